//! One sampled crash: the case with a point's input values applied, run by the 1-D or the 3-D
//! model (or reconstructed from a maximum deformation), reduced to the reported outputs.

use super::uncertainty_table::{self, Correlation, Input, Spec, Target};
use fender_core::bounds::check_1d;
use fender_core::law::{fit_segments, BumperLaw, PiecewiseLinear, QsMeasurement, ReboundRule};
use fender_core::model::reconstruct_with_resistance;
use fender_core::model::replay_1d;
use fender_core::model::{
    simulate_with_resistance, Collision, Resistance, SimOptions, Simulation, Summary,
};
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Replay;
use fender_core::Trace;
use fender_core::{Error, InputError, Result};
use fender_world::{
    simulate_3d_checked, Capture, Crash3d, Options3d, OrientationRule, OrientationSet,
};

/// The outputs every sample reports, by their interchange names.
pub const OUTPUTS: [&str; 13] = [
    "delta_v_target_mps",
    "delta_v_bullet_mps",
    "max_deformation_m",
    "peak_force_n",
    "mean_accel_target_g",
    "mean_accel_bullet_g",
    "peak_accel_target_g",
    "peak_accel_bullet_g",
    "pulse_duration_s",
    "time_to_peak_force_s",
    "restitution",
    "energy_absorbed_j",
    "impact_speed_mps",
];

/// Index of the target's ΔV in [`OUTPUTS`].
pub const DELTA_V_TARGET: usize = 0;
/// Index of the bullet's ΔV in [`OUTPUTS`].
pub const DELTA_V_BULLET: usize = 1;

/// One sample's outputs, in the order of [`OUTPUTS`].
pub type Outputs = [f64; OUTPUTS.len()];

/// Which model runs each sample.
#[derive(Debug, Clone)]
pub enum ModelRun {
    /// The paper's exact 1-D model.
    OneD,
    /// The 3-D rapier model, with its options and orientation rule.
    ThreeD {
        /// World and sampling options.
        options: Options3d,
        /// How the law follows the orientation.
        orientation: OrientationRule,
    },
}

/// Everything needed to run any sample of one analysis.
#[derive(Debug, Clone)]
pub struct Runner<'a> {
    /// The registry the case's files are read through (a 3-D sample reads its vehicles).
    files: &'a Inputs,
    case: Case,
    raw: toml::Table,
    inputs: Vec<Input>,
    correlations: Vec<Correlation>,
    curve: QsMeasurement,
    /// The two curves of the envelope (the case's at 0, the second at 1), interpolated at equal
    /// deformation as a two-member curve set.
    envelope: Option<OrientationSet>,
    rule: ReboundRule,
    fallback_restitution: Option<f64>,
    max_deformation_m: Option<f64>,
    model: ModelRun,
    /// Every sampled case key is one [`set_known_key`] sets directly (no re-parse of the case).
    direct: bool,
}

/// Sets the case field of a dotted key directly, for the keys sampled most (re-parsing the case
/// costs more than a 1-D run); false for any other key, which goes through the case file. Values
/// reach here only after the case's own checks accepted the distribution's extremes.
fn set_known_key(case: &mut Case, path: &[String], x: f64) -> bool {
    let [table, key] = path else {
        return false;
    };
    let field = match (table.as_str(), key.as_str()) {
        ("bullet", "mass_kg") => &mut case.bullet.mass_kg,
        ("bullet", "impact_speed_mps") => &mut case.bullet.impact_speed_mps,
        ("bullet", "vertical_offset_m") => &mut case.bullet.vertical_offset_m,
        ("bullet", "lateral_offset_m") => &mut case.bullet.lateral_offset_m,
        ("bullet", "brake_mu") => &mut case.bullet.brake_mu,
        ("bullet", "brake_onset_s") => &mut case.bullet.brake_onset_s,
        ("bullet", "rolling_resistance") => &mut case.bullet.rolling_resistance,
        ("target", "brake_mu") => &mut case.target.brake_mu,
        ("target", "rolling_resistance") => &mut case.target.rolling_resistance,
        ("bumper_system", "face_friction") => case.bumper_system.face_friction.get_or_insert(x),
        ("target", "mass_kg") if case.target.mass_kg.is_some() => {
            case.target.mass_kg.get_or_insert(x)
        }
        ("bumper_system", "restitution") => case.bumper_system.restitution.get_or_insert(x),
        _ => return false,
    };
    *field = x;
    true
}

