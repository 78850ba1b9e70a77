/**
 * @file imcbf_sbus.c
 * @brief SBUS receiver frames: decoder and encoder (see imcbf_protocol.h).
 *
 * Each decoder appends the byte to its buffer and then runs one bounded resynchronisation
 * pass: while the buffer cannot be the start of a frame, drop its first byte. A complete frame
 * is checked (footer or CRC); a bad one drops its first byte and the rest is rescanned, so a
 * frame start hidden inside garbage is found again.
 */
#include <string.h>
#include "imcbf/imcbf_protocol.h"
#include "imcbf_codec.h"
#include "imcbf_math.h"

#define SBUS_HEADER (0x0FU)
#define SBUS_FLAGS_INDEX (23U)
#define SBUS_FOOTER_INDEX (24U)

/* ------------------------------------------------------------------ SBUS */

void imcbf_sbus_decoder_init(imcbf_sbus_decoder_t *dec)
{
    if (dec != NULL) {
        (void)memset(dec, 0, sizeof(*dec));
    }
}

static uint32_t sbus_footer_ok(uint8_t f)
{
    /* 0x00 (SBUS), or an SBUS2 telemetry-slot footer 0x04, 0x14, 0x24, 0x34 */
    return ((f == 0x00U) || ((f & 0xCFU) == 0x04U)) ? 1U : 0U;
}

imcbf_error_t imcbf_sbus_push(imcbf_sbus_decoder_t *dec, uint8_t byte, imcbf_rc_frame_t *frame, uint32_t *ready)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((dec != NULL) && (frame != NULL) && (ready != NULL)) {
        uint32_t pass;
        *ready = 0U;
        if (dec->len >= IMCBF_SBUS_FRAME_LEN) {
            dec->len = 0U; /* cannot happen through this API; keeps the buffer in bounds */
        }
        dec->buf[dec->len] = byte;
        dec->len++;
        for (pass = 0U; (pass < IMCBF_SBUS_FRAME_LEN) && (dec->len > 0U); pass++) {
            const uint32_t bad_start = (dec->buf[0] != SBUS_HEADER) ? 1U : 0U;
            const uint32_t bad_end = ((dec->len == IMCBF_SBUS_FRAME_LEN) &&
                                      ((sbus_footer_ok(dec->buf[SBUS_FOOTER_INDEX]) == 0U) ||
                                       ((dec->buf[SBUS_FLAGS_INDEX] & 0xF0U) != 0U))) ? 1U : 0U;
            if ((bad_start | bad_end) == 0U) {
                break;
            }
            imcbf_codec_drop(dec->buf, &dec->len, 1U, IMCBF_SBUS_FRAME_LEN);
            dec->dropped++;
        }
        if (dec->len == IMCBF_SBUS_FRAME_LEN) {
            const uint8_t flags = dec->buf[SBUS_FLAGS_INDEX];
            imcbf_rc_unpack(&dec->buf[1], frame->channels);
            frame->digital17 = (uint8_t)(flags & 0x01U);
            frame->digital18 = (uint8_t)((flags >> 1U) & 0x01U);
            frame->frame_lost = (uint8_t)((flags >> 2U) & 0x01U);
            frame->failsafe = (uint8_t)((flags >> 3U) & 0x01U);
            dec->frames++;
            dec->len = 0U;
            *ready = 1U;
        }
        err = IMCBF_OK;
    }
    return err;
}

void imcbf_sbus_idle(imcbf_sbus_decoder_t *dec)
{
    if (dec != NULL) {
        dec->dropped += dec->len;
        dec->len = 0U;
    }
}

imcbf_error_t imcbf_sbus_encode(const imcbf_rc_frame_t *frame, uint8_t out[IMCBF_SBUS_FRAME_LEN])
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((frame != NULL) && (out != NULL)) {
        err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        if ((imcbf_rc_valid(frame->channels) != 0U) && (frame->digital17 <= 1U) && (frame->digital18 <= 1U) &&
            (frame->frame_lost <= 1U) && (frame->failsafe <= 1U)) {
            out[0] = SBUS_HEADER;
            imcbf_rc_pack(frame->channels, &out[1]);
            out[SBUS_FLAGS_INDEX] = (uint8_t)(frame->digital17 | (uint8_t)(frame->digital18 << 1U) |
                                              (uint8_t)(frame->frame_lost << 2U) | (uint8_t)(frame->failsafe << 3U));
            out[SBUS_FOOTER_INDEX] = 0x00U;
            err = IMCBF_OK;
        }
    }
    return err;
}
