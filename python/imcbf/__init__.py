# SPDX-License-Identifier: Apache-2.0
"""Python bindings of the imcbf safety filter (the C library, through ctypes; numpy in and out).

Arrays and units are those of the C API (include/imcbf/*.h):
  state  numpy array of 13: p (m, world frame W, z up), q (unit quaternion body-to-world,
         [w, x, y, z]), v (m/s, W), w (body rates, rad/s, body frame B)
  input  numpy array of 4: throttle (normalised, 0..1), desired body rates roll, pitch, yaw (rad/s, B)

    import numpy as np, imcbf
    af = imcbf.Airframe(latency_s=0.018)          # what was measured on this airframe
    cfg, nav_delay_s = imcbf.Config.from_airframe(af)
    cfg.set_box([-250, -50, 0.5], [120, 50, 150])  # the fence, m
    flt = imcbf.Filter(cfg)
    lat = imcbf.Latency(nav_delay_s)
    x_c, _ = lat.predict(cfg, x_meas, t_us)        # compensate the navigation latency
    u, diag = flt.step(x_c, pilot)                 # diag.status, diag.lambda_, diag.h_implicit, ...
    lat.push(t_us, u)

A configuration, fence or delay the library refuses raises ConfigError, whose .report names the
part, the field, the rule and the limits (imcbf_validation_t). The step never raises: like the C
step it returns a defined output with its error code in the diagnostics.
"""
import ctypes
import enum

import numpy as np

from . import _lib
from ._lib import AIRFRAME_FIELDS, LibraryError  # noqa: F401

__all__ = ["Airframe", "Config", "ConfigError", "Diagnostics", "Error", "Filter", "Latency", "LibraryError", "Report",
           "Status", "model_step", "REAL"]

REAL = np.float64 if _lib.real is ctypes.c_double else np.float32
STATE_LEN, INPUT_LEN = 13, 4


class Error(enum.IntEnum):
    """imcbf_error_t."""
    OK = 0
    NULL_POINTER = 1
    NOT_INITIALISED = 2
    INVALID_MODEL = 3
    INVALID_FENCE = 4
    INVALID_BACKUP = 5
    INVALID_SETTINGS = 6
    BUFFER_TOO_SMALL = 7
    NONFINITE_STATE = 8
    STATE_OUT_OF_RANGE = 9
    NONFINITE_INPUT = 10
    ARGUMENT_OUT_OF_RANGE = 11
    EMPTY_SAFE_SET = 12
    FENCE_OUTSIDE_DOMAIN = 13
    FENCE_TOO_SMALL = 14


class Status(enum.IntEnum):
    """imcbf_status_t: what the filter did in a step."""
    PASSIVE = 0
    BLENDED = 1
    BACKUP = 2
    REJECTED_BACKUP = 3
    REJECTED_HOLD = 4


_LIMITS_RANGE, _LIMITS_BOUND = 1, 2


class Report:
    """A validation report (imcbf_validation_t): the first check that failed, or ok."""

    def __init__(self, raw):
        buf = ctypes.create_string_buffer(160)
        _lib.validation_message(ctypes.byref(raw), buf, len(buf))
        self.error = Error(raw.error)
        self.ok = self.error == Error.OK
        self.message = buf.value.decode()           # "part.field[index]: rule related"
        self.field = (raw.field or b"").decode()
        self.index = None if raw.index == 0xFFFFFFFF else int(raw.index)
        self.rule = int(raw.rule)
        self.related = (raw.related or b"").decode()
        self.unit = (raw.unit or b"").decode()
        self.value = float(raw.value)
        self.limits = None
        if raw.limits == _LIMITS_RANGE:
            self.limits = (float(raw.limit_lo), float(raw.limit_hi))
        elif raw.limits == _LIMITS_BOUND:
            self.limits = (float(raw.limit_lo),)

    @classmethod
    def of_error(cls, err):
        """A report of an error code alone (a refusal that names no field): its message is the code's text."""
        raw = _lib.Validation()
        raw.error = int(err)
        r = cls(raw)
        r.message = _lib.error_message(int(err)).decode()
        return r

    def __str__(self):
        unit = f" {self.unit}" if self.unit else ""
        text = self.message
        if self.limits is not None and len(self.limits) == 2:
            text += f" [{self.limits[0]:g}, {self.limits[1]:g}]{unit}, is {self.value:g}"
        elif self.limits is not None:
            text += f" ({self.limits[0]:g}{unit})"
        return text

    def __repr__(self):
        return f"Report({self})"


