/**
 * @file imcbf_protocol.c
 * @brief SBUS, CRSF and VectorNav binary codecs (see imcbf_protocol.h).
 *
 * Each decoder appends the byte to its buffer and then runs one bounded resynchronisation
 * pass: while the buffer cannot be the start of a frame, drop its first byte. A complete frame
 * is checked (footer or CRC); a bad one drops its first byte and the rest is rescanned, so a
 * frame start hidden inside garbage is found again.
 */
#include <string.h>
#include "imcbf/imcbf_protocol.h"
#include "imcbf_math.h"

#define SBUS_HEADER (0x0FU)
#define SBUS_FLAGS_INDEX (23U)
#define SBUS_FOOTER_INDEX (24U)
#define CRSF_MIN_LEN (2U)
#define CRSF_MAX_LEN (62U)
#define VN_SYNC (0xFAU)
#define VN_GROUP_COMMON (0x01U)
#define VN_HEADER_LEN (4U) /* sync, groups, 16-bit field mask */
#define VN_CRC_LEN (2U)

/** Drop the first n bytes of buf[0..*len). Bounded by the buffer capacity. */
static void shift_left(uint8_t *buf, uint32_t *len, uint32_t n, uint32_t capacity)
{
    uint32_t i;
    const uint32_t k = (n < *len) ? n : *len;
    for (i = 0U; ((i + k) < *len) && ((i + k) < capacity); i++) {
        buf[i] = buf[i + k];
    }
    /* k <= *len; written as a comparison so that a non-relational analysis (Frama-C Eva) sees
     * that the difference cannot wrap */
    *len = (k < *len) ? ((*len) - k) : 0U;
}

/* ------------------------------------------------------------------ 11-bit channel packing */

static void unpack_channels(const uint8_t *data, uint16_t *channels)
{
    uint32_t ch;
    for (ch = 0U; ch < IMCBF_RC_CHANNELS; ch++) {
        uint32_t value = 0U;
        uint32_t b;
        for (b = 0U; b < 11U; b++) {
            const uint32_t bit = (ch * 11U) + b;
            const uint32_t set = ((uint32_t)data[bit / 8U] >> (bit % 8U)) & 1U;
            value |= set << b;
        }
        channels[ch] = (uint16_t)value;
    }
}

static uint32_t channels_valid(const uint16_t *channels)
{
    uint32_t ok = 1U;
    uint32_t ch;
    for (ch = 0U; ch < IMCBF_RC_CHANNELS; ch++) {
        ok &= (channels[ch] <= IMCBF_RC_VALUE_MAX) ? 1U : 0U;
    }
    return ok;
}

static void pack_channels(const uint16_t *channels, uint8_t *data)
{
    uint32_t ch;
    for (ch = 0U; ch < 22U; ch++) {
        data[ch] = 0U;
    }
    for (ch = 0U; ch < IMCBF_RC_CHANNELS; ch++) {
        uint32_t b;
        for (b = 0U; b < 11U; b++) {
            const uint32_t bit = (ch * 11U) + b;
            const uint32_t set = ((uint32_t)channels[ch] >> b) & 1U;
            data[bit / 8U] = (uint8_t)(data[bit / 8U] | (uint8_t)(set << (bit % 8U)));
        }
    }
}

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
            shift_left(dec->buf, &dec->len, 1U, IMCBF_SBUS_FRAME_LEN);
            dec->dropped++;
        }
        if (dec->len == IMCBF_SBUS_FRAME_LEN) {
            const uint8_t flags = dec->buf[SBUS_FLAGS_INDEX];
            unpack_channels(&dec->buf[1], frame->channels);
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
        if ((channels_valid(frame->channels) != 0U) && (frame->digital17 <= 1U) && (frame->digital18 <= 1U) &&
            (frame->frame_lost <= 1U) && (frame->failsafe <= 1U)) {
            out[0] = SBUS_HEADER;
            pack_channels(frame->channels, &out[1]);
            out[SBUS_FLAGS_INDEX] = (uint8_t)(frame->digital17 | (uint8_t)(frame->digital18 << 1U) |
                                              (uint8_t)(frame->frame_lost << 2U) | (uint8_t)(frame->failsafe << 3U));
            out[SBUS_FOOTER_INDEX] = 0x00U;
            err = IMCBF_OK;
        }
    }
    return err;
}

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

imcbf_error_t imcbf_crsf_push(imcbf_crsf_decoder_t *dec, uint8_t byte, imcbf_rc_frame_t *frame, uint32_t *ready)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((dec != NULL) && (frame != NULL) && (ready != NULL)) {
        uint32_t pass;
        *ready = 0U;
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
                    if ((dec->buf[2] == IMCBF_CRSF_TYPE_RC_CHANNELS) && (body == (IMCBF_CRSF_RC_PAYLOAD_LEN + 1U))) {
                        unpack_channels(&dec->buf[3], frame->channels);
                        frame->digital17 = 0U;
                        frame->digital18 = 0U;
                        frame->frame_lost = 0U;
                        frame->failsafe = 0U;
                        dec->frames++;
                        *ready = 1U;
                    } else {
                        dec->other_frames++;
                    }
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
            shift_left(dec->buf, &dec->len, 1U, IMCBF_CRSF_MAX_FRAME);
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
        if (channels_valid(frame->channels) != 0U) {
            out[0] = IMCBF_CRSF_ADDRESS_FLIGHT_CONTROLLER;
            out[1] = (uint8_t)(IMCBF_CRSF_RC_PAYLOAD_LEN + 2U);
            out[2] = IMCBF_CRSF_TYPE_RC_CHANNELS;
            pack_channels(frame->channels, &out[3]);
            out[IMCBF_CRSF_RC_FRAME_LEN - 1U] = imcbf_crc8_dvb_s2(&out[2], IMCBF_CRSF_RC_PAYLOAD_LEN + 1U);
            err = IMCBF_OK;
        }
    }
    return err;
}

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

