//! Helpers shared by the integration tests.

use fender_core::names;
use fender_core::Case;
use fender_core::Inputs;
use fender_synthetic::{random_scenario, write_case};
use std::path::Path;
use std::process::{Command, Output};

/// A command that runs the `fender` binary under test.
pub fn fender() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fender"))
}

/// Runs `command` and returns its output, failing the test with its stderr when it fails.
pub fn run_ok(command: &mut Command) -> Output {
    let out = command.output().expect("the command starts");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The repository root.
pub fn repo() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shared NHTSA 10146 folder (`FENDER_NHTSA_10146`, else `../shared/data/nhtsa-10146`), or
/// `None` with a skip message when it is absent. Under `CI` its absence fails the test: CI always
/// has `../shared` beside the clone.
pub fn nhtsa_dir() -> Option<std::path::PathBuf> {
    shared_test("FENDER_NHTSA_10146", "nhtsa-10146", "v10146.EV5")
}

/// The shared NHTSA 4429 folder (`FENDER_NHTSA_4429`, else `../shared/data/nhtsa-4429`), as
/// [`nhtsa_dir`].
pub fn nhtsa_4429_dir() -> Option<std::path::PathBuf> {
    shared_test("FENDER_NHTSA_4429", "nhtsa-4429", "v04429.179")
}

/// The folder `../shared/data/<folder>` (or the one `variable` names) when it holds `marker`;
/// else `None` with a skip message, or, under `CI`, a failed test.
fn shared_test(variable: &str, folder: &str, marker: &str) -> Option<std::path::PathBuf> {
    let dir = std::env::var_os(variable)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| repo().join("../shared/data").join(folder));
    if dir.join(marker).exists() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI: the {folder} data is missing at {} (../shared must sit beside the clone)",
        dir.display()
    );
    println!("skipping: ../shared not found ({folder} data; set {variable} to its folder)");
    None
}

/// The keys of the JSON `energy` object that both models must give (docs/model.md, docs/3d.md).
pub const ENERGY_LEDGER_KEYS: [&str; 8] = [
    "initial_kinetic_j",
    "final_kinetic_j",
    "final_kinetic_bullet_j",
    "final_kinetic_target_j",
    "absorbed_by_law_j",
    "returned_by_law_j",
    "tyre_j",
    "contact_friction_j",
];

/// One channel of an EV5 test written by [`write_ev5`].
pub struct Ev5TestChannel<'a> {
    /// Vehicle number (0: the barrier).
    pub vehicle: u32,
    /// Sensor type (`AC`, `LC`, ...).
    pub sensor_type: &'a str,
    /// Location code (`ENGN`, `FLLR`, ...).
    pub location: &'a str,
    /// Axis (`XG`, `YG`, ...).
    pub axis: &'a str,
    /// Unit as EV5 writes it (`G'S`, `NWT`).
    pub unit: &'a str,
    /// Description.
    pub description: &'a str,
    /// Samples, in `unit`, one per time step from `start_s`.
    pub values: Vec<f64>,
}

