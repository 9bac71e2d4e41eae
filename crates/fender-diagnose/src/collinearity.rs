//! Whether the crash was collinear. The paper's model and every effect in the vocabulary move
//! the vehicles along one line, without rotation. Two kinds of unmapped sensor show a crash that
//! was not:
//! - a lateral accelerometer whose velocity change over the contact is a large fraction of its
//!   vehicle's change along x (an oblique impact);
//! - a yaw-rate sensor whose change over the contact shows the impulse acting far off the
//!   vehicle's centre of gravity (an offset, yawing impact);
//! - a left and a right longitudinal accelerometer of one vehicle whose velocity changes differ
//!   by as much as such a yaw gives, when the recording has no yaw-rate sensor.
//!
//! A misfit is then physics outside the vocabulary, and no effect is named.

use super::observation::{ChannelKind, Observation};
use super::prediction_test::{Measures, UnfittedChannel};
use fender_core::recording::SensorAxis;
use fender_core::Role;
use serde::Serialize;

/// The largest angle between a vehicle's velocity change and the x axis for which the crash
/// still counts as collinear, degrees. At 18.2° the cosine is 0.95: a one-dimensional model then
/// misses 5 % of the impulse, the size of misfit that is gross in any channel
/// (`GROSS_MISFIT` in the selection). Set from that argument, not from a recording.
pub const OBLIQUE_LIMIT_DEG: f64 = 18.2;
/// The largest share of the contact point's velocity change that rotation may add for the crash
/// to count as collinear. An impulse J along x acting e from the centre of gravity changes the
/// contact point's velocity by J/M·(1 + e²/k²), k the yaw radius of gyration; the
/// one-dimensional model, which has no rotation, then misstates the vehicle's effective mass by
/// e²/k². 5 %, the same share as [`OBLIQUE_LIMIT_DEG`]'s; set from that argument, not from a
/// recording.
pub const ECCENTRIC_LIMIT: f64 = 0.05;
/// Vehicle length assumed when the recording's header states none, m (a mid-size car).
pub const ASSUMED_LENGTH_M: f64 = 4.5;
/// Lateral spacing assumed between a left and a right longitudinal accelerometer of one
/// vehicle, m. Neither EV5 nor ISO-MME states where a sensor sits; the sills and the ends of the
/// rear-seat crossmember, where such pairs are mounted, are 1.0–1.4 m apart in a passenger car.
pub const ASSUMED_SIDE_SPACING_M: f64 = 1.2;
/// Span after separation over which a yaw rate is averaged, s.
const YAW_SPAN_S: f64 = 0.01;
/// Pre-impact record used to take out a sensor's zero offset, s.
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

/// The yaw one yaw-rate sensor saw over the contact.
#[derive(Debug, Clone, Serialize)]
pub struct YawMotion {
    /// The source channel.
    pub channel: String,
    /// The vehicle it is on.
    pub vehicle: &'static str,
    /// Its yaw and what it says of the impulse's lever arm.
    #[serde(flatten)]
    pub rotation: Rotation,
}

/// The yaw a left and a right longitudinal accelerometer of one vehicle show between them: a
/// point at lateral position y reads a_x − ψ̈·y, so their velocity changes differ by Δω·spacing.
#[derive(Debug, Clone, Serialize)]
pub struct SideMotion {
    /// The left sensor.
    pub left: String,
    /// The right sensor.
    pub right: String,
    /// The vehicle they are on.
    pub vehicle: &'static str,
    /// The left sensor's velocity change along x from first contact to separation, m/s.
    pub delta_v_left_mps: f64,
    /// The right sensor's, m/s.
    pub delta_v_right_mps: f64,
    /// Their spacing across the vehicle, m ([`ASSUMED_SIDE_SPACING_M`]).
    pub spacing_assumed_m: f64,
    /// The yaw and what it says of the impulse's lever arm.
    pub rotation: Rotation,
}

/// What a yaw-rate change over the contact says of where the impulse acted.
#[derive(Debug, Clone, Serialize)]
pub struct Rotation {
    /// The yaw rate's change from first contact to separation, rad/s (signed).
    pub delta_yaw_rate_radps: f64,
    /// The vehicle's velocity change along x over the same span, m/s (signed).
    pub delta_v_longitudinal_mps: f64,
    /// The vehicle length the radius of gyration is taken from, m.
    pub vehicle_length_m: f64,
    /// True when the length is [`ASSUMED_LENGTH_M`], the header stating none.
    pub length_assumed: bool,
    /// The yaw radius of gyration assumed, m: length/√12, that of a uniform body of the
    /// vehicle's length.
    pub radius_of_gyration_m: f64,
    /// How far from the centre of gravity the impulse acted, m: |Δω|·k²/|ΔV|.
    pub lever_arm_m: f64,
    /// The share of the contact point's velocity change that rotation added: (lever arm / k)².
    pub rotation_share: f64,
}

