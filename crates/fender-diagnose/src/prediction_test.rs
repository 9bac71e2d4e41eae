//! The prediction test: channels of the recording that no fit uses (an engine accelerometer, a
//! redundant or vertical body accelerometer) are predicted by the paper's model and by the
//! diagnosed model, each compared only inside the span its sensor is declared valid. A model that
//! names the right physics predicts what it never saw better than the paper's model.

use super::augmented_model::Prediction;
use super::measurement_model::{COMPARISON_CFC, FILTER_GUARD_S};
use fender_core::recording::{
    cfc_filter, unmapped_sensors, SensorAxis, SensorQuantity, UnmappedSensor,
};
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Result;
use fender_core::Role;
use serde::Serialize;

/// What an unfitted sensor measures: which part of the vehicle, along which axis, or rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Measures {
    /// The longitudinal acceleration of the instrumented body (a redundant sensor).
    BodyLongitudinal,
    /// The longitudinal acceleration of the engine, ahead of the body's accelerometer.
    EngineLongitudinal,
    /// A vertical or lateral acceleration: a longitudinal model predicts none.
    OffAxis,
    /// An angular rate: a one-dimensional model predicts no rotation. Not predicted; the
    /// collinearity check reads the yaw rates.
    Rotation,
}

/// A recorded channel that no fit used, and what it measures.
#[derive(Debug, Clone)]
pub struct UnfittedChannel {
    /// The channel as read (SI units, the recording's class, time zero at first contact).
    pub source: UnmappedSensor,
    /// The vehicle it is on.
    pub vehicle: Role,
    /// What it measures.
    pub measures: Measures,
    /// Its valid samples in the comparison band, filtered once when the channel is read.
    pub band: Option<Band>,
}

/// A channel's valid span (first and last sample of its record) and its samples there, filtered
/// to the comparison band.
#[derive(Debug, Clone)]
pub struct Band {
    /// First valid sample.
    pub first: usize,
    /// Last valid sample.
    pub last: usize,
    /// The samples `first..=last`, in the comparison band.
    pub values: Vec<f64>,
}

/// The prediction test of one unfitted channel (JSON `prediction_test`).
#[derive(Debug, Clone, Serialize)]
pub struct PredictionTest {
    /// The source channel.
    pub channel: String,
    /// What it measures.
    pub measures: Measures,
    /// The span compared, s (inside the declared validity, less the filter's settling).
    pub compared_s: [f64; 2],
    /// Normalised rms of the paper's model's prediction (the channel's peak magnitude as scale).
    pub rms_paper_model: f64,
    /// Normalised rms of the diagnosed model's prediction.
    pub rms_diagnosed_model: f64,
    /// True when the diagnosed model predicts the channel better; `null` for an off-axis channel
    /// that neither model predicts.
    pub diagnosed_predicts_better: Option<bool>,
}

/// What `p` predicts for an accelerometer measuring `m` on `vehicle`.
fn predicted(p: &Prediction, vehicle: Role, m: Measures) -> Option<&[f64]> {
    match (vehicle, m) {
        (_, Measures::OffAxis | Measures::Rotation) => None,
        (Role::Bullet, Measures::BodyLongitudinal) => Some(&p.bullet_accel_mps2),
        (Role::Target, Measures::BodyLongitudinal) => Some(&p.target_accel_mps2),
        (Role::Bullet, Measures::EngineLongitudinal) => Some(&p.bullet_other_accel_mps2),
        (Role::Target, Measures::EngineLongitudinal) => Some(&p.target_other_accel_mps2),
    }
}

/// The valid span of `c` and its samples there filtered to the comparison band, as the fitted
/// channels were; `None` when fewer than a dozen are valid.
fn in_comparison_band(c: &UnmappedSensor) -> Option<Band> {
    let first = ((c.valid_s[0] - c.start_s) / c.dt_s).ceil().max(0.0) as usize;
    let last = (((c.valid_s[1] - c.start_s) / c.dt_s).floor().max(0.0) as usize)
        .min(c.values.len().checked_sub(1)?);
    if last <= first + 10 {
        return None;
    }
    let mut x = c.values[first..=last].to_vec();
    if COMPARISON_CFC.supports(c.dt_s) {
        x = cfc_filter(&x, c.dt_s, COMPARISON_CFC);
    }
    Some(Band {
        first,
        last,
        values: x,
    })
}

/// Predicts each of `channels` with the paper's model (`paper`) and the diagnosed model
/// (`diagnosed`), both on the comparison time base (`start_s`, `dt_s`). The channel is compared
/// in the comparison band, as the fitted channels were, and only inside its validity window
/// less the filter's settling time.
pub fn test(
    channels: &[UnfittedChannel],
    paper: &Prediction,
    diagnosed: &Prediction,
    time_base_s: (f64, f64),
) -> Vec<PredictionTest> {
    channels
        .iter()
        .filter_map(|c| test_channel(c, paper, diagnosed, time_base_s))
        .collect()
}

