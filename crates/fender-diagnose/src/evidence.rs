//! The recording's internal consistency, before any model is fitted: M·A against IF over time,
//! momentum and impulse balance, accelerometer offsets before impact, accelerations after
//! separation, IF against the QS curve, and the paper's energy check (E_afcm vs E_afc).

use super::observation::{ChannelKind, Observation};
use fender_core::law::BumperLaw;
use fender_core::recording::integrate;
use fender_core::Role;
use serde::Serialize;

/// Figures for one instrumented vehicle.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleEvidence {
    /// Which vehicle.
    pub vehicle: &'static str,
    /// Mean of M·|A| / IF while IF is above 30 % of its peak, before the peak force.
    pub accel_force_ratio_early: f64,
    /// The same after the peak force.
    pub accel_force_ratio_late: f64,
    /// Largest (M·|A| − IF)/IF_peak during the pulse (signed; the larger in magnitude).
    pub accel_force_largest_departure: f64,
    /// Time of that departure, s.
    pub accel_force_largest_departure_s: f64,
    /// Mean accelerometer reading before impact, m/s² (`None` without pre-impact samples).
    pub pre_impact_accel_mps2: Option<f64>,
    /// Mean acceleration from 10 ms after separation to the end, m/s².
    pub post_separation_accel_mps2: Option<f64>,
    /// M·|ΔV| at separation over ∫IF dt (1 for a rigid vehicle of the stated mass).
    pub impulse_ratio: f64,
}

/// A sudden drop of IF relative to the QS curve during compression.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ForceDrop {
    /// Deformation where the drop begins, m.
    pub deformation_m: f64,
    /// Time where it begins, s.
    pub time_s: f64,
    /// IF/F_QS after the drop over IF/F_QS before it.
    pub retained_fraction: f64,
}

/// All internal-consistency figures.
#[derive(Debug, Clone, Serialize)]
pub struct Evidence {
    /// Per instrumented vehicle.
    pub vehicles: Vec<VehicleEvidence>,
    /// (M_B·ΔV_B + M_T·ΔV_T)/(M_B·V_impact) at separation; 0 when momentum is conserved.
    pub momentum_imbalance: Option<f64>,
    /// ΣIF / ΣF_QS(χ) while χ < 40 % of its maximum (fast early compression).
    pub early_force_over_qs: f64,
    /// ΣIF / ΣF_QS(χ) while χ is between 60 % and 100 % of its maximum, still compressing.
    pub late_force_over_qs: f64,
    /// A sudden force drop, if one stands out.
    pub force_drop: Option<ForceDrop>,
    /// Paper's third check: E_afcm (∫IF dχ to maximum deformation) over E_afc (Eq. 6).
    pub energy_ratio: f64,
    /// Paper's first check: time of maximum deformation minus time of common velocity, s.
    pub max_deformation_minus_common_velocity_s: Option<f64>,
}

impl Evidence {
    /// The figures for `vehicle`, if it is instrumented.
    pub fn vehicle(&self, vehicle: Role) -> Option<&VehicleEvidence> {
        self.vehicles.iter().find(|v| v.vehicle == vehicle.name())
    }
}

/// Mean of `x[range]`, `None` when fewer than `min` samples.
fn mean(x: &[f64], min: usize) -> Option<f64> {
    (x.len() >= min).then(|| x.iter().sum::<f64>() / x.len() as f64)
}

