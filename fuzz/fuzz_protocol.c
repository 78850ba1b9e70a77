/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fuzz_protocol.c
 * @brief libFuzzer target: arbitrary bytes through the SBUS, CRSF and VectorNav decoders
 *        (with SBUS idle-line events at 0xFF bytes). Traps on an out-of-range channel, a
 *        decoder error, a re-encoded frame that does not decode to the same values, or a CRSF
 *        link statistics frame reported that is not whole and valid.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "imcbf/imcbf.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    imcbf_sbus_decoder_t sb;
    imcbf_crsf_decoder_t cr;
    imcbf_vn_decoder_t vn;
    imcbf_sbus_decoder_init(&sb);
    imcbf_crsf_decoder_init(&cr);
    imcbf_vn_decoder_init(&vn);
    for (size_t i = 0; i < size; i++) {
        imcbf_rc_frame_t rc;
        imcbf_crsf_link_statistics_t ls;
        imcbf_vn_common_t pk;
        uint32_t ready = 0U;
        if (imcbf_sbus_push(&sb, data[i], &rc, &ready) != IMCBF_OK) abort();
        if (ready != 0U) {
            uint8_t enc[IMCBF_SBUS_FRAME_LEN];
            imcbf_sbus_decoder_t again;
            imcbf_rc_frame_t back;
            uint32_t got = 0U;
            if (imcbf_sbus_encode(&rc, enc) != IMCBF_OK) abort(); /* every decoded value is encodable */
            imcbf_sbus_decoder_init(&again);
            for (uint32_t k = 0; k < IMCBF_SBUS_FRAME_LEN; k++) {
                if (imcbf_sbus_push(&again, enc[k], &back, &got) != IMCBF_OK) abort();
            }
            if (got != 1U || memcmp(back.channels, rc.channels, sizeof rc.channels) != 0) abort();
        }
        if (data[i] == 0xFFU) imcbf_sbus_idle(&sb);
        if (imcbf_crsf_push(&cr, data[i], &rc, &ls, &ready) != IMCBF_OK) abort();
        if (ready == IMCBF_CRSF_READY_RC) {
            for (uint32_t c = 0; c < IMCBF_RC_CHANNELS; c++) {
                if (rc.channels[c] > IMCBF_RC_VALUE_MAX) abort();
            }
        } else if (ready == IMCBF_CRSF_READY_LINK_STATISTICS) {
            /* the frame to forward: whole, of its type and length, with a good CRC */
            if (ls.frame[1] != (uint8_t)(IMCBF_CRSF_LINK_STATISTICS_PAYLOAD_LEN + 2U) ||
                ls.frame[2] != IMCBF_CRSF_TYPE_LINK_STATISTICS ||
                imcbf_crc8_dvb_s2(&ls.frame[2], IMCBF_CRSF_LINK_STATISTICS_PAYLOAD_LEN + 1U) !=
                    ls.frame[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN - 1U]) {
                abort();
            }
        } else if (ready != IMCBF_CRSF_READY_NONE) {
            abort();
        }
        if (imcbf_vn_push(&vn, data[i], &pk, &ready) != IMCBF_OK) abort();
        if (ready != 0U && (pk.present & 0x8000U) != 0U) abort();
    }
    return 0;
}
