//! `Observation`: the recording prepared for comparison — the impact force of Eq. 1 (or the
//! contact force; inferred from an accelerometer when there is none), both accelerations, the
//! deformation, the velocities of Eqs. 4 and 5, each with its normalisation scale, its noise
//! floor and its noise correlation time estimated from the recording itself, on a comparison
//! time base windowed to the crash (see [`super::measurement`]).

use super::augmented_model::{contact_index, Prediction};
use super::measurement_model::{
    clipped_mask, deformation_convention, ClippedChannel, DeformationConvention, MeasurementModel,
    AFTER_SEPARATION_KEPT_S, COMPARISON_CFC, COMPARISON_DT_S, FILTER_GUARD_S, PRE_IMPACT_KEPT_S,
};
use fender_core::recording::integrate;
use fender_core::recording::ChannelValidity;
use fender_core::recording::{cfc_filter, Cfc};
use fender_core::{median, Case};
use fender_core::{names, Trace};
use fender_core::{Error, Result};

/// The channels the diagnosis compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelKind {
    /// Impact force IF (Eq. 1 from the load cells, or the contact force), N.
    ImpactForce,
    /// Bullet acceleration, m/s².
    BulletAccel,
    /// Target acceleration, m/s².
    TargetAccel,
    /// Deformation χ, m.
    Deformation,
    /// Bullet velocity integrated from its accelerometer (Eq. 4), m/s.
    BulletVelocity,
    /// Target velocity integrated from its accelerometer (Eq. 5), m/s.
    TargetVelocity,
}

impl ChannelKind {
    /// Name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            ChannelKind::ImpactForce => "impact_force",
            ChannelKind::BulletAccel => "bullet_accel",
            ChannelKind::TargetAccel => "target_accel",
            ChannelKind::Deformation => "deformation",
            ChannelKind::BulletVelocity => "bullet_velocity",
            ChannelKind::TargetVelocity => "target_velocity",
        }
    }

    /// True for channels integrated from an accelerometer.
    pub fn is_integrated(self) -> bool {
        matches!(
            self,
            ChannelKind::BulletVelocity | ChannelKind::TargetVelocity
        )
    }

    /// The model's version of this channel.
    pub fn of(self, p: &Prediction) -> &[f64] {
        match self {
            ChannelKind::ImpactForce => &p.force_n,
            ChannelKind::BulletAccel => &p.bullet_accel_mps2,
            ChannelKind::TargetAccel => &p.target_accel_mps2,
            ChannelKind::Deformation => &p.deformation_m,
            ChannelKind::BulletVelocity => &p.bullet_velocity_mps,
            ChannelKind::TargetVelocity => &p.target_velocity_mps,
        }
    }
}

/// One recorded channel with its normalisation.
#[derive(Debug, Clone)]
pub struct ObservedChannel {
    /// Which channel.
    pub kind: ChannelKind,
    /// Recorded values on the comparison time base (band-filtered, decimated).
    pub values: Vec<f64>,
    /// Normalisation scale (peak magnitude during the crash; the impact speed for velocities).
    pub scale: f64,
    /// Noise floor: standard deviation of the channel's noise, in the channel's unit.
    pub noise: f64,
    /// Noise floor the adequacy test allows, in the channel's unit: the larger of `noise` and
    /// the scatter of the quiet tail after the last contact, when the record has one (a vehicle
    /// rolling after the crash can read noisier than at rest before it).
    pub adequacy_noise: f64,
    /// Samples compared (false: clipped, outside the sensor's declared span, after the first
    /// undefined sample of the accelerometer a velocity integrates, or outside the recorded
    /// contact for χ).
    pub valid: Vec<bool>,
    /// Number of valid samples.
    pub valid_count: usize,
    /// Compared only while the model's bumpers also touch (the deformation: the model's χ is a
    /// deformation only in contact).
    pub contact_only: bool,
    /// Correlation time of the channel's noise in samples (1 + 2·Σρ_k over the noise segment's
    /// initial positive autocorrelation sequence).
    pub correlation_samples: f64,
}

