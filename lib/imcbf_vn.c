/**
 * @file imcbf_vn.c
 * @brief VectorNav binary output, common group: decoder and CRC-16/XMODEM (see imcbf_protocol.h).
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


/* ------------------------------------------------------------------ VectorNav */

/** Payload bytes of each common-group field (bit 15 is not a field). */
static const uint8_t vn_common_size[15] = {8U, 8U, 8U, 12U, 16U, 12U, 24U, 12U, 12U, 24U, 20U, 28U, 2U, 4U, 8U};

void imcbf_vn_decoder_init(imcbf_vn_decoder_t *dec)
{
    if (dec != NULL) {
        (void)memset(dec, 0, sizeof(*dec));
    }
}

uint16_t imcbf_crc16_xmodem(const uint8_t *data, uint32_t len)
{
    uint32_t crc = 0U;
    if (data != NULL) {
        uint32_t i;
        /*@ loop invariant bound: 0 <= i <= len;
            loop assigns i, crc;
            loop variant len - i; */
        for (i = 0U; i < len; i++) {
            uint32_t b;
            crc ^= ((uint32_t)data[i] << 8U);
            /*@ loop invariant bound: 0 <= b <= 8;
                loop assigns b, crc;
                loop variant 8 - b; */
            for (b = 0U; b < 8U; b++) {
                crc = ((crc & 0x8000U) != 0U) ? (((crc << 1U) ^ 0x1021U) & 0xFFFFU) : ((crc << 1U) & 0xFFFFU);
            }
        }
    }
    return (uint16_t)crc;
}

uint32_t imcbf_vn_field_size(imcbf_vn_common_field_t field)
{
    const uint32_t i = (uint32_t)field;
    return (i < 15U) ? (uint32_t)vn_common_size[i] : 0U;
}

uint32_t imcbf_vn_payload_len(uint32_t mask)
{
    uint32_t total = 0U;
    uint32_t bit;
    for (bit = 0U; bit < 15U; bit++) {
        total += (((mask >> bit) & 1U) != 0U) ? imcbf_vn_field_size((imcbf_vn_common_field_t)bit) : 0U;
    }
    return ((mask & 0x8000U) != 0U) ? 0U : total; /* an empty mask sums to 0 */
}

static uint32_t le_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8U) | ((uint32_t)p[2] << 16U) | ((uint32_t)p[3] << 24U);
}

static uint64_t le_u64(const uint8_t *p)
{
    return (uint64_t)le_u32(p) | ((uint64_t)le_u32(&p[4]) << 32U);
}

/*
 * Wire floats are classified by their bits before they become values: a packet with a NaN or
 * Inf field is dropped (never passed on). The tests are plain comparisons of the bit pattern
 * (finite positive below the +Inf pattern, finite negative from the sign bit to below -Inf),
 * so that Frama-C Eva bounds the value it reinterprets (proofs/eva/).
 */
static imcbf_real_t le_f32(const uint8_t *p, uint32_t *finite)
{
    const uint32_t bits = le_u32(p);
    float f = 0.0F;
    if ((bits < 0x7F800000U) || ((bits >= 0x80000000U) && (bits < 0xFF800000U))) {
        /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits from the wire */
        (void)memcpy(&f, &bits, sizeof(f));
    } else {
        *finite = 0U;
    }
    return (imcbf_real_t)f;
}

static double le_f64(const uint8_t *p, uint32_t *finite)
{
    const uint64_t bits = le_u64(p);
    double d = 0.0;
    if ((bits < 0x7FF0000000000000ULL) || ((bits >= 0x8000000000000000ULL) && (bits < 0xFFF0000000000000ULL))) {
        /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits from the wire */
        (void)memcpy(&d, &bits, sizeof(d));
    } else {
        *finite = 0U;
    }
    return d;
}

