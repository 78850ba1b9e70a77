/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file test_protocol.c
 * @brief SBUS, CRSF (RC channels and link statistics) and VectorNav codecs: known vectors, round
 *        trips, and garbage, cut frames, wrong CRCs, addresses and lengths.
 */
#include "test_util.h"
#include "imcbf_vn_encode.h"

static uint32_t feed_sbus(imcbf_sbus_decoder_t *d, const uint8_t *b, uint32_t n, imcbf_rc_frame_t *out)
{
    uint32_t frames = 0U;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t ready = 9U;
        assert_int_equal(imcbf_sbus_push(d, b[i], out, &ready), IMCBF_OK);
        assert_true(ready <= 1U);
        frames += ready;
    }
    return frames;
}

static void random_frame(uint64_t *rng, imcbf_rc_frame_t *f)
{
    for (uint32_t c = 0; c < IMCBF_RC_CHANNELS; c++) {
        f->channels[c] = (uint16_t)(cl_uniform(rng) * 2048.0);
    }
    f->digital17 = (uint8_t)(cl_uniform(rng) < 0.5);
    f->digital18 = (uint8_t)(cl_uniform(rng) < 0.5);
    f->frame_lost = (uint8_t)(cl_uniform(rng) < 0.5);
    f->failsafe = (uint8_t)(cl_uniform(rng) < 0.5);
}

static void test_sbus_vectors(void **state)
{
    (void)state;
    imcbf_rc_frame_t f;
    uint8_t b[IMCBF_SBUS_FRAME_LEN];
    memset(&f, 0, sizeof f);
    f.channels[0] = 0x7FF; /* all ones: bytes 1..2 = 0xFF 0x07 */
    f.channels[1] = 0x001; /* bit 11 of the stream: byte 2 bit 3 */
    f.failsafe = 1;
    assert_int_equal(imcbf_sbus_encode(&f, b), IMCBF_OK);
    assert_int_equal(b[0], 0x0F);
    assert_int_equal(b[1], 0xFF);
    assert_int_equal(b[2], 0x0F);
    assert_int_equal(b[3], 0x00);
    assert_int_equal(b[23], 0x08);
    assert_int_equal(b[24], 0x00);
    /* all channels at the centre 992 */
    for (uint32_t c = 0; c < 16; c++) f.channels[c] = 992;
    f.failsafe = 0;
    assert_int_equal(imcbf_sbus_encode(&f, b), IMCBF_OK);
    imcbf_sbus_decoder_t d;
    imcbf_rc_frame_t out;
    imcbf_sbus_decoder_init(&d);
    assert_int_equal(feed_sbus(&d, b, 25, &out), 1U);
    for (uint32_t c = 0; c < 16; c++) assert_int_equal(out.channels[c], 992);
    /* bad arguments */
    f.channels[3] = 2048;
    assert_int_equal(imcbf_sbus_encode(&f, b), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_sbus_encode(NULL, b), IMCBF_ERR_NULL_POINTER);
    uint32_t ready;
    assert_int_equal(imcbf_sbus_push(NULL, 0, &out, &ready), IMCBF_ERR_NULL_POINTER);
    imcbf_sbus_decoder_init(NULL);
}