/// The recording, prepared.
#[derive(Debug, Clone)]
pub struct Observation {
    /// Time of the first sample, s.
    pub start_s: f64,
    /// Sampling interval of the comparison time base, s.
    pub dt_s: f64,
    /// Number of samples.
    pub len: usize,
    /// Index of first contact (t = 0).
    pub contact_index: usize,
    /// The channels present.
    pub channels: Vec<ObservedChannel>,
    /// The impact force the timing and the evidence use: measured (contact force or Eq. 1), or
    /// inferred from an accelerometer by Eqs. 2–3 when no force was recorded. N.
    pub force_n: Vec<f64>,
    /// True when `force_n` was measured (not inferred from an accelerometer).
    pub force_measured: bool,
    /// M_BP, kg, when IF is Eq. 1 from the load cells and the bullet's accelerometer
    /// (F_LC − M_BP·A_B, so that the accelerometer's own offset enters the force channel).
    pub eq1_plate_mass_kg: Option<f64>,
    /// Stated bullet mass, kg.
    pub bullet_mass_kg: f64,
    /// Stated target mass, kg; `None` for a barrier.
    pub target_mass_kg: Option<f64>,
    /// Closing speed at first contact, m/s.
    pub impact_speed_mps: f64,
    /// Time at which the recorded impact force ends (separation), s.
    pub separation_s: f64,
    /// Time of the recorded force peak, s.
    pub peak_force_s: f64,
    /// Time of maximum deformation (or common velocity when χ is not recorded), s.
    pub max_deformation_s: f64,
    /// Restitution measured from the recording (Eq. 8) with the velocities at separation.
    pub restitution: Option<f64>,
    /// True when Eq. 8 gave no restitution in (0, 1] and the case none, so the rebound line
    /// started from [`super::UNMEASURED_RESTITUTION_START`].
    pub restitution_unmeasured: bool,
    /// How the noise floor was estimated.
    pub noise_source: &'static str,
    /// The scatter of the QS curve's points, N, whose effect on the model joins each channel's
    /// `noise` ([`super::curve_floor`]); 0 for a curve of straight lines.
    pub qs_curve_scatter_n: f64,
    /// The part of [`Observation::noise_floor`] that the QS curve's scatter makes (combined like
    /// it, normalised).
    pub curve_floor: f64,
    /// The filters the model's channels pass through (the recording's class, the comparison band).
    pub model_filters: Vec<Cfc>,
    /// The measurement model, as reported.
    pub measurement: MeasurementModel,
}

/// Fewest pre-impact samples that give a usable noise estimate.
const MIN_PRE_IMPACT_SAMPLES: usize = 20;
/// Correlation time of CFC60-filtered noise, s (about 1/(2·100 Hz)); the fallback when no noise
/// segment gives an autocorrelation.
pub const NOISE_CORRELATION_S: f64 = 5e-3;
/// Fewest samples of a recording worth diagnosing.
const MIN_SAMPLES: usize = 10;

/// A raw channel before windowing: kind, values and the count of clipped samples.
struct RawChannel {
    kind: ChannelKind,
    values: Vec<f64>,
    valid: Vec<bool>,
}

impl Observation {
    /// Prepares `trace` (the case's recording) for comparison: detects the measurement
    /// conventions, filters to the comparison band, windows to the crash and decimates.
    /// `validity` holds the spans of the channels whose sensors are declared valid over part of
    /// the record only; they are compared inside them.
    ///
    /// Stages: the raw channels (clipping, declared spans, the comparison filter), their
    /// polarity, the pulse (force, peak, separation, last contact), the window, the compared
    /// columns (deformation convention, integrated velocities), and each channel's noise.
    ///
    /// # Errors
    ///
    /// A solver error naming the case when the recording is too short or too coarse, has
    /// neither a force channel nor an accelerometer, or shows no impact.
    pub fn new(case: &Case, trace: &Trace, validity: &[ChannelValidity]) -> Result<Self> {
        check_sampling(case, trace)?;
        let (n, dt) = (trace.len(), trace.dt_s);
        let zero = contact_index(trace.start_s, dt, n);
        let (m_b, m_t) = (case.bullet.mass_kg, case.target_mass());
        let v0 = case.bullet.impact_speed_mps;
        let (mut raw, clipped, force_source) = raw_channels(case, trace, validity);
        let rest = RestLevel::new(zero, n, dt);
        let flipped = set_polarity(&mut raw, &rest);
        let Some((force_full, force_label, force_measured)) =
            pulse_reference(&raw, force_source, m_b, m_t, &rest)
        else {
            return Err(refusal(
                case,
                "has neither a force channel nor an accelerometer: map contact_force_n, loadcell_force_n, bullet_accel_mps2 or target_accel_mps2".into(),
            ));
        };
        let pulse = Pulse::of(&force_full, zero).ok_or_else(|| {
            refusal(
                case,
                format!(
                    "shows no impact: its {force_label} never rises above zero after contact; check the channel mapping and time zero (a broken force channel can be left out: the force is then inferred from the accelerometers)"
                ),
            )
        })?;
        let w = Window::new(trace, zero, &pulse);
        if w.len < MIN_SAMPLES {
            return Err(refusal(
                case,
                format!(
                    "has {} samples around the crash; diagnosis needs at least {MIN_SAMPLES}",
                    w.len
                ),
            ));
        }
        let (columns, sensor_valid, convention) = compared_columns(&raw, &w, v0);
        let floors = noise_floors(&columns, &sensor_valid, &w);
        let channels = observed_channels(columns, floors, w.zero_c, v0);
        let measurement =
            measurement_model(case, trace, &w, force_label, convention, flipped, clipped);
        let mut obs = Observation {
            start_s: w.start_s,
            dt_s: w.dt_c,
            len: w.len,
            contact_index: w.zero_c,
            channels,
            force_n: w.pick(&force_full),
            force_measured,
            eq1_plate_mass_kg: (force_source == EQ1_FORCE_SOURCE)
                .then(|| {
                    case.instrumentation
                        .as_ref()
                        .map_or(0.0, |i| i.plate_mass_kg)
                })
                .filter(|m| *m > 0.0 && trace.values(names::BULLET_ACCEL).is_some()),
            bullet_mass_kg: m_b,
            target_mass_kg: m_t,
            impact_speed_mps: v0,
            separation_s: w.time(w.sep_c),
            peak_force_s: w.time(w.peak_c),
            max_deformation_s: w.time(w.peak_c),
            restitution: None,
            restitution_unmeasured: false,
            noise_source: if w.zero_c >= MIN_PRE_IMPACT_SAMPLES {
                "pre-impact segment"
            } else {
                "detrended tail after separation (and after the last contact)"
            },
            qs_curve_scatter_n: 0.0,
            curve_floor: 0.0,
            model_filters: MeasurementModel::model_filters(
                MeasurementModel::recording_class(case).0,
                w.dt_c,
            ),
            measurement,
        };
        obs.max_deformation_s = obs.time_of_max_deformation().unwrap_or(obs.peak_force_s);
        obs.restitution = obs.restitution_at_separation();
        Ok(obs)
    }