/// Writes an EV5 test into `dir` as `STEM.EV5` plus one `STEM.NNN` file per channel (curve
/// numbers 1, 2, ... in order): `vehicles` as (test weight kg, impact speed km/h; each 4.6 m
/// long), every
/// channel sampled every `dt_s` from `start_s` and declared valid over its whole record.
/// Returns the header's path.
pub fn write_ev5(
    dir: &std::path::Path,
    stem: &str,
    vehicles: &[(f64, f64)],
    channels: &[Ev5TestChannel],
    start_s: f64,
    dt_s: f64,
) -> std::path::PathBuf {
    let vehicle_lines: Vec<String> = vehicles
        .iter()
        .enumerate()
        .map(|(i, (mass, kmh))| {
            let mut fields: Vec<String> = (0..45).map(|k| k.to_string()).collect();
            fields[0] = (i + 1).to_string();
            fields[10] = mass.to_string();
            fields[13] = "4600".into(); // overall length, mm
            fields[41] = kmh.to_string();
            fields.join("|")
        })
        .collect();
    let first = (start_s / dt_s).round() as i64;
    let instrumentation: Vec<String> = channels
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let last = first + c.values.len() as i64 - 1;
            format!(
                "{}|{}|{}|NA|{}|{}|SEC|{}|2800|MFG|01/JAN/2020|1|1|36.0|{first}|{last}|{}|AM|P|{}",
                c.vehicle,
                i + 1,
                c.sensor_type,
                c.location,
                c.axis,
                c.unit,
                (1.0 / dt_s).round(),
                c.description
            )
        })
        .collect();
    let closing_kmh = vehicles.first().map_or(0.0, |v| v.1);
    let header = format!(
        "# synthetic\n----- EV5 -----\n----- TEST -----\nV5|SYNTHETIC|X|D|L|C|R|NCA|VTB|CON|DRY|22|OTH|OTH|{closing_kmh}|0|0|0|3|DAS\n----- VEHICLE -----\n{}\n----- BARRIER -----\nR|LCB|0|0|BARRIER\n----- INSTRUMENTATION -----\n{}\n----- END -----\n",
        vehicle_lines.join("\n"),
        instrumentation.join("\n"),
    );
    let path = dir.join(format!("{stem}.EV5"));
    std::fs::write(&path, header).unwrap();
    for (i, c) in channels.iter().enumerate() {
        let mut text = String::new();
        for (k, v) in c.values.iter().enumerate() {
            let t = start_s + k as f64 * dt_s;
            text.push_str(&format!("{t:.6}\t{v:.6}\n"));
        }
        std::fs::write(dir.join(format!("{stem}.{:03}", i + 1)), text).unwrap();
    }
    path
}

/// Standard gravity, m/s².
const G: f64 = 9.80665;

/// What the unmapped sensors of [`v2v_case`] show besides the mapped x accelerations.
#[derive(Clone, Copy)]
pub enum Sideways {
    /// No unmapped sensor.
    Nothing,
    /// Lateral accelerometers on both vehicles reading this fraction of the x acceleration plus
    /// a 0.5 m/s² zero offset.
    Lateral(f64),
    /// A yaw-rate sensor on the bullet reading the yaw of an impulse acting this far from its
    /// centre of gravity, m (the EV5 header gives a length of [`LENGTH_M`]), plus a 0.3°/s
    /// zero offset.
    Yaw(f64),
    /// Left and right sill x accelerometers on the bullet, [`SIDE_SPACING_M`] apart, reading
    /// the yaw of an impulse acting this far from its centre of gravity, m.
    Sides(f64),
}

/// The spacing of the sill accelerometers [`Sideways::Sides`] writes, m.
pub const SIDE_SPACING_M: f64 = 1.2;

/// The vehicle length [`write_ev5`] writes, m.
pub const LENGTH_M: f64 = 4.6;

/// A synthetic accelerometer-only crash with a concealed effect (`effect`, `seed`), rewritten as
/// an EV5 vehicle-to-vehicle test: x accelerometers of both vehicles (mapped by the case) and the
/// unmapped sensors `sideways` describes. Returns the case.
pub fn v2v_case(dir: &Path, effect: &str, seed: u64, sideways: Sideways) -> Case {
    v2v_case_as(dir, effect, seed, sideways, TestFormat::Ev5)
}

/// The multi-channel formats [`v2v_case_as`] writes.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum TestFormat {
    /// NHTSA EV5 (vehicles [`LENGTH_M`] long in the header).
    Ev5,
    /// ISO-MME (ISO 13499 channel codes; no vehicle length).
    Mme,
}

