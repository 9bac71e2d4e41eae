"""Writers: NHTSA EV5 (header + tab-separated channel files), ISO 13499 (ISO-MME), the
interchange recording CSV, the QS curve CSV and the case TOML.

A channel is a dict: vehicle (1 bullet, 2 target), role (neutral name, see ROLES), desc (EV5
description), senloc, axis (XG/YG/ZG), sentyp (AC/AV), unit_ev5 (G'S/DPS), unit_mme (g, deg/s),
mme_code (16-character ISO 13499 code), t (s), values (in the unit), position_m (body x, y).
Every file is written to a temporary name and renamed.
"""
import os


G = 9.80665

# Neutral channel roles and the interchange channel each maps to. The first two are the
# documented interchange channels; the others are the planar channels a case names through the
# names table (names.toml), whose defaults are these proposals.
ROLES = ("bullet_accel_x", "target_accel_x", "bullet_accel_y", "target_accel_y",
         "bullet_yaw_rate", "target_yaw_rate",
         "bullet_accel_x_left", "bullet_accel_x_right", "target_accel_x_left", "target_accel_x_right")


def _atomic_write(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def _fmt_time(t):
    s = "%.6f" % t
    return "0.000000" if s == "-0.000000" else s


# ----------------------------------------------------------------------------- EV5
def write_ev5(folder, test_no, meta, vehicles, channels):
    """meta: title, date, closing_kph; vehicles: list of dicts (mass_kg, speed_kph,
    length_m, width_m, wheelbase_m, cg_behind_front_axle_m, make, model, year, crab_deg,
    pdof_deg); channels: list (numbered 1.. in order)."""
    name = "v%05d" % test_no
    lines = ["# Source: fender planar crash-test generator (synthetic) - Test Number: %d" % test_no,
             "# Date: <%s>" % meta["date"], "----- EV5 -----", "----- TEST -----"]
    test = ["V5", meta["title"], "SYNTHETIC OBLIQUE AND ECCENTRIC VEHICLE-TO-VEHICLE TEST", meta["date_ev5"],
            "SYN", "NONE", "SYN%05d" % test_no, "RES", "VTV", "CON", "DRY", "20", "OTH", "OTH",
            "%.2f" % meta["closing_kph"], "0", "0", "0", str(len(channels)), "SYNTHETIC DAS"]
    lines.append("|".join(test))
    lines.append("----- VEHICLE -----")
    for k, v in enumerate(vehicles, start=1):
        f = [""] * 81
        f[0] = str(k)
        f[1], f[2], f[3] = "99", "%02d" % k, str(v.get("year", 2015))
        f[4], f[5], f[6] = "SYN%05d%d" % (test_no, k), v.get("body", "4S"), "SYNTHETIC%08d" % (test_no * 10 + k)
        f[7], f[8], f[9] = "4CIF", "2.0", "AF"
        f[10] = "%.0f" % v["mass_kg"]
        f[11] = "%.0f" % (v["mass_kg"] - 150)
        f[12] = "%.0f" % (1000 * v["wheelbase_m"])
        f[13] = "%.0f" % (1000 * v["length_m"])
        f[14] = "%.0f" % (1000 * v["width_m"])
        f[15] = "%.0f" % (1000 * v["cg_behind_front_axle_m"])
        f[16], f[17], f[18] = "UN", "UNK", "P"
        for i in range(20, 41):
            f[i] = "0"
        f[41] = "%.2f" % v["speed_kph"]
        f[42] = "%.0f" % v.get("crab_deg", 0)
        f[43] = "%.0f" % v.get("pdof_deg", 0)
        f[44], f[45], f[46] = "DE", "NA", "NA"
        for i in range(47, 80):
            f[i] = "0"
        lines.append("|".join(f))
    lines.append("----- INSTRUMENTATION -----")
    for no, ch in enumerate(channels, start=1):
        t = ch["t"]
        dt_us = round((t[1] - t[0]) * 1e6)
        nfp = int(round(t[0] / (t[1] - t[0])))
        nlp = nfp + len(t) - 1
        inivel = "%.2f" % vehicles[ch["vehicle"] - 1]["speed_kph"] if ch["axis"] == "XG" and ch["sentyp"] == "AC" else "0.0"
        fields = [str(ch["vehicle"]), str(no), ch["sentyp"], "NA", ch["senloc"], ch["axis"], "SEC",
                  ch["unit_ev5"], "2800", "MFG: SYNTHETIC MODEL: %s SN: S%05d%02d" % (ch["sentyp"], test_no, no),
                  meta["date_ev5"], str(ch["range"]), "0", inivel, str(nfp), str(nlp), str(dt_us), "AM", "P",
                  ch["desc"]]
        lines.append("|".join(fields))
        body = "\n".join("%s\t%.6f" % (_fmt_time(a), b) for a, b in zip(t, ch["values"])) + "\n"
        _atomic_write(os.path.join(folder, "%s.%03d" % (name, no)), body)
    lines.append("----- END -----")
    _atomic_write(os.path.join(folder, name + ".EV5"), "\n".join(lines) + "\n")
    return name + ".EV5", {ch["role"]: no for no, ch in enumerate(channels, start=1)}


# ----------------------------------------------------------------------------- ISO-MME
def _mme_line(key, value):
    return "%-28s:%s" % (key, value)


def write_mme(folder, test_no, meta, vehicles, channels):
    name = "T%05d" % test_no
    os.makedirs(os.path.join(folder, "Channel"), exist_ok=True)
    head = [_mme_line("Data format edition number", "1.6"),
            _mme_line("Laboratory name", "SYNTHETIC"),
            _mme_line("Laboratory test ref. number", "SYN%05d" % test_no),
            _mme_line("Customer name", "NOVALUE"),
            _mme_line("Title", meta["title"]),
            _mme_line("Date of the test", meta["date"]),
            _mme_line("Type of the test", "Vehicle to vehicle"),
            _mme_line("Number of test objects", str(len(vehicles)))]
    for k, v in enumerate(vehicles, start=1):
        head += [_mme_line("Name of test object %d" % k, "%s (synthetic)" % v["label"]),
                 _mme_line("Velocity test object %d" % k, "%.4f" % (v["speed_kph"] / 3.6)),
                 _mme_line("Mass test object %d" % k, "%.1f" % v["mass_kg"])]
    _atomic_write(os.path.join(folder, name + ".mme"), "\r\n".join(head) + "\r\n")
    chn = [_mme_line("Instrumentation standard", "SAE J211"),
           _mme_line("Number of channels", str(len(channels)))]
    for no, ch in enumerate(channels, start=1):
        chn.append(_mme_line("Name of channel %03d" % no, "%s / %s" % (ch["mme_code"], ch["desc"])))
        t = ch["t"]
        dt = t[1] - t[0]
        hdr = [_mme_line("Instrumentation standard", "SAE J211"),
               _mme_line("Name of the channel", ch["desc"]),
               _mme_line("Laboratory channel code", "NOVALUE"),
               _mme_line("Customer channel code", "NOVALUE"),
               _mme_line("Channel code", ch["mme_code"]),
               _mme_line("Location", ch["senloc"]),
               _mme_line("Direction", ch["axis"][0]),
               _mme_line("Unit", ch["unit_mme"]),
               _mme_line("Reference system", "Vehicle"),
               _mme_line("Pre-filter type", "Butterworth 4-pole 2800 Hz"),
               _mme_line("Cut off frequency", "2800"),
               _mme_line("Channel amplitude class", str(ch["range"])),
               _mme_line("Sampling interval", "%.8g" % dt),
               _mme_line("Bit resolution", "16"),
               _mme_line("Time of first sample", "%.8g" % t[0]),
               _mme_line("Number of samples", str(len(t)))]
        body = "\r\n".join(hdr) + "\r\n" + "\r\n".join("%.6f" % x for x in ch["values"]) + "\r\n"
        _atomic_write(os.path.join(folder, "Channel", "%s.%03d" % (name, no)), body)
    _atomic_write(os.path.join(folder, "Channel", name + ".chn"), "\r\n".join(chn) + "\r\n")
    return name + ".mme", {ch["role"]: ch["mme_code"] for ch in channels}


# ----------------------------------------------------------------------------- CSV
def write_csv(folder, columns, t):
    """columns: list of (name, values in SI)."""
    head = ["time_s"] + [c for c, _ in columns]
    rows = [",".join(head)]
    for i in range(len(t)):
        rows.append(",".join(["%.6f" % t[i]] + ["%.5f" % v[i] for _, v in columns]))
    _atomic_write(os.path.join(folder, "rec.csv"), "\n".join(rows) + "\n")
    return "rec.csv"


def write_curve(folder, d, f, comment):
    rows = ["# " + comment, "deformation_m,force_n"] + ["%.6f,%.1f" % (a, b) for a, b in zip(d, f)]
    _atomic_write(os.path.join(folder, "curve.csv"), "\n".join(rows) + "\n")


# ----------------------------------------------------------------------------- case TOML
def case_toml(info, recording, mapping, names=None):
    """info: name, comment, bullet/target mass, closing speed. recording: format, file.
    mapping: role -> dict(select=numbers|description|column, scale, comment). names: role ->
    interchange channel name for the planar roles; None writes the documented channels only."""
    out = ["# " + line for line in info["comment"].splitlines()]
    out += ['name = "%s"' % info["name"], "",
            "[bullet]", "mass_kg = %.1f" % info["bullet_mass"],
            "impact_speed_mps = %.6f   # closing speed at first contact" % info["closing_speed"], "",
            "[target]", "mass_kg = %.1f" % info["target_mass"], "",
            "[bumper_system]",
            'curve = "curve.csv"   # the pair\'s loading curve along the contact normal, measured statically',
            "", "[recording]"]
    if recording["format"] != "csv":
        out.append('format = "%s"' % recording["format"])
    out.append('file = "%s"' % recording["file"])
    if recording["format"] != "csv":
        out.append("filter_cfc = 60")
    out.append("contact_time_s = 0.0")
    documented = {"bullet_accel_x": "bullet_accel_mps2", "target_accel_x": "target_accel_mps2"}
    for role in ROLES:
        if role not in mapping:
            continue
        m = mapping[role]
        if role in documented:
            chan = documented[role]
        elif names is not None and role in names:
            chan = names[role]
        else:
            continue
        if recording["format"] == "csv":
            continue    # CSV columns carry their names
        out += ["", "[recording.channels.%s]   # %s" % (chan, m["comment"])]
        if isinstance(m["select"], int):
            out.append("numbers = [%d]" % m["select"])
        else:
            out.append('description = "%s"' % m["select"])
        if m.get("scale", 1.0) != 1.0:
            out.append("scale = %.1f" % m["scale"])
    return "\n".join(out) + "\n"