    /// Adds the QS curve's imprecision to each channel's noise: `floors` in the channels' units
    /// and order ([`super::curve_floor::channel_floors`]), from a curve scattering by
    /// `scatter_n`.
    pub fn add_curve_floor(&mut self, floors: &[f64], scatter_n: f64) {
        let mut sum = 0.0;
        for (c, f) in self.channels.iter_mut().zip(floors) {
            c.noise = c.noise.hypot(*f);
            c.adequacy_noise = c.adequacy_noise.hypot(*f);
            sum += (f / c.scale).powi(2);
        }
        self.curve_floor = (sum / self.channels.len().max(1) as f64).sqrt();
        self.qs_curve_scatter_n = scatter_n;
    }

    /// The channel of `kind`, if recorded.
    pub fn channel(&self, kind: ChannelKind) -> Option<&ObservedChannel> {
        self.channels.iter().find(|c| c.kind == kind)
    }

    /// Time of sample `i`, s.
    pub fn time(&self, i: usize) -> f64 {
        self.start_s + i as f64 * self.dt_s
    }

    /// Index of the first sample at or after `t`.
    pub fn index_at(&self, t: f64) -> usize {
        (((t - self.start_s) / self.dt_s).ceil().max(0.0) as usize).min(self.len - 1)
    }

    /// Sample index of separation.
    pub fn separation_index(&self) -> usize {
        self.index_at(self.separation_s)
    }

    /// Whether sample `i` of channel `c` is compared against prediction `p`: the sensor defines
    /// it, and for a contact-only channel the model's bumpers still touch (a filter guard
    /// before the model's separation).
    pub fn compared(&self, c: &ObservedChannel, p: &Prediction, i: usize) -> bool {
        c.valid[i] && (!c.contact_only || self.time(i) <= p.contact_end_s - FILTER_GUARD_S)
    }

    /// Maximum recorded deformation (from χ during contact, or from the integrated velocities), m.
    pub fn max_deformation_m(&self) -> f64 {
        let d = self.deformation();
        d[self.contact_index..=self.separation_index().max(self.contact_index)]
            .iter()
            .fold(0.0f64, |m, &d| m.max(d))
    }

    /// Deformation χ: recorded, or integrated from the closing velocity V_B − V_T.
    pub fn deformation(&self) -> Vec<f64> {
        if let Some(d) = self.channel(ChannelKind::Deformation) {
            return d.values.clone();
        }
        let vb = self.channel(ChannelKind::BulletVelocity);
        let vt = self.channel(ChannelKind::TargetVelocity);
        let closing: Vec<f64> = (0..self.len)
            .map(|i| {
                if i < self.contact_index {
                    return 0.0;
                }
                vb.map_or(self.impact_speed_mps, |c| c.values[i]) - vt.map_or(0.0, |c| c.values[i])
            })
            .collect();
        fender_core::recording::integrate(&closing, self.dt_s, 0.0)
    }

    fn time_of_max_deformation(&self) -> Option<f64> {
        let d = self.deformation();
        let end = self
            .separation_index()
            .max(self.contact_index + 1)
            .min(self.len - 1);
        let (i, _) = d[self.contact_index..=end]
            .iter()
            .enumerate()
            .fold((0, f64::MIN), |b, (i, &x)| if x > b.1 { (i, x) } else { b });
        Some(self.time(i + self.contact_index))
    }

    /// Eq. 8 with the velocities at the end of the recorded force pulse.
    fn restitution_at_separation(&self) -> Option<f64> {
        let i = self.separation_index();
        // A vehicle without an accelerometer: its velocity from the impulse of IF on its stated
        // mass (Eqs. 2-3), integrated like the accelerations of Eqs. 4-5.
        let impulse_ns = integrate(
            &self.force_n[self.contact_index..=i.max(self.contact_index)],
            self.dt_s,
            0.0,
        )
        .last()
        .copied()
        .unwrap_or(0.0);
        let vb = match self.channel(ChannelKind::BulletVelocity) {
            Some(c) => c.values[i],
            None => self.impact_speed_mps - impulse_ns / self.bullet_mass_kg,
        };
        let vt = match self.target_mass_kg {
            None => 0.0,
            Some(m) => match self.channel(ChannelKind::TargetVelocity) {
                Some(c) => c.values[i],
                None => impulse_ns / m,
            },
        };
        let e = (vt - vb) / self.impact_speed_mps;
        (e > 0.0).then_some(e.min(1.0))
    }

    /// Peak of the impact force (measured or inferred) after contact, N.
    pub fn peak_force_n(&self) -> f64 {
        self.force_n[self.contact_index..]
            .iter()
            .fold(0.0f64, |m, &f| m.max(f))
            .max(f64::MIN_POSITIVE)
    }

