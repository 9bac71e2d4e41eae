#!/usr/bin/env python3
"""Self-check of gen_beyond.py.

python check_beyond.py --physics            # element checks: momentum, energy, time step, timing, determinism
python check_beyond.py DIR [--plots PLOTDIR] # a written set: detectability per family, one plot per form

Exits non-zero when a physics check fails. Plots need matplotlib (skipped with a message otherwise).
"""
import argparse
import json
import math
import os
import sys

import numpy as np

import gen
import gen_beyond as gb


# ----------------------------------------------------------------------------- physics checks
def crash(seed=5, barrier=False):
    """A plain two-vehicle (or barrier) crash of gen.py's families, for the element checks."""
    rng = np.random.default_rng(seed)
    curve, info = gen.make_true_curve(rng)
    Mb, Mt = 1500.0, (None if barrier else 1200.0)
    mu = Mb if barrier else Mb * Mt / (Mb + Mt)
    v0 = math.sqrt(2 * curve.energy(0.8 * info["D_m"]) / mu)
    return dict(Mb=Mb, Mt=Mt, v0=v0, curve=curve, e=0.4), info


def elements(p, chi_max):
    f_ref = p["curve"](chi_max)
    return {
        "face_drag/coulomb_tanh": gb.FaceDrag("coulomb_tanh", 0.2 * f_ref, 0.02, 0.6),
        "face_drag/stribeck": gb.FaceDrag("stribeck", 0.2 * f_ref, 0.02, 0.6, f_s=0.4 * f_ref, v_s=0.3, delta=1.5),
        "face_drag/area_growth": gb.FaceDrag("area_growth", 0.2 * f_ref, 0.02, 0.6, chi_a=0.004),
        "face_drag/compression_only": gb.FaceDrag("compression_only", 0.2 * f_ref, 0.02, 0.6),
        "second_load_path/elastic": gb.SecondLoadPath("elastic", 0.4 * chi_max, 2e7, 1.5, 0.002),
        "second_load_path/own_restitution": gb.SecondLoadPath("own_restitution", 0.4 * chi_max, 2e7, 1.5, 0.002, e2=0.3),
        "second_load_path/permanent_set": gb.SecondLoadPath("permanent_set", 0.4 * chi_max, 2e7, 1.5, 0.002,
                                                            set_frac=0.5, q=2.0),
        "outside_terms/tearing_bracket": gb.TearingBracket(0.3 * f_ref / 0.005, 0.3 * f_ref, 0.5 * chi_max, 0.003),
        "outside_terms/degrading_damper": gb.DegradingDamper(0.3 * f_ref / p["v0"], 0.004, 50.0),
        "outside_terms/maxwell": gb.Prony([0.3 * f_ref / (0.02 * p["v0"])], [0.02]),
        "outside_terms/fractional": gb.Prony([2e4 * t ** -0.5 for t in np.logspace(-3.3, 0.3, 10)],
                                             list(np.logspace(-3.3, 0.3, 10))),
        "outside_terms/loose_part_strike(target)": gb.LoosePart("target", 60.0, 0.01, 60.0 * (math.pi / 0.004) ** 2, 4e3),
        "outside_terms/loose_part_strike(bullet)": gb.LoosePart("bullet", 60.0, 0.01, 60.0 * (math.pi / 0.004) ** 2, 4e3),
    }


