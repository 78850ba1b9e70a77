/**
 * @file imcbf.h
 * @brief Umbrella header of imcbf, the implicit-CBF geofence safety filter.
 *
 * Include this one header to use the library. See README.md for a firmware example and
 * docs/user-guide.md for frames, units and tuning.
 */
#ifndef IMCBF_H
#define IMCBF_H

#include "imcbf/imcbf_types.h"
#include "imcbf/imcbf_defaults.h"
#include "imcbf/imcbf_validation.h"
#include "imcbf/imcbf_quad.h"
#include "imcbf/imcbf_fence.h"
#include "imcbf/imcbf_backup.h"
#include "imcbf/imcbf_settings.h"
#include "imcbf/imcbf_regulation.h"
#include "imcbf/imcbf_filter.h"
#include "imcbf/imcbf_generic.h"
#include "imcbf/imcbf_pendulum.h"
#include "imcbf/imcbf_protocol.h"
#include "imcbf/imcbf_latency.h"
#include "imcbf/imcbf_monitor.h"
#include "imcbf/imcbf_robust.h"
#include "imcbf/imcbf_airframe.h"

/** @brief Library version, major.minor.patch. */
#define IMCBF_VERSION_MAJOR (0)
/** @brief Library minor version. */
#define IMCBF_VERSION_MINOR (1)
/** @brief Library patch version. */
#define IMCBF_VERSION_PATCH (0)

#endif /* IMCBF_H */
