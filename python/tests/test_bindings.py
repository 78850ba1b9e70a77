# SPDX-License-Identifier: Apache-2.0
"""pytest suite of the Python bindings (python/imcbf) against the shared build of the C library."""
import math
import os
import sys

import numpy as np
import pytest

import imcbf
from imcbf import _lib

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "examples"))
import paper_horizontal  # noqa: E402


def hover_state(p=(0.0, 0.0, 20.0), v=(0.0, 0.0, 0.0)):
    x = np.zeros(13)
    x[0:3] = p
    x[3] = 1.0
    x[7:10] = v
    return x


def hover_throttle(cfg):
    lo, hi = 0.0, 1.0
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cfg.thrust_accel(mid) < cfg.model["gravity"] else (lo, mid)
    return 0.5 * (lo + hi)


def test_layout_matches_the_library():
    assert _lib.LAYOUT["real_size"] == np.dtype(imcbf.REAL).itemsize
    assert _lib.LAYOUT["config_size"] > _lib.LAYOUT["config_settings"] > _lib.LAYOUT["config_fence"] > 0
    assert _lib.LAYOUT["filter_size"] > _lib.LAYOUT["config_size"]


def test_airframe_defaults_and_fields():
    af = imcbf.Airframe()
    assert af.validate().ok and str(af.validate()) == "ok"
    assert af.latency_s == pytest.approx(0.025)
    assert set(af.as_dict()) == set(imcbf.AIRFRAME_FIELDS)
    af = imcbf.Airframe(latency_s=0.018, rate_lag_min=40)
    assert af.latency_s == pytest.approx(0.018) and af.rate_lag_min == 40
    with pytest.raises(AttributeError, match="no field 'latency_ms'"):
        imcbf.Airframe(latency_ms=18)
    with pytest.raises(AttributeError, match="no field 'wind'"):
        _ = imcbf.Airframe().wind


def test_airframe_report_names_field_rule_and_limits():
    rep = imcbf.Airframe(latency_s=math.nan).validate()
    assert not rep.ok and rep.error == imcbf.Error.INVALID_SETTINGS
    assert rep.field == "latency_s" and rep.message == "airframe.latency_s: must be finite" and rep.unit == "s"
    rep = imcbf.Airframe(thrust_error=0.7).validate()
    assert rep.field == "thrust_error" and rep.limits == (0.0, 0.5) and rep.value == pytest.approx(0.7)
    assert "is outside its documented range [0, 0.5], is 0.7" in str(rep)
    rep = imcbf.Airframe(rate_lag_min=60, rate_lag_max=40).validate()
    assert rep.message == "airframe.rate_lag_min: must not exceed airframe.rate_lag_max" and rep.limits == (40.0,)


def test_config_from_airframe():
    cfg, delay = imcbf.Config.from_airframe(imcbf.Airframe())
    assert delay == pytest.approx(0.025)
    assert cfg.validate().ok
    assert cfg.steps > 0 and cfg.control_period == pytest.approx(0.0025)
    assert cfg.horizon_s == pytest.approx(cfg.steps * 0.03)  # the default schedule: no fine steps, 30 ms
    # the tube grows with the airframe's error bounds and along the horizon
    wider, _ = imcbf.Config.from_airframe(imcbf.Airframe(position_3sigma_m=0.5))
    assert wider.robust_margin(cfg.horizon_s) > cfg.robust_margin(cfg.horizon_s) > cfg.robust_margin(0.1) > 0.0
    with pytest.raises(imcbf.ConfigError, match="airframe.speed_max_mps") as e:
        imcbf.Config.from_airframe(imcbf.Airframe(speed_max_mps=-1))
    assert e.value.report.field == "speed_max_mps"
    # valid one by one, but the tube leaves no room in the fence: the error code, no field
    with pytest.raises(imcbf.ConfigError) as e:
        imcbf.Config.from_airframe(imcbf.Airframe(drag_linear_max=10, drag_quadratic_max=1, wind_max_mps=50))
    assert e.value.report.error == imcbf.Error.FENCE_TOO_SMALL


def test_fence_box_and_cylinder():
    cfg = imcbf.Config.default().set_box([-10, -10, 0.5], [10, 10, 20])
    assert cfg.fence_h([0, 0, 10]) == pytest.approx(9.5)
    assert cfg.fence_h([12, 0, 10]) == pytest.approx(-2.0)
    with pytest.raises(imcbf.ConfigError, match=r"fence.hi\[2\]: must be greater than lo \(30 m\)") as e:
        cfg.set_box([-10, -10, 30], [10, 10, 20])
    assert e.value.report.index == 2 and e.value.report.limits == (30.0,)
    assert cfg.fence_h([0, 0, 10]) == pytest.approx(9.5)  # untouched by the refused box
    with pytest.raises(imcbf.ConfigError, match=r"fence.lo\[1\]: must be finite"):
        cfg.set_box([0, math.nan, 0], [1, 1, 1])
    with pytest.raises(ValueError, match="lo: expected 3 numbers"):
        cfg.set_box([0, 0], [1, 1, 1])
    cfg.add_cylinder([5, 0], 2.0)
    assert cfg.fence_h([5, 3, 10]) == pytest.approx(1.0)
    with pytest.raises(imcbf.ConfigError, match="cylinder"):
        cfg.add_cylinder([0, 0], -1.0)


