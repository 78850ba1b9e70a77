/**
 * @file imcbf_protocol.h
 * @brief Byte-at-a-time codecs for the filter's wire protocols: SBUS and CRSF RC channels
 *        (receiver in, flight controller out), CRSF link statistics (receiver in, forwarded to
 *        the flight controller) and VectorNav binary output (navigation in), in
 *        the library imcbf_protocol (lib/imcbf_sbus.c, lib/imcbf_crsf.c, lib/imcbf_vn.c), apart
 *        from the filter, which does not need them.
 *
 * Every decoder is a state machine fed one byte at a time; it survives garbage, resynchronises
 * on the next frame start and counts what it dropped. Decoders never read past their own
 * fixed-size buffers and run in bounded time per byte.
 */
#ifndef IMCBF_PROTOCOL_H
#define IMCBF_PROTOCOL_H

#include "imcbf/imcbf_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------ SBUS */

/** @brief SBUS frame length: header, 22 bytes of channels, flags, footer. */
#define IMCBF_SBUS_FRAME_LEN (25U)
/** @brief Proportional channels in an SBUS or CRSF RC frame. */
#define IMCBF_RC_CHANNELS (16U)
/** @brief Largest 11-bit channel value. */
#define IMCBF_RC_VALUE_MAX (2047U)

/** @brief Decoded RC channels (SBUS or CRSF), 11-bit values (SBUS 172..1811, centre 992). */
typedef struct {
    uint16_t channels[IMCBF_RC_CHANNELS]; /**< Channel values, 0..2047. */
    uint8_t digital17;  /**< SBUS digital channel 17 (flags bit 0), 0 or 1. */
    uint8_t digital18;  /**< SBUS digital channel 18 (flags bit 1), 0 or 1. */
    uint8_t frame_lost; /**< SBUS flags bit 2: the receiver lost a frame (passed through unchanged). */
    uint8_t failsafe;   /**< SBUS flags bit 3: the receiver is in failsafe (passed through unchanged). */
} imcbf_rc_frame_t;

/** @brief SBUS decoder state (caller-allocated; members private). */
typedef struct {
    uint8_t buf[IMCBF_SBUS_FRAME_LEN]; /**< Private: bytes of the frame being received. */
    uint32_t len;                      /**< Private: bytes in buf. */
    uint32_t frames;                   /**< Frames decoded. */
    uint32_t dropped;                  /**< Bytes discarded while resynchronising. */
} imcbf_sbus_decoder_t;

/**
 * @brief Reset an SBUS decoder.
 * @param[out] dec decoder; ignored if NULL.
 */
void imcbf_sbus_decoder_init(imcbf_sbus_decoder_t *dec);

/**
 * @brief Feed one byte (after the UART's 100000 baud 8E2 inverted framing).
 * A frame is 0x0F, 22 bytes of 16 x 11-bit channels LSB first, a flags byte (upper nibble 0)
 * and a footer (0x00, or an SBUS2 footer 0x04/0x14/0x24/0x34). On a bad flags byte or footer
 * the decoder rescans the received bytes for the next 0x0F. See imcbf_sbus_idle.
 * @param[in,out] dec initialised decoder.
 * @param[in] byte received byte.
 * @param[out] frame written only when a frame completes.
 * @param[out] ready 1 when frame was written, else 0.
 * @return IMCBF_OK or IMCBF_ERR_NULL_POINTER.
 */
imcbf_error_t imcbf_sbus_push(imcbf_sbus_decoder_t *dec, uint8_t byte, imcbf_rc_frame_t *frame, uint32_t *ready);

/**
 * @brief Signal an idle line (the UART's idle-line event, or more than 1 ms since the last
 *        byte): a partial frame is discarded. SBUS framing is only a 0x0F header, a flags byte
 *        whose upper nibble is 0 and a footer, so in a corrupted stream a misaligned frame can
 *        pass those checks; the 3 ms inter-frame gap is what keeps a decoder aligned. Call this
 *        at every idle event.
 * @param[in,out] dec decoder; ignored if NULL.
 */
void imcbf_sbus_idle(imcbf_sbus_decoder_t *dec);

/**
 * @brief Encode an SBUS frame (footer 0x00).
 * @param[in] frame channels 0..2047 and flags 0/1.
 * @param[out] out IMCBF_SBUS_FRAME_LEN bytes.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (out untouched).
 */