def physics_checks():
    fails = []

    def check(name, ok, detail):
        print(f"  {'ok  ' if ok else 'FAIL'} {name}: {detail}")
        if not ok:
            fails.append(name)

    p, _ = crash()
    r0 = gen.simulate(dict(p), post=0.0)
    print(f"crash: Mb {p['Mb']} kg, Mt {p['Mt']} kg, v0 {p['v0']:.3f} m/s, chi_max {1e3 * r0['chi_max']:.1f} mm")
    print("momentum (CG velocities at separation, loose part included) and time-step convergence:")
    for name, el in elements(p, r0["chi_max"]).items():
        q = dict(p, extra=el)
        r = gen.simulate(q, post=0.0)
        pm = p["Mb"] * r["vb_sep"] + p["Mt"] * r["vt_sep"]
        rel = abs(pm - p["Mb"] * p["v0"]) / (p["Mb"] * p["v0"])
        tol = 1e-9
        fam = gb.OutsideTermsFamily("loose_part_strike", el.veh) if isinstance(el, gb.LoosePart) else gb.FaceDragFamily("x")
        f1 = fam.concealed(r, p)
        r2 = gen.simulate(q, dt=gen.DT / 2, post=0.0)
        f2 = np.interp(r["t"], r2["t"], fam.concealed(r2, p))
        conv = float(np.sqrt(np.mean((f1 - f2) ** 2)) / max(1e-9, np.sqrt(np.mean(f1 ** 2))))
        ends = r["t_sep"] < 1.5 * r0["t_sep"]
        check(name, rel < tol and conv < 0.01 and np.max(np.abs(f1)) > 0 and ends,
              f"momentum error {rel:.1e} (< {tol:.0e}), concealed force dt vs dt/2 rms diff {conv:.1e} (< 1e-2),"
              f" peak {np.max(np.abs(f1)):.0f} N, contact {1e3 * r['t_sep']:.1f} ms (plain {1e3 * r0['t_sep']:.1f};"
              f" < 1.5x), e_kin {r['e_kin']:.3f}")

    print("energy:")
    pe = dict(p, e=1.0)
    r_el = gen.simulate(dict(pe, extra=gb.SecondLoadPath("elastic", 0.4 * r0["chi_max"], 2e7, 1.5, 0.002)), post=0.0)
    check("elastic law (e=1) + elastic second path returns the energy", abs(r_el["e_kin"] - 1.0) < 2e-3,
          f"kinematic restitution {r_el['e_kin']:.5f}")
    r_base = gen.simulate(dict(p), post=0.0)
    for name in ("outside_terms/maxwell", "face_drag/coulomb_tanh"):
        r_d = gen.simulate(dict(p, extra=elements(p, r0["chi_max"])[name]), post=0.0)
        check(f"{name} dissipates", r_d["e_kin"] < r_base["e_kin"],
              f"e_kin {r_d['e_kin']:.3f} < {r_base['e_kin']:.3f} without it")

    print("channel timing:")
    fs = 10000
    t_fine = np.arange(-0.06, 0.2, gen.DT)
    y = np.where(t_fine > 0, np.sin(np.pi * np.clip(t_fine, 0, 0.1) / 0.1) ** 2, 0.0)
    spec = dict(noise=1e-3, lsb=1e-6, lf_frac=0.1)
    ts, c0, _ = gen.sensor_chain(np.random.default_rng(1), y, t_fine, fs, spec)
    for m in (-50, 30):
        _, c1, _ = gen.sensor_chain(np.random.default_rng(1), y, t_fine, fs, dict(spec, timing=m / fs))
        inner = slice(600, len(c0) - 600)
        err = np.max(np.abs(np.roll(c0, m)[inner] - c1[inner]))
        check(f"timing {m / fs * 1e3:+.1f} ms shifts the record by {m} samples", err < 1e-9, f"max diff {err:.1e}")

    print("determinism:")
    fam = gb.make_family("outside_terms", "loose_part_strike", "target", {})
    a = gen.build_case(np.random.default_rng([9, 1, 77]), "c", "outside_terms", "strong", "target", False, "mixed", fam)
    fam = gb.make_family("outside_terms", "loose_part_strike", "target", {})
    b = gen.build_case(np.random.default_rng([9, 1, 77]), "c", "outside_terms", "strong", "target", False, "mixed", fam)
    check("same seed, same files and truth", a[0] == b[0] and json.dumps(a[1], default=float) == json.dumps(b[1], default=float),
          "rec.csv, curve.csv, case.toml and truth compared")
    return fails


# ----------------------------------------------------------------------------- set review
def read_rec(path):
    with open(path) as fh:
        head = fh.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return {h: data[:, i] for i, h in enumerate(head)}


def review(d, plots):
    with open(os.path.join(d, "truth.json")) as fh:
        truth = json.load(fh)
    by_fam = {}
    print(f"{'id':5s} {'family/form/strength':46s} {'vehicle':7s} {'detect.':>7s} {'on':18s} {'concealed':>10s}")
    for cid in sorted(truth):
        t = truth[cid]
        snr = t["case"]["effect_snr"]
        ch = max(snr, key=snr.get)
        what = (f"{t['channel']} {1e3 * t['lag_s']:+.2f} ms" if t["family"] == "channel_timing" else
                f"{t['concealed_peak_n'] / 1e3:.1f} kN peak, {100 * t['concealed_peak_n'] / t['peak_law_force_n']:.0f} % of the law's")
        print(f"{cid:5s} {t['family'] + '/' + t['form'] + '/' + t['strength']:46s} {str(t['vehicle']):7s} "
              f"{snr[ch]:7.1f} {ch:18s} {what}")
        by_fam.setdefault(t["family"], []).append((cid, snr[ch]))
    print("\ndetectability (rms of truth minus paper model through the same noise-free chain, over the noise rms;"
          " the largest channel):")
    for fam, xs in by_fam.items():
        v = np.array([x for _, x in xs])
        print(f"  {fam:18s} n={len(v):3d}  min {v.min():6.1f}  median {np.median(v):6.1f}  max {v.max():7.1f}"
              f"  below 2: {int(np.sum(v < 2.0))}")
    if plots:
        plot_examples(d, truth, plots)


