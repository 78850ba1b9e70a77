/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file fw_config.h
 * @brief Compile-time configuration of the Teensy 4.1 image, all in this one file (override
 *        with -D, e.g. through CMAKE_C_FLAGS, or edit here): receiver protocol, the airframe's
 *        measured latency, baud rates, the site (origin with its altitude datum, fence). The
 *        filter configuration is derived by imcbf_airframe_config() from imcbf_default_airframe()
 *        with the latency below; everything else is the documented default of
 *        imcbf_app_default_config(). The whole configuration is validated at boot
 *        (imcbf_airframe_config, then imcbf_app_check_config); an invalid one is a pre-arm failure.
 */
#ifndef FW_CONFIG_H
#define FW_CONFIG_H

#include "imcbf_app.h"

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
/** VN-200 serial port 1 baud rate (set in the sensor at every boot by the image; 400 Hz output needs >= 460800). */
#ifndef FW_NAV_BAUD
#define FW_NAV_BAUD 921600U
#endif
/** Longest filter step, CPU cycles at 600 MHz: half the 2.5 ms control period; a longer step sets
 *  the telemetry flag DEADLINE_MISS (imcbf_app_config_t::step_budget_ticks). */
#ifndef FW_STEP_BUDGET_CYCLES
#define FW_STEP_BUDGET_CYCLES 750000U
#endif
/** How long the VN-200 bring-up probes for the sensor before it gives up, us (a VN-200 starts
 *  in well under it; in [50000, 60000000]). */
#ifndef FW_VN200_BOOT_WAIT_US
#define FW_VN200_BOOT_WAIT_US 5000000U
#endif
/** Telemetry baud rate (pin 14). */
#ifndef FW_TEL_BAUD
#define FW_TEL_BAUD 921600U
#endif
/**
 * Site: the origin of the world frame W (North-West-Up about it) and the fence in W. There is no
 * built-in site: an image built without FW_ORIGIN_* boots into the pre-arm failure state (the arm
 * channel is forwarded as disarmed and telemetry names the missing field every second).
 * FW_ORIGIN_ALT_M is the height above the WGS-84 ellipsoid (what the VN-200 reports in its LLA
 * position), not the height above sea level: they differ by the geoid undulation (tens of metres).
 */
#ifndef FW_ORIGIN_LAT_DEG
#define FW_ORIGIN_LAT_DEG IMCBF_APP_ORIGIN_UNSET
#endif
#ifndef FW_ORIGIN_LON_DEG
#define FW_ORIGIN_LON_DEG IMCBF_APP_ORIGIN_UNSET
#endif
#ifndef FW_ORIGIN_ALT_M
#define FW_ORIGIN_ALT_M IMCBF_APP_ORIGIN_UNSET
#endif
/** Fence in W, m (the library's fence types): a box from FW_FENCE_BOX_LO to FW_FENCE_BOX_HI
 *  ({x, y, z}), FW_FENCE_HALFSPACE_COUNT more half-spaces FW_FENCE_HALFSPACES ({{nx, ny, nz, b}, ...}:
 *  outward unit normal, the face at n . p = b) and FW_FENCE_CYLINDER_COUNT keep-out cylinders
 *  FW_FENCE_CYLINDERS ({{cx, cy, r}, ...}). Checked at boot by imcbf_app_check_config. */
#ifndef FW_FENCE_BOX_LO
#define FW_FENCE_BOX_LO {-50.0, -50.0, 0.5}
#endif
#ifndef FW_FENCE_BOX_HI
#define FW_FENCE_BOX_HI {50.0, 50.0, 100.0}
#endif
#ifndef FW_FENCE_HALFSPACE_COUNT
#define FW_FENCE_HALFSPACE_COUNT 0
#endif
#ifndef FW_FENCE_CYLINDER_COUNT
#define FW_FENCE_CYLINDER_COUNT 0
#endif

#endif
