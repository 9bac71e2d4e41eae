#!/usr/bin/env python3
"""Generate planar (oblique / eccentric) vehicle-to-vehicle crash tests as real tests ship.

    python gen.py --seed S --out DIR [--only NAME]

Writes DIR/<test>/ (recording, case.toml, case-planar.toml, curve.csv, channels.json) for every
test of the plan and the hidden DIR/truth.json. Deterministic from the seed.
"""
import argparse
import json
import math
import os
import sys
import tomllib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import formats  # noqa: E402
import scenarios  # noqa: E402
import sensors  # noqa: E402
from cfc import cfc_filter  # noqa: E402

FS_SIM = 100_000
DT = 1.0 / FS_SIM
G = 9.80665

# (name, kind, role, count): role decides the draw ranges, see draw_test
PLAN = [
    ("accept-31p5", "frontal", "acceptance", 1),
    ("rear-ecc", "rear", "eccentric", 5),
    ("rear-ctrl", "rear", "control", 2),
    ("front-ecc", "frontal", "eccentric", 5),
    ("front-small-overlap", "frontal", "small_overlap", 2),
    ("front-ctrl", "frontal", "control", 2),
    ("nhtsa4429-style", "frontal", "sill_pair", 2),
]


def load_names():
    with open(os.path.join(HERE, "names.toml"), "rb") as fh:
        return tomllib.load(fh)["channels"]


def draw_test(rng, kind, role, index_in_role):
    """The physical parameters of one test."""
    p = dict(kind=kind, role=role, tilt_deg=0.0)
    if kind == "rear":
        p["bullet"] = scenarios.draw_vehicle(rng)
        p["target"] = scenarios.draw_vehicle(rng)
        p["v_close"] = rng.uniform(1.0, 5.0)
        p["restitution"] = rng.uniform(0.25, 0.55)
        p["d_target"] = rng.uniform(0.04, 0.14)
        p["target_share"] = 0.0
    else:
        truck = rng.uniform() < 0.3
        p["bullet"] = scenarios.draw_vehicle(rng, "SUV or pickup" if truck else None)
        p["target"] = scenarios.draw_vehicle(rng)
        p["v_close"] = rng.uniform(15.0, 32.0)
        p["restitution"] = rng.uniform(0.05, 0.2)
        p["d_target"] = rng.uniform(0.5, 0.9)
        p["target_share"] = 0.5 if rng.uniform() < 0.5 else rng.uniform(0.0, 0.6)
    p["mu"] = rng.uniform(0.2, 0.6)
    sgn = 1.0 if rng.uniform() < 0.5 else -1.0
    wmin = min(p["bullet"].width, p["target"].width)
    if role == "control":
        p["angle_deg"], p["shift_m"] = 0.0, 0.0
    elif role == "acceptance":
        p["v_close"] = 31.5
        p["angle_deg"] = sgn * rng.uniform(12.0, 25.0)
        p["shift_m"] = -sgn * rng.uniform(0.2, 0.7)
        p["target_share"] = 0.5
    elif role == "small_overlap":
        p["angle_deg"] = sgn * rng.uniform(0.0, 15.0)
        p["shift_m"] = sgn * (wmin - rng.uniform(0.25, 0.45))
        p["mu"] = rng.uniform(0.1, 0.35)
        p["tilt_deg"] = rng.uniform(10.0, 30.0)
    elif role == "sill_pair":
        if index_in_role == 0:           # as NHTSA 4429: head-on, 0 % offset
            p["angle_deg"], p["shift_m"] = 0.0, 0.0
        else:
            p["angle_deg"], p["shift_m"] = sgn * rng.uniform(0.0, 10.0), sgn * rng.uniform(0.3, 0.8)
        p["target_share"] = 0.5
        p["v_close"] = rng.uniform(24.0, 30.0)
    else:
        amax = 20.0 if kind == "rear" else 30.0
        p["angle_deg"] = sgn * rng.uniform(0.0, amax)
        p["shift_m"] = (1.0 if rng.uniform() < 0.5 else -1.0) * rng.uniform(0.2, min(1.4, wmin - 0.35))
    if kind == "rear":
        fam, shape = scenarios.bumper_shape(rng)
        D = p["d_target"]
        p["curve_family"] = fam
        p["law_maker"] = lambda E, s=shape, D=D, e=p["restitution"]: scenarios.scaled_law(
            lambda d: s(d / D), E, D, 3.0 * D, e)
    else:
        fam, shape = scenarios.frontal_shape(rng)
        D = p["d_target"]
        p["curve_family"] = fam
        p["law_maker"] = lambda E, s=shape, D=D, e=p["restitution"]: scenarios.scaled_law(
            s, E, D, 2.2 * D, e)
    return p