impl Rotation {
    /// The rotation of a vehicle `length` long (`None`: not stated) whose yaw rate changed by
    /// `delta_yaw_rate_radps` while its velocity along x changed by `delta_v_longitudinal_mps`.
    fn new(delta_yaw_rate_radps: f64, delta_v_longitudinal_mps: f64, length: Option<f64>) -> Self {
        let vehicle_length_m = length.unwrap_or(ASSUMED_LENGTH_M);
        let k = vehicle_length_m / 12f64.sqrt();
        let lever_arm_m = delta_yaw_rate_radps.abs() * k * k
            / delta_v_longitudinal_mps.abs().max(f64::MIN_POSITIVE);
        Rotation {
            delta_yaw_rate_radps,
            delta_v_longitudinal_mps,
            vehicle_length_m,
            length_assumed: length.is_none(),
            radius_of_gyration_m: k,
            lever_arm_m,
            rotation_share: (lever_arm_m / k).powi(2),
        }
    }

    /// The explanation's words from "the impulse acted" on, beyond `limit` (a share).
    fn words(&self, limit: f64) -> String {
        let length = if self.length_assumed {
            format!("an assumed length of {:.1} m", self.vehicle_length_m)
        } else {
            format!("its length of {:.2} m", self.vehicle_length_m)
        };
        format!(
            "With a yaw radius of gyration of {:.2} m (from {length}), the impulse acted {:.2} m from the centre of gravity and rotation added {:.0} % to the contact point's velocity change, above the {:.0} % within which a one-dimensional model holds: an offset, yawing impact that the one-dimensional vocabulary cannot describe, so no effect of it is named.",
            self.radius_of_gyration_m,
            self.lever_arm_m,
            100.0 * self.rotation_share,
            100.0 * limit
        )
    }
}

/// The collinearity check of one diagnosis (JSON `collinearity`).
#[derive(Debug, Clone, Serialize)]
pub struct Collinearity {
    /// [`OBLIQUE_LIMIT_DEG`].
    pub limit_deg: f64,
    /// Every lateral accelerometer read.
    pub lateral: Vec<LateralMotion>,
    /// [`ECCENTRIC_LIMIT`].
    pub rotation_share_limit: f64,
    /// Every yaw-rate sensor read.
    pub yaw: Vec<YawMotion>,
    /// Every left and right pair of longitudinal accelerometers read.
    pub sides: Vec<SideMotion>,
    /// False when any of them exceeds its limit.
    pub collinear: bool,
}

impl Collinearity {
    /// The check of the lateral accelerometers and yaw-rate sensors among `unfitted` against the
    /// observation; `None` when the recording has neither, usable, on either vehicle.
    pub fn assess(obs: &Observation, unfitted: &[UnfittedChannel]) -> Option<Self> {
        let lateral: Vec<LateralMotion> = unfitted
            .iter()
            .filter(|c| c.measures == Measures::OffAxis && c.source.axis == SensorAxis::Lateral)
            .filter_map(|c| lateral_motion(obs, c))
            .collect();
        let yaw: Vec<YawMotion> = unfitted
            .iter()
            .filter(|c| c.measures == Measures::Rotation && c.source.axis == SensorAxis::Vertical)
            .filter_map(|c| yaw_motion(obs, c))
            .collect();
        let longitudinal: Vec<&UnfittedChannel> = unfitted
            .iter()
            .filter(|c| c.measures == Measures::BodyLongitudinal)
            .collect();
        let mut sides = Vec::new();
        for (i, a) in longitudinal.iter().enumerate() {
            for b in &longitudinal[i + 1..] {
                let pair = match left_and_right(&a.source.location, &b.source.location) {
                    Some(true) if a.vehicle == b.vehicle => (a, b),
                    Some(false) if a.vehicle == b.vehicle => (b, a),
                    _ => continue,
                };
                sides.extend(side_motion(obs, pair.0, pair.1));
            }
        }
        if lateral.is_empty() && yaw.is_empty() && sides.is_empty() {
            return None;
        }
        let collinear = lateral.iter().all(|m| m.angle_deg <= OBLIQUE_LIMIT_DEG)
            && yaw
                .iter()
                .all(|m| m.rotation.rotation_share <= ECCENTRIC_LIMIT)
            && sides
                .iter()
                .all(|m| m.rotation.rotation_share <= ECCENTRIC_LIMIT);
        Some(Collinearity {
            limit_deg: OBLIQUE_LIMIT_DEG,
            lateral,
            rotation_share_limit: ECCENTRIC_LIMIT,
            yaw,
            sides,
            collinear,
        })
    }