class ConfigError(ValueError):
    """The library refused a configuration, fence, airframe or delay; .report says which field."""

    def __init__(self, what, report):
        super().__init__(f"{what}: {report} ({_lib.error_message(int(report.error)).decode()})")
        self.report = report


def _reals(values, n, name):
    a = np.asarray(values, dtype=np.float64).reshape(-1)
    if a.shape != (n,):
        raise ValueError(f"{name}: expected {n} numbers, got shape {np.shape(values)}")
    return (_lib.real * n)(*a.tolist())


def _state(x, name="state"):
    a = _reals(x, STATE_LEN, name)
    return _lib.QuadState(tuple(a[0:3]), tuple(a[3:7]), tuple(a[7:10]), tuple(a[10:13]))


def _state_array(s):
    return np.array(list(s.p) + list(s.q) + list(s.v) + list(s.w), dtype=REAL)


def _input(u, name="input"):
    a = _reals(u, INPUT_LEN, name)
    return _lib.QuadInput(a[0], tuple(a[1:4]))


def _input_array(u):
    return np.array([u.throttle] + list(u.rate), dtype=REAL)


class Airframe:
    """imcbf_airframe_t: what is measured on the bench and in flight logs, each with its bound.

    Fields (units in include/imcbf/imcbf_airframe.h): latency_s, latency_bound_s, drag_linear_max,
    drag_quadratic_max, wind_max_mps, position_3sigma_m, velocity_3sigma_mps, attitude_3sigma_rad,
    rate_3sigma_radps, thrust_error, rate_lag_min, rate_lag_max, speed_max_mps. Unset fields keep
    the documented defaults (imcbf_default_airframe)."""

    def __init__(self, **fields):
        object.__setattr__(self, "_raw", _lib.Airframe())
        _lib.default_airframe(ctypes.byref(self._raw))
        for k, v in fields.items():
            setattr(self, k, v)

    def __getattr__(self, name):
        if name in AIRFRAME_FIELDS:
            return float(getattr(self._raw, name))
        raise AttributeError(f"Airframe has no field '{name}' (fields: {', '.join(AIRFRAME_FIELDS)})")

    def __setattr__(self, name, value):
        if name not in AIRFRAME_FIELDS:
            raise AttributeError(f"Airframe has no field '{name}' (fields: {', '.join(AIRFRAME_FIELDS)})")
        setattr(self._raw, name, float(value))

    def validate(self):
        """The airframe's validation report (imcbf_airframe_validate_report)."""
        raw = _lib.Validation()
        _lib.airframe_validate_report(ctypes.byref(self._raw), ctypes.byref(raw))
        return Report(raw)

    def as_dict(self):
        return {k: getattr(self, k) for k in AIRFRAME_FIELDS}


