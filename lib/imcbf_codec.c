/**
 * @file imcbf_codec.c
 * @brief What the wire codecs share: dropping bytes from a receive buffer while
 *        resynchronising, and the 11-bit channel packing of SBUS and CRSF RC frames.
 */
#include "imcbf_codec.h"
#include "imcbf_math.h"

/** Drop the first n bytes of buf[0..*len). Bounded by the buffer capacity (imcbf_count_cap). */
void imcbf_codec_drop(uint8_t *buf, uint32_t *len, uint32_t n, uint32_t capacity)
{
    uint32_t i;
    const uint32_t k = (n < *len) ? n : *len;
    for (i = 0U; (i + k) < imcbf_count_cap(*len, capacity); i++) {
        buf[i] = buf[i + k];
    }
    /* k <= *len; written as a comparison so that a non-relational analysis (Frama-C Eva) sees
     * that the difference cannot wrap */
    *len = (k < *len) ? ((*len) - k) : 0U;
}

void imcbf_rc_unpack(const uint8_t *data, uint16_t *channels)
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

uint32_t imcbf_rc_valid(const uint16_t *channels)
{
    uint32_t ok = 1U;
    uint32_t ch;
    for (ch = 0U; ch < IMCBF_RC_CHANNELS; ch++) {
        ok &= (channels[ch] <= IMCBF_RC_VALUE_MAX) ? 1U : 0U;
    }
    return ok;
}

void imcbf_rc_pack(const uint16_t *channels, uint8_t *data)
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