    /// Combined normalised noise floor: √(mean over channels of (noise/scale)²).
    pub fn noise_floor(&self) -> f64 {
        let s: f64 = self
            .channels
            .iter()
            .map(|c| (c.noise / c.scale).powi(2))
            .sum();
        (s / self.channels.len() as f64).sqrt()
    }

    /// Effective number of independent samples over all channels: each measured channel's
    /// compared samples divided by its noise correlation time (from the noise segment's
    /// autocorrelation). Velocities integrated from an accelerometer add nothing: they are the
    /// same data.
    pub fn independent_samples(&self) -> f64 {
        self.channels
            .iter()
            .filter(|c| !c.kind.is_integrated())
            .map(|c| c.valid_count as f64 / c.correlation_samples.max(1.0))
            .sum::<f64>()
            .max(1.0)
    }
}

/// The diagnosis' refusal of case `case`'s recording: "the recording of case … `what`".
fn refusal(case: &Case, what: String) -> Error {
    Error::Solver(format!("the recording of case {} {what}", case.name))
}

/// Refuses a recording too short to diagnose or sampled too slowly for the comparison band.
fn check_sampling(case: &Case, trace: &Trace) -> Result<()> {
    let n = trace.len();
    if n < MIN_SAMPLES {
        return Err(refusal(
            case,
            format!("has {n} samples; diagnosis needs at least {MIN_SAMPLES}"),
        ));
    }
    if !COMPARISON_CFC.supports(trace.dt_s) {
        return Err(refusal(
            case,
            format!(
                "is sampled at {:.0} Hz, too slow for the comparison band CFC {}",
                trace.sample_rate_hz(),
                COMPARISON_CFC.class()
            ),
        ));
    }
    Ok(())
}

/// The measurement model, as reported: the filters, rates and window, and the conventions
/// found.
fn measurement_model(
    case: &Case,
    trace: &Trace,
    w: &Window,
    force_source: &'static str,
    convention: DeformationConvention,
    flipped_channels: Vec<String>,
    clipped_channels: Vec<ClippedChannel>,
) -> MeasurementModel {
    let (recording_cfc, recording_cfc_source) = MeasurementModel::recording_class(case);
    MeasurementModel {
        recording_cfc: recording_cfc.map(|c| c.class() as u32),
        recording_cfc_source,
        comparison_cfc: COMPARISON_CFC.class() as u32,
        sample_rate_hz: trace.sample_rate_hz(),
        comparison_rate_hz: 1.0 / w.dt_c,
        window_s: [w.start_s, w.time(w.len - 1)],
        pre_impact_s: (-trace.start_s).max(0.0),
        force_source,
        deformation_convention: convention,
        deformation_compared: if convention == DeformationConvention::Absent {
            "not recorded: χ integrated from the accelerometers where needed"
        } else {
            "only while the bumpers touch in both the model and the recording (the model's χ is a deformation only in contact), up to 5 ms before the earlier separation"
        },
        flipped_channels,
        clipped_channels,
    }
}

/// The recorded channels on the recording's time base, each filtered to the comparison band
/// and marked valid where it is not clipped and inside its sensors' declared spans (less the
/// filter's settling where a span ends inside the record); the clipped channels; the source of
/// the impact force.
fn raw_channels(
    case: &Case,
    trace: &Trace,
    validity: &[ChannelValidity],
) -> (Vec<RawChannel>, Vec<ClippedChannel>, &'static str) {
    let (n, dt) = (trace.len(), trace.dt_s);
    let guard = ((FILTER_GUARD_S / dt).round() as usize).max(1);
    let (first_s, last_s) = (trace.time(0), trace.time(n - 1));
    let settling = |t: f64, end: f64| {
        if (t - end).abs() > 0.5 * dt {
            FILTER_GUARD_S
        } else {
            0.0
        }
    };
    let spans: Vec<(&str, [f64; 2])> = validity
        .iter()
        .map(|v| {
            let [a, b] = v.valid_s;
            (
                v.channel.as_str(),
                [a + settling(a, first_s), b - settling(b, last_s)],
            )
        })
        .collect();
    let declared_valid = |names: &[&str], i: usize| {
        let t = trace.time(i);
        spans
            .iter()
            .filter(|(channel, _)| names.contains(channel))
            .all(|(_, [a, b])| t >= *a && t <= *b)
    };
    let mut clipped = Vec::new();
    let mut raw: Vec<RawChannel> = Vec::new();
    let mut add = |kind: ChannelKind, name: &str, values: &[f64]| {
        let (mut valid, count) = clipped_mask(values, guard);
        let made_of: &[&str] = if name == EQ1_FORCE_SOURCE {
            &[names::LOADCELL_FORCE, names::BULLET_ACCEL]
        } else {
            &[name]
        };
        for (i, v) in valid.iter_mut().enumerate() {
            *v &= declared_valid(made_of, i);
        }
        if count > 0 {
            clipped.push(ClippedChannel {
                channel: name.to_string(),
                samples: count,
            });
        }
        raw.push(RawChannel {
            kind,
            values: cfc_filter(values, dt, COMPARISON_CFC),
            valid,
        });
    };
    let (force, force_source) = impact_force(case, trace);
    if let Some(f) = &force {
        add(ChannelKind::ImpactForce, force_source, f);
    }
    if let Some(a) = trace.values(names::BULLET_ACCEL) {
        add(ChannelKind::BulletAccel, names::BULLET_ACCEL, a);
    }
    if let (Some(a), Some(_)) = (trace.values(names::TARGET_ACCEL), case.target_mass()) {
        add(ChannelKind::TargetAccel, names::TARGET_ACCEL, a);
    }
    if let Some(d) = trace.values(names::DEFORMATION) {
        add(ChannelKind::Deformation, names::DEFORMATION, d);
    }
    (raw, clipped, force_source)
}

