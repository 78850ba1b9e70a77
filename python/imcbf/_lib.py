# SPDX-License-Identifier: Apache-2.0
"""Loading the shared library and the ctypes mirrors of the structures the bindings read and write.

The library is found from the environment variable IMCBF_LIBRARY (a path to libimcbf_shared.so),
else in the build folders of the source tree this package sits in (build/default, build/float).
Before any call, the layout the library reports (imcbf_abi_layout, python/imcbf_abi.h) is
compared with these mirrors: a library built from other headers is refused with the item that
differs, never called with a wrong layout. The structures the bindings do not read field by field
(imcbf_config_t, imcbf_filter_t, imcbf_latency_t) are opaque byte buffers of the reported size.
"""
import ctypes
import glob
import os

ABI_ITEMS = ("real_size", "config_size", "config_model", "config_fence", "config_backup", "config_settings",
             "model_size", "fence_size", "filter_size", "latency_size", "state_size", "input_size",
             "diagnostics_size", "validation_size", "airframe_size", "settings_steps", "settings_period",
             "settings_fine_steps", "settings_fine_dt", "settings_step_dt")


class LibraryError(RuntimeError):
    """The shared library was not found, or its layout is not the one these bindings mirror."""


def _find_library():
    path = os.environ.get("IMCBF_LIBRARY")
    if path:
        if not os.path.isfile(path):
            raise LibraryError(f"IMCBF_LIBRARY={path}: no such file")
        return path
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    for preset in ("default", "float"):
        hits = sorted(glob.glob(os.path.join(root, "build", preset, "python", "libimcbf_shared.so")))
        if hits:
            return hits[0]
    raise LibraryError("libimcbf_shared.so not found: build it (cmake --preset default && cmake --build --preset default "
                       "--target imcbf_shared) or set IMCBF_LIBRARY to its path")


_path = _find_library()
lib = ctypes.CDLL(_path)
lib.imcbf_abi_layout.restype = ctypes.c_uint32
lib.imcbf_abi_layout.argtypes = [ctypes.c_uint32]
LAYOUT = {name: int(lib.imcbf_abi_layout(i)) for i, name in enumerate(ABI_ITEMS)}
if LAYOUT["real_size"] == 8:
    real = ctypes.c_double
    SUFFIX = "_f64"
elif LAYOUT["real_size"] == 4:
    real = ctypes.c_float
    SUFFIX = "_f32"
else:
    raise LibraryError(f"{_path}: imcbf_abi_layout reports a real of {LAYOUT['real_size']} bytes")
enum = ctypes.c_int  # the C enumerations (int-sized on the host ABI)


class QuadState(ctypes.Structure):
    _fields_ = [("p", real * 3), ("q", real * 4), ("v", real * 3), ("w", real * 3)]


class QuadInput(ctypes.Structure):
    _fields_ = [("throttle", real), ("rate", real * 3)]


class QuadModel(ctypes.Structure):
    _fields_ = [("rate_lag", real), ("thrust_coeff", real * 3), ("gravity", real), ("throttle_min", real),
                ("throttle_max", real), ("rate_max", real * 3), ("position_limit", real), ("speed_limit", real),
                ("body_rate_limit", real)]


class Constraint(ctypes.Structure):
    _fields_ = [("kind", enum), ("index", ctypes.c_uint32)]


class Diagnostics(ctypes.Structure):
    _fields_ = [("status", enum), ("error", enum), ("h", real), ("h_implicit", real), ("lambda_", real),
                ("lambda_next", real), ("v_perp", real), ("active", Constraint), ("time_of_min_s", real),
                ("time_to_violation_s", real), ("certified", ctypes.c_uint32), ("pilot_clamped", ctypes.c_uint32),
                ("limit_hit", ctypes.c_uint32)]


class Validation(ctypes.Structure):
    _fields_ = [("error", enum), ("part", enum), ("field", ctypes.c_char_p), ("index", ctypes.c_uint32),
                ("rule", enum), ("related", ctypes.c_char_p), ("unit", ctypes.c_char_p), ("limits", enum),
                ("value", real), ("limit_lo", real), ("limit_hi", real)]