def draw_instrumentation(rng, p):
    """Which channels, at what rate, how noisy."""
    role = p["role"]
    inst = dict(fs=12_500 if (role == "sill_pair" or rng.uniform() < 0.3) else 10_000)
    inst["pre_s"] = 0.02 if role == "sill_pair" else float(rng.choice([0.02, 0.05, 0.1]))
    if role == "acceptance":
        inst["sets"] = ["cg"]
    elif role == "sill_pair":
        inst["sets"] = ["left_sill_only"]
    else:
        sets = ["cg"]
        if rng.uniform() < 0.4:
            sets.append("sills")
        if rng.uniform() < 0.4:
            sets.append("yaw_rate")
        inst["sets"] = sets
    if role in ("acceptance", "sill_pair"):
        inst["format"] = "ev5"
    else:
        inst["format"] = str(rng.choice(["ev5", "ev5", "ev5", "mme", "csv"]))
    inst["noise_scale"] = 1.0 if role != "sill_pair" else 4.0
    return inst


def sensor_spec(rng, kind_of_channel, noise_scale):
    if kind_of_channel == "yaw_rate":
        return dict(antialias_hz=2800.0, offset=rng.uniform(-0.5, 0.5), noise=rng.uniform(0.2, 1.0),
                    lsb=0.05, ring=None)
    sill = kind_of_channel == "sill"
    return dict(antialias_hz=2800.0, offset=rng.uniform(-0.3, 0.3), noise=noise_scale * rng.uniform(0.05, 0.3),
                lsb=rng.uniform(0.005, 0.035),
                ring=(rng.uniform(150.0, 400.0), rng.uniform(0.05, 0.15),
                      rng.uniform(0.2, 0.6) if sill else rng.uniform(0.05, 0.3)))


