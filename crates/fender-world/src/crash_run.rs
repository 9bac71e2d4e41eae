//! `simulate_3d`: runs one crash in the 3-D world by phase — the world is built (at rest on
//! the suspension and placed at first contact, [`CrashWorld::new`]), the law is fitted to the
//! orientation, the step phase runs ([`run_steps`]), and the run is summarised into the same
//! [`Summary`] and [`Trace`] channels as the 1-D model, the 3-D results ([`Results3d`]) and a
//! [`Replay`].

use super::crash_steps::{
    run_steps, Override, StepRecord, StepSettings, COARSE_ITERATIONS, COARSE_STEP_S,
};
use super::crash_world::{CrashWorld, Drivetrain, Offsets, Suspension, WorldOptions};
use super::face_friction::DEFAULT_FACE_FRICTION;
use super::orientation::OrientationRule;
use super::vehicle::{BumperFace, Vehicle};
use super::vehicle_catalog::{vehicle_for, BUCKS, TARGETS};
use fender_core::law::BumperLaw;
use fender_core::model::Collision;
use fender_core::model::{FirstContact, Summary};
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Replay;
use fender_core::Trace;
use fender_core::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// One crash for the 3-D model: the two vehicles, the impact speed and the orientation.
#[derive(Debug, Clone)]
pub struct Crash3d {
    /// The striking vehicle.
    pub bullet: Vehicle,
    /// The struck vehicle; `None` for a rigid barrier.
    pub target: Option<Vehicle>,
    /// Closing speed at first contact, m/s.
    pub impact_speed_mps: f64,
    /// The bullet's bumper relative to the matched orientation.
    pub offsets: Offsets,
    /// Things the user should know about how the crash was set up (default vehicles, masses).
    pub notes: Vec<String>,
    /// Coulomb friction between the bumper faces: the case's `bumper_system.face_friction`;
    /// `None` for the URDFs' value or, failing that, [`DEFAULT_FACE_FRICTION`].
    pub face_friction: Option<f64>,
    /// Brakes and rolling resistance of [bullet, target].
    pub drivetrains: [Drivetrain; 2],
    /// The case file the crash comes from, for messages.
    pub case: PathBuf,
}

impl Crash3d {
    /// The crash a case describes. A case without URDFs gets the shipped vehicles closest in
    /// mass (the buck for the bullet, a production car for the target), and says so in `notes`.
    ///
    /// # Errors
    ///
    /// An input error when a vehicle description (given, or the shipped default) cannot be read or
    /// is invalid.
    pub fn from_case(inputs: &Inputs, case: &Case) -> Result<Crash3d> {
        let mut notes = Vec::new();
        let (bullet, note) = vehicle_for(
            inputs,
            "bullet",
            case.bullet.urdf.as_deref(),
            &BUCKS,
            case.bullet.mass_kg,
        )?;
        notes.extend(note);
        let target = match case.target_mass() {
            Some(mass) => {
                let (t, note) = vehicle_for(
                    inputs,
                    "target",
                    case.target.urdf.as_deref(),
                    &TARGETS,
                    mass,
                )?;
                notes.extend(note);
                Some(t)
            }
            None => None,
        };
        Ok(Crash3d {
            bullet,
            target,
            impact_speed_mps: case.bullet.impact_speed_mps,
            offsets: Offsets {
                vertical_m: case.bullet.vertical_offset_m,
                lateral_m: case.bullet.lateral_offset_m,
            },
            notes,
            face_friction: case.bumper_system.face_friction,
            drivetrains: [
                Drivetrain {
                    brake_mu: case.bullet.brake_mu,
                    brake_onset_s: case.bullet.brake_onset_s,
                    rolling_resistance: case.bullet.rolling_resistance,
                },
                Drivetrain {
                    brake_mu: case.target.brake_mu,
                    // The target is held on its brakes from the start.
                    brake_onset_s: f64::NEG_INFINITY,
                    rolling_resistance: case.target.rolling_resistance,
                },
            ],
            case: case.path.clone(),
        })
    }