/// [`test`] of one channel; `None` for an angular rate, or a channel with too few valid samples
/// on the time base.
pub fn test_channel(
    c: &UnfittedChannel,
    paper: &Prediction,
    diagnosed: &Prediction,
    time_base_s: (f64, f64),
) -> Option<PredictionTest> {
    let (start_s, dt_s) = time_base_s;
    if c.measures == Measures::Rotation {
        return None;
    }
    let band = c.band.as_ref()?;
    let (first, last, x) = (band.first, band.last, &band.values);
    let source = &c.source;
    let t0 = source.start_s + first as f64 * source.dt_s + FILTER_GUARD_S;
    let t1 = source.start_s + last as f64 * source.dt_s - FILTER_GUARD_S;
    let n = paper.bullet_accel_mps2.len();
    let samples: Vec<(usize, f64)> = (0..n)
        .filter_map(|i| {
            let t = start_s + i as f64 * dt_s;
            if t < t0.max(0.0) || t > t1 {
                return None;
            }
            let j = ((t - source.start_s) / source.dt_s).round() as usize;
            x.get(j.checked_sub(first)?).map(|&v| (i, v))
        })
        .collect();
    if samples.len() < 10 {
        return None;
    }
    let scale = samples
        .iter()
        .fold(0.0f64, |m, (_, v)| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let rms = |p: Option<&[f64]>| {
        let ms = samples
            .iter()
            .map(|&(i, v)| ((p.map_or(0.0, |p| p[i]) - v) / scale).powi(2))
            .sum::<f64>()
            / samples.len() as f64;
        ms.sqrt()
    };
    let a = rms(predicted(paper, c.vehicle, c.measures));
    let b = rms(predicted(diagnosed, c.vehicle, c.measures));
    Some(PredictionTest {
        channel: source.label.clone(),
        measures: c.measures,
        compared_s: [
            start_s + samples[0].0 as f64 * dt_s,
            start_s + samples[samples.len() - 1].0 as f64 * dt_s,
        ],
        rms_paper_model: a,
        rms_diagnosed_model: b,
        diagnosed_predicts_better: (c.measures != Measures::OffAxis).then_some(b < a),
    })
}

/// The structure sensors of the case's recording that its channel mapping leaves out
/// ([`fender_core::recording::unmapped_sensors`]), on the bullet (vehicle 1) or the target
/// (vehicle 2), with what each measures: engine accelerometers (location `ENGN`) the engine,
/// other x accelerometers the body, y and z ones off-axis motion, angular-rate sensors
/// rotation. Also the lines of the channels that could not be read, with why.
pub fn unfitted_channels(
    inputs: &Inputs,
    case: &Case,
) -> Result<(Vec<UnfittedChannel>, Vec<String>)> {
    let Some(spec) = case.recording.as_ref() else {
        return Ok((Vec::new(), Vec::new()));
    };
    let unmapped = unmapped_sensors(inputs, spec)?;
    let channels = unmapped
        .channels
        .into_iter()
        .filter_map(|source| {
            let vehicle = match source.vehicle {
                1 => Role::Bullet,
                2 if case.target_mass().is_some() => Role::Target,
                _ => return None,
            };
            let measures = match (source.quantity, source.axis, source.location.as_str()) {
                (SensorQuantity::AngularRate, _, _) => Measures::Rotation,
                (_, SensorAxis::Lateral | SensorAxis::Vertical, _) => Measures::OffAxis,
                (_, SensorAxis::Longitudinal, "ENGN") => Measures::EngineLongitudinal,
                (_, SensorAxis::Longitudinal, _) => Measures::BodyLongitudinal,
            };
            Some(UnfittedChannel {
                band: in_comparison_band(&source),
                source,
                vehicle,
                measures,
            })
        })
        .collect();
    Ok((channels, unmapped.skipped))
}

/// One sentence on the prediction test for the explanation, `None` when nothing was predicted.
pub fn words(tests: &[PredictionTest]) -> Option<String> {
    let predicted: Vec<&PredictionTest> = tests
        .iter()
        .filter(|t| t.diagnosed_predicts_better.is_some())
        .collect();
    if predicted.is_empty() {
        return None;
    }
    let better = predicted
        .iter()
        .filter(|t| t.diagnosed_predicts_better == Some(true))
        .count();
    let list: Vec<String> = predicted
        .iter()
        .map(|t| {
            format!(
                "{} {:.3} against {:.3}",
                t.channel, t.rms_diagnosed_model, t.rms_paper_model
            )
        })
        .collect();
    let channels = match predicted.len() {
        1 => "the 1 longitudinal channel".to_string(),
        n => format!("the {n} longitudinal channels"),
    };
    Some(format!(
        "Of {channels} no fit used, the diagnosed model predicts {better} better than the paper's model ({}).",
        list.join("; ")
    ))
}