/// A sampled case ready to run.
struct Sampled {
    case: Case,
    law: BumperLaw,
    max_deformation_m: Option<f64>,
}

impl Sampled {
    /// The 1-D run of the sample: reconstructed from its maximum deformation in reconstruct
    /// mode, else simulated at its impact speed; braking and rolling resistance as the case says.
    fn run_1d(&self, collision: &Collision, options: &SimOptions) -> Result<Simulation> {
        let resistance = Resistance::from_case(&self.case);
        let mut sim = match self.max_deformation_m {
            Some(d) => {
                reconstruct_with_resistance(collision, &resistance, &self.law, d, options)?
                    .simulation
            }
            None => simulate_with_resistance(collision, &resistance, &self.law, options)?,
        };
        // A reconstruction runs at the speed it found.
        let ran = collision.at_speed(sim.summary.impact_speed_mps);
        check_1d(
            &self.case.path,
            &ran,
            &resistance,
            &self.law,
            &mut sim.summary,
        )?;
        Ok(sim)
    }

    /// The 3-D run of the sample.
    fn run_3d(
        &self,
        files: &Inputs,
        options: &Options3d,
        orientation: &OrientationRule,
        capture: Capture,
    ) -> Result<fender_world::Simulation3d> {
        simulate_3d_checked(
            &Crash3d::from_case(files, &self.case)?,
            &self.law,
            orientation,
            &Options3d {
                capture,
                ..*options
            },
        )
    }
}

/// The reported outputs of a run, from its summary (pulse metrics as the models define them).
fn outputs(s: &Summary) -> Outputs {
    [
        s.delta_v_target_mps,
        s.delta_v_bullet_mps,
        s.max_deformation_m,
        s.peak_force_n,
        s.mean_accel_target_g,
        s.mean_accel_bullet_g,
        s.peak_accel_target_g,
        s.peak_accel_bullet_g,
        s.pulse_duration_s,
        s.time_to_peak_force_s,
        s.restitution,
        s.energy_absorbed_j,
        s.impact_speed_mps,
    ]
}

fn scaled(curve: &PiecewiseLinear, deformation: f64, force: f64) -> PiecewiseLinear {
    let points: Vec<(f64, f64)> = curve
        .points()
        .map(|(d, f)| (d * deformation, f * force))
        .collect();
    PiecewiseLinear::new(&points).expect("a positive scale keeps the deformations increasing")
}

