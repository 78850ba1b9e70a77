/**
 * @file imcbf_crsf.c
 * @brief CRSF RC channels and link statistics frames: decoder, RC encoder and CRC-8/DVB-S2
 *        (see imcbf_protocol.h).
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

#define CRSF_MIN_LEN (2U)
#define CRSF_MAX_LEN (62U)

/* ------------------------------------------------------------------ CRSF */

void imcbf_crsf_decoder_init(imcbf_crsf_decoder_t *dec)
{
    if (dec != NULL) {
        (void)memset(dec, 0, sizeof(*dec));
    }
}

uint8_t imcbf_crc8_dvb_s2(const uint8_t *data, uint32_t len)
{
    uint32_t crc = 0U;
    if (data != NULL) {
        uint32_t i;
        /*@ loop invariant bound: 0 <= i <= len;
            loop assigns i, crc;
            loop variant len - i; */
#ifndef IMCBF_PROOF_BROKEN_WP
        for (i = 0U; i < len; i++) {
#else
        for (i = 0U; i <= len; i++) { /* proofs/wp/run_wp.sh --broken only: WP must then fail */
#endif
            uint32_t b;
            crc ^= (uint32_t)data[i];
            /*@ loop invariant bound: 0 <= b <= 8;
                loop assigns b, crc;
                loop variant 8 - b; */
            for (b = 0U; b < 8U; b++) {
                crc = ((crc & 0x80U) != 0U) ? (((crc << 1U) ^ 0xD5U) & 0xFFU) : ((crc << 1U) & 0xFFU);
            }
        }
    }
    return (uint8_t)crc;
}

static uint32_t crsf_address_ok(uint8_t a)
{
    return ((a == 0xC8U) || (a == 0xEAU) || (a == 0xECU) || (a == 0xEEU)) ? 1U : 0U;
}

/** A signed byte of a link statistics payload (SNR, two's complement on the wire). */
static int8_t crsf_signed(uint8_t b)
{
    const int32_t v = (b > 127U) ? ((int32_t)b - 256) : (int32_t)b;
    return (int8_t)v;
}

/** A complete frame with a good CRC in dec->buf (dec->len bytes): the output it gives. */
static uint32_t crsf_deliver(imcbf_crsf_decoder_t *dec, imcbf_rc_frame_t *frame, imcbf_crsf_link_statistics_t *link)
{
    uint32_t ready = IMCBF_CRSF_READY_NONE;
    const uint32_t payload = dec->len - 4U; /* address, length, type and CRC around it */
    const uint8_t type = dec->buf[2];
    if ((type == IMCBF_CRSF_TYPE_RC_CHANNELS) && (payload == IMCBF_CRSF_RC_PAYLOAD_LEN)) {
        imcbf_rc_unpack(&dec->buf[3], frame->channels);
        frame->digital17 = 0U;
        frame->digital18 = 0U;
        frame->frame_lost = 0U;
        frame->failsafe = 0U;
        dec->frames++;
        ready = IMCBF_CRSF_READY_RC;
    } else if ((type == IMCBF_CRSF_TYPE_LINK_STATISTICS) && (payload == IMCBF_CRSF_LINK_STATISTICS_PAYLOAD_LEN)) {
        const uint8_t *p = &dec->buf[3];
        (void)memcpy(link->frame, dec->buf, IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN);
        link->uplink_rssi_ant1 = p[0];
        link->uplink_rssi_ant2 = p[1];
        link->uplink_lq = p[2];
        link->uplink_snr = crsf_signed(p[3]);
        link->active_antenna = p[4];
        link->rf_mode = p[5];
        link->uplink_tx_power = p[6];
        link->downlink_rssi = p[7];
        link->downlink_lq = p[8];
        link->downlink_snr = crsf_signed(p[9]);
        dec->link_statistics++;
        ready = IMCBF_CRSF_READY_LINK_STATISTICS;
    } else if ((type == IMCBF_CRSF_TYPE_RC_CHANNELS) || (type == IMCBF_CRSF_TYPE_LINK_STATISTICS)) {
        dec->length_errors++;
    } else {
        dec->other_frames++;
    }
    return ready;
}

imcbf_error_t imcbf_crsf_push(imcbf_crsf_decoder_t *dec, uint8_t byte, imcbf_rc_frame_t *frame,
                              imcbf_crsf_link_statistics_t *link, uint32_t *ready)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((dec != NULL) && (frame != NULL) && (link != NULL) && (ready != NULL)) {
        uint32_t pass;
        *ready = IMCBF_CRSF_READY_NONE;
        if (dec->len >= IMCBF_CRSF_MAX_FRAME) {
            dec->len = 0U; /* cannot happen through this API; keeps the buffer in bounds */
        }
        dec->buf[dec->len] = byte;
        dec->len++;
        for (pass = 0U; (pass < IMCBF_CRSF_MAX_FRAME) && (dec->len > 0U); pass++) {
            uint32_t drop = 0U;
            const uint32_t flen = (uint32_t)dec->buf[1]; /* meaningful once len >= 2 */
            if (crsf_address_ok(dec->buf[0]) == 0U) { /* NOLINT(bugprone-branch-clone): MISRA.md T3 */
                drop = 1U;
            } else if (dec->len < 2U) { /* NOLINT(bugprone-branch-clone): MISRA.md T3 */
                /* a possible frame start, length byte not yet received */
            } else if ((flen < CRSF_MIN_LEN) || (flen > CRSF_MAX_LEN)) {
                drop = 1U;
            } else if (dec->len == (flen + 2U)) {
                const uint32_t body = flen - 1U; /* type + payload */
                if (imcbf_crc8_dvb_s2(&dec->buf[2], body) == dec->buf[dec->len - 1U]) {
                    *ready = crsf_deliver(dec, frame, link);
                    dec->len = 0U;
                } else {
                    dec->crc_errors++;
                    drop = 1U;
                }
            } else {
                /* a possible frame start, still incomplete */
            }
            if (drop == 0U) {
                break;
            }
            imcbf_codec_drop(dec->buf, &dec->len, 1U, IMCBF_CRSF_MAX_FRAME);
            dec->dropped++;
        }
        err = IMCBF_OK;
    }
    return err;
}

imcbf_error_t imcbf_crsf_encode_rc(const imcbf_rc_frame_t *frame, uint8_t out[IMCBF_CRSF_RC_FRAME_LEN])
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((frame != NULL) && (out != NULL)) {
        err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        if (imcbf_rc_valid(frame->channels) != 0U) {
            out[0] = IMCBF_CRSF_ADDRESS_FLIGHT_CONTROLLER;
            out[1] = (uint8_t)(IMCBF_CRSF_RC_PAYLOAD_LEN + 2U);
            out[2] = IMCBF_CRSF_TYPE_RC_CHANNELS;
            imcbf_rc_pack(frame->channels, &out[3]);
            out[IMCBF_CRSF_RC_FRAME_LEN - 1U] = imcbf_crc8_dvb_s2(&out[2], IMCBF_CRSF_RC_PAYLOAD_LEN + 1U);
            err = IMCBF_OK;
        }
    }
    return err;
}
