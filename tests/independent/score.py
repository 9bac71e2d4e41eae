#!/usr/bin/env python3
"""Score `fender diagnose` on a set written by gen.py.

python score.py DIR --fender PATH [--jobs 2] [--timeout 60]
(report.py scores several sets and prints one table.)
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor


def run_one(fender, d, cid, timeout):
    case = os.path.join(d, cid, "case.toml")
    out = os.path.join(d, cid, "out.json")
    if os.path.exists(out):
        os.remove(out)
    try:
        p = subprocess.run([fender, "diagnose", case, "--json", out], capture_output=True, text=True,
                           timeout=timeout)
        rc, err = p.returncode, p.stderr.strip().splitlines()
        err = err[-1] if err else ""
    except subprocess.TimeoutExpired:
        rc, err = "timeout", f"timeout after {timeout} s"
    js = None
    if rc == 0 and os.path.exists(out):
        try:
            with open(out) as fh:
                js = json.load(fh)
        except Exception as ex:   # noqa
            rc, err = "badjson", f"unreadable JSON: {ex}"
    elif rc == 0:
        rc, err = "nojson", "exit 0 but no JSON written"
    return cid, rc, err, js


def score(d, fender, jobs=2, timeout=60.0):
    """Diagnose every case of set `d`; returns (classes, held-out ratios, rows, refusals)."""
    with open(os.path.join(d, "truth.json")) as fh:
        truth = json.load(fh)
    ids = sorted(truth)
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as ex:
        results = list(ex.map(lambda c: run_one(fender, d, c, timeout), ids))

    cls = {"strong": dict(n=0, right=0, unexpl=0, refused=0, extra=0),
           "subtle": dict(n=0, right=0, unexpl=0, refused=0, extra=0),
           "none": dict(n=0, right=0, unexpl=0, refused=0, extra=0, fp=0)}
    ratios = []
    rows = []
    refusals = []
    for cid, rc, err, js in results:
        t = truth[cid]
        st = t["strength"]
        c = cls[st]
        c["n"] += 1
        found, fveh, ratio, n_eff = "REFUSED", "", None, 0
        ok = False
        if rc != 0 or js is None:
            c["refused"] += 1
            refusals.append((cid, rc, err))
            if st == "none":
                c["fp"] += 1
        else:
            eff_list = js.get("effects")
            first = (eff_list[0] if isinstance(eff_list, list) and eff_list
                     else {"effect": js.get("effect"), "vehicle": js.get("vehicle")})
            found, fveh = str(first.get("effect")), first.get("vehicle")
            n_eff = len(eff_list) if isinstance(eff_list, list) else 1
            if found == "unexplained":
                c["unexpl"] += 1
            if st == "none":
                ok = found == "none"
                if not ok:
                    c["fp"] += 1
            else:
                ok = found == t["effect"] and (t["vehicle"] is None or fveh == t["vehicle"])
            if n_eff > 1:
                c["extra"] += 1
            ho = (js.get("fit") or {}).get("held_out") or {}
            try:
                if t["effect"] != "none" and ho.get("rms_before"):
                    ratio = float(ho["rms_after"]) / float(ho["rms_before"])
                    ratios.append(ratio)
            except (TypeError, ValueError):
                pass
        if ok:
            c["right"] += 1
        rows.append((cid, f"{t['effect']}/{t['vehicle'] or '-'}/{st}", found, str(fveh) if fveh else "-",
                     "" if ratio is None else f"{ratio:.3f}", "ok" if ok else "WRONG", n_eff))
    return cls, ratios, rows, refusals


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--fender", required=True)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60.0)
    a = ap.parse_args()
    cls, ratios, rows, refusals = score(a.dir, a.fender, a.jobs, a.timeout)
    print(f"set: {a.dir}   fender: {a.fender}")
    for st in ("strong", "subtle"):
        c = cls[st]
        pct = 100.0 * c["right"] / c["n"] if c["n"] else float("nan")
        print(f"{st:7s}: {c['right']}/{c['n']} right = {pct:.1f} %   unexplained {c['unexpl']}   refused {c['refused']}"
              f"   extra-effect answers {c['extra']}")
    c = cls["none"]
    fp = c["fp"]
    print(f"none   : {fp}/{c['n']} false positives ({100.0 * fp / c['n'] if c['n'] else float('nan'):.1f} %)"
          f" of which unexplained {c['unexpl']}, refused {c['refused']}   extra-effect answers {c['extra']}")
    if ratios:
        print(f"median held-out rms_after/rms_before over {len(ratios)} effect cases: {statistics.median(ratios):.3f}")
    else:
        print("median held-out ratio: n/a (no fit.held_out in any effect case)")
    print()
    print(f"{'id':5s} {'truth':32s} {'found':16s} {'vehicle':8s} {'held-out':9s} {'':5s} n_effects")
    for r in rows:
        print(f"{r[0]:5s} {r[1]:32s} {r[2]:16s} {r[3]:8s} {r[4]:9s} {r[5]:5s} {r[6]}")
    if refusals:
        print("\nrefused:")
        for cid, rc, err in refusals:
            print(f"  {cid} rc={rc}: {err}")


if __name__ == "__main__":
    main()
