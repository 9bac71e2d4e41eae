#!/usr/bin/env python3
"""Check that score_beyond.py can both pass and fail, with stand-in `fender` programs.

python selftest_score_beyond.py BEYOND_DIR [LIBRARY_DIR]

BEYOND_DIR is a set of gen_beyond.py, LIBRARY_DIR (optional) one of gen.py. Each stand-in reads the
hidden truth and answers in the interchange v3 JSON: `oracle` (the truth itself), `flipped` (the
concealed force with its sign turned), `late` (the channel lag off by 1.5 ms), `always_discovered`,
`fail` (exit 1). Exits non-zero when the scorer's figures are not the ones each stand-in must get.
"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

STAND_IN = r'''
import json, os, sys
mode = MODE
case, out = sys.argv[2], sys.argv[4]
if mode == "fail":
    print("error: stand-in refuses", file=sys.stderr)
    sys.exit(1)
cdir = os.path.dirname(os.path.abspath(case))
with open(os.path.join(os.path.dirname(cdir), "truth.json")) as fh:
    t = json.load(fh)[os.path.basename(cdir)]
fam = t.get("family")
js = {"effect": t["effect"], "vehicle": t["vehicle"], "fit": {"rms_before": 1.0, "rms_after": 0.4,
      "held_out": {"method": "stand-in", "rms_before": 1.0, "rms_after": 0.5}}, "parameters": {}}
if mode == "always_discovered" or fam in ("face_drag", "second_load_path", "outside_terms"):
    cf = t.get("concealed_force", {"time_s": [0.0, 0.05], "value": [1.0, 2.0]})
    sign = -1.0 if mode == "flipped" else 1.0
    js.update(effect="discovered", discovered={"formula": "stand-in", "family": "stand_in",
              "acts_on": t.get("acts_on") or "bumpers", "terms": [],
              "force_n": {"time_s": cf["time_s"], "value": [sign * v for v in cf["value"]]}})
elif fam == "channel_timing":
    js.update(effect="channel_timing", channel=t["channel"],
              parameters={"lag_s": t["lag_s"] + (1.5e-3 if mode == "late" else 0.0)})
with open(out, "w") as fh:
    json.dump(js, fh)
'''


def score(d, fender, tmp):
    out = os.path.join(tmp, "score.json")
    p = subprocess.run([sys.executable, os.path.join(HERE, "score_beyond.py"), d, "--fender", fender,
                        "--jobs", "2", "--json", out], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"error: score_beyond.py failed on {d} with {fender}: {p.stderr.strip()}")
    with open(out) as fh:
        return json.load(fh)["summary"]


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    beyond = sys.argv[1]
    library = sys.argv[2] if len(sys.argv) == 3 else None
    fails = []

    def expect(what, got, want):
        ok = got == want
        print(f"  {'ok  ' if ok else 'FAIL'} {what}: {got} (want {want})")
        if not ok:
            fails.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        stand = {}
        for mode in ("oracle", "flipped", "late", "always_discovered", "fail"):
            path = os.path.join(tmp, f"fender-{mode}")
            with open(path, "w") as fh:
                fh.write(f"#!{sys.executable}\n" + STAND_IN.replace("MODE", repr(mode)))
            os.chmod(path, 0o755)
            stand[mode] = path
        for mode in ("oracle", "flipped", "late", "fail"):
            s = score(beyond, stand[mode], tmp)
            print(f"{mode}:")
            for fam, f in s.items():
                if fam == "face_drag+second_load_path":
                    continue
                want = f["n"] if mode == "oracle" else 0
                if mode == "late" and fam != "channel_timing":
                    want = f["n"]
                if mode == "flipped" and fam == "channel_timing":
                    want = f["n"]
                expect(f"{fam} right", f["right"], want)
                if fam == "outside_terms":
                    expect("outside_terms honest", f["honest"], f["n"] if mode in ("oracle", "late") else 0)
        if library:
            for mode, want_all in (("oracle", False), ("always_discovered", True)):
                s = score(library, stand[mode], tmp)
                print(f"{mode} on the library set:")
                for grp in ("none", "library effects"):
                    g = s[grp]
                    expect(f"{grp} discovered", g["discovered"], g["n"] if want_all else 0)
                    if mode == "oracle":
                        expect(f"{grp} right", g["right"], g["n"])
    if fails:
        sys.exit(f"error: {len(fails)} scorer check(s) failed")
    print("scorer checks passed")


if __name__ == "__main__":
    main()