/// The index of the raw channel of `kind`.
fn raw_index(raw: &[RawChannel], kind: ChannelKind) -> Option<usize> {
    raw.iter().position(|c| c.kind == kind)
}

/// A channel's resting level: the median of the 50 ms before contact, else of the record after
/// the first 0.2 s of contact, else (too short, or no finite sample there) 0. Also holds that 0.2 s span, where the pulse is sought.
struct RestLevel {
    zero: usize,
    n: usize,
    span: std::ops::Range<usize>,
    pre_impact: std::ops::Range<usize>,
    after_span: std::ops::Range<usize>,
}

impl RestLevel {
    fn new(zero: usize, n: usize, dt: f64) -> RestLevel {
        let span = zero..(zero + (0.2 / dt) as usize).min(n);
        RestLevel {
            zero,
            n,
            pre_impact: zero.saturating_sub((0.05 / dt) as usize)..zero,
            after_span: span.end..n,
            span,
        }
    }

    fn of(&self, values: &[f64]) -> f64 {
        let level = if self.pre_impact.len() >= MIN_PRE_IMPACT_SAMPLES {
            median(&values[self.pre_impact.clone()])
        } else if self.after_span.len() >= MIN_PRE_IMPACT_SAMPLES {
            median(&values[self.after_span.clone()])
        } else {
            None
        };
        level.unwrap_or(0.0)
    }
}

/// Polarity: in the crash pulse the force pushes the target forward (+) and the bullet back
/// (−), and the bumpers are compressed (+). The pulse is the largest excursion from the
/// channel's resting level in the first 0.2 s of contact (the force's, when there is a force
/// channel, for every channel); a channel whose excursion over it has the other sign is
/// flipped. Judging the excursion from the resting level, rather than the integral over a fixed
/// span, keeps a zero offset, or a bullet braking before the impact and coming to rest after
/// it, from passing for the opposite convention. Returns the flipped channels' names.
fn set_polarity(raw: &mut [RawChannel], rest: &RestLevel) -> Vec<String> {
    let (zero, n) = (rest.zero, rest.n);
    let mut flipped = Vec::new();
    let mut force_pulse: Option<std::ops::Range<usize>> = None;
    let mut accel_pulse: Option<std::ops::Range<usize>> = None;
    let mut order: Vec<usize> = (0..raw.len()).collect();
    order.sort_by_key(|&i| raw[i].kind != ChannelKind::ImpactForce);
    for i in order {
        let c = &mut raw[i];
        let expected = match c.kind {
            ChannelKind::BulletAccel => -1.0,
            ChannelKind::ImpactForce | ChannelKind::TargetAccel | ChannelKind::Deformation => 1.0,
            _ => continue,
        };
        // A deformation is nothing at first contact, whatever its sensor reads before or
        // after the crash (a held value, a signed separation); an accelerometer or a force
        // rests at its level.
        let level = if c.kind == ChannelKind::Deformation {
            c.values[zero.min(n - 1)]
        } else {
            rest.of(&c.values)
        };
        // A deformation is judged on the accelerometers' pulse when there is no force: its
        // own largest excursion may be a signed separation after the crash.
        let pulse = match (&force_pulse, &accel_pulse) {
            (Some(p), _) => p.clone(),
            (None, Some(p)) if c.kind == ChannelKind::Deformation => p.clone(),
            _ => largest_excursion(&c.values, level, rest.span.clone()),
        };
        if matches!(c.kind, ChannelKind::BulletAccel | ChannelKind::TargetAccel) {
            accel_pulse.get_or_insert(pulse.clone());
        }
        let sum: f64 = c.values[pulse.clone()].iter().map(|v| v - level).sum();
        if sum * expected < 0.0 {
            c.values.iter_mut().for_each(|v| *v = -*v);
            flipped.push(c.kind.name().to_string());
        }
        if c.kind == ChannelKind::ImpactForce {
            force_pulse = Some(pulse);
        }
    }
    flipped
}

/// The pulse, for polarity and timing: the force, else the target's M·A, else the bullet's
/// M·|A|, each accelerometer taken from its resting level (a zero offset, or a vehicle already
/// braking, is no impact force). With its label and whether it was measured.
fn pulse_reference(
    raw: &[RawChannel],
    force_source: &'static str,
    m_b: f64,
    m_t: Option<f64>,
    rest: &RestLevel,
) -> Option<(Vec<f64>, &'static str, bool)> {
    if let Some(i) = raw_index(raw, ChannelKind::ImpactForce) {
        return Some((raw[i].values.clone(), force_source, true));
    }
    if let (Some(i), Some(m)) = (raw_index(raw, ChannelKind::TargetAccel), m_t) {
        let level = rest.of(&raw[i].values);
        return Some((
            raw[i].values.iter().map(|a| m * (a - level)).collect(),
            "inferred: M_T·A_T (Eq. 2), no force channel",
            false,
        ));
    }
    let i = raw_index(raw, ChannelKind::BulletAccel)?;
    let level = rest.of(&raw[i].values);
    Some((
        raw[i].values.iter().map(|a| -m_b * (a - level)).collect(),
        "inferred: M_B·(−A_B) (Eq. 3), no force channel",
        false,
    ))
}