def make_channels(rng, p, inst, crash, run):
    """The recorded channels (unfiltered, own axes, g or deg/s) and their truth-side facts."""
    fs = inst["fs"]
    sig = sensors.body_signals(crash, run, FS_SIM)
    t_sep = run["t_sep"]
    t_end = max(0.3, math.ceil((t_sep + 0.12) * 20) / 20)
    n_contact = len(sig["t"])
    n_post = int(round(t_end * FS_SIM)) + 1 - n_contact
    n_pre = int(round(inst["pre_s"] * FS_SIM))
    ext = {}
    for v in ("bullet", "target"):
        s = sig[v]
        ext[v] = dict(ax=sensors.extend(s["ax"], n_pre, n_post, 0.0),
                      ay=sensors.extend(s["ay"], n_pre, n_post, 0.0),
                      alpha=sensors.extend(s["alpha"], n_pre, n_post, 0.0),
                      w=sensors.extend(s["w"], n_pre, n_post, s["w"][-1]))
    veh = {"bullet": p["bullet"], "target": p["target"]}
    no = {"bullet": 1, "target": 2}
    chans = []
    for v in ("bullet", "target"):
        vv, e = veh[v], ext[v]
        vname = "VEHICLE %d" % no[v]
        code = "%d0" % no[v]
        pos = []
        if "cg" in inst["sets"]:
            pos.append(("cg", (0.0, 0.0)))
        if "sills" in inst["sets"]:
            xs = -rng.uniform(0.4, 1.0)
            ys = vv.width / 2 - 0.12
            pos += [("left_sill", (xs, -ys)), ("right_sill", (xs, ys))]
        if "left_sill_only" in inst["sets"]:
            pos.append(("left_sill", (-rng.uniform(0.4, 1.0), -(vv.width / 2 - 0.12))))
        for where, r in pos:
            ax, ay = sensors.point_accel(e, r)
            axes = [("X", ax)]
            if where == "cg":
                lp = cfc_filter(ax, FS_SIM, 15)
                kz = (1 if rng.uniform() < 0.5 else -1) * rng.uniform(0.02, 0.12)
                axes += [("Y", ay), ("Z", kz * lp)]
            for axis, x in axes:
                spec = sensor_spec(rng, "sill" if where != "cg" else "cg", inst["noise_scale"])
                if spec["ring"] is not None:
                    x = sensors.ringing(x, FS_SIM, *spec["ring"])
                t, vals = sensors.record(rng, x / G, FS_SIM, fs, n_pre, spec)
                if where == "cg":
                    desc = "%s CG %s" % (vname, axis)
                    senloc, mme = "VECG", "%sVEHCCG0000AC%s0" % (code, axis)
                    role = {"X": "%s_accel_x", "Y": "%s_accel_y", "Z": None}[axis]
                else:
                    side = "LEFT" if where == "left_sill" else "RIGHT"
                    desc = "%s %s REAR SILL X (X %.2f M, Y %.2f M FROM CG)" % (vname, side, r[0], r[1])
                    senloc = "LRSL" if side == "LEFT" else "RRSL"
                    mme = "%sSILB%sRE00ACX0" % (code, "LE" if side == "LEFT" else "RI")
                    role = "%s_accel_x_" + ("left" if side == "LEFT" else "right")
                chans.append(dict(vehicle=no[v], role=(role % v) if role else "%s_accel_z" % v, desc=desc,
                                  senloc=senloc, axis=axis + "G", sentyp="AC", unit_ev5="G'S", unit_mme="g",
                                  mme_code=mme, t=t, values=vals, position_m=list(r), range=2000,
                                  spec={k: spec[k] for k in ("offset", "noise", "lsb")}))
        if "yaw_rate" in inst["sets"]:
            spec = sensor_spec(rng, "yaw_rate", 1.0)
            t, vals = sensors.record(rng, np.degrees(e["w"]), FS_SIM, fs, n_pre, spec)
            chans.append(dict(vehicle=no[v], role="%s_yaw_rate" % v, desc="%s CG YAW RATE Z" % vname,
                              senloc="VECG", axis="ZG", sentyp="AV", unit_ev5="DPS", unit_mme="deg/s",
                              mme_code="%sVEHCCG0000AVZ0" % code, t=t, values=vals, position_m=[0.0, 0.0],
                              range=1500, spec={k: spec[k] for k in ("offset", "noise", "lsb")}))
    return chans, t_end