def plot_examples(d, truth, outdir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not available: plots skipped")
        return
    os.makedirs(outdir, exist_ok=True)
    fams = {}
    for cid in sorted(truth):
        t = truth[cid]
        key = (t["family"], t["form"])
        if key not in fams or (t["strength"] == "strong" and truth[fams[key]]["strength"] != "strong"):
            fams[key] = cid
    for fam in gb.FAMILIES:
        keys = [k for k in fams if k[0] == fam]
        if not keys:
            continue
        fig, axes = plt.subplots(len(keys), 2, figsize=(13, 2.8 * len(keys)), squeeze=False)
        for row, key in enumerate(keys):
            cid = fams[key]
            t = truth[cid]
            rec = read_rec(os.path.join(d, cid, "rec.csv"))
            ax = axes[row][0]
            if fam == "channel_timing":
                for ch in t["case"]["channels"]:
                    y = rec[ch]
                    ax.plot(rec["time_s"] * 1e3, y / max(1e-12, np.max(np.abs(y))),
                            lw=2.2 if ch == t["channel"] else 1.0, label=ch + (" (timed)" if ch == t["channel"] else ""))
                ax.set_ylabel("channel / its peak")
                ax.set_title(f"{cid} {key[1]} {t['strength']}: {t['channel']} lag {1e3 * t['lag_s']:+.2f} ms", fontsize=9)
                ax.legend(fontsize=7)
            else:
                cf = t["concealed_force"]
                ax.plot(np.array(cf["time_s"]) * 1e3, np.array(cf["value"]) / 1e3, color="C3")
                ax.axhline(0, color="k", lw=0.5)
                ax.set_ylabel("concealed force (kN)")
                ax.set_title(f"{cid} {key[1]} {t['strength']} on {t['acts_on']}: peak "
                             f"{t['concealed_peak_n'] / 1e3:.1f} kN, law peak {t['peak_law_force_n'] / 1e3:.1f} kN",
                             fontsize=9)
            ax.axvline(t["case"]["t_sep_s"] * 1e3, color="grey", ls=":", lw=0.8)
            ax.set_xlabel("time (ms)")
            ax2 = axes[row][1]
            for ch in t["case"]["channels"]:
                y = rec[ch]
                scale = {"deformation_m": 1e3, "loadcell_force_n": 1e-3, "contact_force_n": 1e-3}.get(ch, 1.0)
                unit = {"deformation_m": "mm", "loadcell_force_n": "kN", "contact_force_n": "kN"}.get(ch, "m/s²")
                ax2.plot(rec["time_s"] * 1e3, y * scale, lw=0.9, label=f"{ch} ({unit})")
            ax2.axvline(0, color="grey", ls=":", lw=0.8)
            ax2.axvline(t["case"]["t_sep_s"] * 1e3, color="grey", ls=":", lw=0.8)
            snr = t["case"]["effect_snr"]
            ax2.set_title(f"recorded channels (fs {t['case']['fs_hz']} Hz, CFC60); detectability "
                          f"{max(snr.values()):.1f} on {max(snr, key=snr.get)}", fontsize=9)
            ax2.set_xlabel("time (ms)")
            ax2.legend(fontsize=7)
        fig.tight_layout()
        out = os.path.join(outdir, f"{fam}.png")
        fig.savefig(out, dpi=90)
        plt.close(fig)
        print(f"wrote {out}")


def main():
    ap = argparse.ArgumentParser(description="Self-check of gen_beyond.py")
    ap.add_argument("dir", nargs="?", help="a set written by gen_beyond.py")
    ap.add_argument("--physics", action="store_true", help="run the element checks")
    ap.add_argument("--plots", help="folder for one PNG per family (default DIR/plots)")
    a = ap.parse_args()
    if not a.physics and not a.dir:
        ap.error("give DIR, --physics, or both")
    fails = []
    if a.physics:
        fails = physics_checks()
    if a.dir:
        review(a.dir, a.plots or os.path.join(a.dir, "plots"))
    if fails:
        sys.exit(f"error: {len(fails)} physics check(s) failed: {', '.join(fails)}")


if __name__ == "__main__":
    main()
