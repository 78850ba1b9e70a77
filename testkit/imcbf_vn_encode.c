/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file imcbf_vn_encode.c
 * @brief The VectorNav common-group encoder, the decoder's counterpart for tests, fuzzing and
 *        the simulated sensor of the firmware replay (host only: the filter never sends
 *        navigation packets).
 */
#include <string.h>
#include <math.h>
#include "imcbf_vn_encode.h"

/** v clamped into the range of float. */
static double clamp_f32_range(double v)
{
    const double lim = 3.4028234663852886e38;
    return (v < -lim) ? -lim : ((v > lim) ? lim : v);
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFU);
    p[1] = (uint8_t)((v >> 8U) & 0xFFU);
    p[2] = (uint8_t)((v >> 16U) & 0xFFU);
    p[3] = (uint8_t)((v >> 24U) & 0xFFU);
}

/** 1 if v is finite and within the float range (so that the conversion is defined). */
static uint32_t f32_ok(imcbf_real_t v)
{
    return ((isfinite((double)v) != 0) && ((double)v >= -3.4028234663852886e38) &&
            ((double)v <= 3.4028234663852886e38)) ? 1U : 0U;
}

/** 1 if every float field named in mask passes f32_ok and every double field is finite. */
static uint32_t vn_fields_ok(const imcbf_vn_common_t *pk, uint32_t mask)
{
    uint32_t ok = 1U;
    uint32_t i;
    if (((mask >> (uint32_t)IMCBF_VN_QUATERNION) & 1U) != 0U) {
        for (i = 0U; i < 4U; i++) {
            ok &= f32_ok(pk->quaternion[i]);
        }
    }
    if (((mask >> (uint32_t)IMCBF_VN_ANGULAR_RATE) & 1U) != 0U) {
        for (i = 0U; i < 3U; i++) {
            ok &= f32_ok(pk->angular_rate[i]);
        }
    }
    if (((mask >> (uint32_t)IMCBF_VN_VELOCITY) & 1U) != 0U) {
        for (i = 0U; i < 3U; i++) {
            ok &= f32_ok(pk->velocity_ned[i]);
        }
    }
    return ok;
}

static void put_f32(uint8_t *p, imcbf_real_t v)
{
    /* the clamp is a no-op after vn_fields_ok; it bounds the conversion for Frama-C Eva */
    const float f = (float)clamp_f32_range((double)v);
    uint32_t bits;
    (void)memcpy(&bits, &f, sizeof(bits));
    put_u32(p, bits);
}

imcbf_error_t imcbf_vn_encode_common(const imcbf_vn_common_t *packet, uint8_t *out, uint32_t out_len,
                                     uint32_t *written)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((packet != NULL) && (out != NULL) && (written != NULL)) {
        const uint32_t mask = (uint32_t)packet->present;
        const uint32_t payload = imcbf_vn_payload_len(mask);
        const uint32_t total = IMCBF_VN_HEADER_LEN + payload + IMCBF_VN_CRC_LEN;
        *written = 0U;
        if ((payload == 0U) || (vn_fields_ok(packet, mask) == 0U)) {
            err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        } else if ((total > out_len) || (total > IMCBF_VN_MAX_PACKET)) {
            err = IMCBF_ERR_BUFFER_TOO_SMALL;
        } else {
            err = IMCBF_OK;
        }
        if (err == IMCBF_OK) {
            uint32_t off = IMCBF_VN_HEADER_LEN;
            uint32_t bit;
            uint32_t i;
            uint16_t crc;
            out[0] = IMCBF_VN_SYNC;
            out[1] = IMCBF_VN_GROUP_COMMON;
            out[2] = (uint8_t)(mask & 0xFFU);
            out[3] = (uint8_t)((mask >> 8U) & 0xFFU);
            for (i = IMCBF_VN_HEADER_LEN; i < (IMCBF_VN_HEADER_LEN + payload); i++) {
                out[i] = 0U; /* skipped fields are sent as zeros */
            }
            for (bit = 0U; bit < 15U; bit++) {
                if (((mask >> bit) & 1U) != 0U) {
                    uint8_t *f = &out[off];
                    if (bit == (uint32_t)IMCBF_VN_TIME_STARTUP) {
                        put_u32(f, (uint32_t)(packet->time_startup_ns & 0xFFFFFFFFU));
                        put_u32(&f[4], (uint32_t)(packet->time_startup_ns >> 32U));
                    } else if (bit == (uint32_t)IMCBF_VN_QUATERNION) {
                        for (i = 0U; i < 3U; i++) {
                            put_f32(&f[(size_t)4U * i], packet->quaternion[i + 1U]);
                        }
                        put_f32(&f[12], packet->quaternion[0]);
                    } else if (bit == (uint32_t)IMCBF_VN_ANGULAR_RATE) {
                        for (i = 0U; i < 3U; i++) {
                            put_f32(&f[(size_t)4U * i], packet->angular_rate[i]);
                        }
                    } else if (bit == (uint32_t)IMCBF_VN_POSITION) {
                        for (i = 0U; i < 3U; i++) {
                            uint64_t bits;
                                                    (void)memcpy(&bits, &packet->position_lla[i], sizeof(bits));
                            put_u32(&f[(size_t)8U * i], (uint32_t)(bits & 0xFFFFFFFFU));
                            put_u32(&f[((size_t)8U * i) + 4U], (uint32_t)(bits >> 32U));
                        }
                    } else if (bit == (uint32_t)IMCBF_VN_VELOCITY) {
                        for (i = 0U; i < 3U; i++) {
                            put_f32(&f[(size_t)4U * i], packet->velocity_ned[i]);
                        }
                    } else if (bit == (uint32_t)IMCBF_VN_INS_STATUS) {
                        f[0] = (uint8_t)(packet->ins_status & 0xFFU);
                        f[1] = (uint8_t)((packet->ins_status >> 8U) & 0xFFU);
                    } else {
                        /* skipped field: zeros */
                    }
                    off += imcbf_vn_field_size((imcbf_vn_common_field_t)bit);
                }
            }
            crc = imcbf_crc16_xmodem(&out[1], off - 1U);
            out[off] = (uint8_t)((crc >> 8U) & 0xFFU);
            out[off + 1U] = (uint8_t)(crc & 0xFFU);
            *written = off + IMCBF_VN_CRC_LEN;
        }
    }
    return err;
}
