//! Whether the crash was collinear. The paper's model and every effect in the vocabulary move
//! the vehicles along one line. A lateral accelerometer the case does not map, whose velocity
//! change over the contact is a large fraction of its vehicle's change along x, shows an oblique
//! or yawing impact: a misfit is then physics outside the vocabulary, and no effect is named.

use super::augmented_model::Vehicle;
use super::observation::{ChannelKind, Observation};
use super::prediction::{in_comparison_band, UnfittedChannel};
use crate::recording::SensorAxis;
use serde::Serialize;

/// The largest angle between a vehicle's velocity change and the x axis for which the crash
/// still counts as collinear, degrees. At 18.2° the cosine is 0.95: a one-dimensional model then
/// misses 5 % of the impulse, the size of misfit that is gross in any channel
/// ([`super::select::GROSS_MISFIT`]). Set from that argument, not from a recording.
pub const OBLIQUE_LIMIT_DEG: f64 = 18.2;
/// Pre-impact record used to take out a lateral sensor's zero offset, s.
const OFFSET_SPAN_S: f64 = 0.05;
/// Fewest pre-impact samples for an offset estimate.
const OFFSET_MIN_SAMPLES: usize = 20;

/// The velocity change one lateral accelerometer saw over the contact.
#[derive(Debug, Clone, Serialize)]
pub struct LateralMotion {
    /// The source channel.
    pub channel: String,
    /// The vehicle it is on.
    pub vehicle: &'static str,
    /// Its velocity change across x from first contact to separation, m/s (signed).
    pub delta_v_lateral_mps: f64,
    /// The vehicle's velocity change along x over the same span, m/s (signed).
    pub delta_v_longitudinal_mps: f64,
    /// The angle of the velocity change from the x axis, degrees (0 to 90).
    pub angle_deg: f64,
    /// True when the zero offset of its pre-impact record was taken out.
    pub offset_removed: bool,
}

/// The collinearity check of one diagnosis (JSON `collinearity`).
#[derive(Debug, Clone, Serialize)]
pub struct Collinearity {
    /// [`OBLIQUE_LIMIT_DEG`].
    pub limit_deg: f64,
    /// Every lateral accelerometer read.
    pub lateral: Vec<LateralMotion>,
    /// False when any of them exceeds the limit.
    pub collinear: bool,
}

impl Collinearity {
    /// The check of the lateral channels among `unfitted` against the observation; `None` when
    /// the recording has no usable lateral accelerometer on either vehicle.
    pub fn assess(obs: &Observation, unfitted: &[UnfittedChannel]) -> Option<Self> {
        let lateral: Vec<LateralMotion> = unfitted
            .iter()
            .filter(|c| c.source.axis == SensorAxis::Lateral)
            .filter_map(|c| lateral_motion(obs, c))
            .collect();
        if lateral.is_empty() {
            return None;
        }
        let collinear = lateral.iter().all(|m| m.angle_deg <= OBLIQUE_LIMIT_DEG);
        Some(Collinearity {
            limit_deg: OBLIQUE_LIMIT_DEG,
            lateral,
            collinear,
        })
    }

    /// One sentence for the explanation when the crash was not collinear.
    pub fn words(&self) -> Option<String> {
        let worst = self
            .lateral
            .iter()
            .max_by(|a, b| a.angle_deg.total_cmp(&b.angle_deg))?;
        (!self.collinear).then(|| {
            format!(
                " The crash was not collinear: {} on the {} changed velocity by {:.2} m/s across x against {:.2} m/s along it during the contact ({:.0}° from x, above the {:.1}° within which a one-dimensional model holds to 5 %), an oblique or yawing impact that the one-dimensional vocabulary cannot describe, so no effect of it is named.",
                worst.channel,
                worst.vehicle,
                worst.delta_v_lateral_mps.abs(),
                worst.delta_v_longitudinal_mps.abs(),
                worst.angle_deg,
                self.limit_deg
            )
        })
    }
}

/// The velocity changes of `c` and of its vehicle along x, from first contact to separation;
/// `None` when the channel is not valid over the whole contact.
fn lateral_motion(obs: &Observation, c: &UnfittedChannel) -> Option<LateralMotion> {
    let s = &c.source;
    let (first, last, x) = in_comparison_band(s)?;
    let time = |k: usize| s.start_s + (first + k) as f64 * s.dt_s;
    let contact_end = obs.separation_s;
    if time(0) > 0.0 || time(last - first) < contact_end {
        return None;
    }
    let before: Vec<f64> = (0..x.len())
        .filter(|&k| time(k) < 0.0 && time(k) >= -OFFSET_SPAN_S)
        .map(|k| x[k])
        .collect();
    let offset_removed = before.len() >= OFFSET_MIN_SAMPLES;
    let offset = if offset_removed {
        before.iter().sum::<f64>() / before.len() as f64
    } else {
        0.0
    };
    let delta_v_lateral_mps: f64 = (0..x.len())
        .filter(|&k| time(k) >= 0.0 && time(k) <= contact_end)
        .map(|k| (x[k] - offset) * s.dt_s)
        .sum();
    let delta_v_longitudinal_mps = longitudinal_delta_v(obs, c.vehicle);
    let angle_deg = delta_v_lateral_mps
        .abs()
        .atan2(delta_v_longitudinal_mps.abs())
        .to_degrees();
    Some(LateralMotion {
        channel: s.label.clone(),
        vehicle: c.vehicle.name(),
        delta_v_lateral_mps,
        delta_v_longitudinal_mps,
        angle_deg,
        offset_removed,
    })
}

/// The velocity change of `vehicle` along x over the contact: from its mapped accelerometer
/// when every sample of the contact is valid there, else from the impact force's impulse over its stated mass.
fn longitudinal_delta_v(obs: &Observation, vehicle: Vehicle) -> f64 {
    let kind = match vehicle {
        Vehicle::Bullet => ChannelKind::BulletAccel,
        Vehicle::Target => ChannelKind::TargetAccel,
    };
    let span = obs.contact_index..=obs.separation_index().min(obs.len - 1);
    if let Some(a) = obs
        .channel(kind)
        .filter(|a| span.clone().all(|i| a.valid[i]))
    {
        return span.map(|i| a.values[i] * obs.dt_s).sum();
    }
    let mass = match vehicle {
        Vehicle::Bullet => obs.bullet_mass_kg,
        Vehicle::Target => obs.target_mass_kg.unwrap_or(f64::INFINITY),
    };
    let impulse: f64 = span.map(|i| obs.force_n[i] * obs.dt_s).sum();
    match vehicle {
        Vehicle::Bullet => -impulse / mass,
        Vehicle::Target => impulse / mass,
    }
}