def test_filter_step_and_diagnostics():
    cfg = imcbf.Config.default().set_box([-100, -100, 0.5], [100, 100, 100])
    flt = imcbf.Filter(cfg)
    pilot = np.array([hover_throttle(cfg), 0.1, -0.2, 0.05])
    u, d = flt.step(hover_state(), pilot)
    # the first step of the certified mode has no certified candidate yet: the backup flies it
    assert d.status == imcbf.Status.BACKUP and d.lambda_ == 0.0 and d.lambda_next == 1.0
    u, d = flt.step(hover_state(), pilot)
    assert u.shape == (4,) and u.dtype == imcbf.REAL
    assert d.status == imcbf.Status.PASSIVE and d.error == imcbf.Error.OK
    np.testing.assert_array_equal(u, pilot.astype(imcbf.REAL))  # passed through bit for bit
    assert d.lambda_ == 1.0 and d.h == pytest.approx(19.5) and d.h_implicit > 0 and d.certified
    # fast toward the wall, close: the filter takes over
    flt.reset()
    u, d = flt.step(hover_state(p=(95, 0, 20), v=(30, 0, 0)), pilot)
    assert d.status in (imcbf.Status.BACKUP, imcbf.Status.BLENDED) and d.lambda_ < 1.0
    assert not np.allclose(u, pilot)


def test_filter_evaluate_is_the_membership_test():
    cfg = imcbf.Config.default().set_box([-100, -100, 0.5], [100, 100, 100])
    flt = imcbf.Filter(cfg)
    h_far, d_far = flt.evaluate(hover_state(p=(0, 0, 20), v=(30, 0, 0)))
    h_near, d_near = flt.evaluate(hover_state(p=(97, 0, 20), v=(30, 0, 0)))
    assert h_far > 0.0 and d_far.lambda_ == 1.0
    assert h_near < 0.0 and d_near.lambda_ == 0.0  # 3 m from the wall at 30 m/s: no plan stops in time
    h_bad, d_bad = flt.evaluate(hover_state(v=(math.nan, 0, 0)))
    assert h_bad == pytest.approx(-1e30) and d_bad.error == imcbf.Error.NONFINITE_STATE


def test_filter_bad_values_give_defined_output():
    cfg = imcbf.Config.default()
    flt = imcbf.Filter(cfg)
    pilot = np.array([0.3, 0.0, 0.0, 0.0])
    flt.step(hover_state(), pilot)
    x = hover_state()
    x[7] = math.nan
    u, d = flt.step(x, pilot)
    assert d.error == imcbf.Error.NONFINITE_STATE and d.status == imcbf.Status.REJECTED_HOLD
    assert np.all(np.isfinite(u))
    u, d = flt.step(hover_state(), [math.nan, 0, 0, 0])
    assert d.error == imcbf.Error.NONFINITE_INPUT and d.status == imcbf.Status.REJECTED_BACKUP
    assert np.all(np.isfinite(u))
    with pytest.raises(ValueError, match="state: expected 13 numbers"):
        flt.step(np.zeros(12), pilot)
    with pytest.raises(ValueError, match="pilot: expected 4 numbers"):
        flt.step(hover_state(), [0.3, 0, 0])


def test_buffer_report_gives_the_length_needed():
    cfg = imcbf.Config.default()
    rep = cfg.validate(plan_len=1)
    assert rep.error == imcbf.Error.BUFFER_TOO_SMALL
    assert rep.message == "init.plan_buffer_len: is shorter than required"
    assert rep.limits == (2 * cfg.steps * 4,) and cfg.plan_len == 2 * cfg.steps * 4
    assert cfg.validate(plan_len=2 * cfg.steps * 4).ok


def test_latency_compensator():
    with pytest.raises(imcbf.ConfigError, match="latency"):
        imcbf.Latency(-0.01)
    with pytest.raises(imcbf.ConfigError):
        imcbf.Latency(math.nan)
    cfg = imcbf.Config.default()
    lat = imcbf.Latency(0.025)
    x = hover_state(v=(10.0, 0.0, 0.0))
    out, err = lat.predict(cfg, x, 0)
    assert err == imcbf.Error.BUFFER_TOO_SMALL  # no history yet: the measurement comes back
    np.testing.assert_array_equal(out, x.astype(imcbf.REAL))
    hover = [hover_throttle(cfg), 0, 0, 0]
    for k in range(20):
        assert lat.push(k * 2500, hover) == imcbf.Error.OK
    assert lat.push(19 * 2500, hover) == imcbf.Error.ARGUMENT_OUT_OF_RANGE  # time must advance
    out, err = lat.predict(cfg, x, 19 * 2500)
    assert err == imcbf.Error.OK
    # 25 ms at 10 m/s in hover: 0.25 m ahead (no drag on the library's model)
    assert out[0] == pytest.approx(0.25, abs=1e-3) and out[2] == pytest.approx(20.0, abs=1e-3)


def test_model_step_is_the_library_model():
    cfg = imcbf.Config.default()
    x = imcbf.model_step(cfg, hover_state(), [0.0, 0, 0, 0], 0.1)  # a_T(0) ~ 0: free fall
    assert x[2] == pytest.approx(20.0 - 0.5 * 9.81 * 0.01, abs=1e-3)
    assert x[9] == pytest.approx(-0.981, abs=1e-3)
    with pytest.raises(ValueError, match="duration 0.5 s"):
        imcbf.model_step(cfg, hover_state(), [0.0, 0, 0, 0], 0.5)


def test_example_flies_the_paper_horizontal_case_inside_the_fence():
    top_kmh, closest, outside, statuses = paper_horizontal.fly()
    assert outside == 0 and closest > 0.0
    assert top_kmh >= 107.0  # the paper's speed
    assert statuses.get("BACKUP", 0) + statuses.get("BLENDED", 0) > 0  # the filter acted