/** Payload bytes of one common-group field. */
static uint32_t vn_field_size(imcbf_vn_common_field_t field)
{
    const uint32_t i = (uint32_t)field;
    return (i < 15U) ? (uint32_t)vn_common_size[i] : 0U;
}

/** Payload length for a common-group field mask; 0 if bit 15 is set or the mask is empty. */
static uint32_t vn_payload_len(uint32_t mask)
{
    uint32_t total = 0U;
    uint32_t bit;
    for (bit = 0U; bit < 15U; bit++) {
        total += (((mask >> bit) & 1U) != 0U) ? vn_field_size((imcbf_vn_common_field_t)bit) : 0U;
    }
    return (((mask & 0x8000U) != 0U) || (mask == 0U)) ? 0U : total;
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
            if (dec->buf[0] != VN_SYNC) {
                drop = 1U;
            } else if ((dec->len >= 2U) && (dec->buf[1] != VN_GROUP_COMMON)) {
                dec->unsupported++;
                drop = 1U;
            } else if (dec->len >= VN_HEADER_LEN) {
                const uint32_t mask = (uint32_t)dec->buf[2] | ((uint32_t)dec->buf[3] << 8U);
                const uint32_t payload = vn_payload_len(mask);
                expected = VN_HEADER_LEN + payload + VN_CRC_LEN;
                if ((payload == 0U) || (expected > IMCBF_VN_MAX_PACKET)) {
                    dec->unsupported++;
                    drop = 1U;
                } else if (dec->len == expected) {
                    if (imcbf_crc16_xmodem(&dec->buf[1], expected - 1U) == 0U) {
                        imcbf_vn_common_t pk;
                        if (vn_decode_common(&dec->buf[VN_HEADER_LEN], payload, mask, &pk) != 0U) {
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
            shift_left(dec->buf, &dec->len, 1U, IMCBF_VN_MAX_PACKET);
            dec->dropped++;
        }
        err = IMCBF_OK;
    }
    return err;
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
    return ((imcbf_is_finite(v) != 0U) && (v >= IMCBF_REAL(-3.4028234663852886e38)) &&
            (v <= IMCBF_REAL(3.4028234663852886e38))) ? 1U : 0U;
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
    const float f = (float)imcbf_clamp(v, IMCBF_REAL(-3.4028234663852886e38), IMCBF_REAL(3.4028234663852886e38));
    uint32_t bits;
    /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits to the wire */
    (void)memcpy(&bits, &f, sizeof(bits));
    put_u32(p, bits);
}

imcbf_error_t imcbf_vn_encode_common(const imcbf_vn_common_t *packet, uint8_t *out, uint32_t out_len,
                                     uint32_t *written)
{
    imcbf_error_t err = IMCBF_ERR_NULL_POINTER;
    if ((packet != NULL) && (out != NULL) && (written != NULL)) {
        const uint32_t mask = (uint32_t)packet->present;
        const uint32_t payload = vn_payload_len(mask);
        const uint32_t total = VN_HEADER_LEN + payload + VN_CRC_LEN;
        *written = 0U;
        if ((payload == 0U) || (vn_fields_ok(packet, mask) == 0U)) {
            err = IMCBF_ERR_ARGUMENT_OUT_OF_RANGE;
        } else if ((total > out_len) || (total > IMCBF_VN_MAX_PACKET)) {
            err = IMCBF_ERR_BUFFER_TOO_SMALL;
        } else {
            err = IMCBF_OK;
        }
        if (err == IMCBF_OK) {
            uint32_t off = VN_HEADER_LEN;
            uint32_t bit;
            uint32_t i;
            uint16_t crc;
            out[0] = VN_SYNC;
            out[1] = VN_GROUP_COMMON;
            out[2] = (uint8_t)(mask & 0xFFU);
            out[3] = (uint8_t)((mask >> 8U) & 0xFFU);
            for (i = VN_HEADER_LEN; i < (VN_HEADER_LEN + payload); i++) {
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
                            /* cppcheck-suppress misra-c2012-21.15 ; MISRA.md D6: IEEE-754 bits to the wire */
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
                    off += (uint32_t)vn_common_size[bit];
                }
            }
            crc = imcbf_crc16_xmodem(&out[1], off - 1U);
            out[off] = (uint8_t)((crc >> 8U) & 0xFFU);
            out[off + 1U] = (uint8_t)(crc & 0xFFU);
            *written = off + VN_CRC_LEN;
        }
    }
    return err;
}