class Config:
    """imcbf_config_t, held opaque: the library's defaults or an airframe's derivation, then the fence."""

    def __init__(self):
        self._buf = ctypes.create_string_buffer(_lib.LAYOUT["config_size"])
        _lib.default_config(self._buf)

    @classmethod
    def default(cls):
        """imcbf_default_config: the default airframe's configuration."""
        return cls()

    @classmethod
    def exact_model(cls):
        """imcbf_exact_model_config: the settings for a drone that is exactly the model."""
        c = cls()
        _lib.exact_model_config(c._buf)
        return c

    @classmethod
    def from_airframe(cls, airframe):
        """imcbf_airframe_config: (Config, nav_delay_s for Latency). Raises ConfigError."""
        cfg = cls()
        delay = _lib.real(0)
        err = _lib.airframe_config(ctypes.byref(airframe._raw), cfg._buf, ctypes.byref(delay))
        if err != Error.OK:
            rep = airframe.validate()
            if rep.ok:  # each field is valid; the configuration derived from them is refused
                rep = Report.of_error(err)
            raise ConfigError("airframe", rep)
        return cfg, float(delay.value)

    def _ptr(self, part):
        return ctypes.cast(ctypes.addressof(self._buf) + _lib.LAYOUT[part], ctypes.c_void_p)

    def set_box(self, lo, hi):
        """The fence: an axis-aligned box from corner lo to corner hi, [x, y, z] in W, m (six faces).
        Raises ConfigError naming the corner and the axis."""
        lo_c, hi_c = _reals(lo, 3, "lo"), _reals(hi, 3, "hi")
        raw = _lib.Validation()
        if _lib.fence_validate_box(lo_c, hi_c, ctypes.byref(raw)) != Error.OK:
            raise ConfigError("fence box", Report(raw))
        _lib.fence_set_box(self._ptr("config_fence"), lo_c, hi_c)
        return self

    def add_cylinder(self, center, radius):
        """A keep-out vertical cylinder: center [x, y] in W, m; radius, m. Raises ConfigError."""
        err = _lib.fence_add_cylinder(self._ptr("config_fence"), _reals(center, 2, "center"), float(radius))
        if err != Error.OK:
            raise ConfigError(f"cylinder at {list(center)} radius {radius} m", Report.of_error(err))
        return self

    def validate(self, plan_len=None):
        """The configuration's report (imcbf_validate_config, or imcbf_validate_init with a plan length)."""
        raw = _lib.Validation()
        if plan_len is None:
            _lib.validate_config(self._buf, ctypes.byref(raw))
        else:
            _lib.validate_init(self._buf, int(plan_len), ctypes.byref(raw))
        return Report(raw)

    @property
    def steps(self):
        """Integrator steps over the horizon."""
        return ctypes.c_uint32.from_buffer(self._buf, _lib.LAYOUT["config_settings"] + _lib.LAYOUT["settings_steps"]).value

    def _setting(self, item, ctype):
        return ctype.from_buffer(self._buf, _lib.LAYOUT["config_settings"] + _lib.LAYOUT[item]).value

    @property
    def control_period(self):
        """Period of the filter step, s."""
        return float(self._setting("settings_period", _lib.real))

    @property
    def horizon_s(self):
        """The prediction horizon T = fine_steps fine_step_dt + (steps - fine_steps) step_dt, s."""
        fine = self._setting("settings_fine_steps", ctypes.c_uint32)
        return float(fine * self._setting("settings_fine_dt", _lib.real) +
                     (self.steps - fine) * self._setting("settings_step_dt", _lib.real))

    @property
    def plan_len(self):
        """Length of the plan buffer the filter needs, reals (IMCBF_PLAN_BUFFER_LEN(steps, 4))."""
        return 2 * self.steps * INPUT_LEN

    @property
    def model(self):
        """A copy of the model (imcbf_quad_model_t) as a dict."""
        m = _lib.QuadModel.from_buffer_copy(self._buf, _lib.LAYOUT["config_model"])
        return {name: (list(getattr(m, name)) if hasattr(getattr(m, name), "__len__") else float(getattr(m, name)))
                for name, _ in m._fields_}

    def fence_h(self, p):
        """h at position p ([x, y, z] in W, m): the signed distance to the fence, positive inside."""
        return float(_lib.fence_h(self._ptr("config_fence"), _reals(p, 3, "p"), None))

    def robust_margin(self, t_s):
        """The robust tube's position margin at time t_s along the horizon, m (imcbf_robust_margin)."""
        return float(_lib.robust_margin(self._buf, float(t_s)))

    def thrust_accel(self, throttle):
        """a_T(throttle) of the model, m/s^2."""
        return float(_lib.quad_thrust_accel(self._ptr("config_model"), float(throttle)))


class Diagnostics:
    """imcbf_diagnostics_t of one step (lambda is spelled lambda_)."""

    def __init__(self, raw):
        self.status = Status(raw.status)
        self.error = Error(raw.error)
        self.h = float(raw.h)
        self.h_implicit = float(raw.h_implicit)
        self.lambda_ = float(raw.lambda_)
        self.lambda_next = float(raw.lambda_next)
        self.v_perp = float(raw.v_perp)
        self.active = (int(raw.active.kind), int(raw.active.index))
        self.time_of_min_s = float(raw.time_of_min_s)
        self.time_to_violation_s = float(raw.time_to_violation_s)
        self.certified = bool(raw.certified)
        self.pilot_clamped = bool(raw.pilot_clamped)
        self.limit_hit = bool(raw.limit_hit)

    def __repr__(self):
        return (f"Diagnostics(status={self.status.name}, error={self.error.name}, h={self.h:.4g}, "
                f"h_implicit={self.h_implicit:.4g}, lambda_={self.lambda_:.4g})")