/// [`v2v_case`] written as `format`.
pub fn v2v_case_as(
    dir: &Path,
    effect: &str,
    seed: u64,
    sideways: Sideways,
    format: TestFormat,
) -> Case {
    let mut s = random_scenario(seed, effect);
    s.has_force = false;
    s.has_deformation = false;
    s.pre_impact_s = 0.03;
    let files = write_case(&s, seed, dir).unwrap();
    let generated = Case::load(&Inputs::new(), &files.case).unwrap();
    let trace = fender_core::recording::load(&Inputs::new(), generated.recording.as_ref().unwrap())
        .unwrap();
    let x = |name| trace.values(name).unwrap().to_vec();
    let (bullet_x, target_x) = (x(names::BULLET_ACCEL), x(names::TARGET_ACCEL));
    let channel = |vehicle, axis, description, values: Vec<f64>| Ev5TestChannel {
        vehicle,
        sensor_type: "AC",
        location: "FLRR",
        axis,
        unit: "G'S",
        description,
        values,
    };
    let in_g = |a: &[f64]| a.iter().map(|v| v / G).collect::<Vec<f64>>();
    let mut channels = vec![
        channel(1, "XG", "BULLET RIGHT REAR SILL X", in_g(&bullet_x)),
        channel(2, "XG", "TARGET RIGHT REAR SILL X", in_g(&target_x)),
    ];
    match sideways {
        Sideways::Nothing | Sideways::Sides(_) => {}
        Sideways::Lateral(fraction) => {
            let lateral =
                |a: &[f64]| -> Vec<f64> { a.iter().map(|v| (fraction * v + 0.5) / G).collect() };
            channels.push(channel(
                1,
                "YG",
                "BULLET RIGHT REAR SILL Y",
                lateral(&bullet_x),
            ));
            channels.push(channel(
                2,
                "YG",
                "TARGET RIGHT REAR SILL Y",
                lateral(&target_x),
            ));
        }
        Sideways::Yaw(lever_arm_m) => {
            // An impulse J at lever arm e: Δω = J·e/(M·k²) = ΔV·e/k², k = length/√12, the
            // length the file states (EV5) or the one fender assumes without it (MME).
            let length = match format {
                TestFormat::Ev5 => LENGTH_M,
                TestFormat::Mme => fender_diagnose::ASSUMED_LENGTH_M,
            };
            let k2 = length * length / 12.0;
            let mut delta_v = 0.0;
            let yaw_dps = bullet_x
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    if trace.time(i) >= 0.0 {
                        delta_v += a * trace.dt_s;
                    }
                    (delta_v * lever_arm_m / k2).to_degrees() + 0.3
                })
                .collect();
            channels.push(Ev5TestChannel {
                vehicle: 1,
                sensor_type: "AV",
                location: "VECG",
                axis: "ZG",
                unit: "DPS",
                description: "BULLET CG YAW RATE",
                values: yaw_dps,
            });
        }
    }
    if let Sideways::Sides(lever_arm_m) = sideways {
        // A point at lateral position y reads a_x − ψ̈·y, with ψ̈ = a_x·e/k² for an impulse e off
        // the centre of gravity (k = length/√12).
        let k2 = LENGTH_M * LENGTH_M / 12.0;
        let side = |y: f64| -> Vec<f64> {
            bullet_x
                .iter()
                .map(|a| (a - a * lever_arm_m / k2 * y) / G)
                .collect()
        };
        let sill = |location, description, y| Ev5TestChannel {
            location,
            ..channel(1, "XG", description, side(y))
        };
        // EV5's location codes; ISO 13499's main location and first fine location.
        let (left, right) = match format {
            TestFormat::Ev5 => ("FLLR", "FLRR"),
            TestFormat::Mme => ("SILLLE", "SILLRI"),
        };
        channels.push(sill(left, "BULLET LEFT SILL X", SIDE_SPACING_M / 2.0));
        channels.push(sill(right, "BULLET RIGHT SILL X", -SIDE_SPACING_M / 2.0));
    }
    let (format_key, file) = match format {
        TestFormat::Ev5 => {
            write_scenario_ev5(dir, "v2v", &s, &channels, trace.start_s, trace.dt_s);
            ("ev5", "v2v.EV5")
        }
        TestFormat::Mme => {
            write_mme(dir, "v2v", &channels, trace.start_s, trace.dt_s);
            ("mme", "v2v.mme")
        }
    };
    let mapping = "[recording.channels.bullet_accel_mps2]\nnumbers = [1]\n\n[recording.channels.target_accel_mps2]\nnumbers = [2]\n";
    write_test_case(
        dir,
        "v2v",
        &s,
        &format!("format = \"{format_key}\"\nfile = \"{file}\""),
        mapping,
    )
}

