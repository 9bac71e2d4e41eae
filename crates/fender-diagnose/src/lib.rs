//! Diagnosis: compare the paper's model with a recording, locate where they differ, name the
//! physics the model left out, add it, fit it, and report how much the fit improved.
//!
//! The parts, one private module each (their items are re-exported below where the crate's
//! users need them): `observation` (the recording with scales and noise floors),
//! `augmented_model` (the paper's model plus optional blocks), `residual` (normalisation and
//! location), `evidence` (the recording's internal consistency), `effect` and [`effects`] (the
//! candidate library), `fit` (Levenberg-Marquardt, multi-start, parameter uncertainties),
//! `select` (BIC, adequacy, held-out validation, pairs and the three verdicts), `materiality`
//! (whether an adequate effect changes what a reconstruction reports), `misfit` (what an
//! unexplained residual looks like), `measurement_model` (the sensors' conventions),
//! `prediction_test` (the channels no fit uses, predicted), `confirmation` (a part an effect
//! moves on its own, observed by its own accelerometer), `collinearity` (whether the crash was
//! collinear), `sensor_lag` (each channel's lag) and `diagnosis` (the result, its JSON and the
//! explanation).

mod answer_check;
mod augmented_model;
mod circularity;
mod collinearity;
mod confirmation;
mod curve_floor;
mod diagnosis;
mod effect;
pub mod effects;
mod evidence;
mod fit;
mod materiality;
mod measurement_model;
mod misfit;
mod observation;
mod prediction_test;
mod residual;
mod select;
mod sensor_lag;

pub use answer_check::ENERGY_TOLERANCE;
pub use augmented_model::{
    AugmentedModel, ContactFigures, Prediction, SecondMass, Stack, TireForce, VehicleBlocks,
};
pub use circularity::{circularity, Circularity};
pub use collinearity::{
    Collinearity, LateralMotion, Rotation, SideMotion, YawMotion, ASSUMED_LENGTH_M,
    ASSUMED_SIDE_SPACING_M, ECCENTRIC_LIMIT, OBLIQUE_LIMIT_DEG,
};
pub use diagnosis::{Adequacy, Candidate, ChannelFigures, Diagnosis, FitFigures, NamedEffect};
pub use effect::EffectId;
pub use fit::predict;
pub use materiality::Materiality;
pub use measurement_model::{ClippedChannel, DeformationConvention, MeasurementModel};
pub use misfit::Misfit;
pub use prediction_test::{Measures, PredictionTest};
pub use select::{HeldOut, HeldOutChannel, Verdict};

use augmented_model::ContactBlocks;
use effect::Context;
use fender_core::recording::Recording;
use fender_core::Case;
use fender_core::Inputs;
use fender_core::{Error, Result};
use observation::Observation;
use rayon::prelude::*;

/// Diagnoses a case against its recording (the case must have `[recording]`), reading the
/// recording through `inputs`.
///
/// Against a recording made by the paper's model itself, the paper's model leaves a residual
/// of a thousandth of the channels' scale:
///
/// ```
/// use fender_core::model::{simulate, Collision, SimOptions};
/// use fender_core::recording::recording_csv_text;
/// use fender_core::{names, Case, Inputs};
/// use fender_diagnose::diagnose_case;
///
/// let dir = tempfile::tempdir()?;
/// let curve = "deformation_m,force_n\n0,0\n0.05,40000\n0.15,90000\n";
/// std::fs::write(dir.path().join("curve.csv"), curve)?;
/// let case_text = "[bullet]\nmass_kg = 1500\nimpact_speed_mps = 2.0\n\
///                  [target]\nmass_kg = 1200\n\
///                  [bumper_system]\ncurve = \"curve.csv\"\nrestitution = 0.5\n";
/// let case = Case::parse(&dir.path().join("test.toml"), case_text)?;
/// let inputs = Inputs::new();
/// let law = case.law_with(&inputs, None)?;
/// let trace = simulate(&Collision::from_case(&case), &law, &SimOptions::default())?.trace;
/// assert!(trace.values(names::TARGET_ACCEL).is_some());
/// std::fs::write(dir.path().join("rec.csv"), recording_csv_text(&trace))?;
/// std::fs::write(
///     dir.path().join("test.toml"),
///     format!("{case_text}[recording]\nfile = \"rec.csv\"\n"),
/// )?;
/// let case = Case::load(&inputs, &dir.path().join("test.toml"))?;
/// let d = diagnose_case(&inputs, &case)?;
/// assert!(d.fit.rms_before < 0.01, "{}", d.explanation);
/// assert!(d.fit.rms_after <= d.fit.rms_before);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
///
/// An input error when the case has no recording or a file cannot be read, or as [`diagnose`].
pub fn diagnose_case(inputs: &Inputs, case: &Case) -> Result<Diagnosis> {
    let recording = fender_core::recording::load_recording(
        inputs,
        case.require_recording("to diagnose against")?,
    )?;
    diagnose(inputs, case, &recording)
}

/// The restitution the rebound line starts from when neither the case nor Eq. 8 gives one.
pub const UNMEASURED_RESTITUTION_START: f64 = 0.5;

/// Everything a diagnosis compares against: the prepared recording, the paper's model, its
/// prediction and the recording's internal-consistency figures.
pub struct Prepared {
    /// The recording, prepared.
    pub observation: Observation,
    /// The paper's model.
    pub baseline: AugmentedModel,
    /// Its prediction on the comparison time base.
    pub baseline_prediction: augmented_model::Prediction,
    /// The recording's internal consistency.
    pub evidence: evidence::Evidence,
    /// The recording's channels that no fit uses (the `prediction_test` module).
    pub unfitted: Vec<prediction_test::UnfittedChannel>,
    /// Declared channels that could not be read for the prediction test, with why.
    pub unfitted_skipped: Vec<String>,
    /// Whether the crash was collinear, from the lateral accelerometers among `unfitted`.
    pub collinearity: Option<Collinearity>,
}

