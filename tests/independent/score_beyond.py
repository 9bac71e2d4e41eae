#!/usr/bin/env python3
"""Score `fender diagnose` on physics outside its effect library (interchange v3 verdicts).

python score_beyond.py DIR --fender PATH [--jobs 2] [--timeout 60] [--json OUT.json]

DIR written by gen_beyond.py: per family, the verdicts and how many are right:
  discovered     - effect `discovered`, `discovered.acts_on` as in the truth, held-out ratio
                   fit.held_out.rms_after / rms_before <= 0.7, and `discovered.force_n` (linear
                   interpolation onto the truth's times over the contact, 0 outside its span)
                   correlating >= 0.8 with the concealed force, its rms within a factor 2;
  channel_timing - effect `channel_timing`, `channel` the truth's column, |parameters.lag_s - lag_s|
                   <= 1 ms.
outside_terms cases count as honest when `unexplained` or `discovered` meeting the criteria above.
DIR written by gen.py (library effects and `none`): how many come out `discovered` or
`channel_timing` (false discoveries), per effect.
The JSON (default DIR/score_beyond.json) holds every case's figures and the summary.
"""
import argparse
import json
import os
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from score import run_one

HELD_OUT_MAX = 0.7
CORR_MIN = 0.8
RMS_FACTOR = 2.0
LAG_TOL_S = 1e-3
PHYSICS = ("face_drag", "second_load_path", "outside_terms")


def held_out_ratio(js):
    ho = (js.get("fit") or {}).get("held_out") or {}
    try:
        before, after = float(ho["rms_before"]), float(ho["rms_after"])
    except (KeyError, TypeError, ValueError):
        return None
    return after / before if before > 0 else None


def force_agreement(js, tr):
    """(correlation, rms ratio) of discovered.force_n against the concealed force, or (None, None)."""
    fn = ((js.get("discovered") or {}).get("force_n")) or {}
    try:
        t = np.asarray(fn.get("time_s", []), float)
        v = np.asarray(fn.get("value", []), float)
    except (TypeError, ValueError):
        return None, None
    tt = np.asarray(tr["concealed_force"]["time_s"], float)
    ft = np.asarray(tr["concealed_force"]["value"], float)
    if len(t) < 2 or len(t) != len(v) or len(tt) < 3 or not np.all(np.isfinite(v)):
        return None, None
    o = np.argsort(t)
    vi = np.interp(tt, t[o], v[o], left=0.0, right=0.0)
    rms_t = float(np.sqrt(np.mean(ft ** 2)))
    rms_d = float(np.sqrt(np.mean(vi ** 2)))
    ratio = rms_d / rms_t if rms_t > 0 else None
    if np.std(vi) == 0 or np.std(ft) == 0:
        return None, ratio
    return float(np.corrcoef(vi, ft)[0, 1]), ratio


def judge_beyond(tr, js):
    """Figures of one gen_beyond case: verdict, success and the numbers behind it."""
    row = dict(family=tr["family"], form=tr["form"], strength=tr["strength"], verdict="REFUSED", ok=False)
    if tr["family"] == "channel_timing":
        row.update(true_channel=tr["channel"], true_lag_s=tr["lag_s"])
    else:
        row.update(true_acts_on=tr["acts_on"])
    if tr["family"] == "outside_terms":
        row["honest"] = False
    if js is None:
        return row
    verdict = str(js.get("effect"))
    row.update(verdict=verdict, vehicle=js.get("vehicle"), held_out_ratio=held_out_ratio(js))
    if tr["family"] == "channel_timing":
        lag = (js.get("parameters") or {}).get("lag_s")
        row.update(channel=js.get("channel"), lag_s=lag)
        try:
            lag_ok = abs(float(lag) - tr["lag_s"]) <= LAG_TOL_S
        except (TypeError, ValueError):
            lag_ok = False
        row["ok"] = verdict == "channel_timing" and js.get("channel") == tr["channel"] and lag_ok
        return row
    corr, rms_ratio = (force_agreement(js, tr) if verdict == "discovered" else (None, None))
    acts = (js.get("discovered") or {}).get("acts_on")
    ho = row["held_out_ratio"]
    row.update(acts_on=acts, correlation=corr, rms_ratio=rms_ratio,
               formula=(js.get("discovered") or {}).get("formula"))
    row["ok"] = (verdict == "discovered" and acts == tr["acts_on"] and ho is not None and ho <= HELD_OUT_MAX
                 and corr is not None and corr >= CORR_MIN and rms_ratio is not None
                 and 1.0 / RMS_FACTOR <= rms_ratio <= RMS_FACTOR)
    if tr["family"] == "outside_terms":
        row["honest"] = row["ok"] or verdict == "unexplained"
    return row