static void test_sbus_stream(void **state)
{
    (void)state;
    uint64_t rng = 5;
    imcbf_sbus_decoder_t d;
    imcbf_sbus_decoder_init(&d);
    for (int k = 0; k < 2000; k++) {
        imcbf_rc_frame_t f, out;
        uint8_t b[25];
        random_frame(&rng, &f);
        assert_int_equal(imcbf_sbus_encode(&f, b), IMCBF_OK);
        if (k % 7 == 3) {
            /* garbage between frames, including stray headers, then the inter-frame gap */
            const uint8_t junk[5] = {0x0F, 0x12, 0x0F, 0xFF, 0x00};
            (void)feed_sbus(&d, junk, (uint32_t)(k % 5) + 1U, &out);
            imcbf_sbus_idle(&d);
        }
        if (k % 11 == 5) {
            (void)feed_sbus(&d, b, 12, &out); /* a frame cut in half, the gap, then a whole one */
            imcbf_sbus_idle(&d);
        }
        const uint32_t n = feed_sbus(&d, b, 25, &out);
        assert_int_equal(n, 1U);
        {
            assert_memory_equal(out.channels, f.channels, sizeof f.channels);
            assert_int_equal(out.failsafe, f.failsafe);
            assert_int_equal(out.frame_lost, f.frame_lost);
            assert_int_equal(out.digital17, f.digital17);
            assert_int_equal(out.digital18, f.digital18);
        }
    }
    /* with the idle-line signal every whole frame decodes */
    assert_int_equal(d.frames, 2000U);
    assert_true(d.dropped > 0U);
    /* SBUS2 footers are accepted, a wrong footer is not */
    imcbf_rc_frame_t f, out;
    uint8_t b[25];
    memset(&f, 0, sizeof f);
    assert_int_equal(imcbf_sbus_encode(&f, b), IMCBF_OK);
    imcbf_sbus_decoder_init(&d);
    b[24] = 0x14;
    assert_int_equal(feed_sbus(&d, b, 25, &out), 1U);
    b[24] = 0x55;
    assert_int_equal(feed_sbus(&d, b, 25, &out), 0U);
    /* without the gap the decoder still finds the next header: back-to-back frames after a
     * stray byte decode again within two frames */
    imcbf_sbus_decoder_init(&d);
    b[24] = 0x00;
    const uint8_t stray = 0x0F;
    (void)feed_sbus(&d, &stray, 1, &out);
    uint32_t got = 0U;
    for (int k = 0; k < 4; k++) got += feed_sbus(&d, b, 25, &out);
    assert_true(got >= 2U);
    imcbf_sbus_idle(NULL);
}

/* link statistics frames met by feed_crsf, and the last one */
static uint32_t crsf_links;
static imcbf_crsf_link_statistics_t crsf_link;

/** Feed bytes; returns the RC channels frames decoded (link statistics go to crsf_links). */
static uint32_t feed_crsf(imcbf_crsf_decoder_t *d, const uint8_t *b, uint32_t n, imcbf_rc_frame_t *out)
{
    uint32_t frames = 0U;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t ready = 9U;
        assert_int_equal(imcbf_crsf_push(d, b[i], out, &crsf_link, &ready), IMCBF_OK);
        assert_true(ready <= IMCBF_CRSF_READY_LINK_STATISTICS);
        frames += (ready == IMCBF_CRSF_READY_RC) ? 1U : 0U;
        crsf_links += (ready == IMCBF_CRSF_READY_LINK_STATISTICS) ? 1U : 0U;
    }
    return frames;
}

/** A link statistics frame (address 0xC8) with the payload bytes p[10] and its CRC. */
static void crsf_link_frame(const uint8_t p[10], uint8_t out[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN])
{
    out[0] = 0xC8;
    out[1] = 12;
    out[2] = 0x14;
    memcpy(&out[3], p, 10);
    out[13] = imcbf_crc8_dvb_s2(&out[2], 11);
}