AIRFRAME_FIELDS = ("latency_s", "latency_bound_s", "drag_linear_max", "drag_quadratic_max", "wind_max_mps",
                   "position_3sigma_m", "velocity_3sigma_mps", "attitude_3sigma_rad", "rate_3sigma_radps",
                   "thrust_error", "rate_lag_min", "rate_lag_max", "speed_max_mps")


class Airframe(ctypes.Structure):
    _fields_ = [(name, real) for name in AIRFRAME_FIELDS]


for _name, _cls in (("state_size", QuadState), ("input_size", QuadInput), ("model_size", QuadModel),
                    ("diagnostics_size", Diagnostics), ("validation_size", Validation), ("airframe_size", Airframe)):
    if ctypes.sizeof(_cls) != LAYOUT[_name]:
        raise LibraryError(f"{_path}: {_name} is {LAYOUT[_name]} bytes in the library, {ctypes.sizeof(_cls)} in the "
                           f"bindings' mirror ({_cls.__name__}): rebuild the library from these sources")
if LAYOUT["config_model"] != 0:
    raise LibraryError(f"{_path}: imcbf_config_t.model is at offset {LAYOUT['config_model']}, the bindings expect 0")

P = ctypes.POINTER
vp = ctypes.c_void_p


def _fn(name, restype, argtypes, suffixed=False):
    f = getattr(lib, name + (SUFFIX if suffixed else ""))
    f.restype = restype
    f.argtypes = argtypes
    return f


default_config = _fn("imcbf_default_config", None, [vp])
exact_model_config = _fn("imcbf_exact_model_config", None, [vp])
validate_config = _fn("imcbf_validate_config", enum, [vp, P(Validation)], suffixed=True)
validate_init = _fn("imcbf_validate_init", enum, [vp, ctypes.c_uint32, P(Validation)])
filter_init = _fn("imcbf_filter_init", enum, [vp, vp, vp, ctypes.c_uint32], suffixed=True)
filter_reset = _fn("imcbf_filter_reset", enum, [vp])
filter_evaluate = _fn("imcbf_filter_evaluate", enum, [vp, P(QuadState), P(real), P(Diagnostics)])
filter_step = _fn("imcbf_filter_step", enum, [vp, P(QuadState), P(QuadInput), P(QuadInput), P(Diagnostics)])
default_airframe = _fn("imcbf_default_airframe", None, [P(Airframe)])
airframe_validate_report = _fn("imcbf_airframe_validate_report", enum, [P(Airframe), P(Validation)])
airframe_config = _fn("imcbf_airframe_config", enum, [P(Airframe), vp, P(real)])
fence_set_box = _fn("imcbf_fence_set_box", enum, [vp, P(real), P(real)])
fence_validate_box = _fn("imcbf_fence_validate_box", enum, [P(real), P(real), P(Validation)])
fence_add_cylinder = _fn("imcbf_fence_add_cylinder", enum, [vp, P(real), real])
fence_validate = _fn("imcbf_fence_validate", enum, [vp, P(Validation)])
fence_h = _fn("imcbf_fence_h", real, [vp, P(real), P(Constraint)])
latency_validate_delays = _fn("imcbf_latency_validate_delays", enum, [real, real, P(Validation)])
latency_init = _fn("imcbf_latency_init", enum, [vp, real, real], suffixed=True)
latency_push = _fn("imcbf_latency_push", enum, [vp, ctypes.c_uint32, P(QuadInput)])
latency_predict = _fn("imcbf_latency_predict", enum, [vp, vp, P(QuadState), ctypes.c_uint32, P(QuadState)])
quad_predict_held = _fn("imcbf_quad_predict_held", enum, [vp, P(QuadState), P(QuadInput), real, P(QuadState)])
quad_thrust_accel = _fn("imcbf_quad_thrust_accel", real, [vp, real])
robust_margin = _fn("imcbf_robust_margin", real, [vp, real])
validation_message = _fn("imcbf_validation_message", ctypes.c_uint32, [P(Validation), ctypes.c_char_p, ctypes.c_uint32])
error_message = _fn("imcbf_error_message", ctypes.c_char_p, [enum])
status_message = _fn("imcbf_status_message", ctypes.c_char_p, [enum])
PATH = _path
