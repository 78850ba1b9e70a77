#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The paper's horizontal case on the library's own model, through the Python bindings.

A pilot accelerates from rest at x = -200 m toward the wall x = 120 m of the box
[-250, 120] x [-50, 50] x [0.5, 150] m, asking for 32 m/s (115 km/h) and never letting go; the
filter (the library's default configuration) runs at its control period and its output is flown
on the library's model (imcbf.model_step, RK4) for 16 s. Prints the top speed, the closest
approach to the fence and the steps outside it; exit 0 only if the drone stayed inside.

Usage: paper_horizontal.py [--latency]   (--latency: 25 ms of navigation latency on the plant,
compensated by imcbf.Latency with the airframe configuration of imcbf.Airframe())
"""
import sys

import numpy as np

import imcbf

LO, HI = [-250.0, -50.0, 0.5], [120.0, 50.0, 150.0]
V_TARGET = np.array([32.0, 0.0, 0.0])  # m/s
TILT_MAX = 1.2                         # rad
DURATION = 16.0                        # s


def body_axes(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def velocity_pilot(cfg, model, x):
    """Track V_TARGET with a tilt limit: desired acceleration, body z axis toward it, throttle for it."""
    kv, katt = 2.0, 8.0
    a = kv * (V_TARGET - x[7:10])
    a[2] = np.clip(a[2] + model["gravity"], 1.0, 60.0)
    ah, ah_max = np.hypot(a[0], a[1]), a[2] * np.tan(TILT_MAX)
    if ah > ah_max:
        a[:2] *= ah_max / ah
    r = body_axes(x[3:7])
    b3 = r[:, 2]
    e = np.cross(b3, a / np.linalg.norm(a))
    rates = [katt * r[:, 0] @ e, katt * r[:, 1] @ e, 0.0]
    want = a @ b3
    lo, hi = 0.0, 1.0
    for _ in range(40):  # bisection on the thrust curve
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cfg.thrust_accel(mid) < want else (lo, mid)
    return np.array([0.5 * (lo + hi)] + rates)


def fly(latency_s=0.0):
    if latency_s > 0.0:
        cfg, nav_delay = imcbf.Config.from_airframe(imcbf.Airframe(latency_s=latency_s))
        lat = imcbf.Latency(nav_delay)
    else:
        cfg, lat = imcbf.Config.default(), None
    cfg.set_box(LO, HI)
    flt = imcbf.Filter(cfg)
    model, dt = cfg.model, cfg.control_period
    x = np.zeros(13)
    x[0:4] = [-200.0, 0.0, 20.0, 1.0]
    delay_steps = int(round(latency_s / dt))
    history = [x.copy()] * (delay_steps + 1)  # the navigation solution is delay_steps periods old
    top, closest, outside = 0.0, np.inf, 0
    statuses = {}
    for k in range(int(round(DURATION / dt))):
        t_us = k * int(round(dt * 1e6))
        nav = history[0]
        if lat is not None:
            x_c, err = lat.predict(cfg, nav, t_us)
            if err != imcbf.Error.OK:
                x_c = nav
        else:
            x_c = nav
        u, diag = flt.step(x_c, velocity_pilot(cfg, model, x_c))
        if lat is not None:
            lat.push(t_us, u)
        statuses[diag.status.name] = statuses.get(diag.status.name, 0) + 1
        x = imcbf.model_step(cfg, x, u, dt)
        history = history[1:] + [x.copy()]
        h = cfg.fence_h(x[0:3])
        closest = min(closest, h)
        outside += int(h < 0.0)
        top = max(top, float(np.linalg.norm(x[7:10])))
    return top * 3.6, closest, outside, statuses


def main(argv):
    latency = 0.025 if "--latency" in argv[1:] else 0.0
    top_kmh, closest, outside, statuses = fly(latency)
    what = "paper-horizontal on the library's model" + (f" with {latency * 1e3:.0f} ms of latency, compensated" if latency else "")
    print(f"{what}: top speed {top_kmh:.1f} km/h, closest approach {closest:.3f} m, {outside} steps outside the fence")
    print("filter status counts: " + ", ".join(f"{k} {v}" for k, v in sorted(statuses.items())))
    return 0 if outside == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