/** Decode the payload into pk; returns 0 if a float field is NaN or Inf. */
static uint32_t vn_decode_common(const uint8_t *payload, uint32_t payload_len, uint32_t mask, imcbf_vn_common_t *pk)
{
    uint32_t finite = 1U;
    uint32_t off = 0U;
    uint32_t bit;
    uint32_t i;
    (void)memset(pk, 0, sizeof(*pk));
    pk->present = (uint16_t)mask;
    for (bit = 0U; bit < 15U; bit++) {
        /* payload_len is the sum of the field sizes of mask, so the second test always holds;
         * it bounds the reads for Frama-C Eva, which cannot relate off to mask */
        if ((((mask >> bit) & 1U) != 0U) && ((off + (uint32_t)vn_common_size[bit]) <= payload_len)) {
            const uint8_t *f = &payload[off];
            if (bit == (uint32_t)IMCBF_VN_TIME_STARTUP) {
                pk->time_startup_ns = le_u64(f);
            } else if (bit == (uint32_t)IMCBF_VN_QUATERNION) {
                /* wire order x, y, z, w (scalar last) -> [w, x, y, z] */
                pk->quaternion[0] = le_f32(&f[12], &finite);
                for (i = 0U; i < 3U; i++) {
                    pk->quaternion[i + 1U] = le_f32(&f[(size_t)4U * i], &finite);
                }
            } else if (bit == (uint32_t)IMCBF_VN_ANGULAR_RATE) {
                for (i = 0U; i < 3U; i++) {
                    pk->angular_rate[i] = le_f32(&f[(size_t)4U * i], &finite);
                }
            } else if (bit == (uint32_t)IMCBF_VN_POSITION) {
                for (i = 0U; i < 3U; i++) {
                    pk->position_lla[i] = le_f64(&f[(size_t)8U * i], &finite);
                }
            } else if (bit == (uint32_t)IMCBF_VN_VELOCITY) {
                for (i = 0U; i < 3U; i++) {
                    pk->velocity_ned[i] = le_f32(&f[(size_t)4U * i], &finite);
                }
            } else if (bit == (uint32_t)IMCBF_VN_INS_STATUS) {
                pk->ins_status = (uint16_t)((uint32_t)f[0] | ((uint32_t)f[1] << 8U));
            } else {
                /* a field this codec skips */
            }
            off += (uint32_t)vn_common_size[bit];
        }
    }
    return finite;
}

imcbf_error_t imcbf_vn_push(imcbf_vn_decoder_t *dec, uint8_t byte, imcbf_vn_common_t *packet, uint32_t *ready)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((dec != NULL) && (packet != NULL) && (ready != NULL)) {
        uint32_t pass;
        *ready = 0U;
        if (dec->len >= IMCBF_VN_MAX_PACKET) {
            dec->len = 0U; /* cannot happen through this API; keeps the buffer in bounds */
        }
        dec->buf[dec->len] = byte;
        dec->len++;
        for (pass = 0U; (pass < IMCBF_VN_MAX_PACKET) && (dec->len > 0U); pass++) {
            uint32_t drop = 0U;
            uint32_t expected = 0U;
            if (dec->buf[0] != IMCBF_VN_SYNC) {
                drop = 1U;
            } else if ((dec->len >= 2U) && (dec->buf[1] != IMCBF_VN_GROUP_COMMON)) {
                dec->unsupported++;
                drop = 1U;
            } else if (dec->len >= IMCBF_VN_HEADER_LEN) {
                const uint32_t mask = (uint32_t)dec->buf[2] | ((uint32_t)dec->buf[3] << 8U);
                const uint32_t payload = imcbf_vn_payload_len(mask);
                expected = IMCBF_VN_HEADER_LEN + payload + IMCBF_VN_CRC_LEN;
                if ((payload == 0U) || (expected > IMCBF_VN_MAX_PACKET)) {
                    dec->unsupported++;
                    drop = 1U;
                } else if (dec->len == expected) {
                    if (imcbf_crc16_xmodem(&dec->buf[1], expected - 1U) == 0U) {
                        imcbf_vn_common_t pk;
                        if (vn_decode_common(&dec->buf[IMCBF_VN_HEADER_LEN], payload, mask, &pk) != 0U) {
                            *packet = pk;
                            dec->packets++;
                            *ready = 1U;
                        } else {
                            dec->nonfinite++;
                        }
                        dec->len = 0U;
                    } else {
                        dec->crc_errors++;
                        drop = 1U;
                    }
                } else {
                    /* incomplete */
                }
            } else {
                /* header incomplete */
            }
            dec->expected = expected;
            if (drop == 0U) {
                break;
            }
            imcbf_codec_drop(dec->buf, &dec->len, 1U, IMCBF_VN_MAX_PACKET);
            dec->dropped++;
        }
        err = IMCBF_OK;
    }
    return err;
}