/// The recorded pulse's timing on the recording's time base.
struct Pulse {
    /// Sample of the force peak after contact.
    peak: usize,
    /// First sample after the peak below 2 % of it (separation).
    separation: usize,
    /// The last sample at or above a tenth of the peak (a later impact loads above it, which
    /// noise does not reach).
    last_contact: usize,
}

impl Pulse {
    /// The pulse of `force` after contact sample `zero`; `None` when it never rises above zero.
    fn of(force: &[f64], zero: usize) -> Option<Pulse> {
        let n = force.len();
        let (peak_i, peak) = force[zero..]
            .iter()
            .enumerate()
            .fold((0, 0.0f64), |b, (i, &f)| if f > b.1 { (i, f) } else { b });
        if peak <= 0.0 {
            return None;
        }
        let peak_i = peak_i + zero;
        let separation = (peak_i..n)
            .find(|&i| force[i] < 0.02 * peak)
            .unwrap_or(n - 1);
        let last_contact = (separation..n)
            .rev()
            .find(|&i| force[i] >= 0.1 * peak)
            .unwrap_or(separation);
        Some(Pulse {
            peak: peak_i,
            separation,
            last_contact,
        })
    }
}

/// The comparison time base: the crash windowed and decimated, keeping the contact sample.
struct Window {
    /// The recording's samples kept.
    idx: Vec<usize>,
    len: usize,
    dt_c: f64,
    start_s: f64,
    /// Contact, separation, peak and last contact samples on the comparison time base.
    zero_c: usize,
    sep_c: usize,
    peak_c: usize,
    last_contact_c: usize,
    /// The filter's settling, in comparison samples.
    guard_c: usize,
}

impl Window {
    fn new(trace: &Trace, zero: usize, pulse: &Pulse) -> Window {
        let (n, dt) = (trace.len(), trace.dt_s);
        let q = ((COMPARISON_DT_S / dt).floor() as usize).max(1);
        let pre_keep = ((PRE_IMPACT_KEPT_S / dt) as usize).min(zero);
        let i0 = zero - q * (pre_keep / q);
        let i1 = (pulse.separation + (AFTER_SEPARATION_KEPT_S / dt) as usize + 1).min(n);
        let idx: Vec<usize> = (i0..i1).step_by(q).collect();
        let len = idx.len();
        let dt_c = q as f64 * dt;
        let last = len.saturating_sub(1);
        Window {
            len,
            dt_c,
            start_s: trace.time(i0),
            zero_c: (zero - i0) / q,
            sep_c: ((pulse.separation - i0) / q).min(last),
            peak_c: ((pulse.peak - i0) / q).min(last),
            last_contact_c: ((pulse.last_contact.saturating_sub(i0)) / q).min(last),
            guard_c: ((FILTER_GUARD_S / dt_c).round() as usize).max(1),
            idx,
        }
    }

    fn pick(&self, x: &[f64]) -> Vec<f64> {
        self.idx.iter().map(|&i| x[i]).collect()
    }

    fn pick_mask(&self, x: &[bool]) -> Vec<bool> {
        self.idx.iter().map(|&i| x[i]).collect()
    }

    fn time(&self, i: usize) -> f64 {
        self.start_s + i as f64 * self.dt_c
    }
}

/// A compared channel on the comparison time base: kind, values, compared samples.
type Column = (ChannelKind, Vec<f64>, Vec<bool>);

/// The compared columns: the raw channels on the comparison time base (the deformation
/// compared only in contact), then the velocities of Eqs. 4 and 5 integrated from the
/// accelerations. Also what each measured sensor defines (for its noise floor: the
/// deformation's noise is still read outside the contact) and the deformation convention.
fn compared_columns(
    raw: &[RawChannel],
    w: &Window,
    v0: f64,
) -> (Vec<Column>, Vec<Vec<bool>>, DeformationConvention) {
    let (len, zero_c, sep_c, guard_c) = (w.len, w.zero_c, w.sep_c, w.guard_c);
    let mut convention = DeformationConvention::Absent;
    let mut columns: Vec<Column> = raw
        .iter()
        .map(|c| (c.kind, w.pick(&c.values), w.pick_mask(&c.valid)))
        .collect();
    let sensor_valid: Vec<Vec<bool>> = columns.iter().map(|c| c.2.clone()).collect();
    if let Some(col) = columns.iter_mut().find(|c| c.0 == ChannelKind::Deformation) {
        let peak_d = col.1[zero_c..=sep_c].iter().fold(0.0f64, |m, &d| m.max(d));
        let tail_from = (sep_c + guard_c).min(len);
        convention = deformation_convention(&col.1[tail_from..], col.1[sep_c], peak_d);
        let until = sep_c.saturating_sub(guard_c);
        for (i, v) in col.2.iter_mut().enumerate() {
            *v &= i >= zero_c && i <= until;
        }
    }
    let velocity = |a: &[f64], initial: f64| {
        let mut v = vec![initial; zero_c];
        v.extend(integrate(&a[zero_c..], w.dt_c, initial));
        v
    };
    // A velocity is integrated from first contact: it is known up to the first sample its
    // accelerometer does not define (clipped, or outside its declared span), not after.
    let integrated_valid = |accel_valid: &[bool]| -> Vec<bool> {
        let mut defined = true;
        (0..len)
            .map(|i| {
                if i >= zero_c {
                    defined &= accel_valid[i];
                }
                defined
            })
            .collect()
    };
    let mut derived = Vec::new();
    for (accel, vel, initial) in [
        (ChannelKind::BulletAccel, ChannelKind::BulletVelocity, v0),
        (ChannelKind::TargetAccel, ChannelKind::TargetVelocity, 0.0),
    ] {
        if let Some(c) = columns.iter().find(|c| c.0 == accel) {
            derived.push((vel, velocity(&c.1, initial), integrated_valid(&c.2)));
        }
    }
    columns.extend(derived);
    (columns, sensor_valid, convention)
}