/// Computes the evidence of `obs` against the QS law.
///
/// Stages: each instrumented vehicle's M·A against IF, the momentum balance, IF against the QS
/// curve with the energy absorbed to maximum deformation, and the paper's checks.
pub fn gather(obs: &Observation, law: &BumperLaw) -> Evidence {
    let zero = obs.contact_index;
    let sep = obs.separation_index();
    let peak_i = obs.index_at(obs.peak_force_s);
    let peak = obs.force_n[peak_i].max(f64::MIN_POSITIVE);
    let vehicles = [
        (
            Role::Bullet,
            ChannelKind::BulletAccel,
            ChannelKind::BulletVelocity,
            Some(obs.bullet_mass_kg),
            -1.0,
        ),
        (
            Role::Target,
            ChannelKind::TargetAccel,
            ChannelKind::TargetVelocity,
            obs.target_mass_kg,
            1.0,
        ),
    ]
    .into_iter()
    .filter_map(|(vehicle, accel, velocity, mass, sign)| {
        let (Some(a), Some(v), Some(m)) = (obs.channel(accel), obs.channel(velocity), mass) else {
            return None;
        };
        Some(vehicle_evidence(
            obs,
            vehicle,
            &a.values,
            &v.values,
            (m, sign),
        ))
    })
    .collect();
    let momentum_imbalance = match (
        obs.channel(ChannelKind::BulletVelocity),
        obs.channel(ChannelKind::TargetVelocity),
        obs.target_mass_kg,
    ) {
        (Some(vb), Some(vt), Some(mt)) => {
            let p = obs.bullet_mass_kg * (vb.values[sep] - vb.values[zero])
                + mt * (vt.values[sep] - vt.values[zero]);
            Some(p / (obs.bullet_mass_kg * obs.impact_speed_mps))
        }
        _ => None,
    };
    let chi = obs.deformation();
    let max_def_i = obs.index_at(obs.max_deformation_s);
    let qs = against_qs(obs, law, &chi, max_def_i);
    let reduced = match obs.target_mass_kg {
        Some(mt) => obs.bullet_mass_kg * mt / (obs.bullet_mass_kg + mt),
        None => obs.bullet_mass_kg,
    };
    let e_afc = 0.5 * reduced * obs.impact_speed_mps.powi(2);
    let common_velocity = match (
        obs.channel(ChannelKind::BulletVelocity),
        obs.channel(ChannelKind::TargetVelocity),
    ) {
        (Some(vb), Some(vt)) => (zero..=sep)
            .find(|&i| vb.values[i] <= vt.values[i])
            .map(|i| obs.time(i)),
        (Some(vb), None) if obs.target_mass_kg.is_none() => (zero..=sep)
            .find(|&i| vb.values[i] <= 0.0)
            .map(|i| obs.time(i)),
        _ => None,
    };
    Evidence {
        vehicles,
        momentum_imbalance,
        early_force_over_qs: qs.early,
        late_force_over_qs: qs.late,
        force_drop: force_drop(obs, &obs.force_n, &chi, law, max_def_i, peak),
        energy_ratio: qs.energy_j / e_afc,
        max_deformation_minus_common_velocity_s: common_velocity.map(|t| obs.max_deformation_s - t),
    }
}

/// One vehicle's M·A against IF over the pulse, its accelerometer's means before impact and
/// after separation, and its impulse ratio; `a` and `v` are its acceleration and velocity, M
/// its mass and `sign` the one that makes M·A push like IF (−1 for the bullet).
fn vehicle_evidence(
    obs: &Observation,
    vehicle: Role,
    a: &[f64],
    v: &[f64],
    (m, sign): (f64, f64),
) -> VehicleEvidence {
    let force = &obs.force_n;
    let zero = obs.contact_index;
    let sep = obs.separation_index();
    let peak_i = obs.index_at(obs.peak_force_s);
    let peak = force[peak_i].max(f64::MIN_POSITIVE);
    let impulse: f64 = integrate(&force[zero..=sep.max(zero)], obs.dt_s, 0.0)
        .last()
        .copied()
        .unwrap_or(0.0);
    let after = obs.index_at(obs.separation_s + 0.01);
    let (mut early, mut early_f, mut late, mut late_f) = (0.0, 0.0, 0.0, 0.0);
    let (mut largest, mut largest_t) = (0.0f64, 0.0);
    for i in zero..=sep {
        let ma = sign * m * a[i];
        if force[i] > 0.3 * peak {
            if i <= peak_i {
                early += ma;
                early_f += force[i];
            } else {
                late += ma;
                late_f += force[i];
            }
        }
        let d = (ma - force[i]) / peak;
        if d.abs() > largest.abs() {
            largest = d;
            largest_t = obs.time(i);
        }
    }
    let dv = v[sep] - v[zero];
    VehicleEvidence {
        vehicle: vehicle.name(),
        accel_force_ratio_early: early / early_f.max(f64::MIN_POSITIVE),
        accel_force_ratio_late: late / late_f.max(f64::MIN_POSITIVE),
        accel_force_largest_departure: largest,
        accel_force_largest_departure_s: largest_t,
        pre_impact_accel_mps2: mean(&a[..zero], 20),
        post_separation_accel_mps2: mean(&a[after.min(a.len())..], 20),
        impulse_ratio: m * dv.abs() / impulse.max(f64::MIN_POSITIVE),
    }
}