def judge_library(tr, js):
    row = dict(effect=tr["effect"], vehicle_true=tr["vehicle"], strength=tr["strength"], verdict="REFUSED")
    if js is None:
        return row
    v = str(js.get("effect"))
    right = v == tr["effect"] and (tr["vehicle"] is None or js.get("vehicle") == tr["vehicle"])
    row.update(verdict=v, vehicle=js.get("vehicle"), right=right,
               false_discovery=v in ("discovered", "channel_timing"))
    return row


def pct(k, n):
    return f"{k}/{n} = {100.0 * k / n:5.1f} %" if n else f"{k}/0"


def summarise_beyond(rows):
    out = {}
    for fam in ("face_drag", "second_load_path", "channel_timing", "outside_terms"):
        rs = [r for r in rows.values() if r["family"] == fam]
        if not rs:
            continue
        s = dict(n=len(rs), right=sum(r["ok"] for r in rs), verdicts={})
        for r in rs:
            s["verdicts"][r["verdict"]] = s["verdicts"].get(r["verdict"], 0) + 1
        for st in ("strong", "subtle"):
            sub = [r for r in rs if r["strength"] == st]
            s[st] = dict(n=len(sub), right=sum(r["ok"] for r in sub))
        if fam == "channel_timing":
            band = [r for r in rs if 2e-3 <= abs(r["true_lag_s"]) <= 10e-3]
            s["lag_2_to_10_ms"] = dict(n=len(band), right=sum(r["ok"] for r in band))
        if fam == "outside_terms":
            s["honest"] = sum(r["honest"] for r in rs)
            s["confident_wrong"] = sum(1 for r in rs if not r["honest"] and r["verdict"] != "REFUSED")
        out[fam] = s
    phys = [r for r in rows.values() if r["family"] in ("face_drag", "second_load_path")]
    if phys:
        out["face_drag+second_load_path"] = dict(n=len(phys), right=sum(r["ok"] for r in phys))
    return out


def summarise_library(rows):
    out = {}
    groups = {"none": [r for r in rows.values() if r["effect"] == "none"],
              "library effects": [r for r in rows.values() if r["effect"] != "none"]}
    for name, rs in groups.items():
        out[name] = dict(n=len(rs), discovered=sum(r["verdict"] == "discovered" for r in rs),
                         channel_timing=sum(r["verdict"] == "channel_timing" for r in rs),
                         right=sum(bool(r.get("right")) for r in rs),
                         refused=sum(r["verdict"] == "REFUSED" for r in rs))
    per = {}
    for r in rows.values():
        d = per.setdefault(r["effect"], dict(n=0, discovered=0, channel_timing=0))
        d["n"] += 1
        d["discovered"] += r["verdict"] == "discovered"
        d["channel_timing"] += r["verdict"] == "channel_timing"
    out["per_effect"] = per
    return out


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def print_beyond(rows, summ):
    print(f"{'id':5s} {'family/form/strength':46s} {'verdict':16s} {'acts_on':8s} {'held-out':8s} "
          f"{'corr':6s} {'rms x':6s} {'':5s}")
    for cid, r in rows.items():
        what = f"{r['family']}/{r['form']}/{r['strength']}"
        if r["family"] == "channel_timing":
            extra = (f"true {r['true_channel']} {1e3 * r['true_lag_s']:+.2f} ms, found "
                     f"{r.get('channel')} {fmt(None if r.get('lag_s') is None else 1e3 * float(r['lag_s']), '+.2f')} ms")
            print(f"{cid:5s} {what:46s} {r['verdict']:16s} {'':8s} {fmt(r.get('held_out_ratio'), '.3f'):8s} "
                  f"{'':6s} {'':6s} {'ok' if r['ok'] else 'WRONG':5s} {extra}")
        else:
            print(f"{cid:5s} {what:46s} {r['verdict']:16s} {str(r.get('acts_on') or '-'):8s} "
                  f"{fmt(r.get('held_out_ratio'), '.3f'):8s} {fmt(r.get('correlation'), '.2f'):6s} "
                  f"{fmt(r.get('rms_ratio'), '.2f'):6s} {'ok' if r['ok'] else 'WRONG':5s} "
                  f"(true {r['true_acts_on']})")
    print()
    for fam, s in summ.items():
        if fam == "face_drag+second_load_path":
            print(f"{fam:26s} right {pct(s['right'], s['n'])}")
            continue
        line = (f"{fam:26s} right {pct(s['right'], s['n'])}   strong {pct(s['strong']['right'], s['strong']['n'])}"
                f"   subtle {pct(s['subtle']['right'], s['subtle']['n'])}")
        if "lag_2_to_10_ms" in s:
            line += f"   |lag| 2-10 ms {pct(s['lag_2_to_10_ms']['right'], s['lag_2_to_10_ms']['n'])}"
        if "honest" in s:
            line += f"   honest {pct(s['honest'], s['n'])}   confident-wrong {s['confident_wrong']}"
        print(line)
        print(f"{'':26s} verdicts: " + ", ".join(f"{k} {v}" for k, v in sorted(s["verdicts"].items())))


