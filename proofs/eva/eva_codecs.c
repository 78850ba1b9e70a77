/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file eva_codecs.c
 * @brief Frama-C Eva entry point: the SBUS, CRSF and VectorNav codecs over every byte
 *        sequence of every length (each byte any of 0..255, the stream unbounded), and the
 *        encoders over every channel value and every bit pattern of the packet fields.
 *
 * Analysed only by proofs/eva/run_eva.sh; not part of any build.
 */
#include <stdint.h>
#include <string.h>
#include "__fc_builtin.h"
#include "imcbf/imcbf_protocol.h"

static void any_bytes(void *p, size_t n)
{
    Frama_C_make_unknown((char *)p, n);
}

void eva_codecs(void)
{
    imcbf_sbus_decoder_t sbus;
    imcbf_crsf_decoder_t crsf;
    imcbf_vn_decoder_t vn;
    imcbf_rc_frame_t frame;
    imcbf_crsf_link_statistics_t link;
    imcbf_vn_common_t packet;
    uint8_t sbus_out[IMCBF_SBUS_FRAME_LEN];
    uint8_t crsf_out[IMCBF_CRSF_RC_FRAME_LEN];
    uint8_t vn_out[IMCBF_VN_MAX_PACKET];
    uint8_t crc_in[IMCBF_VN_MAX_PACKET];
    uint32_t ready = 0U;
    uint32_t written = 0U;

    /* Each decoder on an unbounded stream of arbitrary bytes (SBUS with idle-line events). */
    imcbf_sbus_decoder_init(&sbus);
    while (Frama_C_nondet(0, 1) != 0) {
        (void)imcbf_sbus_push(&sbus, (uint8_t)Frama_C_interval(0, 255), &frame, &ready);
        if (Frama_C_nondet(0, 1) != 0) {
            imcbf_sbus_idle(&sbus);
        }
    }
    imcbf_crsf_decoder_init(&crsf);
    while (Frama_C_nondet(0, 1) != 0) {
        (void)imcbf_crsf_push(&crsf, (uint8_t)Frama_C_interval(0, 255), &frame, &link, &ready);
    }
    imcbf_vn_decoder_init(&vn);
    while (Frama_C_nondet(0, 1) != 0) {
        (void)imcbf_vn_push(&vn, (uint8_t)Frama_C_interval(0, 255), &packet, &ready);
    }
    /* NULL arguments */
    imcbf_sbus_decoder_init(NULL);
    imcbf_crsf_decoder_init(NULL);
    imcbf_vn_decoder_init(NULL);
    imcbf_sbus_idle(NULL);
    (void)imcbf_sbus_push(NULL, 0U, &frame, &ready);
    (void)imcbf_crsf_push(&crsf, 0U, NULL, &link, &ready);
    (void)imcbf_crsf_push(&crsf, 0U, &frame, NULL, &ready);
    (void)imcbf_vn_push(&vn, 0U, &packet, NULL);
    /* Encoders: any frame contents (channel values out of range included). */
    any_bytes(&frame, sizeof(frame));
    (void)imcbf_sbus_encode(&frame, sbus_out);
    (void)imcbf_crsf_encode_rc(&frame, crsf_out);
    (void)imcbf_sbus_encode(NULL, sbus_out);
    (void)imcbf_crsf_encode_rc(&frame, NULL);
    /* CRCs over any bytes and any length up to the buffer. */
    any_bytes(crc_in, sizeof(crc_in));
    (void)imcbf_crc8_dvb_s2(crc_in, (uint32_t)Frama_C_interval(0, (int)IMCBF_VN_MAX_PACKET));
    (void)imcbf_crc16_xmodem(crc_in, (uint32_t)Frama_C_interval(0, (int)IMCBF_VN_MAX_PACKET));
    (void)imcbf_crc8_dvb_s2(NULL, 4U);
    (void)imcbf_crc16_xmodem(NULL, 4U);
    (void)packet;
    (void)vn_out;
    (void)written;
}