    /// One sentence for the explanation when the crash was not collinear: on the lateral
    /// accelerometer furthest beyond its limit, else on the yaw-rate sensor, else on the pair of
    /// left and right accelerometers.
    pub fn words(&self) -> Option<String> {
        if self.collinear {
            return None;
        }
        let oblique = self
            .lateral
            .iter()
            .filter(|m| m.angle_deg > self.limit_deg)
            .max_by(|a, b| a.angle_deg.total_cmp(&b.angle_deg));
        let limit = self.rotation_share_limit;
        let yawing = most_eccentric(&self.yaw, |m| &m.rotation, limit);
        let sides = most_eccentric(&self.sides, |m| &m.rotation, limit);
        match (oblique, yawing, sides) {
            (Some(m), _, _) => Some(m.words(self.limit_deg)),
            (None, Some(m), _) => Some(m.words(limit)),
            (None, None, Some(m)) => Some(m.words(limit)),
            (None, None, None) => None,
        }
    }
}

impl LateralMotion {
    /// The explanation's sentence on this sensor, beyond `limit_deg`.
    fn words(&self, limit_deg: f64) -> String {
        format!(
            " The crash was not collinear: {} on the {} changed velocity by {:.2} m/s across x against {:.2} m/s along it during the contact ({:.0}° from x, above the {:.1}° within which a one-dimensional model holds to 5 %), an oblique or yawing impact that the one-dimensional vocabulary cannot describe, so no effect of it is named.",
            self.channel,
            self.vehicle,
            self.delta_v_lateral_mps.abs(),
            self.delta_v_longitudinal_mps.abs(),
            self.angle_deg,
            limit_deg
        )
    }
}

impl YawMotion {
    /// The explanation's sentence on this sensor, beyond `limit` (a share).
    fn words(&self, limit: f64) -> String {
        let r = &self.rotation;
        format!(
            " The crash was not collinear: {} on the {} changed its yaw rate by {:.1}°/s during the contact against a velocity change of {:.2} m/s along x. {}",
            self.channel,
            self.vehicle,
            r.delta_yaw_rate_radps.abs().to_degrees(),
            r.delta_v_longitudinal_mps.abs(),
            r.words(limit)
        )
    }
}

impl SideMotion {
    /// The explanation's sentence on this pair, beyond `limit` (a share).
    fn words(&self, limit: f64) -> String {
        let r = &self.rotation;
        format!(
            " The crash was not collinear: on the {}, {} and {} changed velocity along x by {:.2} and {:.2} m/s during the contact (the vehicle by {:.2} m/s). Taken {:.1} m apart (the file gives no spacing), that is a yaw-rate change of {:.1}°/s. {}",
            self.vehicle,
            self.left,
            self.right,
            self.delta_v_left_mps,
            self.delta_v_right_mps,
            r.delta_v_longitudinal_mps,
            self.spacing_assumed_m,
            r.delta_yaw_rate_radps.abs().to_degrees(),
            r.words(limit)
        )
    }
}

/// Of `motions`, the one whose rotation (`rotation`) adds the largest share beyond `limit`.
fn most_eccentric<T>(motions: &[T], rotation: impl Fn(&T) -> &Rotation, limit: f64) -> Option<&T> {
    let share = |m: &T| rotation(m).rotation_share;
    motions
        .iter()
        .filter(|m| share(m) > limit)
        .max_by(|a, b| share(a).total_cmp(&share(b)))
}

/// An unmapped channel over the contact, in the comparison band: its samples, their times, its
/// sampling interval and its zero offset from the pre-impact record.
struct OverContact<'a> {
    x: &'a [f64],
    times: Vec<f64>,
    dt_s: f64,
    offset: f64,
    offset_removed: bool,
}

impl<'a> OverContact<'a> {
    /// `c`'s record; `None` when it is not valid over the whole contact (first contact to
    /// `obs`'s separation).
    fn of(obs: &Observation, c: &'a UnfittedChannel) -> Option<Self> {
        let s = &c.source;
        let band = c.band.as_ref()?;
        let (first, last, x) = (band.first, band.last, &band.values);
        let times: Vec<f64> = (0..x.len())
            .map(|k| s.start_s + (first + k) as f64 * s.dt_s)
            .collect();
        if times[0] > 0.0 || times[last - first] < obs.separation_s {
            return None;
        }
        let before: Vec<f64> = (0..x.len())
            .filter(|&k| times[k] < 0.0 && times[k] >= -OFFSET_SPAN_S)
            .map(|k| x[k])
            .collect();
        let offset_removed = before.len() >= OFFSET_MIN_SAMPLES;
        let offset = if offset_removed {
            before.iter().sum::<f64>() / before.len() as f64
        } else {
            0.0
        };
        Some(OverContact {
            x,
            times,
            dt_s: s.dt_s,
            offset,
            offset_removed,
        })
    }

