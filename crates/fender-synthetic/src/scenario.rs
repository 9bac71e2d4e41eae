//! Randomised scenarios: masses, speed, curve shape, restitution, concealed effect and its
//! strength (subtle to strong), noise, sampling rate and which channels were recorded.

use fender_core::Role;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// The concealed physics of one scenario, with its true parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "effect", rename_all = "snake_case")]
#[non_exhaustive]
pub enum TrueEffect {
    /// The paper's physics only.
    None,
    /// The instrumented body carries `body_fraction` of the mass; the rest hangs on mounts.
    SprungMass {
        /// Vehicle.
        vehicle: Role,
        /// Instrumented body's share of the mass.
        body_fraction: f64,
        /// Mount frequency, Hz.
        frequency_hz: f64,
        /// Mount damping ratio.
        damping_ratio: f64,
        /// Free play of the mount before it carries force, m (an engine on mounts with a gap).
        gap_m: f64,
    },
    /// F = F_static·(1 + coefficient·sign(χ̇)·|χ̇|^exponent) + damping·χ̇, χ̇ in m/s.
    RateDependence {
        /// Rate coefficient.
        coefficient: f64,
        /// Rate exponent.
        exponent: f64,
        /// A viscous damper in parallel, N·s/m (the other physical form of a rate effect).
        damping_n_s_per_m: f64,
    },
    /// Stick-slip tire or brake force.
    TireForces {
        /// Vehicle.
        vehicle: Role,
        /// Sliding force, N.
        kinetic_n: f64,
        /// Holding force at rest, N.
        static_n: f64,
    },
    /// A component fails at `deformation_m`, the force falling over `ramp_m` to a fraction.
    Fracture {
        /// Failure deformation, m.
        deformation_m: f64,
        /// Retained fraction of the curve.
        retained_fraction: f64,
        /// Deformation over which the force falls, m.
        ramp_m: f64,
    },
    /// The vehicle's true mass differs from the stated one.
    MassError {
        /// Vehicle.
        vehicle: Role,
        /// True mass, kg.
        true_mass_kg: f64,
    },
    /// The vehicle's accelerometer reads `offset_mps2` too much.
    SensorBias {
        /// Vehicle.
        vehicle: Role,
        /// Offset, m/s².
        offset_mps2: f64,
    },
}

impl TrueEffect {
    /// The interchange effect name.
    pub fn name(&self) -> &'static str {
        match self {
            TrueEffect::None => "none",
            TrueEffect::SprungMass { .. } => "sprung_mass",
            TrueEffect::RateDependence { .. } => "rate_dependence",
            TrueEffect::TireForces { .. } => "tire_forces",
            TrueEffect::Fracture { .. } => "fracture",
            TrueEffect::MassError { .. } => "mass_error",
            TrueEffect::SensorBias { .. } => "sensor_bias",
        }
    }

    /// The vehicle, if the effect has one.
    pub fn vehicle(&self) -> Option<Role> {
        match *self {
            TrueEffect::SprungMass { vehicle, .. }
            | TrueEffect::TireForces { vehicle, .. }
            | TrueEffect::MassError { vehicle, .. }
            | TrueEffect::SensorBias { vehicle, .. } => Some(vehicle),
            _ => None,
        }
    }
}

/// Every effect name the generator can conceal.
pub const EFFECTS: [&str; 7] = [
    "none",
    "sprung_mass",
    "rate_dependence",
    "tire_forces",
    "fracture",
    "mass_error",
    "sensor_bias",
];

/// What a deformation sensor reads once the bumpers separate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DeformationOutside {
    /// The relative displacement, carrying on (negative as the vehicles part).
    Signed,
    /// Zero.
    Zero,
    /// Its last in-contact value.
    Hold,
}