/// Each column's (noise, adequacy noise, correlation samples): a measured channel's from its
/// noise segment and quiet tail; an integrated velocity's as the random walk of its
/// accelerometer's noise over the record.
fn noise_floors(
    columns: &[Column],
    sensor_valid: &[Vec<bool>],
    w: &Window,
) -> Vec<(f64, f64, f64)> {
    let (zero_c, sep_c) = (w.zero_c, w.sep_c);
    let duration_s = (w.len - 1 - zero_c) as f64 * w.dt_c;
    let quiet_from = w.last_contact_c + w.guard_c;
    // The quiet tail's scatter, where the record has a tail of its own after the noise
    // segment (never more than that segment's estimate when there is no pre-impact record).
    let tail_noise_of = |values: &[f64], valid: &[bool]| -> f64 {
        let start = quiet_tail_start(values.len(), sep_c, quiet_from);
        let run = longest_valid_run(start..values.len(), valid);
        if run.len() >= MIN_PRE_IMPACT_SAMPLES {
            detrended_std(&values[run])
        } else {
            0.0
        }
    };
    let fallback_correlation = (NOISE_CORRELATION_S / w.dt_c).max(1.0);
    let measured: Vec<Option<(f64, f64, f64)>> = columns
        .iter()
        .enumerate()
        .map(|(i, (kind, values, _))| {
            (!kind.is_integrated()).then(|| {
                let valid = &sensor_valid[i];
                let segment = noise_segment(values, valid, zero_c, sep_c, quiet_from);
                let noise = detrended_std(segment);
                (
                    noise,
                    noise.max(tail_noise_of(values, valid)),
                    correlation_samples(segment).unwrap_or(fallback_correlation),
                )
            })
        })
        .collect();
    let floors_of = |kind: ChannelKind| {
        columns
            .iter()
            .zip(&measured)
            .find(|((k, _, _), _)| *k == kind)
            .and_then(|(_, m)| *m)
    };
    columns
        .iter()
        .zip(&measured)
        .map(|((kind, _, _), own)| match (own, *kind) {
            (Some(own), _) => *own,
            (None, velocity) => {
                let source = if velocity == ChannelKind::BulletVelocity {
                    ChannelKind::BulletAccel
                } else {
                    ChannelKind::TargetAccel
                };
                let (sa, sa_adequacy, _) = floors_of(source).unwrap_or((0.0, 0.0, 0.0));
                // Integrated band-limited noise: a random walk over the record.
                let walk = (duration_s * NOISE_CORRELATION_S).sqrt();
                (sa * walk, sa_adequacy * walk, f64::INFINITY)
            }
        })
        .collect()
}

/// The observed channels: each column with its noise floors and its scale (the peak magnitude
/// of its compared samples after contact; the impact speed for velocities).
fn observed_channels(
    columns: Vec<Column>,
    floors: Vec<(f64, f64, f64)>,
    zero_c: usize,
    v0: f64,
) -> Vec<ObservedChannel> {
    columns
        .into_iter()
        .zip(floors)
        .map(
            |((kind, values, valid), (noise, adequacy_noise, correlation_samples))| {
                let scale = match kind {
                    ChannelKind::BulletVelocity | ChannelKind::TargetVelocity => v0,
                    _ => values[zero_c..]
                        .iter()
                        .zip(&valid[zero_c..])
                        .filter(|(_, ok)| **ok)
                        .fold(0.0f64, |m, (v, _)| m.max(v.abs()))
                        .max(f64::MIN_POSITIVE),
                };
                let valid_count = valid.iter().filter(|v| **v).count();
                ObservedChannel {
                    contact_only: kind == ChannelKind::Deformation,
                    kind,
                    values,
                    scale,
                    noise,
                    adequacy_noise,
                    valid,
                    valid_count,
                    correlation_samples,
                }
            },
        )
        .collect()
}