class Filter:
    """The quadrotor safety filter (imcbf_filter_t) with its plan buffer, both owned by this object."""

    def __init__(self, config):
        self._plan_len = config.plan_len
        rep = config.validate(self._plan_len)
        if not rep.ok:
            raise ConfigError("filter", rep)
        self._buf = ctypes.create_string_buffer(_lib.LAYOUT["filter_size"])
        self._plan = (_lib.real * self._plan_len)()
        err = _lib.filter_init(self._buf, config._buf, self._plan, self._plan_len)
        if err != Error.OK:
            raise ConfigError("filter", config.validate(self._plan_len))
        self._out = _lib.QuadInput()
        self._diag = _lib.Diagnostics()

    def step(self, state, pilot):
        """One filter step: (input to send as a numpy array of 4, Diagnostics). Never raises on bad
        values: a NaN state or pilot input gives the library's defined output and its error code."""
        x = _state(state)
        u = _input(pilot, "pilot")
        _lib.filter_step(self._buf, ctypes.byref(x), ctypes.byref(u), ctypes.byref(self._out), ctypes.byref(self._diag))
        return _input_array(self._out), Diagnostics(self._diag)

    def evaluate(self, state):
        """The tightened implicit CBF h_I at a state, without changing the filter (imcbf_filter_evaluate):
        (h_I in units of h, Diagnostics with lambda_ = lambda(h_I)); h_I >= 0 exactly when a
        certified plan exists from the state (certified mode)."""
        x = _state(state)
        h = _lib.real(0)
        diag = _lib.Diagnostics()
        _lib.filter_evaluate(self._buf, ctypes.byref(x), ctypes.byref(h), ctypes.byref(diag))
        return float(h.value), Diagnostics(diag)

    def reset(self):
        """imcbf_filter_reset: forget the plan and the last output."""
        return Error(_lib.filter_reset(self._buf))


class Latency:
    """The latency compensator (imcbf_latency_t): the inputs sent, to predict the navigation state
    forward over nav_delay_s + actuation_delay_s (s)."""

    def __init__(self, nav_delay_s, actuation_delay_s=0.0):
        raw = _lib.Validation()
        if _lib.latency_validate_delays(float(nav_delay_s), float(actuation_delay_s), ctypes.byref(raw)) != Error.OK:
            raise ConfigError("latency", Report(raw))
        self._buf = ctypes.create_string_buffer(_lib.LAYOUT["latency_size"])
        err = _lib.latency_init(self._buf, float(nav_delay_s), float(actuation_delay_s))
        if err != Error.OK:
            raise ConfigError("latency", Report(raw))

    def push(self, t_send_us, u):
        """Record the input u (4) sent at t_send_us (us, uint32 wrapping). Returns the Error code."""
        x = _input(u)
        return Error(_lib.latency_push(self._buf, int(t_send_us) & 0xFFFFFFFF, ctypes.byref(x)))

    def predict(self, config, x_meas, t_now_us):
        """(predicted state, Error): the state at t_now + actuation delay from the measurement
        received at t_now_us; on an error the state is x_meas (feed it to the filter then)."""
        x = _state(x_meas, "x_meas")
        out = _lib.QuadState()
        err = _lib.latency_predict(self._buf, config._ptr("config_model"), ctypes.byref(x), int(t_now_us) & 0xFFFFFFFF,
                                   ctypes.byref(out))
        return _state_array(out), Error(err)


def model_step(config, state, u, duration_s):
    """The state after holding u for duration_s (s, <= 0.1) on the library's own model (RK4,
    imcbf_quad_predict_held): a plant for simulations that fly the filter on its model."""
    x = _state(state)
    uu = _input(u)
    out = _lib.QuadState()
    err = _lib.quad_predict_held(config._ptr("config_model"), ctypes.byref(x), ctypes.byref(uu), float(duration_s),
                                 ctypes.byref(out))
    if err != Error.OK:
        raise ValueError(f"model_step: {_lib.error_message(err).decode()} (duration {duration_s} s)")
    return _state_array(out)