imcbf_error_t imcbf_sbus_encode(const imcbf_rc_frame_t *frame, uint8_t out[IMCBF_SBUS_FRAME_LEN]);

/* ------------------------------------------------------------------------------ CRSF */

/** @brief Largest CRSF frame: address, length, up to 62 bytes of type, payload and CRC. */
#define IMCBF_CRSF_MAX_FRAME (64U)
/** @brief CRSF RC channels packed frame type. */
#define IMCBF_CRSF_TYPE_RC_CHANNELS (0x16U)
/** @brief Payload length of an RC channels frame (16 x 11 bits). */
#define IMCBF_CRSF_RC_PAYLOAD_LEN (22U)
/** @brief Length of an encoded RC channels frame: address, length, type, payload, CRC. */
#define IMCBF_CRSF_RC_FRAME_LEN (26U)
/** @brief CRSF address of the flight controller (the address used by receivers toward it). */
#define IMCBF_CRSF_ADDRESS_FLIGHT_CONTROLLER (0xC8U)
/** @brief CRSF link statistics frame type (receiver to flight controller). */
#define IMCBF_CRSF_TYPE_LINK_STATISTICS (0x14U)
/** @brief Payload length of a link statistics frame. */
#define IMCBF_CRSF_LINK_STATISTICS_PAYLOAD_LEN (10U)
/** @brief Length of a whole link statistics frame: address, length (12), type, payload, CRC. */
#define IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN (14U)
/** @brief imcbf_crsf_push ready value: no frame completed by this byte. */
#define IMCBF_CRSF_READY_NONE (0U)
/** @brief imcbf_crsf_push ready value: an RC channels frame was written to frame. */
#define IMCBF_CRSF_READY_RC (1U)
/** @brief imcbf_crsf_push ready value: a link statistics frame was written to link. */
#define IMCBF_CRSF_READY_LINK_STATISTICS (2U)

/**
 * @brief A validated CRSF link statistics frame (type 0x14): the frame as received, for
 *        forwarding byte for byte, and its payload fields. RSSI values are in dBm with the sign
 *        dropped on the wire (a byte 70 is -70 dBm); the RF mode and TX power are the
 *        transmitter's enumerations, passed on unchanged.
 */
typedef struct {
    uint8_t frame[IMCBF_CRSF_LINK_STATISTICS_FRAME_LEN]; /**< Address, length 12, type 0x14, payload, CRC: the received bytes. */
    uint8_t uplink_rssi_ant1;  /**< Uplink RSSI of antenna 1, -dBm. */
    uint8_t uplink_rssi_ant2;  /**< Uplink RSSI of antenna 2, -dBm. */
    uint8_t uplink_lq;         /**< Uplink link quality, % of packets received. */
    int8_t uplink_snr;         /**< Uplink signal-to-noise ratio, dB. */
    uint8_t active_antenna;    /**< Antenna in use by the receiver (0 or 1). */
    uint8_t rf_mode;           /**< RF mode (packet rate) index. */
    uint8_t uplink_tx_power;   /**< Transmitter power index. */
    uint8_t downlink_rssi;     /**< Downlink RSSI, -dBm. */
    uint8_t downlink_lq;       /**< Downlink link quality, %. */
    int8_t downlink_snr;       /**< Downlink signal-to-noise ratio, dB. */
} imcbf_crsf_link_statistics_t;

/** @brief CRSF decoder state (caller-allocated; members private). */
typedef struct {
    uint8_t buf[IMCBF_CRSF_MAX_FRAME]; /**< Private: bytes of the frame being received. */
    uint32_t len;                      /**< Private: bytes in buf. */
    uint32_t frames;                   /**< RC channels frames decoded. */
    uint32_t link_statistics;          /**< Link statistics frames decoded. */
    uint32_t other_frames;             /**< Valid frames of other types (ignored). */
    uint32_t length_errors;            /**< RC channels or link statistics frames with a good CRC
                                            and a payload length other than their type's (dropped). */
    uint32_t crc_errors;               /**< Frames dropped for a wrong CRC (including a frame cut
                                            short by the next one). */
    uint32_t dropped;                  /**< Bytes discarded while resynchronising. */
} imcbf_crsf_decoder_t;

/**
 * @brief Reset a CRSF decoder.
 * @param[out] dec decoder; ignored if NULL.
 */
void imcbf_crsf_decoder_init(imcbf_crsf_decoder_t *dec);

