#!/usr/bin/env python3
"""Score fender on a set written by gen.py.

    python score.py DIR --fender PATH [--names names.toml] [--jobs 1] [--timeout 300]

For every test and both case variants (case.toml: the documented channels; case-planar.toml:
also the lateral, yaw-rate and sill channels under the names of the names table) it runs
    fender check CASE --json        fender derive-curve CASE -o derived.csv
    fender simulate <CASE with the derived curve> --json   (is the written curve read back?)
    fender diagnose CASE --json
and reports refusals with their messages, verdict counts, for eccentric tests whether the verdict
names the eccentricity (a fitted parameter named like *offset*, compared with the truth within
30 % or 0.1 m), held-out ratios, and for controls that the verdict is not an eccentricity verdict.
Outputs go to DIR/<test>/score-<variant>/ and DIR/score.json; inputs are never changed.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tomllib
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ECC_WORDS = ("eccentric", "offset", "planar", "yaw", "rotation", "oblique")
TOL_REL, TOL_ABS = 0.30, 0.10


def run(cmd, timeout):
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout", "timeout after %g s" % timeout, ""
    err = [x for x in p.stderr.strip().splitlines() if x.strip()]
    errs = [x for x in err if "error" in x.lower()]
    msg = (errs[-1] if errs else (err[-1] if err else ""))
    warns = [x for x in err if x.lower().startswith("warning")]
    return p.returncode, msg, "\n".join(warns)


def load_json(path):
    try:
        with open(path) as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None


def offset_parameters(js, path=""):
    """Every numeric value under a key named like *offset* (path, value)."""
    out = []
    if isinstance(js, dict):
        for k, v in js.items():
            p = "%s.%s" % (path, k) if path else k
            if "offset" in k.lower() and isinstance(v, (int, float)) and not isinstance(v, bool):
                out.append((p, float(v)))
            else:
                out += offset_parameters(v, p)
    elif isinstance(js, list):
        for i, v in enumerate(js):
            out += offset_parameters(v, "%s[%d]" % (path, i))
    return out


def fitted_offsets(diag):
    """Offset parameters of the verdict: in `parameters` (top level or of the named effect),
    not those of the rejected candidates."""
    if diag is None:
        return []
    found = [(p, v) for p, v in offset_parameters({"parameters": diag.get("parameters", {})})]
    for key in ("eccentric", "planar", "discovered"):
        if isinstance(diag.get(key), dict):
            found += [("%s.%s" % (key, p), v) for p, v in offset_parameters(diag[key])]
    return found


def is_eccentricity_verdict(diag):
    if diag is None:
        return False
    names = [str(diag.get("effect", ""))] + [str(e.get("effect", "")) for e in diag.get("effects", []) or []
                                             if isinstance(e, dict)]
    return bool(fitted_offsets(diag)) or any(w in n.lower() for n in names for w in ECC_WORDS)


def compare_offset(path, value, truth):
    if "bullet" in path.lower():
        ref, which = abs(truth["moment_arm_bullet_m"]), "bullet moment arm"
    elif "target" in path.lower():
        ref, which = abs(truth["moment_arm_target_m"]), "target moment arm"
    else:
        ref, which = truth["contact_offset_m"], "contact offset"
    err = abs(abs(value) - ref)
    return dict(parameter=path, fitted_m=value, truth_m=ref, against=which, error_m=err,
                within=err <= max(TOL_REL * ref, TOL_ABS))


def with_curve(case_path, curve_name, out_path):
    """A copy of the case whose bumper_system.curve is the derived curve (paths made relative
    to the copy's folder)."""
    src_dir = os.path.dirname(os.path.abspath(case_path))
    dst_dir = os.path.dirname(os.path.abspath(out_path))
    rel = os.path.relpath(src_dir, dst_dir)
    lines = []
    for line in open(case_path).read().splitlines():
        m = re.match(r'^(\s*(curve|file)\s*=\s*)"([^"]*)"(.*)$', line)
        if m and m.group(2) == "curve":
            line = '%s"%s"%s' % (m.group(1), curve_name, m.group(4))
        elif m:
            line = '%s"%s"%s' % (m.group(1), os.path.join(rel, m.group(3)), m.group(4))
        lines.append(line)
    with open(out_path + ".tmp", "w") as fh:
        fh.write("\n".join(lines) + "\n")
    os.replace(out_path + ".tmp", out_path)


def renamed_variant(test_dir, names):
    """case-planar.toml (and rec.csv) with the planar channel names of `names` instead of the
    defaults. Returns the case path to run."""
    with open(os.path.join(HERE, "names.toml"), "rb") as fh:
        default = tomllib.load(fh)["channels"]
    if names == default:
        return os.path.join(test_dir, "case-planar.toml")
    text = open(os.path.join(test_dir, "case-planar.toml")).read()
    for role, old in default.items():
        text = re.sub(r"\b%s\b" % re.escape(old), names.get(role, old), text)
    csv = os.path.join(test_dir, "rec.csv")
    if os.path.exists(csv):
        lines = open(csv).read().split("\n", 1)
        head = lines[0].split(",")
        inverse = {v: k for k, v in default.items()}
        head = [names.get(inverse[c], c) if c in inverse else c for c in head]
        with open(os.path.join(test_dir, "rec-named.csv"), "w") as fh:
            fh.write(",".join(head) + "\n" + lines[1])
        text = text.replace('file = "rec.csv"', 'file = "rec-named.csv"')
    path = os.path.join(test_dir, "case-planar-named.toml")
    with open(path, "w") as fh:
        fh.write(text)
    return path


def score_variant(fender, test_dir, case, variant, timeout):
    out = os.path.join(test_dir, "score-" + variant)
    os.makedirs(out, exist_ok=True)
    for f in os.listdir(out):
        os.remove(os.path.join(out, f))
    r = {}
    rc, msg, warn = run([fender, "check", case, "--json", os.path.join(out, "check.json")], timeout)
    chk = load_json(os.path.join(out, "check.json"))
    r["check"] = dict(rc=rc, message=msg, warnings=warn,
                      warn=[c["name"] for c in (chk or {}).get("checks", []) if c.get("status") == "warn"])
    curve = os.path.join(out, "derived.csv")
    rc, msg, warn = run([fender, "derive-curve", case, "-o", curve], timeout)
    r["derive_curve"] = dict(rc=rc, message=msg, warnings=warn)
    if rc == 0 and os.path.exists(curve):
        rows = [x for x in open(curve).read().splitlines() if x and not x.startswith("#")][1:]
        dmax = max(float(x.split(",")[0]) for x in rows) if rows else None
        r["derive_curve"].update(rows=len(rows), max_deformation_m=dmax,
                                 header=open(curve).readline().strip()[:300])
        sim_case = os.path.join(out, "derived-case.toml")
        with_curve(case, "derived.csv", sim_case)
        rc, msg, warn = run([fender, "simulate", sim_case, "--json", os.path.join(out, "simulate.json")], timeout)
        r["simulate_derived"] = dict(rc=rc, message=msg, warnings=warn)
    rc, msg, warn = run([fender, "diagnose", case, "--json", os.path.join(out, "diagnose.json")], timeout)
    d = load_json(os.path.join(out, "diagnose.json")) if rc == 0 else None
    r["diagnose"] = dict(rc=rc, message=msg, warnings=warn)
    if d is not None:
        ho = (d.get("fit") or {}).get("held_out") or {}
        ratio = None
        if ho.get("rms_before"):
            ratio = ho.get("rms_after", 0.0) / ho["rms_before"]
        r["diagnose"].update(effect=d.get("effect"), vehicle=d.get("vehicle"), parameters=d.get("parameters"),
                             held_out_ratio=ratio, held_out_method=ho.get("method"),
                             offsets=fitted_offsets(d), eccentricity_verdict=is_eccentricity_verdict(d))
    return r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("dir")
    ap.add_argument("--fender", required=True)
    ap.add_argument("--names", default=os.path.join(HERE, "names.toml"),
                    help="TOML table [channels] role = interchange name (default: names.toml here)")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=300.0)
    a = ap.parse_args(argv)
    with open(os.path.join(a.dir, "truth.json")) as fh:
        truth = json.load(fh)
    with open(a.names, "rb") as fh:
        names = tomllib.load(fh)["channels"]
    fender = os.path.abspath(a.fender)
    tests = sorted(truth)

    def one(t):
        d = os.path.join(a.dir, t)
        res = {"documented": score_variant(fender, d, os.path.join(d, "case.toml"), "documented", a.timeout),
               "planar": score_variant(fender, d, renamed_variant(d, names), "planar", a.timeout)}
        dg = res["planar"]["diagnose"]
        print("  %-28s planar: %s" % (t, dg.get("effect") or "refused: " + dg["message"][:90]),
              file=sys.stderr, flush=True)
        return t, res

    print("scoring %d tests x 2 variants with %s" % (len(tests), fender), file=sys.stderr)
    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        results = dict(ex.map(one, tests))

    summary = {}
    for variant in ("documented", "planar"):
        s = dict(refusals=[], verdicts={}, eccentric=[], controls=[], held_out=[], acceptance=None)
        for t in tests:
            tr, r = truth[t], results[t][variant]
            for cmd in ("check", "derive_curve", "simulate_derived", "diagnose"):
                if cmd in r and r[cmd]["rc"] != 0:
                    s["refusals"].append(dict(test=t, command=cmd, message=r[cmd]["message"]))
            dg = r["diagnose"]
            eff = dg.get("effect") if dg["rc"] == 0 else "refused"
            s["verdicts"][eff] = s["verdicts"].get(eff, 0) + 1
            if dg.get("held_out_ratio") is not None:
                s["held_out"].append(dict(test=t, effect=eff, ratio=dg["held_out_ratio"]))
            if tr["eccentric"]:
                cmp_ = [compare_offset(p, v, tr) for p, v in dg.get("offsets", [])]
                s["eccentric"].append(dict(test=t, effect=eff, named=bool(dg.get("eccentricity_verdict")),
                                           offsets=cmp_, offset_within=any(c["within"] for c in cmp_),
                                           truth_offset_m=tr["contact_offset_m"],
                                           truth_rotational_share_of_absorbed=tr["rotational_share_of_absorbed"]))
            elif tr["role"] in ("control", "sill_pair"):
                s["controls"].append(dict(test=t, effect=eff, not_eccentric=not dg.get("eccentricity_verdict")))
            if tr["role"] == "acceptance":
                s["acceptance"] = dict(
                    test=t, check=r["check"]["rc"] == 0, derive_curve=r["derive_curve"]["rc"] == 0,
                    derived_curve_read_back=r.get("simulate_derived", {}).get("rc") == 0,
                    diagnose=dg["rc"] == 0, verdict=eff, verdict_not_none=eff not in ("none", "refused"))
        summary[variant] = s
    out = dict(fender=fender, names=names, results=results, summary=summary)
    with open(os.path.join(a.dir, "score.json.tmp"), "w") as fh:
        json.dump(out, fh, indent=1, default=str)
    os.replace(os.path.join(a.dir, "score.json.tmp"), os.path.join(a.dir, "score.json"))
    report(summary, truth)


