#!/usr/bin/env python3
"""Plot one test of each kind: trajectories with the vehicles' outlines, yaw, the recorded CG
accelerations (CFC 60) and the contact force against crush.

    python plot.py --seed S --out DIR [--tests rear-ecc-1,front-ecc-1,...]
"""
import argparse
import math
import os
import sys
import tempfile

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import gen  # noqa: E402
from cfc import cfc_filter  # noqa: E402

DEFAULT = "accept-31p5,rear-ecc-1,rear-ctrl-1,front-ecc-1,front-small-overlap-2,front-ctrl-1,nhtsa4429-style-1"


def outline(v, x, y, psi):
    pts = np.array([[v.cg_to_front, -v.width / 2], [v.cg_to_front, v.width / 2], [-v.cg_to_rear, v.width / 2],
                    [-v.cg_to_rear, -v.width / 2], [v.cg_to_front, -v.width / 2]])
    c, s = math.cos(psi), math.sin(psi)
    return x + c * pts[:, 0] - s * pts[:, 1], y + s * pts[:, 0] + c * pts[:, 1]


def plot_test(label, truth, crash, run, chans, path):
    fig, ax = plt.subplots(2, 2, figsize=(13, 9))
    t, y = run["t"], run["y"]
    i_pk = int(np.argmax(run["delta"]))
    # (a) trajectories, world frame: x forward of the bullet, y to its right (drawn downwards)
    a = ax[0, 0]
    for v, ix, col in ((crash.vb, 0, "C0"), (crash.vt, 6, "C3")):
        a.plot(y[:, ix], y[:, ix + 1], col, lw=2)
        for i, ls in ((0, "-"), (i_pk, "--"), (len(t) - 1, ":")):
            ox, oy = outline(v, y[i, ix], y[i, ix + 1], y[i, ix + 2])
            a.plot(ox, oy, col, ls=ls, lw=1)
    a.set_aspect("equal")
    a.invert_yaxis()
    a.set_xlabel("x (m), bullet's heading")
    a.set_ylabel("y (m), to the bullet's right")
    a.set_title("outlines at first contact (solid), peak crush (dashed), separation (dotted)\n"
                "bullet blue, target red; CG paths over the contact", fontsize=9)
    # (b) yaw
    b = ax[0, 1]
    for ix, col, name in ((0, "C0", "bullet"), (6, "C3", "target")):
        b.plot(t * 1e3, np.degrees(y[:, ix + 2] - y[0, ix + 2]), col, label="%s yaw (deg)" % name)
        b.plot(t * 1e3, np.degrees(y[:, ix + 5]) / 10, col, ls="--", label="%s yaw rate / 10 (deg/s)" % name)
    b.set_xlabel("time from first contact (ms)")
    b.legend(fontsize=8)
    b.grid(alpha=0.3)
    b.set_title("yaw over the contact", fontsize=9)
    # (c) recorded accelerations, CFC 60
    c = ax[1, 0]
    for ch in chans:
        if ch["sentyp"] != "AC" or ch["axis"] == "ZG":
            continue
        col = "C0" if ch["vehicle"] == 1 else "C3"
        ls = "-" if ch["axis"] == "XG" else "--"
        if "SILL" in ch["desc"]:
            ls = ":"
        fs = 1.0 / (ch["t"][1] - ch["t"][0])
        c.plot(ch["t"] * 1e3, cfc_filter(ch["values"], fs, 60), col, ls=ls, lw=1, label=ch["desc"][:34].lower())
    c.axvline(truth["contact_duration_s"] * 1e3, color="k", lw=0.5)
    c.set_xlim(-10, 1e3 * truth["contact_duration_s"] + 60)
    c.set_xlabel("time (ms)")
    c.set_ylabel("g (own axes, SAE J211)")
    c.legend(fontsize=7)
    c.grid(alpha=0.3)
    c.set_title("recorded accelerations, CFC 60 (written unfiltered); vertical line: separation", fontsize=9)
    # (d) force against crush
    d = ax[1, 1]
    d.plot(run["delta"] * 1e3, run["fn"] / 1e3, "k", label="normal force")
    d.plot(run["delta"] * 1e3, np.abs(run["ft"]) / 1e3, "C2", label="|face force|")
    dd = np.linspace(0, max(run["delta"]) * 1.1, 200)
    d.plot(dd * 1e3, [crash.c.law.load(x) / 1e3 for x in dd], "C1", ls=":", label="loading curve")
    d.set_xlabel("crush along the contact normal (mm)")
    d.set_ylabel("kN")
    d.legend(fontsize=8)
    d.grid(alpha=0.3)
    d.set_title("contact force against crush", fontsize=9)
    fig.suptitle("%s: %s, %.1f m/s closing, %.1f deg, offset %.2f m, %s; rotation %.1f %% of absorbed energy" % (
        label, truth["kind"], truth["closing_speed_mps"], truth["angle_deg"], truth["contact_offset_m"],
        truth["contact_outcome"].replace("_", " "), 100 * (truth["rotational_share_of_absorbed"] or 0)), fontsize=11)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=72)
    plt.close(fig)
    os.replace(path + ".tmp.png", path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--tests", default=DEFAULT)
    a = ap.parse_args(argv)
    wanted = a.tests.split(",")
    os.makedirs(a.out, exist_ok=True)
    names = gen.load_names()
    idx = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, kind, role, count in gen.PLAN:
            for k in range(count):
                idx += 1
                label = name if count == 1 else "%s-%d" % (name, k + 1)
                if label not in wanted:
                    continue
                sub = np.random.default_rng([a.seed, idx])
                folder, truth, (crash, run, chans) = gen.build_one(sub, a.seed, idx, label, kind, role, k, tmp, names)
                path = os.path.join(a.out, folder + ".png")
                plot_test(folder, truth, crash, run, chans, path)
                print("wrote " + path, file=sys.stderr)


if __name__ == "__main__":
    main()