    /// The face friction coefficient: the case's, else the larger of the two bumpers' URDF
    /// values, else [`DEFAULT_FACE_FRICTION`].
    pub fn face_friction(&self) -> f64 {
        let from_urdf = [
            self.bullet.front_bumper.face_friction,
            self.target
                .as_ref()
                .and_then(|t| t.rear_bumper.face_friction),
        ]
        .into_iter()
        .flatten()
        .reduce(f64::max);
        self.face_friction
            .or(from_urdf)
            .unwrap_or(DEFAULT_FACE_FRICTION)
    }

    /// The same crash with other offsets.
    pub fn with_offsets(&self, offsets: Offsets) -> Crash3d {
        Crash3d {
            offsets,
            ..self.clone()
        }
    }

    /// The crash's world, at rest and placed at first contact ([`CrashWorld::new`]).
    pub fn world(&self, options: &WorldOptions) -> CrashWorld {
        CrashWorld::new(
            &self.bullet,
            self.target.as_ref(),
            self.impact_speed_mps,
            self.offsets,
            options,
            self.drivetrains,
        )
    }

    fn collision(&self) -> Collision {
        Collision {
            bullet_mass_kg: self.bullet.total_mass_kg(),
            target_mass_kg: self.target.as_ref().map(|t| t.total_mass_kg()),
            impact_speed_mps: self.impact_speed_mps,
        }
    }
}

/// Settings of a 3-D run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options3d {
    /// The world.
    pub world: WorldOptions,
    /// Trace sampling interval, s (the run's samples are interpolated onto this grid).
    pub sample_dt_s: f64,
    /// Trace length, s; `None` for max(0.3 s, 1.5 × pulse duration).
    pub duration_s: Option<f64>,
    /// Time step once the bodies move freely after separation, s (`None`: keep the crash
    /// step throughout).
    pub coarse_step_s: Option<f64>,
    /// Solver iterations per coarse step.
    pub coarse_iterations: usize,
    /// Whether the run keeps its trace and replay, or only its summary.
    pub capture: Capture,
}

/// What a 3-D run keeps beyond its summary and 3-D results.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Capture {
    /// The trace and the replay, resampled onto the trace grid (for `.rrd` files, reports and
    /// trace outputs).
    #[default]
    Full,
    /// The summary and the 3-D results only: [`Simulation3d::trace`] and
    /// [`Simulation3d::replay`] are `None`. The numbers are the same; the resampling onto the
    /// trace grid is skipped.
    SummaryOnly,
}

impl Default for Options3d {
    fn default() -> Self {
        Options3d {
            world: WorldOptions::default(),
            sample_dt_s: 2e-4,
            duration_s: None,
            coarse_step_s: Some(COARSE_STEP_S),
            coarse_iterations: COARSE_ITERATIONS,
            capture: Capture::Full,
        }
    }
}

impl Options3d {
    /// The 1-D-equivalent configuration: locked suspension, frictionless ground (no rolling
    /// resistance), gravity on.
    pub fn one_d_equivalent() -> Options3d {
        Options3d {
            world: WorldOptions {
                suspension: Suspension::Locked,
                ..WorldOptions::default()
            },
            ..Options3d::default()
        }
    }
}

/// The 3-D results beyond the [`Summary`] (interchange version 2 fields and their details).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Results3d {
    /// Signed vertical component of the contact force on the target when its magnitude peaks,
    /// N (+: up).
    pub vertical_force_target_n: f64,
    /// Signed bullet pitch of largest magnitude from the attitude at first contact, degrees
    /// (+: nose down).
    pub pitch_bullet_deg: f64,
    /// Signed target pitch of largest magnitude, degrees (+: nose down).
    pub pitch_target_deg: f64,
    /// Bullet pitch at first contact relative to its attitude at rest, degrees (+: nose down;
    /// the brake dive of pre-impact braking).
    pub pitch_bullet_at_contact_deg: f64,
    /// One bumper riding over the other, or `None`.
    #[serde(rename = "override")]
    pub override_event: Option<Override>,
    /// When the faces' overlap fell to zero during contact, s (`None`: it did not).
    pub overlap_lost_s: Option<f64>,
    /// Deepest interpenetration of the body shapes, m.
    pub max_body_penetration_m: f64,
    /// The face friction coefficient used.
    pub face_friction: f64,
}