/// IF: `contact_force_n` when present; otherwise Eq. 1 from the load cells, F_LC + M_BP·|A_B|
/// (`recording::quantities::impact_force_from_load_cells`; M_BP from `[instrumentation]`, zero
/// when absent; A_B = −IF/M_B without a bullet accelerometer); `None` without a force channel.
pub fn impact_force(case: &Case, trace: &Trace) -> (Option<Vec<f64>>, &'static str) {
    if let Some(f) = trace.values(names::CONTACT_FORCE) {
        return (Some(f.to_vec()), "contact_force_n");
    }
    let Some(lc) = trace.values(names::LOADCELL_FORCE) else {
        return (None, "none");
    };
    let m_bp = case
        .instrumentation
        .as_ref()
        .map_or(0.0, |i| i.plate_mass_kg);
    let a_b = trace.values(names::BULLET_ACCEL);
    (
        Some(fender_core::recording::impact_force_from_load_cells(
            lc,
            a_b,
            m_bp,
            case.bullet.mass_kg,
        )),
        EQ1_FORCE_SOURCE,
    )
}

/// The force source of an IF from the load cells by Eq. 1 (as `measurement.force_source` says).
const EQ1_FORCE_SOURCE: &str = "loadcell_force_n with Eq. 1";

/// The samples a channel's noise is estimated from: the pre-impact segment when it is long
/// enough, otherwise the last two thirds of the record after separation, and after the last
/// contact (`quiet_from`: a second impact, once a braked vehicle has stopped, is no noise).
/// Only samples the sensor defines count (`valid`: not clipped, inside its declared span): the
/// longest run of them in that segment, and the tail's when the pre-impact segment has too few.
fn noise_segment<'a>(
    values: &'a [f64],
    valid: &[bool],
    zero: usize,
    separation: usize,
    quiet_from: usize,
) -> &'a [f64] {
    let len = values.len();
    let tail_start = quiet_tail_start(len, separation, quiet_from);
    let tail = tail_start.min(len.saturating_sub(MIN_PRE_IMPACT_SAMPLES))..len;
    let run = if zero >= MIN_PRE_IMPACT_SAMPLES {
        let pre = longest_valid_run(0..zero, valid);
        if pre.len() >= MIN_PRE_IMPACT_SAMPLES {
            pre
        } else {
            longest_valid_run(tail, valid)
        }
    } else {
        longest_valid_run(tail, valid)
    };
    &values[run]
}

/// The longest run of samples in `range` that `valid` marks true (the start of `range` when
/// there is none).
fn longest_valid_run(range: std::ops::Range<usize>, valid: &[bool]) -> std::ops::Range<usize> {
    let mut best = range.start..range.start;
    let mut start = range.start;
    for i in range.clone() {
        if !valid[i] {
            start = i + 1;
        } else if i + 1 - start > best.len() {
            best = start..i + 1;
        }
    }
    best
}

/// Start of the quiet tail of a record of `len` samples: its last two thirds after
/// `separation`, and not before `quiet_from` (after the last contact).
fn quiet_tail_start(len: usize, separation: usize, quiet_from: usize) -> usize {
    (separation + (len - separation) / 3).max(quiet_from)
}

/// Correlation time in samples of a noise record, 1 + 2·Σρ_k summed over the initial positive
/// autocorrelation sequence (the record detrended first); `None` for a flat or short record.
fn correlation_samples(x: &[f64]) -> Option<f64> {
    if x.len() < MIN_PRE_IMPACT_SAMPLES {
        return None;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let d: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let c0: f64 = d.iter().map(|v| v * v).sum();
    if c0.is_nan() || c0 <= 0.0 {
        return None;
    }
    let mut tau = 1.0;
    for k in 1..x.len() / 2 {
        let ck: f64 = d.iter().zip(&d[k..]).map(|(a, b)| a * b).sum();
        let rho = ck / c0;
        if rho <= 0.0 {
            break;
        }
        tau += 2.0 * rho;
    }
    Some(tau)
}

/// The samples of the largest excursion of `values` from `level` within `span`: from its peak
/// outwards while the excursion keeps its sign and stays above a tenth of the peak's.
fn largest_excursion(
    values: &[f64],
    level: f64,
    span: std::ops::Range<usize>,
) -> std::ops::Range<usize> {
    let Some(peak) = span.clone().max_by(|&a, &b| {
        (values[a] - level)
            .abs()
            .total_cmp(&(values[b] - level).abs())
    }) else {
        return span;
    };
    let height = values[peak] - level;
    let inside = |i: usize| (values[i] - level) * height >= 0.1 * height * height;
    let start = (span.start..peak)
        .rev()
        .find(|&i| !inside(i))
        .map_or(span.start, |i| i + 1);
    let end = (peak..span.end).find(|&i| !inside(i)).unwrap_or(span.end);
    start..end
}

/// Standard deviation about the least-squares line.
fn detrended_std(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    if x.len() < 3 {
        return 0.0;
    }
    let tm = (n - 1.0) / 2.0;
    let xm = x.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, &v) in x.iter().enumerate() {
        let dt = i as f64 - tm;
        sxy += dt * (v - xm);
        sxx += dt * dt;
    }
    let slope = sxy / sxx;
    let ss: f64 = x
        .iter()
        .enumerate()
        .map(|(i, &v)| (v - xm - slope * (i as f64 - tm)).powi(2))
        .sum();
    (ss / (n - 2.0)).sqrt()
}
