#!/usr/bin/env python3
"""The blind results table of `fender diagnose` on gen.py's report seeds.

python report.py --seeds 43,44,45,47,48 --fender PATH --out DIR [--jobs 1] [--timeout 60]

For every seed it writes two sets with gen.py into DIR (`sS-with`, `sS-without`: the deformation
channel recorded or not; a set already there is reused), scores each with score.py and prints
one Markdown table: right answers on strong and subtle effects, false positives on `none`, and
the median held-out ratio, per set and in total. README.md says which seeds may be reported.
"""
import argparse
import os
import statistics
import subprocess
import sys

from score import score

HERE = os.path.dirname(os.path.abspath(__file__))


def make_set(seed, deformation, out):
    """Writes gen.py's set for `seed` into `out` unless it is there already."""
    if os.path.exists(os.path.join(out, "truth.json")):
        return
    subprocess.run([sys.executable, os.path.join(HERE, "gen.py"), "--seed", str(seed), "--out", out,
                    "--deformation", deformation], check=True, stdout=subprocess.DEVNULL)


def fraction(right, n):
    return f"{right}/{n} ({100.0 * right / n:.1f} %)" if n else "—"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", required=True, help="comma-separated gen.py seeds")
    ap.add_argument("--fender", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=60.0)
    a = ap.parse_args()
    seeds = [int(s) for s in a.seeds.split(",")]
    version = subprocess.run([a.fender, "--version"], capture_output=True, text=True).stdout.strip()
    total = {"strong": [0, 0], "subtle": [0, 0], "none": [0, 0]}
    all_ratios = []
    lines = []
    for seed in seeds:
        for deformation in ("with", "without"):
            d = os.path.join(a.out, f"s{seed}-{deformation}")
            make_set(seed, deformation, d)
            cls, ratios, _, refusals = score(d, a.fender, a.jobs, a.timeout)
            for st in ("strong", "subtle"):
                total[st][0] += cls[st]["right"]
                total[st][1] += cls[st]["n"]
            total["none"][0] += cls["none"]["fp"]
            total["none"][1] += cls["none"]["n"]
            all_ratios += ratios
            median = f"{statistics.median(ratios):.3f}" if ratios else "—"
            lines.append(f"| {seed}, {deformation} `deformation_m` "
                         f"| {fraction(cls['strong']['right'], cls['strong']['n'])} "
                         f"| {fraction(cls['subtle']['right'], cls['subtle']['n'])} "
                         f"| {fraction(cls['none']['fp'], cls['none']['n'])} "
                         f"| {len(refusals)} | {median} |")
    print(f"{version}; gen.py seeds {a.seeds}, each with and without `deformation_m`")
    print()
    print("| set | strong right | subtle right | false positives on `none` | refused "
          "| median held-out ratio |")
    print("|---|---|---|---|---|---|")
    for line in lines:
        print(line)
    median = f"{statistics.median(all_ratios):.3f}" if all_ratios else "—"
    print(f"| **all** | **{fraction(*total['strong'])}** | **{fraction(*total['subtle'])}** "
          f"| **{fraction(*total['none'])}** | | {median} |")


if __name__ == "__main__":
    main()