impl<'a> Runner<'a> {
    /// Reads and checks the `[uncertainty]` table of `case` and prepares its runs (see
    /// [`Runner::new`]); the case's files are read through `files`.
    ///
    /// # Errors
    ///
    /// An input error when the case file cannot be re-read or its `[uncertainty]` table is
    /// invalid, or as [`Runner::new`].
    pub fn for_case(
        files: &'a Inputs,
        case: &Case,
        fallback_restitution: Option<f64>,
        max_deformation_m: Option<f64>,
        model: ModelRun,
    ) -> Result<Runner<'a>> {
        let raw: toml::Table = toml::from_str(&files.read_text(&case.path)?).map_err(|e| {
            InputError::new(
                &case.path,
                e.message().replace('\n', " "),
                "fix the TOML syntax",
            )
        })?;
        let spec = Spec::parse(case, &raw, max_deformation_m)?;
        Runner::new(
            files,
            case,
            raw,
            &spec,
            fallback_restitution,
            max_deformation_m,
            model,
        )
    }

    /// Prepares the runs of `spec` on `case`. `fallback_restitution` is the restitution to use
    /// when the case gives none (e.g. measured from its recording); `max_deformation_m` selects
    /// reconstruct mode. The case's files are read through `files`.
    ///
    /// # Errors
    ///
    /// An input error when the case's curve cannot be read or a sampled key cannot act on the
    /// model asked for (a restitution on the QS rebound branch, a curve key with an orientation
    /// curve set, reconstruct mode with the 3-D model).
    pub fn new(
        files: &'a Inputs,
        case: &Case,
        raw: toml::Table,
        spec: &Spec,
        fallback_restitution: Option<f64>,
        max_deformation_m: Option<f64>,
        model: ModelRun,
    ) -> Result<Runner<'a>> {
        let law = case.law_with(files, fallback_restitution)?;
        let curve = case.measurement(files)?;
        let envelope = match &spec.envelope_curve {
            Some(path) => {
                let mut second = QsMeasurement::read_csv(files, path)?;
                if let Some(n) = case.bumper_system.segments {
                    second.compression = fit_segments(&second.compression, n);
                }
                Some(OrientationSet {
                    path: path.clone(),
                    curves: vec![(0.0, curve.clone()), (1.0, second)],
                })
            }
            None => None,
        };
        for input in &spec.inputs {
            let restitution = matches!(&input.target, Target::CaseKey { path, .. }
                if path.len() == 2 && path[0] == "bumper_system" && path[1] == "restitution");
            if restitution && law.rule() == ReboundRule::QsBranch {
                return Err(uncertainty_table::key_error(
                    case,
                    &input.key,
                    "the case uses the QS rebound branch (rebound = \"qs\"), on which the restitution has no effect",
                    "remove the key, or use rebound = \"line\"",
                ));
            }
            let curve_key = matches!(
                input.target,
                Target::ForceScale | Target::DeformationScale | Target::CurveEnvelope
            );
            if let ModelRun::ThreeD { orientation, .. } = &model {
                if curve_key && matches!(orientation, OrientationRule::CurveSet(_)) {
                    return Err(uncertainty_table::key_error(
                        case,
                        &input.key,
                        "the 3-D run takes its law from the case's orientation curve set",
                        "remove bumper_system.orientations for this analysis, or the curve key",
                    ));
                }
            }
        }
        if max_deformation_m.is_some() && matches!(model, ModelRun::ThreeD { .. }) {
            return Err(InputError::new(
                &case.path,
                "--max-deformation (reconstruct mode) runs the 1-D model only",
                "use --model 1d, or sample bullet.impact_speed_mps with the 3-D model",
            )
            .into());
        }
        let direct = spec.inputs.iter().all(|i| match &i.target {
            Target::CaseKey { path, .. } => set_known_key(&mut case.clone(), path, 1.0),
            _ => true,
        });
        Ok(Runner {
            files,
            direct,
            case: case.clone(),
            raw,
            inputs: spec.inputs.clone(),
            correlations: spec.correlations.clone(),
            curve,
            envelope,
            rule: law.rule(),
            fallback_restitution,
            max_deformation_m,
            model,
        })
    }

    /// The case's name.
    pub fn case_name(&self) -> &str {
        &self.case.name
    }

    /// The inputs, in the order of a point's values.
    pub fn inputs(&self) -> &[Input] {
        &self.inputs
    }

    /// The declared correlations.
    pub fn correlations(&self) -> &[Correlation] {
        &self.correlations
    }

    /// `"1d"` or `"3d"`.
    pub fn model_name(&self) -> &'static str {
        match self.model {
            ModelRun::OneD => "1d",
            ModelRun::ThreeD { .. } => "3d",
        }
    }

    /// True in reconstruct mode.
    pub fn reconstructs(&self) -> bool {
        self.max_deformation_m.is_some()
    }

    /// The values of the inputs at a point of uniform numbers.
    pub fn values(&self, point: &[f64]) -> Vec<f64> {
        self.inputs
            .iter()
            .zip(point)
            .map(|(input, u)| input.distribution.quantile(*u))
            .collect()
    }

    fn sampled(&self, values: &[f64]) -> Result<Sampled> {
        let mut raw: Option<toml::Table> = None;
        let mut direct = self.case.clone();
        let (mut force, mut deformation, mut envelope) = (1.0, 1.0, None);
        let mut max_deformation_m = self.max_deformation_m;
        for (input, &x) in self.inputs.iter().zip(values) {
            match &input.target {
                Target::CaseKey { path, .. } if self.direct => {
                    set_known_key(&mut direct, path, x);
                }
                Target::CaseKey { path, integer } => uncertainty_table::set(
                    raw.get_or_insert_with(|| self.raw.clone()),
                    path,
                    uncertainty_table::toml_number(x, *integer),
                ),
                Target::ForceScale => force = x,
                Target::DeformationScale => deformation = x,
                Target::CurveEnvelope => envelope = Some(x),
                Target::MaxDeformation => max_deformation_m = Some(x),
            }
        }
        let case = match raw {
            Some(raw) => Case::parse(
                &self.case.path,
                &toml::to_string(&raw).expect("a TOML table serialises"),
            )?,
            None => direct,
        };
        let rule = match self.rule {
            ReboundRule::RestitutionLine { restitution } => ReboundRule::RestitutionLine {
                restitution: case
                    .bumper_system
                    .restitution
                    .or(self.fallback_restitution)
                    .unwrap_or(restitution),
            },
            ReboundRule::QsBranch => ReboundRule::QsBranch,
        };
        let blended;
        let (compression, rebound) = match (&self.envelope, envelope) {
            (Some(set), Some(w)) => {
                blended = set.law_at(w, rule)?.0;
                (blended.compression(), blended.qs_rebound())
            }
            _ => (&self.curve.compression, self.curve.rebound.as_ref()),
        };
        let law = BumperLaw::new(
            scaled(compression, deformation, force),
            rebound.map(|r| scaled(r, deformation, force)),
            rule,
        )
        .map_err(|e| InputError::new(&self.case.path, e, ""))?;
        Ok(Sampled {
            case,
            law,
            max_deformation_m,
        })
    }

    /// Runs the sample with input `values` and returns its outputs; an output that is not a
    /// finite number is an error.
    ///
    /// # Errors
    ///
    /// The sample's error from the model, or a solver error naming the output that is not finite.
    pub fn run(&self, values: &[f64]) -> Result<Outputs> {
        let outputs = self.run_model(values)?;
        match outputs.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(Error::Solver(format!(
                "the result `{}` is not a finite number; the draw lies outside what the model can compute",
                OUTPUTS[i]
            ))),
            None => Ok(outputs),
        }
    }

    fn run_model(&self, values: &[f64]) -> Result<Outputs> {
        let s = self.sampled(values)?;
        let collision = Collision::from_case(&s.case);
        match &self.model {
            ModelRun::OneD => {
                // The trace is not used: sample it coarsely.
                let options = SimOptions {
                    sample_dt_s: 0.05,
                    duration_s: None,
                };
                let sim = s.run_1d(&collision, &options)?;
                Ok(outputs(&sim.summary))
            }
            ModelRun::ThreeD {
                options,
                orientation,
            } => {
                let sim = s.run_3d(self.files, options, orientation, Capture::SummaryOnly)?;
                Ok(outputs(&sim.summary))
            }
        }
    }

    /// Runs the sample with input `values` in full, for viewing: its trace, replay and law.
    ///
    /// # Errors
    ///
    /// The sample's error from the model.
    pub fn run_for_view(&self, values: &[f64]) -> Result<(Trace, Replay, BumperLaw)> {
        let s = self.sampled(values)?;
        let collision = Collision::from_case(&s.case);
        match &self.model {
            ModelRun::OneD => {
                let options = SimOptions::default();
                let sim = s.run_1d(&collision, &options)?;
                let speed = sim.summary.impact_speed_mps;
                let replay = replay_1d(&sim, &collision.at_speed(speed));
                Ok((sim.trace, replay, s.law))
            }
            ModelRun::ThreeD {
                options,
                orientation,
            } => {
                let sim = s.run_3d(self.files, options, orientation, Capture::Full)?;
                let (trace, replay) = sim
                    .trace
                    .zip(sim.replay)
                    .expect("a fully captured run has its trace and replay");
                Ok((trace, replay, s.law))
            }
        }
    }
}

/// Adds the sample's input values to a run error, so that the failing draw can be reproduced.
pub fn in_sample(error: Error, index: usize, inputs: &[Input], values: &[f64]) -> Error {
    let drawn: Vec<String> = inputs
        .iter()
        .zip(values)
        .map(|(i, v)| format!("{} = {v}", i.key))
        .collect();
    Error::Solver(format!(
        "sample {index} ({}) failed: {error}",
        drawn.join(", ")
    ))
}