    /// Its velocity change, offset removed, from first contact to `obs`'s separation, m/s.
    fn delta_v(&self, obs: &Observation) -> f64 {
        (0..self.x.len())
            .filter(|&k| self.times[k] >= 0.0 && self.times[k] <= obs.separation_s)
            .map(|k| (self.x[k] - self.offset) * self.dt_s)
            .sum()
    }
}

/// The yaw-rate change of `c` over the contact, and what it says of the impulse's lever arm;
/// `None` when the channel is not valid over the whole contact.
fn yaw_motion(obs: &Observation, c: &UnfittedChannel) -> Option<YawMotion> {
    let r = OverContact::of(obs, c)?;
    // The rate just after separation, averaged over the next few milliseconds (the vehicle
    // then spins freely, so its rate holds while the structure's ringing averages out).
    let after: Vec<f64> = (0..r.x.len())
        .filter(|&k| r.times[k] >= obs.separation_s && r.times[k] <= obs.separation_s + YAW_SPAN_S)
        .map(|k| r.x[k])
        .collect();
    if after.is_empty() {
        return None;
    }
    let delta_yaw_rate_radps = after.iter().sum::<f64>() / after.len() as f64 - r.offset;
    Some(YawMotion {
        channel: c.source.label.clone(),
        vehicle: c.vehicle.name(),
        rotation: Rotation::new(
            delta_yaw_rate_radps,
            longitudinal_delta_v(obs, c.vehicle),
            c.source.vehicle_length_m,
        ),
    })
}

/// Whether location codes `a` and `b` name the two sides of one place: of equal length, they
/// differ in one character only, `L` in one and `R` in the other (EV5's `FLLR` and `FLRR`;
/// an ISO 13499 code's side `LE` or `RI` in the first fine location is read as `L` or `R`).
/// `Some(true)` when `a` is the left one.
fn left_and_right(a: &str, b: &str) -> Option<bool> {
    if a.len() != b.len() {
        return None;
    }
    let mut differing = a.chars().zip(b.chars()).filter(|(x, y)| x != y);
    match (differing.next(), differing.next()) {
        (Some(('L', 'R')), None) => Some(true),
        (Some(('R', 'L')), None) => Some(false),
        _ => None,
    }
}

/// The yaw that `left` and `right`, longitudinal accelerometers of one vehicle, show between
/// them over the contact; `None` when either is not valid over the whole contact.
fn side_motion(
    obs: &Observation,
    left: &UnfittedChannel,
    right: &UnfittedChannel,
) -> Option<SideMotion> {
    let delta_v_left_mps = OverContact::of(obs, left)?.delta_v(obs);
    let delta_v_right_mps = OverContact::of(obs, right)?.delta_v(obs);
    // a_left − a_right = −ψ̈·(y_left − y_right): the yaw acceleration integrates to Δω.
    let delta_yaw_rate_radps = (delta_v_right_mps - delta_v_left_mps) / ASSUMED_SIDE_SPACING_M;
    Some(SideMotion {
        left: left.source.label.clone(),
        right: right.source.label.clone(),
        vehicle: left.vehicle.name(),
        delta_v_left_mps,
        delta_v_right_mps,
        spacing_assumed_m: ASSUMED_SIDE_SPACING_M,
        rotation: Rotation::new(
            delta_yaw_rate_radps,
            longitudinal_delta_v(obs, left.vehicle),
            left.source.vehicle_length_m,
        ),
    })
}

/// The velocity changes of `c` and of its vehicle along x, from first contact to separation;
/// `None` when the channel is not valid over the whole contact.
fn lateral_motion(obs: &Observation, c: &UnfittedChannel) -> Option<LateralMotion> {
    let s = &c.source;
    let record = OverContact::of(obs, c)?;
    let delta_v_lateral_mps = record.delta_v(obs);
    let offset_removed = record.offset_removed;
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
fn longitudinal_delta_v(obs: &Observation, vehicle: Role) -> f64 {
    let kind = match vehicle {
        Role::Bullet => ChannelKind::BulletAccel,
        Role::Target => ChannelKind::TargetAccel,
    };
    let span = obs.contact_index..=obs.separation_index().min(obs.len - 1);
    if let Some(a) = obs
        .channel(kind)
        .filter(|a| span.clone().all(|i| a.valid[i]))
    {
        return span.map(|i| a.values[i] * obs.dt_s).sum();
    }
    let mass = match vehicle {
        Role::Bullet => obs.bullet_mass_kg,
        Role::Target => obs.target_mass_kg.unwrap_or(f64::INFINITY),
    };
    let impulse: f64 = span.map(|i| obs.force_n[i] * obs.dt_s).sum();
    match vehicle {
        Role::Bullet => -impulse / mass,
        Role::Target => impulse / mass,
    }
}
