//! The prediction test: channels of the recording that no fit uses (an engine accelerometer, a
//! redundant or vertical body accelerometer) are predicted by the paper's model and by the
//! diagnosed model, each compared only inside the span its sensor is declared valid. A model that
//! names the right physics predicts what it never saw better than the paper's model.

use super::augmented_model::{Prediction, Vehicle};
use super::measurement::{COMPARISON_CFC, FILTER_GUARD_S};
use crate::case::Case;
use crate::recording::ev5;
use crate::recording::{cfc_filter, to_si, Cfc, RecordingFormat};
use serde::Serialize;

/// Which part of a vehicle an unfitted accelerometer measures, and along which axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measures {
    /// The longitudinal acceleration of the instrumented body (a redundant sensor).
    BodyLongitudinal,
    /// The longitudinal acceleration of the engine, ahead of the body's accelerometer.
    EngineLongitudinal,
    /// A vertical or lateral acceleration: a longitudinal model predicts none.
    OffAxis,
}

/// A recorded channel that no fit used, on its own time base (time zero at first contact).
#[derive(Debug, Clone)]
pub struct UnfittedChannel {
    /// Source label, e.g. `95: TOP OF ENGINE X`.
    pub label: String,
    /// The vehicle it is on.
    pub vehicle: Vehicle,
    /// What it measures.
    pub measures: Measures,
    /// Time of the first sample, s.
    pub start_s: f64,
    /// Sampling interval, s.
    pub dt_s: f64,
    /// Values, m/s², in the interchange sign convention of the vehicle's accelerometer.
    pub values: Vec<f64>,
    /// The span its sensor is declared valid, s.
    pub valid_s: [f64; 2],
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
fn predicted(p: &Prediction, vehicle: Vehicle, m: Measures) -> Option<&[f64]> {
    match (vehicle, m) {
        (_, Measures::OffAxis) => None,
        (Vehicle::Bullet, Measures::BodyLongitudinal) => Some(&p.bullet_accel_mps2),
        (Vehicle::Target, Measures::BodyLongitudinal) => Some(&p.target_accel_mps2),
        (Vehicle::Bullet, Measures::EngineLongitudinal) => Some(&p.bullet_other_accel_mps2),
        (Vehicle::Target, Measures::EngineLongitudinal) => Some(&p.target_other_accel_mps2),
    }
}

/// Predicts each of `channels` with the paper's model (`paper`) and the diagnosed model
/// (`diagnosed`), both on the comparison time base (`start_s`, `dt_s`). The channel goes through
/// the recording's class (`recording_cfc`) and the comparison band, as the fitted channels did,
/// and is compared only inside its validity window less the filter's settling time.
pub fn test(
    channels: &[UnfittedChannel],
    paper: &Prediction,
    diagnosed: &Prediction,
    time_base_s: (f64, f64),
    recording_cfc: Option<Cfc>,
) -> Vec<PredictionTest> {
    let (start_s, dt_s) = time_base_s;
    channels
        .iter()
        .filter_map(|c| {
            let first = ((c.valid_s[0] - c.start_s) / c.dt_s).ceil().max(0.0) as usize;
            let last = (((c.valid_s[1] - c.start_s) / c.dt_s).floor() as usize)
                .min(c.values.len().checked_sub(1)?);
            if last <= first + 10 {
                return None;
            }
            let mut x = c.values[first..=last].to_vec();
            for class in recording_cfc.into_iter().chain([COMPARISON_CFC]) {
                if class.supports(c.dt_s) {
                    x = cfc_filter(&x, c.dt_s, class);
                }
            }
            let t0 = c.start_s + first as f64 * c.dt_s + FILTER_GUARD_S;
            let t1 = c.start_s + last as f64 * c.dt_s - FILTER_GUARD_S;
            let n = paper.bullet_accel_mps2.len();
            let samples: Vec<(usize, f64)> = (0..n)
                .filter_map(|i| {
                    let t = start_s + i as f64 * dt_s;
                    if t < t0.max(0.0) || t > t1 {
                        return None;
                    }
                    let j = ((t - c.start_s) / c.dt_s).round() as usize;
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
                channel: c.label.clone(),
                measures: c.measures,
                compared_s: [
                    start_s + samples[0].0 as f64 * dt_s,
                    start_s + samples[samples.len() - 1].0 as f64 * dt_s,
                ],
                rms_paper_model: a,
                rms_diagnosed_model: b,
                diagnosed_predicts_better: (c.measures != Measures::OffAxis).then_some(b < a),
            })
        })
        .collect()
}

/// The accelerometers on the vehicles' structure that an EV5 recording's header lists and the
/// case's channel mapping does not use, with the validity span the header declares (the whole
/// record when it declares none). Engine channels (location `ENGN`) measure the engine; other
/// X channels the body; Y and Z channels are off-axis. A channel whose file is missing or
/// unreadable is left out. Other formats give none.
pub fn unfitted_channels(case: &Case) -> Vec<UnfittedChannel> {
    let Some(spec) = case.recording.as_ref() else {
        return Vec::new();
    };
    if spec.format != RecordingFormat::Ev5 {
        return Vec::new();
    }
    let Ok(header) = ev5::read_header(&spec.file) else {
        return Vec::new();
    };
    let mapped: Vec<u32> = spec
        .channels
        .values()
        .flat_map(|m| m.numbers.iter().copied())
        .collect();
    let vehicle_of = |number: u32| match number {
        1 => Some(Vehicle::Bullet),
        2 if case.target_mass().is_some() => Some(Vehicle::Target),
        _ => None,
    };
    header
        .channels
        .iter()
        .filter(|c| {
            c.sensor_type == "AC" && c.occupant == "NA" && !mapped.contains(&c.source.number)
        })
        .filter_map(|c| {
            let vehicle = vehicle_of(c.vehicle)?;
            let factor = to_si(&c.source.unit)
                .filter(|u| u.si_unit == "m/s^2")?
                .factor;
            if !ev5::channel_file(&header.path, c.source.number).exists() {
                return None;
            }
            let data = ev5::read_channel(&header, &c.source).ok()?;
            let measures = match (c.location.as_str(), c.axis.chars().next()) {
                (_, Some('Y' | 'Z')) => Measures::OffAxis,
                ("ENGN", _) => Measures::EngineLongitudinal,
                _ => Measures::BodyLongitudinal,
            };
            let start_s = data.start_s - spec.contact_time_s;
            let end_s = start_s + (data.values.len() - 1) as f64 * data.dt_s;
            let valid_s = c
                .valid_window_s(data.dt_s)
                .map(|[a, b]| [a.max(start_s), b.min(end_s)])
                .unwrap_or([start_s, end_s]);
            Some(UnfittedChannel {
                label: format!("{}: {}", c.source.number, c.source.description),
                vehicle,
                measures,
                start_s,
                dt_s: data.dt_s,
                values: data.values.iter().map(|v| v * factor).collect(),
                valid_s,
            })
        })
        .collect()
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
    Some(format!(
        "Of the {} longitudinal channels no fit used, the diagnosed model predicts {better} better than the paper's model ({}).",
        predicted.len(),
        list.join("; ")
    ))
}