/// The result of a 3-D run.
#[derive(Debug, Clone)]
pub struct Simulation3d {
    /// Headline results (the 1-D fields plus the 3-D ones).
    pub summary: Summary,
    /// The 3-D results beyond the summary.
    pub results: Results3d,
    /// The 1-D channels plus the 3-D channels (`crash_recorder::channels`); `None` when the
    /// options asked for [`Capture::SummaryOnly`].
    pub trace: Option<Trace>,
    /// Bodies and contact per trace sample; `None` when the options asked for
    /// [`Capture::SummaryOnly`].
    pub replay: Option<Replay>,
    /// Steps taken at the crash step and at the coarse step after separation.
    pub steps: [usize; 2],
    /// The deepest deformation the bumper law was loaded to while the bumpers were engaged, m
    /// (`max_deformation_m` is the geometric one, which grows on after an override).
    pub law_max_deformation_m: f64,
}

impl Simulation3d {
    /// The JSON of the run: the summary's fields and the 3-D results.
    pub fn to_json(&self) -> String {
        let mut value = serde_json::to_value(&self.summary).expect("summary serialises");
        let extra = serde_json::to_value(&self.results).expect("results serialise");
        if let (Some(map), serde_json::Value::Object(more)) = (value.as_object_mut(), extra) {
            map.extend(more);
        }
        serde_json::to_string_pretty(&value).expect("JSON serialises")
    }
}

/// The overlap-area scaling assumption in words.
pub fn area_scaling_assumption_text() -> String {
    "ASSUMPTION: the bumper force is the measured QS law scaled by the face overlap area relative to the measured orientation; the QS curve was measured in one orientation only and this scaling is not validated by the paper".to_string()
}

/// The statement printed whenever overlap-area scaling is used, with the fraction.
pub fn area_scaling_assumption(fraction: f64) -> String {
    format!(
        "{} (overlap fraction {fraction:.3})",
        area_scaling_assumption_text()
    )
}

/// Below this departure from 1 an overlap counts as exactly the measured one.
const MATCHED_TOLERANCE: f64 = 1e-9;

/// Runs `crash` with `law` in the 3-D world. `rule` says how the law follows the orientation.
///
/// A case that names no URDF gets the shipped vehicles closest in mass; in the 1-D-equivalent
/// configuration (locked suspension, frictionless ground) the 3-D run gives the paper's model's
/// ΔVs:
///
/// ```
/// use fender_core::model::{simulate, Collision, SimOptions};
/// use fender_core::{shipped_path, Case, Inputs, ShippedFiles};
/// use fender_world::{simulate_3d, Crash3d, Options3d, OrientationRule};
///
/// const FILES: ShippedFiles = ShippedFiles(&[
///     (
///         "case.toml",
///         "[bullet]\nmass_kg = 2453\nimpact_speed_mps = 1.7\n\
///          [target]\nmass_kg = 977\n\
///          [bumper_system]\ncurve = \"curve.csv\"\nrestitution = 0.5\n",
///     ),
///     ("curve.csv", "deformation_m,force_n\n0,0\n0.05,40000\n0.15,90000\n"),
/// ]);
/// let inputs = Inputs::with_shipped(FILES);
/// let case = Case::load(&inputs, &shipped_path("case.toml"))?;
/// let law = case.law_with(&inputs, None)?;
/// let crash = Crash3d::from_case(&inputs, &case)?;
/// assert!(crash.notes.iter().any(|n| n.contains("using the shipped")));
/// let rule = OrientationRule::for_case(&inputs, &case)?;
/// let three = simulate_3d(&crash, &law, &rule, &Options3d::one_d_equivalent())?.summary;
/// let one = simulate(&Collision::from_case(&case), &law, &SimOptions::default())?.summary;
/// let relative = (three.delta_v_target_mps - one.delta_v_target_mps) / one.delta_v_target_mps;
/// assert!(relative.abs() < 0.01, "ΔV_T differs by {relative}");
/// # Ok::<(), fender_core::Error>(())
/// ```
///
/// # Errors
///
/// A solver error when the crash cannot be run to separation (no contact, or the law cannot
/// follow the orientation), or an input error from the orientation rule's curve set.
pub fn simulate_3d(
    crash: &Crash3d,
    law: &BumperLaw,
    rule: &OrientationRule,
    options: &Options3d,
) -> Result<Simulation3d> {
    let mut world = crash.world(&options.world);
    let (law, scale, area_fraction, mut warnings) = law_for_orientation(crash, law, rule, &world)?;
    let settings = StepSettings {
        scale,
        face_friction: crash.face_friction(),
        sample_dt_s: options.sample_dt_s,
        duration_s: options.duration_s,
        coarse: options
            .coarse_step_s
            .map(|step| (step, options.coarse_iterations)),
        missed: world.offset_overlap_m.0 <= 0.0 || world.offset_overlap_m.1 <= 0.0,
        reference_overlap_m2: world.reference_overlap_area_m2,
    };
    let record = run_steps(&mut world, &law, &settings)?;
    warnings.extend(crash.notes.iter().cloned());
    let mut sim = summarise(
        crash,
        &law,
        &settings,
        &world,
        record,
        warnings,
        options.capture,
    );
    sim.summary.overlap_fraction = Some(area_fraction);
    Ok(sim)
}

