#!/usr/bin/env python3
"""Physics checks of the planar generator: conservation, the energy ledger, exact restitution,
time-step convergence, mirror symmetry, sensor geometry and determinism.

    python selftest.py        (prints each check and 'N passed, N failed'; exit 1 on a failure)
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import scenarios  # noqa: E402
import sensors  # noqa: E402

RESULTS = []


def check(name, ok, detail):
    RESULTS.append(ok)
    print("[%s] %s: %s" % ("pass" if ok else "FAIL", name, detail))


def crash(kind, v, angle, shift, mu, tilt=0.0, e=None, seed=3, share=0.5):
    rng = np.random.default_rng(seed)
    b = scenarios.draw_vehicle(rng, "midsize car")
    t = scenarios.draw_vehicle(rng, "small car" if kind == "rear" else "SUV or pickup")
    if kind == "rear":
        _, shape = scenarios.bumper_shape(rng)
        law = lambda E: scenarios.scaled_law(lambda d: shape(d / 0.09), E, 0.09, 0.27, e or 0.4)  # noqa: E731
    else:
        _, shape = scenarios.frontal_shape(rng)
        law = lambda E: scenarios.scaled_law(shape, E, 0.7, 1.6, e or 0.12)  # noqa: E731
    return scenarios.build_crash(kind, b, t, v, angle, shift, share, law, mu, tilt)


CASES = {
    "rear, 12 deg, 0.6 m shift": ("rear", 3.5, 12.0, 0.6, 0.4),
    "frontal, 25 deg, 0.5 m shift": ("frontal", 28.0, 25.0, 0.5, 0.5),
    "frontal small overlap (slides past)": ("frontal", 25.0, 5.0, 1.5, 0.15, 25.0),
}


def conservation_and_ledger():
    for label, args in CASES.items():
        c, _ = crash(*args)
        r = c.run()
        p0, p1 = c.momentum(c.y0), c.momentum(r["y_end"])
        mb, mt = c.vb.mass, c.vt.mass
        p_ref = math.hypot(mb * c.y0[3], mb * c.y0[4]) + math.hypot(mt * c.y0[9], mt * c.y0[10])
        l_ref = p_ref * (c.vb.length + c.vt.length)
        dp = max(abs(p1[0] - p0[0]), abs(p1[1] - p0[1])) / p_ref
        dl = abs(p1[2] - p0[2]) / l_ref
        check("linear momentum, " + label, dp < 1e-6, "relative change %.1e (outcome %s)" % (dp, r["outcome"]))
        check("angular momentum about the origin, " + label, dl < 1e-6, "relative change %.1e" % dl)
        ke0 = sum(c.kinetic(c.y0))
        ke1 = sum(c.kinetic(r["y_end"]))
        w_n, w_face = r["y_end"][12], r["y_end"][14]
        bal = (ke0 - ke1 - w_n - w_face) / ke0
        check("energy ledger closes, " + label, abs(bal) < 1e-6 and w_face > -1e-6 * ke0,
              "KE0 %.0f J = KE %.0f + law %.0f + face %.0f J, error %.1e" % (ke0, ke1, w_n, w_face, bal))
    c, _ = crash(*CASES["frontal small overlap (slides past)"])
    check("the small-overlap case slides past", c.run()["outcome"] == "slid_past", "")


def exact_restitution():
    for kind, v, e in (("rear", 3.0, 0.45), ("frontal", 25.0, 0.12)):
        c, _ = crash(kind, v, 0.0, 0.0, 0.3, e=e, share=0.0 if kind == "rear" else 0.5)
        r = c.run()
        vb, vt = r["y_end"][3] - r["y_end"][9], c.y0[3] - c.y0[9]
        eps = -vb / vt
        check("aligned central %s crash returns e^2 of the absorbed energy" % kind, abs(eps - e) < 1e-3,
              "restitution %.5f, law %.5f; yaw rates %.1e %.1e rad/s" % (eps, e, r["y_end"][5], r["y_end"][11]))


def convergence():
    label = "frontal, 25 deg, 0.5 m shift"
    out = {}
    for dt in (2e-5, 1e-5, 5e-6):
        c, _ = crash(*CASES[label])
        r = c.run(dt=dt)
        y = r["y_end"]
        out[dt] = np.array([y[3], y[4], y[5], y[9], y[10], y[11], r["peak"]["delta"]])
    ref = out[5e-6]
    scale = np.array([30, 30, 3, 30, 30, 3, 1.0])
    e10 = np.max(np.abs(out[1e-5] - ref) / scale)
    e20 = np.max(np.abs(out[2e-5] - ref) / scale)
    check("time-step convergence (10 us against 5 us)", e10 < 1e-3,
          "largest scaled difference %.1e at 10 us, %.1e at 20 us" % (e10, e20))


def mirror():
    a, _ = crash("frontal", 26.0, 18.0, 0.6, 0.4)
    b, _ = crash("frontal", 26.0, -18.0, -0.6, 0.4)
    ra, rb = a.run(), b.run()
    ya, yb = ra["y_end"], rb["y_end"]
    err = max(abs(ya[5] + yb[5]), abs(ya[11] + yb[11]), abs(ya[3] - yb[3]), abs(ya[4] + yb[4]))
    check("mirror symmetry (angle and shift negated)", err < 1e-6,
          "yaw rates %.4f/%.4f against %.4f/%.4f rad/s" % (ya[5], ya[11], yb[5], yb[11]))


def sensor_geometry():
    c, _ = crash("frontal", 26.0, 18.0, 0.6, 0.4)
    r = c.run()
    sig = sensors.body_signals(c, r, 100_000)
    for v, iw in (("bullet", 5), ("target", 11)):
        s = sig[v]
        yl, yr = -0.8, 0.8
        al, _ = sensors.point_accel(s, (-0.6, yl))
        ar, _ = sensors.point_accel(s, (-0.6, yr))
        alpha = -(al - ar) / (yl - yr)
        w = float(np.sum(alpha[:-1]) * 1e-5)
        check("sill pair gives the yaw rate, " + v, abs(w - r["y_end"][iw]) < 1e-3 * max(1.0, abs(w)),
              "integral of -(a_L - a_R)/(y_L - y_R) %.4f rad/s, integrator %.4f" % (w, r["y_end"][iw]))
    dv = float(np.sum(sig["target"]["ax"][:-1]) * 1e-5)
    check("head-on: the target's own x reads the crash negative", dv < 0, "integral of a_x %.2f m/s" % dv)


def recording_and_determinism():
    with tempfile.TemporaryDirectory() as d:
        outs = []
        for k in range(2):
            o = os.path.join(d, "s%d" % k)
            subprocess.run([sys.executable, os.path.join(HERE, "gen.py"), "--seed", "2", "--out", o,
                            "--only", "front-ecc-1"], check=True, capture_output=True)
            outs.append(o)
        a = open(os.path.join(outs[0], "truth.json")).read()
        b = open(os.path.join(outs[1], "truth.json")).read()
        t = json.loads(a)
        name = next(iter(t))
        ch1 = open(os.path.join(outs[0], name, "channels.json")).read()
        ch2 = open(os.path.join(outs[1], name, "channels.json")).read()
        check("same seed, same test", a == b and ch1 == ch2, "truth.json and channels.json identical")
        tr = t[name]
        # integrate the written bullet CG x channel (EV5, MME or CSV) and compare with the truth
        side = json.load(open(os.path.join(outs[0], name, "channels.json")))
        fmt = side["format"]
        folder = os.path.join(outs[0], name)
        if fmt == "ev5":
            data = np.loadtxt(os.path.join(folder, side["recording"][:-4] + ".001"))
            tt, g = data[:, 0], data[:, 1] * 9.80665
        elif fmt == "mme":
            lines = open(os.path.join(folder, "Channel", side["recording"][:-4] + ".001")).read().splitlines()
            vals = np.array([float(x) for x in lines if ":" not in x])
            tt = np.arange(len(vals)) / side["fs_hz"] - side["pre_trigger_s"]
            g = vals * 9.80665
        else:
            data = np.genfromtxt(os.path.join(folder, "rec.csv"), delimiter=",", names=True)
            tt, g = data["time_s"], data["bullet_accel_mps2"]
        pre = tt < 0
        g = g - g[pre].mean()
        m = (tt >= 0) & (tt <= tr["contact_duration_s"] + 0.01)
        dv = float(np.sum(g[m]) * (tt[1] - tt[0]))
        ref = tr["delta_v_bullet_integrated_own_axes_mps"][0]
        check("written bullet CG x integrates to its delta-V (%s)" % fmt, abs(dv - ref) < 0.03 * abs(ref) + 0.1,
              "%.3f m/s against %.3f m/s" % (dv, ref))


def main():
    conservation_and_ledger()
    exact_restitution()
    convergence()
    mirror()
    sensor_geometry()
    recording_and_determinism()
    n_fail = sum(1 for ok in RESULTS if not ok)
    print("%d passed, %d failed" % (len(RESULTS) - n_fail, n_fail))
    sys.exit(1 if n_fail else 0)


if __name__ == "__main__":
    main()