/// IF against the QS curve, and the energy it absorbed.
struct AgainstQs {
    /// ΣIF / ΣF_QS(χ) while χ < 40 % of its maximum.
    early: f64,
    /// ΣIF / ΣF_QS(χ) while χ is above 60 % of its maximum.
    late: f64,
    /// ∫IF dχ to maximum deformation (E_afcm), J.
    energy_j: f64,
}

/// IF against the QS curve from contact to the maximum deformation at `max_def_i`.
fn against_qs(obs: &Observation, law: &BumperLaw, chi: &[f64], max_def_i: usize) -> AgainstQs {
    let force = &obs.force_n;
    let zero = obs.contact_index;
    let d_max = chi[max_def_i].max(f64::MIN_POSITIVE);
    let qs = law.compression();
    let (mut e_f, mut e_q, mut l_f, mut l_q) = (0.0, 0.0, 0.0, 0.0);
    let mut energy = 0.0;
    for i in zero..=max_def_i {
        let q = qs.force(chi[i]).max(0.0);
        if chi[i] < 0.4 * d_max {
            e_f += force[i];
            e_q += q;
        } else if chi[i] > 0.6 * d_max {
            l_f += force[i];
            l_q += q;
        }
        if i > zero {
            energy += 0.5 * (force[i] + force[i - 1]) * (chi[i] - chi[i - 1]);
        }
    }
    AgainstQs {
        early: e_f / e_q.max(f64::MIN_POSITIVE),
        late: l_f / l_q.max(f64::MIN_POSITIVE),
        energy_j: energy,
    }
}

/// The largest fall of IF/F_QS(χ) within 5 ms during compression, when it exceeds 15 %.
fn force_drop(
    obs: &Observation,
    force: &[f64],
    chi: &[f64],
    law: &BumperLaw,
    max_def_i: usize,
    peak: f64,
) -> Option<ForceDrop> {
    let zero = obs.contact_index;
    let qs = law.compression();
    let ratio: Vec<Option<f64>> = (zero..=max_def_i)
        .map(|i| {
            let q = qs.force(chi[i]);
            (q > 0.15 * peak).then(|| force[i] / q)
        })
        .collect();
    let w = ((0.005 / obs.dt_s).round() as usize).max(1);
    let mut best: Option<(usize, f64)> = None;
    for i in 0..ratio.len().saturating_sub(w) {
        if let (Some(a), Some(b)) = (ratio[i], ratio[i + w]) {
            if a - b > best.map_or(0.15, |x| x.1) {
                best = Some((i, a - b));
            }
        }
    }
    let (i, _) = best?;
    let before: Vec<f64> = ratio[..=i].iter().flatten().copied().collect();
    let after: Vec<f64> = ratio[(i + w)..].iter().flatten().copied().collect();
    let before = mean(&before, 1)?;
    let after = mean(&after, 1)?;
    Some(ForceDrop {
        deformation_m: chi[zero + i],
        time_s: obs.time(zero + i),
        retained_fraction: (after / before).clamp(0.0, 1.0),
    })
}
