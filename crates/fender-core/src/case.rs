//! `Case`: one collision as described by a case file (TOML, docs/formats.md).

use crate::error::{Error, InputError, Result};
use crate::inputs::Inputs;
use crate::law::{segment_fit::fit_segments, BumperLaw, QsMeasurement, ReboundRule};
use crate::limits;
use crate::recording::{RecordingSpec, TestInputs};
use serde::Deserialize;

use std::path::{Path, PathBuf};

/// The striking vehicle.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bullet {
    /// Mass, kg (> 0).
    pub mass_kg: f64,
    /// Closing speed at first contact, m/s (> 0).
    pub impact_speed_mps: f64,
    /// Optional 3-D description (URDF), relative to the case file.
    pub urdf: Option<PathBuf>,
    /// 3-D only: the bullet's bumper raised (+) or lowered (−) from the matched orientation, m.
    #[serde(default)]
    pub vertical_offset_m: f64,
    /// 3-D only: the bullet's bumper shifted to its left (+) or right (−), m.
    #[serde(default)]
    pub lateral_offset_m: f64,
    /// Friction coefficient the bullet's brakes develop at its wheels, in [0, 2] (default 0: rolling
    /// free). Interchange v2.
    #[serde(default)]
    pub brake_mu: f64,
    /// When the bullet's braking starts, relative to first contact, s (negative: before it).
    /// Default 0. The closing speed at first contact is still `impact_speed_mps`. Interchange v2.
    #[serde(default)]
    pub brake_onset_s: f64,
    /// Rolling-resistance coefficient, in [0, 0.5] (default 0). Interchange v2.
    #[serde(default)]
    pub rolling_resistance: f64,
}

/// The struck vehicle, at rest, or a rigid barrier.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Mass, kg; required unless `rigid_barrier`.
    pub mass_kg: Option<f64>,
    /// True when the bullet strikes a rigid, immovable barrier.
    #[serde(default)]
    pub rigid_barrier: bool,
    /// Optional 3-D description (URDF), relative to the case file.
    pub urdf: Option<PathBuf>,
    /// Friction coefficient of the target's brakes at its wheels, in [0, 2] (default 0: free rolling).
    /// It also expresses "in gear" as an equivalent coefficient (docs/model.md). Interchange v2.
    #[serde(default)]
    pub brake_mu: f64,
    /// Rolling-resistance coefficient, in [0, 0.5] (default 0). Interchange v2.
    #[serde(default)]
    pub rolling_resistance: f64,
}

/// The bumper system: its QS curve and rebound behaviour.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BumperSystem {
    /// QS F-D measurement CSV, relative to the case file.
    pub curve: PathBuf,
    /// Coefficient of restitution ε in (0, 1]. When absent it is measured from the recording
    /// (Eq. 8), or else implied by the QS rebound branch.
    pub restitution: Option<f64>,
    /// Extension: `"line"` (Eqs. 8–10, the default when ε is known) or `"qs"` (the measured
    /// rebound branch shifted to D_max).
    pub rebound: Option<String>,
    /// Extension: fit this many straight-line segments to the compression branch first.
    pub segments: Option<usize>,
    /// Extension (3-D): curves measured at several vertical offsets, interpolated at the
    /// bullet's `vertical_offset_m` (format: crates/fender-world/src/orientation.rs). Relative to the case file.
    pub orientations: Option<PathBuf>,
    /// Coulomb friction coefficient between the two bumpers' faces, in [0, 2] (3-D model;
    /// interchange v2). Absent: the bumpers' URDF `face_friction`, else the 3-D model's documented
    /// default (`fender_world::DEFAULT_FACE_FRICTION`).
    pub face_friction: Option<f64>,
}

/// Instrumentation details needed by the paper's equations.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Instrumentation {
    /// M_BP, kg: mass between the bullet's load cells and its bumper (Eq. 1).
    pub plate_mass_kg: f64,
}

/// The raw file layout, before paths are resolved.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseFile {
    name: Option<String>,
    bullet: Bullet,
    target: Target,
    bumper_system: BumperSystem,
    instrumentation: Option<Instrumentation>,
    recording: Option<RecordingSpec>,
    uncertainty: Option<toml::Table>,
}