def truth_of(p, crash, geo, run):
    y0, y1 = crash.y0, run["y_end"]
    tr0, _ = crash.kinetic(y0)
    tr1, rot1 = crash.kinetic(y1)
    absorbed = tr0 - tr1 - rot1
    mb, mt = p["bullet"].mass, p["target"].mass
    vrel = math.hypot(y0[3] - y0[9], y0[4] - y0[10])
    ke_target_rest = 0.5 * mb * vrel ** 2
    ke_com = 0.5 * mb * mt / (mb + mt) * vrel ** 2
    out = {}
    for v, i in (("bullet", 0), ("target", 6)):
        psi0 = y0[i + 2]
        dvx_w, dvy_w = y1[i + 3] - y0[i + 3], y1[i + 4] - y0[i + 4]
        c, s = math.cos(psi0), math.sin(psi0)
        out["delta_v_%s_mps" % v] = [c * dvx_w + s * dvy_w, -s * dvx_w + c * dvy_w]
        out["yaw_rate_%s_degps" % v] = math.degrees(y1[i + 5])
        out["yaw_change_%s_deg" % v] = math.degrees(y1[i + 2] - psi0)
    sig = sensors.body_signals(crash, run, FS_SIM)
    for v in ("bullet", "target"):
        out["delta_v_%s_integrated_own_axes_mps" % v] = [float(np.sum(sig[v]["ax"][:-1]) * DT),
                                                         float(np.sum(sig[v]["ay"][:-1]) * DT)]
    pk = run["peak"]
    common = run["outcome"] == "separated" and abs(pk["sdot"]) < max(0.05 * vrel, 0.1)
    fn = run["fn"]
    arm_b, arm_t = geo["moment_arm_bullet_m"], geo["moment_arm_target_m"]
    out.update(
        kind=p["kind"], role=p["role"], eccentric=p["role"] not in ("control",) and not (
            p["role"] == "sill_pair" and p["shift_m"] == 0.0),
        bullet=vars(p["bullet"]), target=vars(p["target"]),
        closing_speed_mps=vrel, angle_deg=p["angle_deg"], lateral_shift_m=p["shift_m"],
        target_share_of_closing_speed=p["target_share"], face_friction_mu=p["mu"],
        law_restitution=p["restitution"], normal_tilt_deg=p["tilt_deg"], curve_family=p["curve_family"],
        contact_offset_m=0.5 * (abs(arm_b) + abs(arm_t)),
        contact_offset_definition="mean over both vehicles of the perpendicular distance from the CG to the "
                                  "line of action (contact point, contact normal) at first contact",
        moment_arm_bullet_m=arm_b, moment_arm_target_m=arm_t,
        geometry={k: v for k, v in geo.items() if k not in ("moment_arm_bullet_m", "moment_arm_target_m")},
        peak_crush_m=float(pk["delta"]), time_of_peak_crush_s=float(pk["t"]),
        peak_normal_force_n=float(fn.max()), peak_face_force_n=float(np.abs(run["ft"]).max()),
        final_face_slip_m=float(run["s"][-1]),
        contact_duration_s=float(run["t_sep"]), contact_outcome=run["outcome"],
        common_velocity_at_contact=bool(common),
        tangential_slip_rate_at_peak_crush_mps=float(pk["sdot"]),
        initial_ke_target_rest_frame_j=ke_target_rest, initial_ke_com_frame_j=ke_com,
        energy_absorbed_j=absorbed, energy_normal_law_j=float(y1[12]), energy_face_j=float(y1[14]),
        rotational_ke_at_separation_j=rot1,
        rotational_share_of_initial_ke=rot1 / ke_target_rest,
        rotational_share_of_initial_ke_com=rot1 / ke_com,
        rotational_share_of_absorbed=rot1 / absorbed if absorbed > 0 else None,
        max_overlap_loss_fraction=float(1.0 - np.nanmin(run["g"])),
        restitution_normal_at_contact=_normal_restitution(crash, run),
    )
    return out


def _normal_restitution(crash, run):
    """Normal separation speed over normal closing speed at the contact's material points."""
    def vn(y):
        _, _, _, _, p_n, _, aux = crash.forces(y, dict(dmax=1e9, fmax=0, kun=0, s_anchor=0, engaged=True))
        c = crash.c
        rB = (math.cos(y[2]) * c.p_bullet[0] - math.sin(y[2]) * c.p_bullet[1],
              math.sin(y[2]) * c.p_bullet[0] + math.cos(y[2]) * c.p_bullet[1])
        rT = (math.cos(y[8]) * c.p_target[0] - math.sin(y[8]) * c.p_target[1],
              math.sin(y[8]) * c.p_target[0] + math.cos(y[8]) * c.p_target[1])
        vB = (y[3] - y[5] * rB[1], y[4] + y[5] * rB[0])
        vT = (y[9] - y[11] * rT[1], y[10] + y[11] * rT[0])
        nx, ny = aux[5], aux[6]
        return (vB[0] - vT[0]) * nx + (vB[1] - vT[1]) * ny
    v0 = vn(crash.y0)
    v1 = vn(run["y_end"])
    return -v1 / v0