/// Physics outside the diagnosis' vocabulary; the right answer is `unexplained`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum OutOfVocabulary {
    /// An offset impact: the target yaws, so the bumper force turns away from the x axis by an
    /// angle growing to `final_angle_rad` at the end of contact, and the accelerometers read
    /// only its x component while the load cells read all of it.
    Yaw {
        /// Angle of the force at the end of the pulse, rad.
        final_angle_rad: f64,
    },
    /// Two contact stages: after `deformation_m` the bumpers slip and the force falls to a
    /// fraction, then a stiffer structure behind engages `gap_m` later (force rises again).
    TwoStage {
        /// Deformation of the first stage's end, m.
        deformation_m: f64,
        /// Slack before the second stage, m.
        gap_m: f64,
        /// Stiffness multiplier of the second stage.
        stiffening: f64,
    },
}

/// One randomised crash test.
#[derive(Debug, Clone, Serialize)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Stated bullet mass, kg.
    pub bullet_mass_kg: f64,
    /// Stated target mass, kg.
    pub target_mass_kg: f64,
    /// Impact speed, m/s.
    pub impact_speed_mps: f64,
    /// The true loading curve (deformation m, force N).
    pub curve: Vec<(f64, f64)>,
    /// True restitution of the unloading.
    pub restitution: f64,
    /// The concealed effect.
    pub effect: TrueEffect,
    /// Sampling interval, s.
    pub sample_dt_s: f64,
    /// Pre-impact record length, s.
    pub pre_impact_s: f64,
    /// Record length after contact, s.
    pub duration_s: f64,
    /// Noise standard deviations before filtering: accelerations m/s², force N, deformation m.
    pub accel_noise_mps2: f64,
    /// Force noise, N.
    pub force_noise_n: f64,
    /// Deformation noise, m.
    pub deformation_noise_m: f64,
    /// M_BP when the force is recorded by load cells behind a bumper plate; `None` when a
    /// contact force is recorded directly.
    pub plate_mass_kg: Option<f64>,
    /// Whether the deformation was recorded.
    pub has_deformation: bool,
    /// Relative noise of the QS measurement rows.
    pub curve_noise: f64,
    /// A second effect acting at once, if any.
    pub second: Option<TrueEffect>,
    /// Physics outside the vocabulary, if any.
    pub out_of_vocabulary: Option<OutOfVocabulary>,
    /// What the deformation sensor reads after separation.
    pub deformation_outside: DeformationOutside,
    /// Whether a force (load cells or contact force) was recorded; false: accelerometers only.
    pub has_force: bool,
    /// The CFC class the recording's channels were filtered to.
    pub cfc_class: u32,
}

impl Scenario {
    /// Every effect acting (none, one or two).
    pub fn effects(&self) -> Vec<TrueEffect> {
        std::iter::once(self.effect)
            .chain(self.second)
            .filter(|e| *e != TrueEffect::None)
            .collect()
    }

    /// The answer a perfect diagnosis gives: `unexplained` for out-of-vocabulary physics, else
    /// the (first) effect's name.
    pub fn expected_name(&self) -> &'static str {
        if self.out_of_vocabulary.is_some() {
            "unexplained"
        } else {
            self.effect.name()
        }
    }
}

/// A random loading curve whose work up to `d_max` equals `energy_j`.
fn random_curve(rng: &mut ChaCha8Rng, d_max: f64, energy_j: f64) -> Vec<(f64, f64)> {
    let knots = rng.random_range(3..=6);
    let extent = 1.7 * d_max;
    let mut xs: Vec<f64> = (0..knots).map(|_| rng.random_range(0.05..0.95)).collect();
    xs.sort_by(f64::total_cmp);
    let toe = rng.random_range(0.0..0.08) * d_max;
    let mut points = vec![(0.0, 0.0), (toe + 1e-4, 0.0)];
    let mut f = 0.0;
    let mut last = toe + 1e-4;
    let progressive = rng.random_bool(0.6);
    for (k, x) in xs.iter().chain(std::iter::once(&1.0)).enumerate() {
        let d = (toe + x * (extent - toe)).max(last + 1e-4);
        let slope = if progressive {
            rng.random_range(0.5..1.5) * (1.0 + k as f64 * 0.5)
        } else {
            rng.random_range(0.2..1.5)
        };
        f += slope * (d - last);
        points.push((d, f));
        last = d;
    }
    // Scale to the energy.
    let mut work = 0.0;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a.0 >= d_max {
            break;
        }
        let bx = b.0.min(d_max);
        let fb = a.1 + (b.1 - a.1) * (bx - a.0) / (b.0 - a.0);
        work += 0.5 * (a.1 + fb) * (bx - a.0);
    }
    let scale = energy_j / work;
    points.iter().map(|&(d, f)| (d, f * scale)).collect()
}