/// A validated case with paths resolved against the case file's folder.
#[derive(Debug, Clone)]
pub struct Case {
    /// Case name (the file stem when the file gives none).
    pub name: String,
    /// The case file.
    pub path: PathBuf,
    /// The striking vehicle.
    pub bullet: Bullet,
    /// The struck vehicle or barrier.
    pub target: Target,
    /// The bumper system.
    pub bumper_system: BumperSystem,
    /// Instrumentation, if given.
    pub instrumentation: Option<Instrumentation>,
    /// The recording, if given.
    pub recording: Option<RecordingSpec>,
    /// The raw `[uncertainty]` table, if given; the uncertainty analysis parses and checks it.
    pub uncertainty: Option<toml::Table>,
}

impl Case {
    /// Reads and validates a case file.
    ///
    /// # Errors
    ///
    /// An input error when the file is missing or its TOML, keys or values are invalid (the
    /// message names the key and the fix); an I/O error when it cannot be read.
    pub fn load(inputs: &Inputs, path: &Path) -> Result<Case> {
        let text = inputs.read_text(path)?;
        Case::parse(path, &text)
    }

    /// Parses and validates case text; `path` is used for messages and to resolve relative paths.
    ///
    /// # Errors
    ///
    /// An input error naming the line, table or key when the TOML is malformed, a key is unknown
    /// or missing, or a value lies outside its physical range.
    pub fn parse(path: &Path, text: &str) -> Result<Case> {
        let raw: CaseFile = toml::from_str(text).map_err(|e| toml_error(path, text, &e))?;
        let base = path.parent().unwrap_or(Path::new("."));
        let resolve = |p: &Path| base.join(p);
        let mut case = Case {
            name: raw.name.unwrap_or_else(|| {
                path.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "case".into())
            }),
            path: path.to_path_buf(),
            bullet: raw.bullet,
            target: raw.target,
            bumper_system: raw.bumper_system,
            instrumentation: raw.instrumentation,
            recording: raw.recording,
            uncertainty: raw.uncertainty,
        };
        case.bullet.urdf = case.bullet.urdf.as_deref().map(resolve);
        case.target.urdf = case.target.urdf.as_deref().map(resolve);
        case.bumper_system.curve = resolve(&case.bumper_system.curve);
        case.bumper_system.orientations = case.bumper_system.orientations.as_deref().map(resolve);
        if let Some(rec) = &mut case.recording {
            rec.file = resolve(&rec.file);
            rec.case_file = path.to_path_buf();
        }
        case.validate()?;
        Ok(case)
    }

    fn validate(&self) -> Result<()> {
        let bad = |key: &str, problem: String, fix: &str| -> Error {
            InputError::at(&self.path, key, problem, fix).into()
        };
        let within = |key: &str, v: f64, range: limits::Range, fix: &str| -> Result<()> {
            range
                .check(v)
                .map(|_| ())
                .map_err(|problem| bad(key, problem, fix))
        };
        let mass = |key: &str, v: f64, fix: &str| within(key, v, limits::MASS_KG, fix);
        mass(
            "bullet.mass_kg",
            self.bullet.mass_kg,
            "give the bullet's test mass in kg",
        )?;
        within(
            "bullet.impact_speed_mps",
            self.bullet.impact_speed_mps,
            limits::IMPACT_SPEED_MPS,
            "give the closing speed at first contact in m/s",
        )?;
        for (key, v) in [
            ("bullet.vertical_offset_m", self.bullet.vertical_offset_m),
            ("bullet.lateral_offset_m", self.bullet.lateral_offset_m),
        ] {
            within(key, v, limits::OFFSET_M, "give the bumper offset in metres")?;
        }
        match (self.target.rigid_barrier, self.target.mass_kg) {
            (false, None) => {
                return Err(bad(
                    "target.mass_kg",
                    "missing required key".into(),
                    "give the target's mass in kg, or set rigid_barrier = true",
                ))
            }
            (false, Some(m)) => mass("target.mass_kg", m, "give the target's mass in kg")?,
            (true, Some(_)) => {
                return Err(bad(
                    "target.mass_kg",
                    "a rigid barrier has no mass".into(),
                    "remove mass_kg or set rigid_barrier = false",
                ))
            }
            (true, None) => {}
        }
        self.validate_resistance()?;
        if let Some(e) = self.bumper_system.restitution {
            if !(e > 0.0 && e <= 1.0) {
                return Err(bad(
                    "bumper_system.restitution",
                    format!("must be in (0, 1], got {e}"),
                    "the coefficient of restitution of Eq. 8 lies between 0 (exclusive) and 1",
                ));
            }
        }
        if let Some(r) = &self.bumper_system.rebound {
            if r != "line" && r != "qs" {
                return Err(bad(
                    "bumper_system.rebound",
                    format!("unknown rebound rule `{r}`"),
                    "use \"line\" (Eqs. 8-10) or \"qs\" (shifted QS rebound branch)",
                ));
            }
        }
        if let Some(n) = self.bumper_system.segments {
            within(
                "bumper_system.segments",
                n as f64,
                limits::SEGMENTS,
                "give the number of straight lines to fit",
            )?;
        }
        if let Some(spec) = &self.recording {
            spec.validate()?;
        }
        if let Some(i) = &self.instrumentation {
            within(
                "instrumentation.plate_mass_kg",
                i.plate_mass_kg,
                limits::PLATE_MASS_KG,
                "give M_BP in kg",
            )?;
            if i.plate_mass_kg >= self.bullet.mass_kg {
                return Err(bad(
                    "instrumentation.plate_mass_kg",
                    format!(
                        "{} kg is not less than the bullet's mass ({} kg)",
                        i.plate_mass_kg, self.bullet.mass_kg
                    ),
                    "M_BP is the part of the bullet between its load cells and its bumper",
                ));
            }
        }
        Ok(())
    }

    /// Range checks of the v2 braking, rolling-resistance and face-friction keys.
    fn validate_resistance(&self) -> Result<()> {
        let bad = |key: &str, problem: String, fix: &str| -> Error {
            InputError::at(&self.path, key, problem, fix).into()
        };
        let coefficients = [
            (
                "bullet.brake_mu",
                self.bullet.brake_mu,
                limits::BRAKE_MU,
                "give the braking friction coefficient at the wheels (0 = rolling free)",
            ),
            (
                "bullet.rolling_resistance",
                self.bullet.rolling_resistance,
                limits::ROLLING_RESISTANCE,
                "give the rolling-resistance coefficient (typically 0.01-0.02)",
            ),
            (
                "target.brake_mu",
                self.target.brake_mu,
                limits::BRAKE_MU,
                "give the braking friction coefficient at the wheels (0 = free rolling)",
            ),
            (
                "target.rolling_resistance",
                self.target.rolling_resistance,
                limits::ROLLING_RESISTANCE,
                "give the rolling-resistance coefficient (typically 0.01-0.02)",
            ),
            (
                "bumper_system.face_friction",
                self.bumper_system.face_friction.unwrap_or(0.0),
                limits::FACE_FRICTION,
                "give the Coulomb friction coefficient between the bumper faces",
            ),
        ];
        for (key, value, range, fix) in coefficients {
            range
                .check(value)
                .map_err(|problem| bad(key, problem, fix))?;
        }
        self.check_brake_onset().map_err(|problem| {
            bad(
                "bullet.brake_onset_s",
                problem,
                "give the braking onset in s relative to first contact (negative: before it)",
            )
        })?;
        if self.target.rigid_barrier {
            for (key, value) in [
                ("target.brake_mu", self.target.brake_mu),
                ("target.rolling_resistance", self.target.rolling_resistance),
            ] {
                if value != 0.0 {
                    return Err(bad(
                        key,
                        "a rigid barrier does not move, so it has no braking or rolling resistance"
                            .into(),
                        "remove the key or set rigid_barrier = false",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The bullet's braking onset: within [`limits::BRAKE_ONSET_S`], and, when the bullet brakes
    /// before first contact, from a speed (the impact speed plus what the brakes and rolling
    /// resistance took since the onset) within the impact speed's range.
    fn check_brake_onset(&self) -> std::result::Result<(), String> {
        let onset = self.bullet.brake_onset_s;
        limits::BRAKE_ONSET_S.check(onset)?;
        let decel =
            (self.bullet.brake_mu + self.bullet.rolling_resistance) * crate::STANDARD_GRAVITY_MPS2;
        let from = self.bullet.impact_speed_mps + decel * (-onset).max(0.0);
        if from > limits::IMPACT_SPEED_MPS.max {
            return Err(format!(
                "braking from {onset} s before contact at {:.1} m/s² means the bullet was at \
                 {from:.1} m/s when it began, more than the {} m/s any road vehicle reaches",
                decel,
                limits::IMPACT_SPEED_MPS.max
            ));
        }
        Ok(())
    }

    /// The case's recording, or an error naming the case when it has none; `purpose` says what
    /// needed it (e.g. "to check").
    ///
    /// # Errors
    ///
    /// An input error naming the case when it has no `[recording]` table.
    pub fn require_recording(&self, purpose: &str) -> Result<&RecordingSpec> {
        self.recording.as_ref().ok_or_else(|| {
            InputError::at(
                &self.path,
                "recording",
                format!("the case has no recording {purpose}"),
                "add a [recording] table (see the README's Recordings section)",
            )
            .into()
        })
    }

    /// The inputs of the paper's equations (masses, speed, M_BP) for reading a recording.
    pub fn test_inputs(&self) -> TestInputs {
        TestInputs {
            bullet_mass_kg: self.bullet.mass_kg,
            target_mass_kg: self.target_mass(),
            impact_speed_mps: self.bullet.impact_speed_mps,
            plate_mass_kg: self
                .instrumentation
                .as_ref()
                .map_or(0.0, |i| i.plate_mass_kg),
        }
    }

    /// Warnings for the case's inputs outside the paper's validated envelope (impact speed,
    /// masses; [`crate::envelope`]).
    pub fn envelope_warnings(&self) -> Vec<String> {
        crate::envelope::warnings(
            self.bullet.mass_kg,
            self.target_mass(),
            self.bullet.impact_speed_mps,
            None,
        )
    }

    /// Target mass, kg; `None` for a rigid barrier.
    pub fn target_mass(&self) -> Option<f64> {
        if self.target.rigid_barrier {
            None
        } else {
            self.target.mass_kg
        }
    }

    /// Reads the QS curve, applying the optional straight-line fit.
    ///
    /// # Errors
    ///
    /// An input error when the curve file is missing or a row is malformed or out of range.
    pub fn measurement(&self, inputs: &Inputs) -> Result<QsMeasurement> {
        let mut m = QsMeasurement::read_csv(inputs, &self.bumper_system.curve)?;
        if let Some(n) = self.bumper_system.segments {
            m.compression = fit_segments(&m.compression, n);
        }
        Ok(m)
    }

    /// What the case gives that the run does not use, one sentence each (said as warnings): the
    /// 1-D model (`three_d` false) has no geometry, so it uses neither the bumper offsets, the
    /// curve set, the face friction nor the vehicles' URDFs; and `rebound = "qs"` follows the
    /// QS curve's rebound branch, so a given restitution is not used by either model.
    pub fn unused_inputs(&self, three_d: bool) -> Vec<String> {
        let mut unused = Vec::new();
        let by_1d = format!("is {NOT_USED_BY_1D}");
        if !three_d {
            for (key, value) in [
                ("bullet.vertical_offset_m", self.bullet.vertical_offset_m),
                ("bullet.lateral_offset_m", self.bullet.lateral_offset_m),
            ] {
                if value != 0.0 {
                    unused.push(format!("{key} = {value} m {by_1d}"));
                }
            }
            if let Some(friction) = self.bumper_system.face_friction {
                unused.push(format!("bumper_system.face_friction = {friction} {by_1d}"));
            }
            for (key, path) in [
                (
                    "bumper_system.orientations",
                    &self.bumper_system.orientations,
                ),
                ("bullet.urdf", &self.bullet.urdf),
                ("target.urdf", &self.target.urdf),
            ] {
                if let Some(path) = path {
                    unused.push(format!("{key} = {} {by_1d}", path.display()));
                }
            }
        }
        if let (Some("qs"), Some(restitution)) = (
            self.bumper_system.rebound.as_deref(),
            self.bumper_system.restitution,
        ) {
            unused.push(format!(
                "bumper_system.restitution = {restitution} is not used: rebound = \"qs\" follows \
                 the QS curve's rebound branch (remove rebound = \"qs\" to use the restitution line)"
            ));
        }
        unused
    }

    /// Why a run does not use the case key `key` (dotted, e.g. `bullet.vertical_offset_m`), or
    /// `None` when it does: the 1-D model (`three_d` false) has no geometry, and
    /// `rebound = "qs"` uses no restitution ([`Case::unused_inputs`] says the same of the
    /// values the case gives).
    pub fn unused_key(&self, key: &str, three_d: bool) -> Option<&'static str> {
        if !three_d && GEOMETRY_KEYS.contains(&key) {
            return Some(NOT_USED_BY_1D);
        }
        (key == "bumper_system.restitution" && self.bumper_system.rebound.as_deref() == Some("qs"))
            .then_some("not used: rebound = \"qs\" follows the QS curve's rebound branch")
    }

    /// The bumper law with the rebound rule the case asks for, given the restitution to use when
    /// the case gives none (for example one measured from the recording).
    ///
    /// # Errors
    ///
    /// As [`Case::measurement`] and [`Case::law_from`].
    pub fn law_with(
        &self,
        inputs: &Inputs,
        fallback_restitution: Option<f64>,
    ) -> Result<BumperLaw> {
        self.law_from(self.measurement(inputs)?, fallback_restitution)
    }

    /// The bumper law from an already read measurement `m` of the case's curve (see
    /// [`Case::law_with`]).
    ///
    /// # Errors
    ///
    /// An input error when the rule the case asks for cannot be built: the restitution line without
    /// a restitution, or the QS rebound branch without rebound rows or with rows that return more
    /// energy than the compression absorbed.
    pub fn law_from(
        &self,
        m: QsMeasurement,
        fallback_restitution: Option<f64>,
    ) -> Result<BumperLaw> {
        let restitution = self.bumper_system.restitution.or(fallback_restitution);
        let rule =
            match (self.bumper_system.rebound.as_deref(), restitution) {
                (Some("qs"), _) => ReboundRule::QsBranch,
                (_, Some(restitution)) => ReboundRule::RestitutionLine { restitution },
                (Some("line"), None) => return Err(InputError::at(
                    &self.path,
                    "bumper_system.restitution",
                    "the restitution line needs a coefficient of restitution",
                    "set restitution, add a recording to measure it from, or use rebound = \"qs\"",
                )
                .into()),
                _ => ReboundRule::QsBranch,
            };
        if let Err(e) = m.check_rebound_energy() {
            if rule == ReboundRule::QsBranch {
                return Err(e);
            }
            eprintln!(
                "warning: {e}; the rows are not used, the rebound follows the restitution line"
            );
        }
        if rule == ReboundRule::QsBranch && m.rebound.is_none() {
            return Err(InputError::at(
                &self.bumper_system.curve,
                "rebound phase",
                "no restitution is given and the curve has no rebound phase",
                "set bumper_system.restitution in the case, or give the curve's rebound rows",
            )
            .into());
        }
        let note = m.dropped_rows_note();
        BumperLaw::new(m.compression, m.rebound, rule)
            .map(|law| law.with_rebound_rows_note(note))
            .map_err(|e| InputError::new(&self.path, e, "").into())
    }
}

/// The case keys only the 3-D model uses.
const GEOMETRY_KEYS: [&str; 6] = [
    "bullet.vertical_offset_m",
    "bullet.lateral_offset_m",
    "bumper_system.face_friction",
    "bumper_system.orientations",
    "bullet.urdf",
    "target.urdf",
];

/// Why the 1-D model does not use a key of [`GEOMETRY_KEYS`].
const NOT_USED_BY_1D: &str =
    "not used by the 1-D model, which has no geometry (run --model 3d to use it)";

/// Turns a TOML parse error into one line with the file, line number and key.
fn toml_error(path: &Path, text: &str, e: &toml::de::Error) -> Error {
    let location = e.span().map(|span| {
        let before = &text[..span.start.min(text.len())];
        let line = before.matches('\n').count() + 1;
        // The table the key belongs to: the last `[header]` at or before the error's line.
        let line_end = text[span.start.min(text.len())..]
            .find('\n')
            .map_or(text.len(), |i| span.start + i);
        let table = text[..line_end]
            .lines()
            .rev()
            .map(str::trim)
            .find(|l| l.starts_with('['))
            .map(|header| format!(", table {header}"))
            .unwrap_or_default();
        format!("line {line}{table}")
    });
    let message = e.message().replace('\n', " ");
    let fix = if message.contains("unknown field") {
        "remove or correct the key; docs/formats.md lists the keys a case may hold"
    } else if message.contains("missing field") {
        "add the key"
    } else {
        "fix the TOML syntax or value type"
    };
    Error::Input(InputError {
        file: path.to_path_buf(),
        location,
        problem: message,
        fix: fix.into(),
    })
}