/**
 * @brief CRC-8/DVB-S2 (polynomial 0xD5, initial 0) over len bytes.
 * @param[in] data bytes (for CRSF: the type and the payload).
 * @param[in] len number of bytes.
 * @return the CRC; 0 if data is NULL.
 */
/*@ requires valid_data: data == \null || \valid_read(data + (0 .. len - 1));
    assigns \nothing;
    behavior null_data:
      assumes data == \null;
      ensures zero: \result == 0;
    behavior bytes:
      assumes data != \null;
    complete behaviors;
    disjoint behaviors;
*/
uint8_t imcbf_crc8_dvb_s2(const uint8_t *data, uint32_t len);

/**
 * @brief Feed one byte (420000 baud 8N1). Frames are [address][len][type][payload][crc] with
 * len = payload + 2 in 2..62 and the CRC over type and payload. Accepted addresses: 0xC8
 * (flight controller), 0xEA (radio), 0xEC (receiver), 0xEE (transmitter module). Two types
 * produce output: RC channels (type 0x16, 22-byte payload; digital channels and flags are 0) and
 * link statistics (type 0x14, 10-byte payload). A frame of either type with a good CRC and
 * another length is dropped (length_errors); valid frames of other types are counted
 * (other_frames) and ignored.
 * @param[in,out] dec initialised decoder.
 * @param[in] byte received byte.
 * @param[out] frame written only when an RC channels frame completes.
 * @param[out] link written only when a link statistics frame completes.
 * @param[out] ready IMCBF_CRSF_READY_RC when frame was written, IMCBF_CRSF_READY_LINK_STATISTICS
 *             when link was written, else IMCBF_CRSF_READY_NONE.
 * @return IMCBF_OK or IMCBF_ERR_NULL_POINTER.
 */
imcbf_error_t imcbf_crsf_push(imcbf_crsf_decoder_t *dec, uint8_t byte, imcbf_rc_frame_t *frame,
                              imcbf_crsf_link_statistics_t *link, uint32_t *ready);

/**
 * @brief Encode an RC channels frame to the flight controller (address 0xC8).
 * @param[in] frame channels 0..2047 (flags ignored: CRSF carries link state in other frames).
 * @param[out] out IMCBF_CRSF_RC_FRAME_LEN bytes.
 * @return IMCBF_OK, IMCBF_ERR_NULL_POINTER or IMCBF_ERR_ARGUMENT_OUT_OF_RANGE (out untouched).
 */
imcbf_error_t imcbf_crsf_encode_rc(const imcbf_rc_frame_t *frame, uint8_t out[IMCBF_CRSF_RC_FRAME_LEN]);

/* ------------------------------------------------------------------------------ VectorNav */

/** @brief VectorNav binary sync byte. */
#define IMCBF_VN_SYNC (0xFAU)
/** @brief Bit of the common group in the groups byte. */
#define IMCBF_VN_GROUP_COMMON (0x01U)
/** @brief Bytes before the payload: sync, groups, 16-bit field mask. */
#define IMCBF_VN_HEADER_LEN (4U)
/** @brief Bytes of the CRC-16 after the payload. */
#define IMCBF_VN_CRC_LEN (2U)
/** @brief Largest VectorNav packet accepted, bytes (sync to CRC). */
#define IMCBF_VN_MAX_PACKET (160U)

/** @brief Fields of the VectorNav "common" output group (group 1), as bits of its field mask. */
typedef enum {
    IMCBF_VN_TIME_STARTUP = 0,   /**< uint64, ns since start-up. */
    IMCBF_VN_TIME_GPS = 1,       /**< uint64, ns (skipped). */
    IMCBF_VN_TIME_SYNC_IN = 2,   /**< uint64, ns (skipped). */
    IMCBF_VN_YPR = 3,            /**< float[3], deg (skipped). */
    IMCBF_VN_QUATERNION = 4,     /**< float[4], body to NED, scalar last on the wire. */
    IMCBF_VN_ANGULAR_RATE = 5,   /**< float[3], rad/s, body frame. */
    IMCBF_VN_POSITION = 6,       /**< double[3], latitude deg, longitude deg, altitude m. */
    IMCBF_VN_VELOCITY = 7,       /**< float[3], m/s, NED. */
    IMCBF_VN_ACCEL = 8,          /**< float[3], m/s^2 (skipped). */
    IMCBF_VN_IMU = 9,            /**< float[6] (skipped). */
    IMCBF_VN_MAG_PRES = 10,      /**< float[5] (skipped). */
    IMCBF_VN_DELTA_THETA = 11,   /**< float[7] (skipped). */
    IMCBF_VN_INS_STATUS = 12,    /**< uint16. */
    IMCBF_VN_SYNC_IN_CNT = 13,   /**< uint32 (skipped). */
    IMCBF_VN_TIME_GPS_PPS = 14   /**< uint64 (skipped). */
} imcbf_vn_common_field_t;