/// A scenario concealing `effect` (one of [`EFFECTS`]), random but fixed by `seed`.
pub fn random_scenario(seed: u64, effect: &str) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let m_b = rng.random_range(900.0..2600.0);
    let m_t = rng.random_range(900.0..2400.0);
    let v = rng.random_range(1.0..4.5);
    let mu = m_b * m_t / (m_b + m_t);
    let energy = 0.5 * mu * v * v;
    let d_max = rng.random_range(0.035..0.11);
    let curve = random_curve(&mut rng, d_max, energy);
    let who = |rng: &mut ChaCha8Rng| {
        if rng.random_bool(0.65) {
            Role::Target
        } else {
            Role::Bullet
        }
    };
    let effect = match effect {
        "sprung_mass" => TrueEffect::SprungMass {
            vehicle: who(&mut rng),
            body_fraction: rng.random_range(0.55..0.9),
            frequency_hz: rng.random_range(5.0..20.0),
            damping_ratio: rng.random_range(0.05..0.4),
            gap_m: 0.0,
        },
        "rate_dependence" => {
            let exponent = rng.random_range(0.5..1.0);
            let gain = rng.random_range(0.12..0.6);
            TrueEffect::RateDependence {
                coefficient: gain / v.powf(exponent),
                exponent,
                damping_n_s_per_m: 0.0,
            }
        }
        "tire_forces" => {
            let vehicle = who(&mut rng);
            let m = if vehicle == Role::Bullet { m_b } else { m_t };
            let kinetic = rng.random_range(0.2..0.8) * m * fender_core::STANDARD_GRAVITY_MPS2;
            TrueEffect::TireForces {
                vehicle,
                kinetic_n: kinetic,
                static_n: kinetic * rng.random_range(1.1..1.4),
            }
        }
        "fracture" => TrueEffect::Fracture {
            deformation_m: rng.random_range(0.3..0.75) * d_max,
            retained_fraction: rng.random_range(0.3..0.8),
            ramp_m: rng.random_range(0.001..0.003),
        },
        "mass_error" => {
            let vehicle = who(&mut rng);
            let m = if vehicle == Role::Bullet { m_b } else { m_t };
            let change =
                rng.random_range(0.1..0.35) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            TrueEffect::MassError {
                vehicle,
                true_mass_kg: m * (1.0 + change),
            }
        }
        "sensor_bias" => TrueEffect::SensorBias {
            vehicle: who(&mut rng),
            offset_mps2: rng.random_range(0.5..3.0) * if rng.random_bool(0.5) { 1.0 } else { -1.0 },
        },
        _ => TrueEffect::None,
    };
    let plate = rng.random_bool(0.5).then(|| rng.random_range(50.0..200.0));
    let peak_force = curve
        .iter()
        .filter(|p| p.0 <= d_max * 1.2)
        .fold(0.0f64, |m, p| m.max(p.1));
    Scenario {
        name: format!("synthetic-{}-{seed}", effect.name()),
        bullet_mass_kg: m_b,
        target_mass_kg: m_t,
        impact_speed_mps: v,
        curve,
        restitution: rng.random_range(0.15..0.6),
        effect,
        sample_dt_s: if rng.random_bool(0.7) { 2e-4 } else { 1e-4 },
        pre_impact_s: rng.random_range(0.02..0.05),
        duration_s: rng.random_range(0.3..0.4),
        accel_noise_mps2: rng.random_range(0.5..3.0),
        force_noise_n: rng.random_range(0.003..0.01) * peak_force,
        deformation_noise_m: rng.random_range(2e-4..1e-3),
        plate_mass_kg: plate,
        has_deformation: rng.random_bool(0.8),
        curve_noise: rng.random_range(0.0..0.02),
        second: None,
        out_of_vocabulary: None,
        deformation_outside: DeformationOutside::Signed,
        has_force: true,
        cfc_class: 60,
    }
}