def lab_curve(rng, law, d_end):
    """The curve a lab would hand over: the loading branch tabulated at 30 points to d_end,
    each force within +-1 %."""
    d = np.linspace(0.0, d_end, 31)
    f = np.array([law.load(x) for x in d]) * (1 + rng.uniform(-0.01, 0.01, len(d)))
    f[0] = 0.0
    return d, f


def build_one(rng, seed, idx, name, kind, role, k, out_dir, names):
    for attempt in range(50):
        p = draw_test(rng, kind, role, k)
        try:
            crash, geo = scenarios.build_crash(kind, p["bullet"], p["target"], p["v_close"], p["angle_deg"],
                                               p["shift_m"], p["target_share"], p["law_maker"], p["mu"],
                                               p["tilt_deg"])
        except ValueError:
            continue
        pk_law = max(crash.c.law.f[:int(len(crash.c.law.f) / 2.2)])
        if kind == "frontal" and not (150e3 <= pk_law <= 700e3):
            continue
        if kind == "rear" and not (10e3 <= pk_law <= 100e3):
            continue
        if role in ("eccentric", "small_overlap", "acceptance") and max(
                abs(geo["moment_arm_bullet_m"]), abs(geo["moment_arm_target_m"])) < 0.15:
            continue
        run = crash.run(dt=DT)
        if run["outcome"] == "record_end":
            continue
        if role == "small_overlap" and k == 1 and run["outcome"] != "slid_past":
            continue        # the second small-overlap test is one where the vehicles slide past
        break
    else:
        raise RuntimeError("no valid draw for %s" % name)
    inst = draw_instrumentation(rng, p)
    chans, t_end = make_channels(rng, p, inst, crash, run)
    test_no = 90000 + seed * 100 + idx
    folder_name = "t%02d-%s" % (idx, name)
    folder = os.path.join(out_dir, folder_name)
    os.makedirs(folder, exist_ok=True)
    vb, vt = p["bullet"], p["target"]
    vels = (crash.y0[3:5], crash.y0[9:11])
    vehicles = []
    for v, vel, psi in ((vb, vels[0], crash.y0[2]), (vt, vels[1], crash.y0[8])):
        vehicles.append(dict(label=v.label, mass_kg=v.mass, speed_kph=3.6 * math.hypot(*vel),
                             length_m=v.length, width_m=v.width, wheelbase_m=0.6 * v.length,
                             cg_behind_front_axle_m=max(0.3, v.cg_to_front - 0.2 * v.length),
                             crab_deg=0, pdof_deg=0))
    meta = dict(title="SYNTHETIC %s: %s INTO %s" % (name.upper(), vb.label.upper(), vt.label.upper()),
                date="2027-01-%02d" % (1 + idx % 28), date_ev5="%02d/JAN/2027" % (1 + idx % 28),
                closing_kph=3.6 * p["v_close"])
    head_on = kind == "frontal"
    scales = {"target_accel_x": -1.0 if head_on else 1.0}
    mapping = {}
    fmt = inst["format"]
    if fmt == "ev5":
        rec_file, sel = formats.write_ev5(folder, test_no, meta, vehicles, chans)
    elif fmt == "mme":
        rec_file, sel = formats.write_mme(folder, test_no, meta, vehicles, chans)
    else:
        sel = {}
    by_role = {c["role"]: c for c in chans}
    # the x channel each vehicle's 1-D analysis uses: CG X, else the left rear sill X
    for v in ("bullet", "target"):
        src = "%s_accel_x" % v if "%s_accel_x" % v in by_role else "%s_accel_x_left" % v
        ch = by_role[src]
        mapping["%s_accel_x" % v] = dict(source_role=src, comment=ch["desc"].lower() + ", g",
                                         scale=scales.get("%s_accel_x" % v, 1.0))
    for r in formats.ROLES[2:]:
        if r in by_role:
            mapping[r] = dict(source_role=r, comment=by_role[r]["desc"].lower(), scale=1.0)
    for r, m in mapping.items():
        if fmt in ("ev5", "mme"):
            m["select"] = sel[m["source_role"]]
    if fmt == "csv":
        t = chans[0]["t"]
        cols = []
        for r, m in mapping.items():
            ch = by_role[m["source_role"]]
            if r.endswith("yaw_rate"):
                si = np.radians(ch["values"])
            else:
                si = ch["values"] * G
            si = cfc_filter(si, inst["fs"], 60) * m["scale"]
            colname = {"bullet_accel_x": "bullet_accel_mps2", "target_accel_x": "target_accel_mps2"}.get(r, names.get(r))
            cols.append((colname, si))
        rec_file = formats.write_csv(folder, cols, t)
    recording = dict(format=fmt, file=rec_file)
    d_end = max(1.25 * run["peak"]["delta"], run["peak"]["delta"] + 0.02)
    dc, fc = lab_curve(rng, crash.c.law, d_end)
    formats.write_curve(folder, dc, fc, "loading curve of the pair's front/rear structures along the contact "
                                        "normal (synthetic static test, 30 points, +-1 %)")
    info = dict(name=folder_name, bullet_mass=vb.mass, target_mass=vt.mass, closing_speed=p["v_close"],
                comment="Synthetic %s crash test %d (%s), %s.\nVehicle 1 (bullet): %s %.0f kg; vehicle 2 (target): "
                        "%s %.0f kg.\nAccelerometers on each vehicle's own axes (SAE J211: x forward, y right, "
                        "z down); unfiltered." % (kind, test_no, fmt.upper(), role.replace("_", " "), vb.label,
                                                  vb.mass, vt.label, vt.mass))
    formats._atomic_write(os.path.join(folder, "case.toml"), formats.case_toml(info, recording, mapping))
    formats._atomic_write(os.path.join(folder, "case-planar.toml"),
                          formats.case_toml(info, recording, mapping, names))
    side = dict(format=fmt, recording=rec_file, fs_hz=inst["fs"], pre_trigger_s=inst["pre_s"], t_end_s=t_end,
                head_on=head_on, mapping={r: {k: m[k] for k in m if k != "comment"} for r, m in mapping.items()},
                channels=[dict(number=i + 1, role=c["role"], description=c["desc"], mme_code=c["mme_code"],
                               unit=c["unit_ev5"], position_m=c["position_m"]) for i, c in enumerate(chans)])
    formats._atomic_write(os.path.join(folder, "channels.json"), json.dumps(side, indent=1) + "\n")
    truth = truth_of(p, crash, geo, run)
    truth.update(test_number=test_no, format=fmt, channel_sets=inst["sets"], fs_hz=inst["fs"],
                 sensors=[dict(role=c["role"], **c["spec"]) for c in chans])
    return folder_name, truth, (crash, run, chans)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--only", help="write only the tests whose name contains this")
    a = ap.parse_args(argv)
    if not 1 <= a.seed <= 99:
        sys.exit("gen.py: --seed must be 1-99 (test numbers are 90000 + 100 x seed + index)")
    names = load_names()
    os.makedirs(a.out, exist_ok=True)
    truth = {}
    idx = 0
    total = sum(c for *_, c in PLAN)
    for name, kind, role, count in PLAN:
        for k in range(count):
            idx += 1
            sub = np.random.default_rng([a.seed, idx])
            label = name if count == 1 else "%s-%d" % (name, k + 1)
            if a.only and a.only not in label:
                continue
            print("[%2d/%d] %s" % (idx, total, label), file=sys.stderr, flush=True)
            folder, t, _ = build_one(sub, a.seed, idx, label, kind, role, k, a.out, names)
            truth[folder] = t
    path = os.path.join(a.out, "truth.json")
    formats._atomic_write(path, json.dumps(truth, indent=1, default=float) + "\n")
    print("wrote %d tests and %s" % (len(truth), path), file=sys.stderr)


if __name__ == "__main__":
    main()
