/**
 * @file fw_config.h
 * @brief Compile-time configuration of the Teensy 4.1 image (override with -D, e.g. through
 *        CMAKE_C_FLAGS, or edit here). The filter configuration is derived by
 *        imcbf_airframe_config() from imcbf_default_airframe() with the latency below; everything
 *        else is the documented default of imcbf_app_default_config().
 */
#ifndef FW_CONFIG_H
#define FW_CONFIG_H

/** Receiver protocol: 0 SBUS (100000 baud 8E2 inverted), 1 CRSF (420000 baud 8N1). */
#ifndef FW_RX_PROTOCOL
#define FW_RX_PROTOCOL 0
#endif
/** Measured latency of the navigation state at the filter (estimate age plus actuation delay), s. */
#ifndef FW_AIRFRAME_LATENCY_S
#define FW_AIRFRAME_LATENCY_S 0.025
#endif
/** Bound of its error, jitter included, s (at least one control period, 0.0025). */
#ifndef FW_AIRFRAME_LATENCY_BOUND_S
#define FW_AIRFRAME_LATENCY_BOUND_S 0.0025
#endif
/** VN-200 serial port 1 baud rate (configure the sensor to the same; 400 Hz output needs >= 460800). */
#ifndef FW_NAV_BAUD
#define FW_NAV_BAUD 921600U
#endif
/** Telemetry baud rate (pin 14). */
#ifndef FW_TEL_BAUD
#define FW_TEL_BAUD 921600U
#endif
/** Origin of the world frame (the fence is relative to it): latitude deg, longitude deg, altitude m. */
#ifndef FW_ORIGIN_LAT_DEG
#define FW_ORIGIN_LAT_DEG 47.3977
#endif
#ifndef FW_ORIGIN_LON_DEG
#define FW_ORIGIN_LON_DEG 8.5456
#endif
#ifndef FW_ORIGIN_ALT_M
#define FW_ORIGIN_ALT_M 400.0
#endif
/** Fence box in the world frame (North-West-Up), m: x, y from -/+ FW_FENCE_HALF_XY, z from FW_FENCE_FLOOR to FW_FENCE_CEILING. */
#ifndef FW_FENCE_HALF_XY
#define FW_FENCE_HALF_XY 50.0
#endif
#ifndef FW_FENCE_FLOOR
#define FW_FENCE_FLOOR 0.5
#endif
#ifndef FW_FENCE_CEILING
#define FW_FENCE_CEILING 100.0
#endif

#endif