/// The case kinds the harder generator adds to [`EFFECTS`]: two effects at once, and
/// out-of-vocabulary physics (`unexplained`).
pub const HARDER_EXTRA_KINDS: [&str; 2] = ["pair", "unexplained"];

/// A scenario of the harder generator: other measurement conventions (deformation zero or held
/// after separation, missing channels, accelerometers only, 1–20 kHz, pre-impact records from
/// none to 0.1 s, CFC 60 to 1000), other physical forms (a damper instead of a rate factor, an
/// engine on mounts with free play), two effects at once (`kind = "pair"`) and physics outside
/// the vocabulary (`kind = "unexplained"`).
pub fn harder_scenario(seed: u64, kind: &str) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6a09_e667_f3bc_c908);
    let base_effect = match kind {
        "pair" | "unexplained" => "none",
        k => k,
    };
    let mut s = random_scenario(seed, base_effect);
    let v = s.impact_speed_mps;
    match &mut s.effect {
        TrueEffect::RateDependence {
            coefficient,
            exponent,
            damping_n_s_per_m,
        } if rng.random_bool(0.5) => {
            // The same force gain at the impact speed, as a viscous damper.
            let gain = *coefficient * v.powf(*exponent);
            let peak = s.curve.iter().fold(0.0f64, |m, p| m.max(p.1));
            *damping_n_s_per_m = 0.5 * gain * peak / v;
            *coefficient = 0.0;
        }
        TrueEffect::SprungMass { gap_m, .. } if rng.random_bool(0.5) => {
            *gap_m = rng.random_range(0.002..0.01);
        }
        _ => {}
    }
    if kind == "pair" {
        let options = &EFFECTS[1..];
        let a = rng.random_range(0..options.len());
        let mut b = rng.random_range(0..options.len() - 1);
        if b >= a {
            b += 1;
        }
        // The same seed draws the same masses, speed and curve, so each effect fits this test.
        s.effect = random_scenario(seed, options[a]).effect;
        s.second = Some(random_scenario(seed, options[b]).effect);
    }
    if kind == "unexplained" {
        let d_max = s.curve.last().map_or(0.05, |p| p.0) / 1.7;
        s.out_of_vocabulary = Some(if rng.random_bool(0.5) {
            OutOfVocabulary::Yaw {
                final_angle_rad: rng.random_range(0.7..1.1),
            }
        } else {
            OutOfVocabulary::TwoStage {
                deformation_m: rng.random_range(0.3..0.5) * d_max,
                gap_m: rng.random_range(0.1..0.25) * d_max,
                stiffening: rng.random_range(2.0..3.0),
            }
        });
    }
    s.name = format!("harder-{kind}-{seed}");
    s.sample_dt_s = [1e-3, 5e-4, 2e-4, 1e-4, 5e-5][rng.random_range(0..5usize)];
    s.pre_impact_s = [0.0, 0.005, 0.02, 0.05, 0.1][rng.random_range(0..5usize)];
    s.cfc_class = [60, 60, 180, 600, 1000][rng.random_range(0..5usize)];
    // CFC 600 and 1000 need fast sampling.
    while !fender_core::recording::Cfc::from_class(s.cfc_class)
        .is_some_and(|c| c.supports(s.sample_dt_s))
    {
        s.sample_dt_s /= 2.0;
    }
    s.deformation_outside = [
        DeformationOutside::Signed,
        DeformationOutside::Zero,
        DeformationOutside::Hold,
    ][rng.random_range(0..3usize)];
    s.has_force = rng.random_bool(0.75);
    s
}