/// The law at the crash's orientation, its force scale and the assumptions it makes.
fn law_for_orientation(
    crash: &Crash3d,
    law: &BumperLaw,
    rule: &OrientationRule,
    world: &CrashWorld,
) -> Result<(BumperLaw, f64, f64, Vec<String>)> {
    // The orientation of the crash is that of the design ride heights and the offsets (the
    // few-tenths-of-a-millimetre settling of the suspension does not change the system).
    let (offset_width, offset_height) = world.offset_overlap_m;
    let area_fraction = offset_width * offset_height / world.reference_overlap_area_m2;
    let width_fraction = offset_width / world.reference_overlap_width_m;
    let mut warnings = Vec::new();
    let offset_given = crash.offsets.vertical_m != 0.0 || crash.offsets.lateral_m != 0.0;
    let (law, scale) = match rule {
        OrientationRule::AreaScaling => {
            if offset_given || (area_fraction - 1.0).abs() > MATCHED_TOLERANCE {
                warnings.push(area_scaling_assumption(area_fraction));
                (law.clone(), area_fraction)
            } else {
                (law.clone(), 1.0)
            }
        }
        OrientationRule::CurveSet(set) => {
            let (l, warning) = set.law_at(crash.offsets.vertical_m, law.rule())?;
            warnings.extend(warning);
            warnings.push(format!(
                "law interpolated from the curve set {} at vertical offset {:.3} m",
                set.path.display(),
                crash.offsets.vertical_m
            ));
            if (width_fraction - 1.0).abs() > MATCHED_TOLERANCE {
                warnings.push(format!(
                    "ASSUMPTION: the lateral offset is handled by scaling the law with the face overlap width (fraction {width_fraction:.3}); this is not validated by the paper"
                ));
                (l, width_fraction)
            } else {
                (l, 1.0)
            }
        }
    };
    if !scale.is_finite() {
        return Err(Error::Solver(format!(
            "the bumper overlap cannot be computed at vertical offset {} m, lateral offset {} m",
            crash.offsets.vertical_m, crash.offsets.lateral_m
        )));
    }
    if offset_width <= 0.0 {
        return Err(Error::Solver(format!(
            "the bumpers do not overlap sideways at lateral offset {:.3} m: the vehicles miss each other",
            crash.offsets.lateral_m
        )));
    }
    if offset_height <= 0.0 {
        warnings.push(format!(
            "the bumpers miss each other at vertical offset {:.3} m: the {} bumper rides over and the bodies meet",
            crash.offsets.vertical_m,
            if crash.offsets.vertical_m > 0.0 { "bullet's" } else { "target's" }
        ));
    }
    Ok((law, scale.max(0.0), area_fraction, warnings))
}