/// Writes `channels` of the crash `s` as the EV5 test `STEM.EV5` in `dir` ([`write_ev5`]): both
/// vehicles at their stated masses, the bullet at its impact speed.
pub fn write_scenario_ev5(
    dir: &Path,
    stem: &str,
    s: &fender_synthetic::Scenario,
    channels: &[Ev5TestChannel],
    start_s: f64,
    dt_s: f64,
) {
    write_ev5(
        dir,
        stem,
        &[
            (s.bullet_mass_kg, s.impact_speed_mps * 3.6),
            (s.target_mass_kg, 0.0),
        ],
        channels,
        start_s,
        dt_s,
    );
}

/// Writes the case `STEM.toml` in `dir` for the crash `s` (its stated masses and speed, its QS
/// curve file as [`write_case`] named it) whose `[recording]` has the keys `recording` and the
/// CFC 60 class, then the channel tables `mapping`; returns it loaded.
pub fn write_test_case(
    dir: &Path,
    stem: &str,
    s: &fender_synthetic::Scenario,
    recording: &str,
    mapping: &str,
) -> Case {
    let toml = format!(
        "name = \"{stem}\"\n\n[bullet]\nmass_kg = {:.1}\nimpact_speed_mps = {:.4}\n\n[target]\nmass_kg = {:.1}\n\n[bumper_system]\ncurve = \"{}_qs.csv\"\n\n[recording]\n{recording}\nfilter_cfc = 60\n\n{mapping}",
        s.bullet_mass_kg, s.impact_speed_mps, s.target_mass_kg, s.name
    );
    let case = dir.join(format!("{stem}.toml"));
    std::fs::write(&case, toml).unwrap();
    Case::load(&Inputs::new(), &case).unwrap()
}

/// Writes `channels` as an ISO-MME test into `dir`: `STEM.mme`, and in `Channel/` the channel
/// list `STEM.chn` and one `STEM.NNN` file per channel. Each EV5 channel becomes an ISO 13499
/// code (test object, position 0, its location as the main location and any fine locations
/// after it, padded with `0`, dimension `AC` or `AV`, its axis), in `g` or `deg/s`.
pub fn write_mme(
    dir: &Path,
    stem: &str,
    channels: &[Ev5TestChannel],
    start_s: f64,
    dt_s: f64,
) -> std::path::PathBuf {
    let channel_dir = dir.join("Channel");
    std::fs::create_dir_all(&channel_dir).unwrap();
    let mut list = String::new();
    for (i, c) in channels.iter().enumerate() {
        let axis = c.axis.chars().next().unwrap();
        let code = format!(
            "{}0{:0<10.10}{}{axis}P",
            c.vehicle, c.location, c.sensor_type
        );
        let unit = if c.sensor_type == "AV" { "deg/s" } else { "g" };
        list.push_str(&format!(
            "Name of channel {:03} :{code} / {}\n",
            i + 1,
            c.description
        ));
        let mut text = format!(
            "Name of the channel :{}\nChannel code :{code}\nUnit :{unit}\nTime of first sample :{start_s}\nSampling interval :{dt_s}\nNumber of samples :{}\n",
            c.description,
            c.values.len()
        );
        for v in &c.values {
            text.push_str(&format!("{v:.6}\n"));
        }
        std::fs::write(channel_dir.join(format!("{stem}.{:03}", i + 1)), text).unwrap();
    }
    std::fs::write(channel_dir.join(format!("{stem}.chn")), list).unwrap();
    let path = dir.join(format!("{stem}.mme"));
    std::fs::write(&path, "Data format edition number :1.6\n").unwrap();
    path
}