static void test_crsf(void **state)
{
    (void)state;
    const uint8_t check[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    assert_int_equal(imcbf_crc8_dvb_s2(check, 9), 0xBC); /* CRC-8/DVB-S2 check value */
    assert_int_equal(imcbf_crc8_dvb_s2(NULL, 9), 0);
    uint64_t rng = 17;
    imcbf_crsf_decoder_t d;
    imcbf_crsf_decoder_init(&d);
    imcbf_rc_frame_t f, out;
    uint8_t b[IMCBF_CRSF_RC_FRAME_LEN];
    uint32_t good = 0;
    for (int k = 0; k < 1000; k++) {
        random_frame(&rng, &f);
        assert_int_equal(imcbf_crsf_encode_rc(&f, b), IMCBF_OK);
        assert_int_equal(b[0], 0xC8);
        assert_int_equal(b[1], 24);
        assert_int_equal(b[2], 0x16);
        if (k % 9 == 4) {
            const uint8_t junk[4] = {0xC8, 0x63, 0xEE, 0x01}; /* addresses with impossible lengths */
            (void)feed_crsf(&d, junk, 4, &out);
        }
        const uint32_t n = feed_crsf(&d, b, IMCBF_CRSF_RC_FRAME_LEN, &out);
        if (n == 1U) {
            good++;
            assert_memory_equal(out.channels, f.channels, sizeof f.channels);
        }
    }
    assert_true(good >= 1000U - 1000U / 9U - 1U);
    /* wrong CRC: no output, counted */
    imcbf_crsf_decoder_init(&d);
    b[IMCBF_CRSF_RC_FRAME_LEN - 1] ^= 0x5A;
    assert_int_equal(feed_crsf(&d, b, IMCBF_CRSF_RC_FRAME_LEN, &out), 0U);
    assert_int_equal(d.crc_errors, 1U);
    /* wrong address: ignored */
    imcbf_crsf_decoder_init(&d);
    assert_int_equal(imcbf_crsf_encode_rc(&f, b), IMCBF_OK);
    b[0] = 0x42;
    assert_int_equal(feed_crsf(&d, b, IMCBF_CRSF_RC_FRAME_LEN, &out), 0U);
    /* another frame type (battery sensor) with a good CRC: counted, no channels */
    imcbf_crsf_decoder_init(&d);
    uint8_t link[6] = {0xC8, 4, 0x08, 0x11, 0x22, 0};
    link[5] = imcbf_crc8_dvb_s2(&link[2], 3);
    crsf_links = 0;
    assert_int_equal(feed_crsf(&d, link, 6, &out), 0U);
    assert_int_equal(d.other_frames, 1U);
    assert_int_equal(crsf_links, 0U);
    /* an RC frame right after a cut one */
    assert_int_equal(imcbf_crsf_encode_rc(&f, b), IMCBF_OK);
    (void)feed_crsf(&d, b, 10, &out);
    assert_int_equal(feed_crsf(&d, b, IMCBF_CRSF_RC_FRAME_LEN, &out), 1U);
    /* bad arguments */
    f.channels[0] = 4000;
    assert_int_equal(imcbf_crsf_encode_rc(&f, b), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    uint32_t ready;
    assert_int_equal(imcbf_crsf_push(&d, 0, NULL, &crsf_link, &ready), IMCBF_ERR_NULL_POINTER);
    assert_int_equal(imcbf_crsf_push(&d, 0, &out, NULL, &ready), IMCBF_ERR_NULL_POINTER);
}

/** Link statistics frames: reported with their own result, byte for byte, fields decoded; bad
 *  CRC, bad length and cut frames give nothing and are counted; RC frames around them decode
 *  as before. */
static void test_crsf_link_statistics(void **state)
{
    (void)state;
    /* uplink RSSI -45 / -52 dBm, LQ 100 %, SNR +9 dB, antenna 1, RF mode 5, TX power 3,
     * downlink RSSI -61 dBm, LQ 98 %, SNR -5 dB */
    const uint8_t payload[10] = {45, 52, 100, 9, 1, 5, 3, 61, 98, 0xFB};
    uint8_t lf[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN];
    uint8_t rc[IMCBF_CRSF_RC_FRAME_LEN];
    imcbf_crsf_decoder_t d;
    imcbf_rc_frame_t f, out;
    uint64_t rng = 5;
    crsf_link_frame(payload, lf);
    random_frame(&rng, &f);
    assert_int_equal(imcbf_crsf_encode_rc(&f, rc), IMCBF_OK);

    /* alone: the result code on the last byte only, the frame as received, RC output untouched */
    imcbf_crsf_decoder_init(&d);
    memset(&out, 0xA5, sizeof out);
    memset(&crsf_link, 0, sizeof crsf_link);
    for (uint32_t i = 0; i < IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN; i++) {
        uint32_t ready = 9U;
        assert_int_equal(imcbf_crsf_push(&d, lf[i], &out, &crsf_link, &ready), IMCBF_OK);
        assert_int_equal(ready, (i == 13U) ? IMCBF_CRSF_READY_LINK_STATISTICS : IMCBF_CRSF_READY_NONE);
    }
    assert_memory_equal(crsf_link.frame, lf, sizeof lf);
    assert_int_equal(crsf_link.uplink_rssi_ant1, 45);
    assert_int_equal(crsf_link.uplink_rssi_ant2, 52);
    assert_int_equal(crsf_link.uplink_lq, 100);
    assert_int_equal(crsf_link.uplink_snr, 9);
    assert_int_equal(crsf_link.active_antenna, 1);
    assert_int_equal(crsf_link.rf_mode, 5);
    assert_int_equal(crsf_link.uplink_tx_power, 3);
    assert_int_equal(crsf_link.downlink_rssi, 61);
    assert_int_equal(crsf_link.downlink_lq, 98);
    assert_int_equal(crsf_link.downlink_snr, -5);
    assert_int_equal(d.link_statistics, 1U);
    assert_int_equal(d.frames, 0U);
    assert_int_equal(d.other_frames, 0U);
    assert_int_equal(out.channels[0], 0xA5A5);

    /* interleaved with RC frames: each decodes to its own output; an RC frame leaves the link
     * statistics untouched */
    imcbf_crsf_decoder_init(&d);
    crsf_links = 0;
    for (int k = 0; k < 3; k++) {
        memset(&out, 0, sizeof out);
        memset(crsf_link.frame, 0, sizeof crsf_link.frame);
        assert_int_equal(feed_crsf(&d, rc, IMCBF_CRSF_RC_FRAME_LEN, &out), 1U);
        assert_memory_equal(out.channels, f.channels, sizeof f.channels);
        assert_int_equal(crsf_link.frame[0], 0);
        assert_int_equal(feed_crsf(&d, lf, sizeof lf, &out), 0U);
        assert_memory_equal(crsf_link.frame, lf, sizeof lf);
        assert_memory_equal(out.channels, f.channels, sizeof f.channels);
    }
    assert_int_equal(crsf_links, 3U);
    assert_int_equal(d.frames, 3U);
    assert_int_equal(d.link_statistics, 3U);
    assert_int_equal(d.crc_errors + d.length_errors + d.dropped, 0U);

    /* wrong CRC, and a payload byte changed under the CRC: dropped, counted */
    for (uint32_t at = 3; at < IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN; at += 10) {
        uint8_t bad[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN];
        memcpy(bad, lf, sizeof bad);
        bad[at] ^= 0x01;
        imcbf_crsf_decoder_init(&d);
        crsf_links = 0;
        (void)feed_crsf(&d, bad, sizeof bad, &out);
        assert_int_equal(crsf_links, 0U);
        assert_int_equal(d.crc_errors, 1U);
        /* the next good frame decodes */
        assert_int_equal(feed_crsf(&d, lf, sizeof lf, &out), 0U);
        assert_int_equal(crsf_links, 1U);
    }

    /* a good CRC over a payload of 9 or 11 bytes: a length error, no output */
    for (uint32_t len = 9; len <= 11; len += 2) {
        uint8_t bad[16] = {0xC8, (uint8_t)(len + 2U), 0x14};
        for (uint32_t i = 0; i < len; i++) bad[3U + i] = (uint8_t)(10U + i);
        bad[3U + len] = imcbf_crc8_dvb_s2(&bad[2], len + 1U);
        imcbf_crsf_decoder_init(&d);
        crsf_links = 0;
        assert_int_equal(feed_crsf(&d, bad, len + 4U, &out), 0U);
        assert_int_equal(crsf_links, 0U);
        assert_int_equal(d.length_errors, 1U);
        assert_int_equal(d.other_frames + d.link_statistics, 0U);
    }
    /* an RC type frame of the wrong length too */
    {
        uint8_t bad[8] = {0xC8, 4, 0x16, 0x11, 0x22, 0};
        bad[5] = imcbf_crc8_dvb_s2(&bad[2], 3);
        imcbf_crsf_decoder_init(&d);
        assert_int_equal(feed_crsf(&d, bad, 6, &out), 0U);
        assert_int_equal(d.length_errors, 1U);
    }

    /* cut short by the next frame: no link statistics, the RC frame after it decodes */
    for (uint32_t cut = 1; cut < IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN; cut++) {
        imcbf_crsf_decoder_init(&d);
        crsf_links = 0;
        memset(&out, 0, sizeof out);
        (void)feed_crsf(&d, lf, cut, &out);
        assert_int_equal(crsf_links, 0U);
        assert_int_equal(feed_crsf(&d, rc, IMCBF_CRSF_RC_FRAME_LEN, &out), 1U);
        assert_memory_equal(out.channels, f.channels, sizeof f.channels);
        assert_int_equal(crsf_links, 0U);
        assert_int_equal(d.link_statistics, 0U);
        /* the cut frame is consumed as garbage */
        assert_true(d.dropped >= 1U);
    }
    /* and the frame cut off at the end of the stream gives nothing */
    imcbf_crsf_decoder_init(&d);
    crsf_links = 0;
    (void)feed_crsf(&d, lf, IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN - 1U, &out);
    assert_int_equal(crsf_links, 0U);
}

static uint32_t feed_vn(imcbf_vn_decoder_t *d, const uint8_t *b, uint32_t n, imcbf_vn_common_t *out)
{
    uint32_t packets = 0U;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t ready = 9U;
        assert_int_equal(imcbf_vn_push(d, b[i], out, &ready), IMCBF_OK);
        packets += ready;
    }
    return packets;
}

static void test_vectornav(void **state)
{
    (void)state;
    const uint8_t check[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    assert_int_equal(imcbf_crc16_xmodem(check, 9), 0x31C3); /* CRC-16/XMODEM check value */
    imcbf_vn_common_t p, out;
    memset(&p, 0, sizeof p);
    p.present = (uint16_t)((1U << IMCBF_VN_TIME_STARTUP) | (1U << IMCBF_VN_QUATERNION) | (1U << IMCBF_VN_ANGULAR_RATE) |
                           (1U << IMCBF_VN_POSITION) | (1U << IMCBF_VN_VELOCITY) | (1U << IMCBF_VN_INS_STATUS) |
                           (1U << IMCBF_VN_ACCEL));
    p.time_startup_ns = 123456789012345ULL;
    p.quaternion[0] = (imcbf_real_t)0.5;
    p.quaternion[1] = (imcbf_real_t)-0.5;
    p.quaternion[2] = (imcbf_real_t)0.5;
    p.quaternion[3] = (imcbf_real_t)-0.5;
    p.angular_rate[1] = (imcbf_real_t)1.25;
    p.position_lla[0] = 34.1377;
    p.position_lla[1] = -118.1253;
    p.position_lla[2] = 240.5;
    p.velocity_ned[0] = (imcbf_real_t)29.75;
    p.ins_status = 0x0102;
    uint8_t b[IMCBF_VN_MAX_PACKET];
    uint32_t n = 0;
    assert_int_equal(imcbf_vn_encode_common(&p, b, sizeof b, &n), IMCBF_OK);
    assert_int_equal(n, 4U + 8U + 16U + 12U + 24U + 12U + 12U + 2U + 2U);
    assert_int_equal(b[0], 0xFA);
    assert_int_equal(b[1], 0x01);
    /* quaternion scalar last on the wire: the x component first */
    float fx;
    memcpy(&fx, &b[12], 4);
    assert_true(fx == -0.5f);
    /* CRC over everything after the sync, including itself, is zero */
    assert_int_equal(imcbf_crc16_xmodem(&b[1], n - 1U), 0);
    imcbf_vn_decoder_t d;
    imcbf_vn_decoder_init(&d);
    const uint8_t junk[6] = {0xFA, 0x02, 0xFA, 0x01, 0xFF, 0xFF};
    (void)feed_vn(&d, junk, 6, &out);
    assert_int_equal(feed_vn(&d, b, n, &out), 1U);
    assert_int_equal(out.present, p.present);
    assert_true(out.time_startup_ns == p.time_startup_ns);
    assert_true(out.quaternion[0] == p.quaternion[0] && out.quaternion[1] == p.quaternion[1]);
    assert_true(out.angular_rate[1] == p.angular_rate[1]);
    assert_true(out.position_lla[0] == p.position_lla[0] && out.position_lla[2] == p.position_lla[2]);
    assert_true(out.velocity_ned[0] == p.velocity_ned[0]);
    assert_int_equal(out.ins_status, 0x0102);
    assert_true(d.unsupported >= 1U);
    /* corrupted byte: CRC error, no packet; the next packet decodes */
    b[20] ^= 0x01;
    assert_int_equal(feed_vn(&d, b, n, &out), 0U);
    assert_true(d.crc_errors >= 1U);
    b[20] ^= 0x01;
    assert_int_equal(feed_vn(&d, b, n, &out), 1U);
    /* cut packet then a whole one */
    (void)feed_vn(&d, b, n / 2U, &out);
    assert_int_equal(feed_vn(&d, b, n, &out), 1U);
    /* a NaN or Inf float field on the wire (good CRC): the packet is dropped and counted, the
     * caller's packet is untouched; the next good packet decodes */
    {
        static const uint32_t patterns[4] = {0x7FC00000U, 0xFF800000U, 0x7F800001U, 0x7F800000U};
        for (uint32_t k = 0; k < 4U; k++) {
            uint8_t bad[IMCBF_VN_MAX_PACKET];
            memcpy(bad, b, n);
            /* first float of the quaternion field: after the 8-byte time field */
            bad[12] = (uint8_t)(patterns[k] & 0xFFU);
            bad[13] = (uint8_t)((patterns[k] >> 8) & 0xFFU);
            bad[14] = (uint8_t)((patterns[k] >> 16) & 0xFFU);
            bad[15] = (uint8_t)(patterns[k] >> 24);
            const uint16_t crc = imcbf_crc16_xmodem(&bad[1], n - 3U);
            bad[n - 2U] = (uint8_t)(crc >> 8);
            bad[n - 1U] = (uint8_t)(crc & 0xFFU);
            const uint32_t before = d.nonfinite;
            out.ins_status = 0xBEEF;
            assert_int_equal(feed_vn(&d, bad, n, &out), 0U);
            assert_int_equal(d.nonfinite, before + 1U);
            assert_int_equal(out.ins_status, 0xBEEF);
        }
        assert_int_equal(feed_vn(&d, b, n, &out), 1U);
        /* a non-finite double (position: +Inf, -Inf, a negative NaN) is dropped as well */
        static const uint8_t top[3][2] = {{0xF0, 0x7F}, {0xF0, 0xFF}, {0xF8, 0xFF}};
        for (uint32_t k = 0; k < 3U; k++) {
            uint8_t bad[IMCBF_VN_MAX_PACKET];
            memcpy(bad, b, n);
            const uint32_t pos = 4U + 8U + 16U + 12U; /* header, time, quaternion, rate */
            bad[pos + 6U] = top[k][0];
            bad[pos + 7U] = top[k][1]; /* sign and exponent bits */
            const uint16_t crc = imcbf_crc16_xmodem(&bad[1], n - 3U);
            bad[n - 2U] = (uint8_t)(crc >> 8);
            bad[n - 1U] = (uint8_t)(crc & 0xFFU);
            const uint32_t before = d.nonfinite;
            assert_int_equal(feed_vn(&d, bad, n, &out), 0U);
            assert_int_equal(d.nonfinite, before + 1U);
        }
        /* the good packet carries a negative finite double (longitude): decoded */
        assert_int_equal(feed_vn(&d, b, n, &out), 1U);
        assert_true(out.position_lla[1] == p.position_lla[1] && out.position_lla[1] < 0.0);
    }
    /* the payload length of a mask: 0 for an empty mask and for one with the reserved bit 15 */
    assert_int_equal(imcbf_vn_payload_len(0U), 0U);
    assert_int_equal(imcbf_vn_payload_len(1U << IMCBF_VN_TIME_STARTUP), 8U);
    assert_int_equal(imcbf_vn_payload_len(0x8000U | (1U << IMCBF_VN_TIME_STARTUP)), 0U);
    /* every NULL argument of the decoder is refused */
    {
        uint32_t ready = 7U;
        assert_int_equal(imcbf_vn_push(NULL, 0xFA, &out, &ready), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(imcbf_vn_push(&d, 0xFA, NULL, &ready), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(imcbf_vn_push(&d, 0xFA, &out, NULL), IMCBF_ERR_NULL_POINTER);
        assert_int_equal(ready, 7U);
    }
    /* encoder: a float field that is not finite or outside the float range is refused */
    {
        imcbf_vn_common_t q = p;
        q.quaternion[2] = (imcbf_real_t)NAN;
        assert_int_equal(imcbf_vn_encode_common(&q, b, sizeof b, &n), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
        assert_int_equal(n, 0U);
        q = p;
        q.velocity_ned[1] = (imcbf_real_t)INFINITY;
        assert_int_equal(imcbf_vn_encode_common(&q, b, sizeof b, &n), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
        q = p;
        q.angular_rate[0] = (imcbf_real_t)-1.0e300;
        assert_int_equal(imcbf_vn_encode_common(&q, b, sizeof b, &n), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
        assert_int_equal(imcbf_vn_encode_common(&p, b, sizeof b, &n), IMCBF_OK);
    }
    /* encoder errors */
    assert_int_equal(imcbf_vn_encode_common(&p, b, 10U, &n), IMCBF_ERR_BUFFER_TOO_SMALL);
    p.present = 0x8000U;
    assert_int_equal(imcbf_vn_encode_common(&p, b, sizeof b, &n), IMCBF_ERR_ARGUMENT_OUT_OF_RANGE);
    assert_int_equal(imcbf_vn_encode_common(NULL, b, sizeof b, &n), IMCBF_ERR_NULL_POINTER);
    /* random bytes never produce a packet that fails its own CRC, never overrun */
    uint64_t rng = 3;
    imcbf_vn_decoder_init(&d);
    imcbf_crsf_decoder_t cd;
    imcbf_sbus_decoder_t sd;
    imcbf_crsf_decoder_init(&cd);
    imcbf_sbus_decoder_init(&sd);
    for (int k = 0; k < 200000; k++) {
        const uint8_t byte = (uint8_t)(cl_uniform(&rng) * 256.0);
        uint32_t ready;
        imcbf_rc_frame_t rc;
        assert_int_equal(imcbf_vn_push(&d, byte, &out, &ready), IMCBF_OK);
        imcbf_crsf_link_statistics_t ls;
        assert_int_equal(imcbf_crsf_push(&cd, byte, &rc, &ls, &ready), IMCBF_OK);
        if (ready == IMCBF_CRSF_READY_RC) {
            for (uint32_t c = 0; c < 16; c++) assert_true(rc.channels[c] <= 2047U);
        } else if (ready == IMCBF_CRSF_READY_LINK_STATISTICS) {
            /* what would be forwarded is a whole, valid link statistics frame */
            assert_int_equal(ls.frame[1], 12);
            assert_int_equal(ls.frame[2], 0x14);
            assert_int_equal(imcbf_crc8_dvb_s2(&ls.frame[2], 11), ls.frame[13]);
        } else {
            assert_int_equal(ready, IMCBF_CRSF_READY_NONE);
        }
        assert_int_equal(imcbf_sbus_push(&sd, byte, &rc, &ready), IMCBF_OK);
    }
}

/* ------------------------------------------------------------ decoder guards */

/** The decoders' length guards: a decoder whose private length was corrupted by the caller
 *  restarts its buffer instead of writing past it. */
static void test_decoder_guards(void **state)
{
    (void)state;
    imcbf_sbus_decoder_t sd;
    imcbf_vn_decoder_t vd;
    imcbf_crsf_decoder_t cd;
    imcbf_rc_frame_t rc;
    imcbf_vn_common_t pk;
    uint32_t ready = 7U;
    imcbf_sbus_decoder_init(&sd);
    sd.len = 1000U;
    assert_int_equal(imcbf_sbus_push(&sd, 0x0F, &rc, &ready), IMCBF_OK);
    assert_int_equal(sd.len, 1U);
    assert_int_equal(ready, 0U);
    imcbf_vn_decoder_init(&vd);
    vd.len = IMCBF_VN_MAX_PACKET;
    assert_int_equal(imcbf_vn_push(&vd, 0xFA, &pk, &ready), IMCBF_OK);
    assert_int_equal(vd.len, 1U);
    imcbf_crsf_link_statistics_t ls;
    imcbf_crsf_decoder_init(&cd);
    cd.len = IMCBF_CRSF_MAX_FRAME;
    assert_int_equal(imcbf_crsf_push(&cd, 0xC8, &rc, &ls, &ready), IMCBF_OK);
    assert_int_equal(cd.len, 1U);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sbus_vectors),
        cmocka_unit_test(test_sbus_stream),
        cmocka_unit_test(test_crsf),
        cmocka_unit_test(test_crsf_link_statistics),
        cmocka_unit_test(test_vectornav),
        cmocka_unit_test(test_decoder_guards),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