/// The summary, the 3-D results and (as `capture` asks) the trace and the replay of a finished
/// step phase.
fn summarise(
    crash: &Crash3d,
    law: &BumperLaw,
    settings: &StepSettings,
    world: &CrashWorld,
    record: StepRecord,
    mut warnings: Vec<String>,
    capture: Capture,
) -> Simulation3d {
    let (t_sep, v_bullet_sep, v_target_sep) = record.separation;
    let (d_max, t_dmax, force_at_dmax) = record.max_deformation;
    warnings.extend(law.range_warning(d_max));
    if let Some(o) = &record.override_event {
        warnings.push(format!(
            "override at {:.1} ms: the {}'s bumper rides over (bumpers {:+.1} cm apart in height); the bodies carry the rest of the crash with a stiff contact",
            o.time_s * 1e3,
            o.rider,
            o.offset_m * 1e2
        ));
    }
    let overhang = bumper_overhang(&crash.bullet, BumperFace::Front)
        + crash
            .target
            .as_ref()
            .map_or(f64::INFINITY, |t| bumper_overhang(t, BumperFace::Rear));
    if d_max > overhang {
        warnings.push(format!(
            "deformation {:.1} mm exceeds the bumpers' overhang beyond the bodies ({:.1} mm); the bodies then meet through a stiff contact, not a crush law",
            d_max * 1e3,
            overhang * 1e3
        ));
    }
    let angles = record.recorder.extreme_angles();
    let peak = |i: usize| angles[i].abs();
    let first_contact = FirstContact {
        model: "3d",
        impact_speed_mps: crash.impact_speed_mps,
        barrier: world.barrier,
        initial_velocity_mps: record.initial_velocity,
        separation_velocity_mps: [v_bullet_sep, v_target_sep],
        pulse_duration_s: t_sep,
        max_deformation_m: d_max,
        common_velocity_time_s: t_dmax,
        force_at_max_deformation_n: force_at_dmax,
        peak_force_n: record.peak_force_n,
        time_to_peak_force_s: record.peak_force_time_s,
        peak_accel_mps2: record.peak_accel,
        law_scale: settings.scale,
        energy_available_eq6_j: crash.collision().energy_available(),
        ledger: record.ledger,
        warnings,
    };
    let summary = Summary {
        peak_pitch_bullet_deg: Some(peak(0)),
        peak_pitch_target_deg: Some(peak(1)),
        peak_yaw_bullet_deg: Some(peak(2)),
        peak_yaw_target_deg: Some(peak(3)),
        peak_vertical_force_n: Some(record.recorder.extreme_vertical_force().abs()),
        ..Summary::of_first_contact(law, first_contact)
    };
    let results = Results3d {
        vertical_force_target_n: record.recorder.extreme_vertical_force(),
        pitch_bullet_deg: angles[0],
        pitch_target_deg: angles[1],
        pitch_bullet_at_contact_deg: world.bullet_dive_rad.to_degrees(),
        override_event: record.override_event,
        overlap_lost_s: record.overlap_lost_s,
        max_body_penetration_m: record.max_body_penetration_m,
        face_friction: settings.face_friction,
    };
    let (trace, replay) = match capture {
        Capture::Full => {
            let grid = record.recorder.resample(settings.sample_dt_s);
            let replay = grid.replay(
                &crash.bullet,
                crash.target.as_ref(),
                crash.offsets.vertical_m,
                world,
            );
            (Some(grid.trace()), Some(replay))
        }
        Capture::SummaryOnly => (None, None),
    };
    Simulation3d {
        summary,
        results,
        trace,
        replay,
        steps: record.steps,
        law_max_deformation_m: record.law_max_deformation_m,
    }
}

/// How far a bumper face sticks out beyond the body box, m.
fn bumper_overhang(vehicle: &Vehicle, face: BumperFace) -> f64 {
    let b = &vehicle.body;
    match face {
        BumperFace::Front => {
            vehicle.front_bumper.face_x_m() - (b.center_m[0] + b.half_extents_m[0])
        }
        BumperFace::Rear => (b.center_m[0] - b.half_extents_m[0]) - vehicle.rear_bumper.face_x_m(),
    }
    .max(0.0)
}