impl Prepared {
    /// Prepares `recording`, the case's, for `case`; reads the case's curve and the recording's
    /// channels that no fit uses through `inputs`.
    ///
    /// # Errors
    ///
    /// An input error when the recording lacks what the comparison needs or the case's law cannot
    /// be built; a solver error when the paper's model gives no finite force.
    pub fn new(inputs: &Inputs, case: &Case, recording: &Recording) -> Result<Self> {
        let mut observation = Observation::new(case, &recording.trace, &recording.validity)?;
        let (unfitted, unfitted_skipped) = prediction_test::unfitted_channels(inputs, case)?;
        let collinearity = Collinearity::assess(&observation, &unfitted);
        // Eq. 8 gives no restitution when the recording's velocities at separation do not part
        // (an accelerometer offset integrates into them): the rebound line then starts from
        // a neutral value that every fit refines, rather than refusing the recording.
        let law = case
            .law_with(inputs, observation.restitution)
            .or_else(|e| {
                if observation.restitution.is_some() {
                    return Err(e);
                }
                observation.restitution_unmeasured = true;
                case.law_with(inputs, Some(UNMEASURED_RESTITUTION_START))
            })?;
        let baseline = AugmentedModel {
            law,
            impact_speed_mps: case.bullet.impact_speed_mps,
            bullet: VehicleBlocks::rigid(case.bullet.mass_kg),
            target: case.target_mass().map(VehicleBlocks::rigid),
            contact: ContactBlocks::default(),
        };
        let evidence = evidence::gather(&observation, &baseline.law);
        let mut baseline_prediction = baseline.predict(
            observation.start_s,
            observation.dt_s,
            observation.len,
            &observation.model_filters,
        );
        if baseline_prediction.force_n.iter().any(|f| !f.is_finite()) {
            return Err(Error::Solver(format!(
                "the paper's model of case {} did not produce a finite force; check the QS curve and impact speed",
                case.name
            )));
        }
        answer_check::check_reported(&case.path, "paper's model", &baseline, &baseline_prediction)?;
        // The QS curve's own scatter is noise to every gate, not physics left out.
        let floors = curve_floor::channel_floors(&observation, &baseline, &baseline_prediction);
        observation.add_curve_floor(&floors, curve_floor::scatter_n(baseline.law.compression()));
        // The curve floor compares the model with itself; the recording is compared after the
        // sensors' lags.
        sensor_lag::align(&observation, &mut baseline_prediction, None);
        Ok(Prepared {
            observation,
            baseline,
            baseline_prediction,
            evidence,
            unfitted,
            unfitted_skipped,
            collinearity,
        })
    }

    /// The context the effects and the fit read.
    pub fn context(&self) -> Context<'_> {
        Context {
            observation: &self.observation,
            baseline: &self.baseline,
            baseline_prediction: &self.baseline_prediction,
            evidence: &self.evidence,
            collinearity: self.collinearity.as_ref(),
            unfitted: &self.unfitted,
            fitted_mass: None,
        }
    }
}

/// The answer check of the models the diagnosis reports: the refined paper's model and the
/// chosen (or best partial) model ([`answer_check`]).
fn check_reported_models(
    ctx: &Context,
    case: &Case,
    library: &[Box<dyn effect::Effect>],
    selection: &select::Selection,
) -> Result<()> {
    let model_of = |effect: &dyn effect::Effect, f: &fit::Fit| {
        let x: Vec<f64> = f.values.iter().copied().chain(f.restitution).collect();
        fit::augmented(ctx, effect, &x)
    };
    let none = &selection.none;
    if let Some(paper) = library.iter().find(|e| e.id() == EffectId::None) {
        answer_check::check_reported(
            &case.path,
            "refined paper's model",
            &model_of(paper.as_ref(), none),
            &none.prediction,
        )?;
    }
    if let Some(s) = &selection.chosen {
        let chosen = select::effect_of(ctx, library, s);
        let effect = chosen.effect();
        let label = match effect.vehicle() {
            Some(v) => format!("fitted {} ({}) model", effect.name(), v.name()),
            None => format!("fitted {} model", effect.name()),
        };
        answer_check::check_reported(
            &case.path,
            &label,
            &model_of(effect, &s.fit),
            &s.fit.prediction,
        )?;
    }
    Ok(())
}

/// Diagnoses `case` against `recording`, the case's, and predicts the recording's channels that
/// no fit uses (the `prediction_test` module); the case's files are read through `inputs`.
///
/// # Errors
///
/// As [`Prepared::new`].
pub fn diagnose(inputs: &Inputs, case: &Case, recording: &Recording) -> Result<Diagnosis> {
    let prepared = Prepared::new(inputs, case, recording)?;
    let ctx = prepared.context();
    let mut library = effects::library(&prepared.observation);
    library.insert(0, Box::new(effects::no_effect::NoEffect));
    let fits: Vec<fit::Fit> = library
        .par_iter()
        .map(|e| fit::fit_effect(&ctx, e.as_ref()))
        .collect();
    let selection = select::select(&ctx, &library, fits);
    check_reported_models(&ctx, case, &library, &selection)?;
    let mut d = diagnosis::build(&ctx, &library, selection);
    d.prediction_test =
        prediction_test::test(&prepared.unfitted, &d.baseline, &d.validated, d.time_base_s);
    d.prediction_skipped = prepared.unfitted_skipped.clone();
    if let Some(words) = prediction_test::words(&d.prediction_test) {
        d.explanation.push(' ');
        d.explanation.push_str(&words);
    }
    Ok(d)
}
