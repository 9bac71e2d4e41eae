//! Sensor lag: a recorded channel may run behind (or ahead of) the crash it measures.
//!
//! A data-acquisition system's anti-aliasing filters, a string potentiometer's mechanics or a
//! load cell's amplifier delay a channel by a fraction of a millisecond to about one; the
//! recording's time zero itself is known only to a sample or so. Against low-noise channels
//! that lag misfits by many noise floors, and no crash physics explains it. So every model's
//! prediction is aligned, channel by channel, by the shift within ±[`MAX_LAG_S`] that fits that
//! channel best, found on the samples the model is fitted to (held-out samples are never used).
//! A velocity integrated from an accelerometer takes that accelerometer's lag. The lag is a
//! parameter of the measurement model, fitted the same way for `none` and for every candidate,
//! so it favours none of them.
//!
//! ±1 ms was chosen on development seeds, against 0 and 2 ms, and fixed before any set that
//! reports it was generated: with 2 ms the fits used the lag to stand in for physics (a common 2 ms shift
//! of force and accelerations against the deformation mimicked a gradual fracture); with none,
//! recordings whose sensors lag by a fraction of a millisecond were `unexplained`.

use super::augmented_model::Prediction;
use super::observation::{ChannelKind, Observation};
use super::residual::Subset;

/// Largest lag fitted, s.
pub const MAX_LAG_S: f64 = 0.001;
/// Most samples a lag is fitted on.
const MAX_LAG_SAMPLES: usize = 600;

/// `x` delayed by `lag` samples (fractional, either sign), held at its ends.
fn shifted(x: &[f64], lag: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return x.to_vec();
    }
    let last = (n - 1) as f64;
    (0..n)
        .map(|i| {
            // t ≥ 0, so truncation is its floor (without a call to floor per sample).
            let t = (i as f64 - lag).clamp(0.0, last);
            let j = (t as usize).min(n - 2);
            let f = t - j as f64;
            x[j] * (1.0 - f) + x[j + 1] * f
        })
        .collect()
}

/// The lag, in samples, by which the recorded channel `kind` best matches `model` delayed by it:
/// the best whole-sample shift, refined by the parabola through it and its neighbours.
fn fitted_lag(obs: &Observation, pred: &Prediction, kind: ChannelKind, subset: Subset) -> f64 {
    let Some(c) = obs.channel(kind) else {
        return 0.0;
    };
    let model = kind.of(pred);
    let reach = (MAX_LAG_S / obs.dt_s).floor() as isize;
    if reach < 1 {
        return 0.0;
    }
    let stride = obs.len.div_ceil(MAX_LAG_SAMPLES).max(1);
    let samples: Vec<usize> = (0..obs.len)
        .step_by(stride)
        .filter(|&i| obs.compared(c, pred, i) && subset.is_none_or(|f| f.holds(i)))
        .collect();
    if samples.is_empty() {
        return 0.0;
    }
    let last = obs.len as isize - 1;
    let cost = |k: isize| -> f64 {
        samples
            .iter()
            .map(|&i| {
                let j = (i as isize - k).clamp(0, last) as usize;
                (model[j] - c.values[i]).powi(2)
            })
            .sum()
    };
    let costs: Vec<f64> = (-reach..=reach).map(cost).collect();
    let best = costs
        .iter()
        .enumerate()
        .fold(0, |b, (i, &v)| if v < costs[b] { i } else { b });
    let k = best as f64 - reach as f64;
    if best == 0 || best + 1 == costs.len() {
        return k;
    }
    let (a, b, d) = (costs[best - 1], costs[best], costs[best + 1]);
    let curvature = a - 2.0 * b + d;
    if curvature > 0.0 {
        k + (0.5 * (a - d) / curvature).clamp(-0.5, 0.5)
    } else {
        k
    }
}

/// Aligns `pred` with the recording: each recorded channel's model counterpart is delayed by the
/// channel's fitted lag (fitted on `subset`); the lags, s, are recorded in the prediction.
pub fn align(obs: &Observation, pred: &mut Prediction, subset: Subset) {
    let lag = |kind| fitted_lag(obs, pred, kind, subset);
    let force = lag(ChannelKind::ImpactForce);
    let bullet = lag(ChannelKind::BulletAccel);
    let target = lag(ChannelKind::TargetAccel);
    let deformation = lag(ChannelKind::Deformation);
    let apply = |x: &mut Vec<f64>, k: f64| {
        if k != 0.0 {
            *x = shifted(x, k);
        }
    };
    apply(&mut pred.force_n, force);
    apply(&mut pred.bullet_accel_mps2, bullet);
    apply(&mut pred.bullet_velocity_mps, bullet);
    apply(&mut pred.target_accel_mps2, target);
    apply(&mut pred.target_velocity_mps, target);
    apply(&mut pred.deformation_m, deformation);
    pred.sensor_lags_s = [
        (ChannelKind::ImpactForce, force),
        (ChannelKind::BulletAccel, bullet),
        (ChannelKind::TargetAccel, target),
        (ChannelKind::Deformation, deformation),
    ]
    .into_iter()
    .filter(|(kind, _)| obs.channel(*kind).is_some())
    .map(|(kind, k)| (kind.name(), k * obs.dt_s))
    .collect();
}

#[cfg(test)]
mod tests {
    use super::shifted;

    /// A shift by a whole number of samples moves the samples; a fractional one interpolates;
    /// the ends are held.
    #[test]
    fn shifting_delays_by_whole_and_fractional_samples() {
        let x: Vec<f64> = (0..10).map(f64::from).collect();
        assert_eq!(shifted(&x, 2.0)[5], 3.0);
        assert!((shifted(&x, 0.5)[5] - 4.5).abs() < 1e-12);
        assert!((shifted(&x, -1.25)[5] - 6.25).abs() < 1e-12);
        assert_eq!(shifted(&x, 3.0)[0], 0.0);
        assert_eq!(shifted(&x, -3.0)[9], 9.0);
    }
}