def report(summary, truth):
    for variant, s in summary.items():
        print("\n== %s channels (%s) ==" % (variant, "case.toml" if variant == "documented" else "case-planar.toml"))
        print("verdicts: " + ", ".join("%s %d" % kv for kv in sorted(s["verdicts"].items())))
        print("refusals: %d" % len(s["refusals"]))
        for r in s["refusals"]:
            print("  %-28s %-16s %s" % (r["test"], r["command"], r["message"][:160]))
        e = s["eccentric"]
        print("eccentric tests: %d; verdict names the eccentricity: %d; fitted offset within 30 %% or 0.1 m: %d"
              % (len(e), sum(x["named"] for x in e), sum(x["offset_within"] for x in e)))
        for x in e:
            offs = "; ".join("%s=%.3f (truth %.3f)" % (c["parameter"], c["fitted_m"], c["truth_m"]) for c in x["offsets"])
            print("  %-28s %-16s truth offset %.2f m, rot/absorbed %.3f  %s" % (
                x["test"], x["effect"], x["truth_offset_m"], x["truth_rotational_share_of_absorbed"] or 0, offs))
        c = s["controls"]
        print("controls (aligned, central): %d; not an eccentricity verdict: %d" % (len(c), sum(x["not_eccentric"] for x in c)))
        for x in c:
            print("  %-28s %s" % (x["test"], x["effect"]))
        ho = sorted(h["ratio"] for h in s["held_out"])
        if ho:
            print("held-out rms_after/rms_before: n %d, median %.3f, max %.3f" % (len(ho), ho[len(ho) // 2], ho[-1]))
        if s["acceptance"]:
            print("acceptance (31.5 m/s, oblique, CG x/y/z only): %s" % json.dumps(s["acceptance"]))


if __name__ == "__main__":
    main()