/** @brief Decoded common-group packet. Only fields whose bit is set in present are valid. */
typedef struct {
    uint16_t present;         /**< Field mask of the packet (bits of imcbf_vn_common_field_t). */
    uint64_t time_startup_ns; /**< ns since the sensor started. */
    imcbf_real_t quaternion[4]; /**< Body to NED, converted to scalar first [w, x, y, z]. */
    imcbf_real_t angular_rate[3]; /**< rad/s, body frame. */
    double position_lla[3];   /**< Latitude (deg), longitude (deg), altitude (m). */
    imcbf_real_t velocity_ned[3]; /**< m/s, NED. */
    uint16_t ins_status;      /**< INS status word. */
} imcbf_vn_common_t;

/** @brief VectorNav decoder state (caller-allocated; members private). */
typedef struct {
    uint8_t buf[IMCBF_VN_MAX_PACKET]; /**< Private. */
    uint32_t len;                     /**< Private: bytes in buf. */
    uint32_t expected;                /**< Private: packet length once the header is known (0 before). */
    uint32_t packets;                 /**< Packets decoded. */
    uint32_t crc_errors;              /**< Packets dropped for a wrong CRC. */
    uint32_t unsupported;             /**< Packets with groups other than common (dropped). */
    uint32_t nonfinite;               /**< Packets dropped for a NaN or Inf float field (good CRC). */
    uint32_t dropped;                 /**< Bytes discarded while resynchronising. */
} imcbf_vn_decoder_t;

/**
 * @brief Reset a VectorNav decoder.
 * @param[out] dec decoder; ignored if NULL.
 */
void imcbf_vn_decoder_init(imcbf_vn_decoder_t *dec);

/**
 * @brief CRC-16/XMODEM (polynomial 0x1021, initial 0) over len bytes; 0 when run over a packet
 *        body including its big-endian CRC.
 * @param[in] data bytes (for VectorNav: everything after the sync byte).
 * @param[in] len number of bytes.
 * @return the CRC; 0 if data is NULL.
 */
/*@ requires valid_data: data == \null || \valid_read(data + (0 .. len - 1));
    assigns \nothing;
    behavior null_data:
      assumes data == \null;
      ensures zero: \result == 0;
    behavior bytes:
      assumes data != \null;
    complete behaviors;
    disjoint behaviors;
*/
uint16_t imcbf_crc16_xmodem(const uint8_t *data, uint32_t len);

/**
 * @brief Feed one byte of VectorNav binary output: 0xFA, a groups byte (only group 1, common,
 *        is supported), its little-endian 16-bit field mask, the little-endian payload in field
 *        order, and the big-endian CRC-16/XMODEM over everything after the sync byte.
 * @param[in,out] dec initialised decoder.
 * @param[in] byte received byte.
 * @param[out] packet written only when a packet completes with a good CRC and every float
 *             field finite (a packet with a NaN or Inf field is dropped and counted in nonfinite).
 * @param[out] ready 1 when packet was written, else 0.
 * @return IMCBF_OK or IMCBF_ERR_NULL_POINTER.
 */
imcbf_error_t imcbf_vn_push(imcbf_vn_decoder_t *dec, uint8_t byte, imcbf_vn_common_t *packet, uint32_t *ready);

/**
 * @brief Payload bytes of one common-group field (the VectorNav binary protocol's field sizes).
 * @param[in] field any value.
 * @return bytes; 0 for a value outside the 15 fields.
 */
uint32_t imcbf_vn_field_size(imcbf_vn_common_field_t field);

/**
 * @brief Payload length of a common-group packet with the fields of a field mask.
 * @param[in] mask common-group field mask (bit i: field i).
 * @return bytes; 0 if bit 15 is set or the mask is empty.
 */
uint32_t imcbf_vn_payload_len(uint32_t mask);

#ifdef __cplusplus
}
#endif

#endif /* IMCBF_PROTOCOL_H */