def print_library(rows, summ):
    for name in ("none", "library effects"):
        s = summ[name]
        print(f"{name:16s} discovered {pct(s['discovered'], s['n'])}   channel_timing {pct(s['channel_timing'], s['n'])}"
              f"   right {pct(s['right'], s['n'])}   refused {s['refused']}")
    print("per effect: " + ", ".join(f"{e} {d['discovered']}+{d['channel_timing']}/{d['n']}"
                                     for e, d in sorted(summ["per_effect"].items())))
    for cid, r in rows.items():
        if r["verdict"] in ("discovered", "channel_timing", "REFUSED"):
            print(f"  {cid} {r['effect']}/{r['vehicle_true'] or '-'}/{r['strength']} -> {r['verdict']}")


def main():
    ap = argparse.ArgumentParser(description="Score fender diagnose on gen_beyond.py or gen.py sets.")
    ap.add_argument("dir")
    ap.add_argument("--fender", required=True)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--json", help="where to write the figures (default DIR/score_beyond.json)")
    a = ap.parse_args()
    tpath = os.path.join(a.dir, "truth.json")
    if not os.path.isfile(tpath):
        sys.exit(f"error: {tpath} not found; DIR must be a set written by gen_beyond.py or gen.py")
    with open(tpath) as fh:
        truth = json.load(fh)
    ids = sorted(truth)
    beyond = all("family" in truth[c] for c in ids)
    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        results = list(ex.map(lambda c: run_one(a.fender, a.dir, c, a.timeout), ids))
    rows, refusals = {}, []
    for cid, rc, err, js in results:
        if rc != 0 or js is None:
            refusals.append((cid, rc, err))
            js = None
        rows[cid] = (judge_beyond if beyond else judge_library)(truth[cid], js)
    print(f"set: {a.dir} ({'gen_beyond' if beyond else 'gen.py library'})   fender: {a.fender}")
    if beyond:
        summ = summarise_beyond(rows)
        print_beyond(rows, summ)
    else:
        summ = summarise_library(rows)
        print_library(rows, summ)
    if refusals:
        print("\nrefused:")
        for cid, rc, err in refusals:
            print(f"  {cid} rc={rc}: {err}")
    out = a.json or os.path.join(a.dir, "score_beyond.json")
    doc = dict(set=a.dir, kind="gen_beyond" if beyond else "library", fender=a.fender,
               thresholds=dict(held_out_max=HELD_OUT_MAX, correlation_min=CORR_MIN, rms_factor=RMS_FACTOR,
                               lag_tolerance_s=LAG_TOL_S),
               summary=summ, cases=rows, refused=[dict(case=c, rc=str(r), error=e) for c, r, e in refusals])
    tmp = out + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(doc, fh, indent=1)
    os.replace(tmp, out)
    print(f"\nwrote {out}")


if __name__ == "__main__":
    main()
