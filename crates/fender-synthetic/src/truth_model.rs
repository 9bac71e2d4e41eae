//! The generator's truth model: an ODE written independently of the diagnosis — its own curve
//! interpolation, its own hysteresis, stick-slip friction, rate law and fracture, and its own
//! integrator (semi-implicit Euler at a 10 µs step). Nothing here is shared with
//! `fender_diagnose` or `fender_core::law`, so a diagnosis cannot succeed by recognising its own code.

use super::scenario::{OutOfVocabulary, Scenario, TrueEffect};
use fender_core::Role;

/// Integration step, s.
const STEP_S: f64 = 1e-5;
/// True motion sampled at the recording rate.
#[derive(Debug, Clone, Default)]
pub struct TruthSamples {
    /// Contact force, N.
    pub force_n: Vec<f64>,
    /// Acceleration of the bullet's instrumented body, m/s².
    pub bullet_accel_mps2: Vec<f64>,
    /// Acceleration of the target's instrumented body, m/s².
    pub target_accel_mps2: Vec<f64>,
    /// Deformation, m.
    pub deformation_m: Vec<f64>,
}

/// Linear interpolation in a table of (x, y) with increasing x, extended past the ends.
fn interpolate(table: &[(f64, f64)], x: f64) -> f64 {
    if x <= table[0].0 {
        return table[0].1;
    }
    for w in table.windows(2) {
        if x <= w[1].0 {
            let s = (x - w[0].0) / (w[1].0 - w[0].0);
            return w[0].1 + s * (w[1].1 - w[0].1);
        }
    }
    let (a, b) = (table[table.len() - 2], table[table.len() - 1]);
    b.1 + (b.1 - a.1).max(0.0) / (b.0 - a.0) * (x - b.0)
}

/// The truth bumper: loading curve with memory of its largest deformation and its absorbed work.
struct Bumper<'a> {
    curve: &'a [(f64, f64)],
    two_stage: Option<(f64, f64, f64)>,
    restitution: f64,
    largest_m: f64,
    absorbed_j: f64,
    force_at_largest_n: f64,
    failed_progress: f64,
}

impl Bumper<'_> {
    fn loading_force(&self, chi: f64, effects: &[TrueEffect]) -> f64 {
        let mut f = interpolate(self.curve, chi).max(0.0);
        if let Some((end, gap, stiffening)) = self.two_stage {
            // The first stage slips at `end`; a stiffer structure engages `gap` later.
            if chi > end + gap {
                f = interpolate(self.curve, end) * 0.3
                    + stiffening
                        * (interpolate(self.curve, chi) - interpolate(self.curve, end + gap))
                            .max(0.0);
            } else if chi > end {
                f = interpolate(self.curve, end) * 0.3;
            }
        }
        effects.iter().fold(f, |f, effect| match *effect {
            TrueEffect::Fracture {
                deformation_m,
                retained_fraction,
                ramp_m,
            } => {
                let s = ((chi - deformation_m) / ramp_m)
                    .clamp(0.0, 1.0)
                    .max(self.failed_progress);
                f * (1.0 - (1.0 - retained_fraction) * s)
            }
            _ => f,
        })
    }

    /// Static (rate-free) force at `chi`.
    fn static_force(&self, chi: f64, effects: &[TrueEffect]) -> f64 {
        if chi >= self.largest_m {
            return self.loading_force(chi, effects);
        }
        if self.absorbed_j <= 0.0 || self.force_at_largest_n <= 0.0 {
            return 0.0;
        }
        // Straight unloading that returns ε² of the absorbed work.
        let returned = self.restitution * self.restitution * self.absorbed_j;
        let slope = self.force_at_largest_n.powi(2) / (2.0 * returned);
        (self.force_at_largest_n - slope * (self.largest_m - chi)).max(0.0)
    }

    fn force(&self, chi: f64, rate: f64, effects: &[TrueEffect]) -> f64 {
        let f = self.static_force(chi, effects);
        if f <= 0.0 {
            return 0.0;
        }
        effects.iter().fold(f, |f, effect| match *effect {
            TrueEffect::RateDependence {
                coefficient,
                exponent,
                damping_n_s_per_m,
            } => (f * (1.0 + coefficient * rate.signum() * rate.abs().powf(exponent))
                + damping_n_s_per_m * rate)
                .max(0.0),
            _ => f,
        })
    }

    fn advance(&mut self, chi: f64, effects: &[TrueEffect]) {
        if chi > self.largest_m {
            let f_new = self.loading_force(chi, effects);
            self.absorbed_j += 0.5 * (f_new + self.force_at_largest_n) * (chi - self.largest_m);
            self.largest_m = chi;
            self.force_at_largest_n = f_new;
            for effect in effects {
                if let TrueEffect::Fracture {
                    deformation_m,
                    ramp_m,
                    ..
                } = *effect
                {
                    self.failed_progress = ((chi - deformation_m) / ramp_m).clamp(0.0, 1.0);
                }
            }
        }
    }
}

/// One vehicle: an instrumented body, and optionally a second mass hung on it.
#[derive(Clone, Copy)]
struct Car {
    body_kg: f64,
    hung_kg: f64,
    k: f64,
    c: f64,
    /// Free play of the mount before it carries force, m.
    gap_m: f64,
    kinetic_n: f64,
    static_n: f64,
    x: f64,
    v: f64,
    y: f64,
    w: f64,
}

impl Car {
    fn new(mass_kg: f64, speed: f64, who: Role, effects: &[TrueEffect]) -> Car {
        let mut car = Car {
            body_kg: mass_kg,
            hung_kg: 0.0,
            k: 0.0,
            c: 0.0,
            gap_m: 0.0,
            kinetic_n: 0.0,
            static_n: 0.0,
            x: 0.0,
            v: speed,
            y: 0.0,
            w: speed,
        };
        for effect in effects {
            match *effect {
                TrueEffect::SprungMass {
                    vehicle,
                    body_fraction,
                    frequency_hz,
                    damping_ratio,
                    gap_m,
                } if vehicle == who => {
                    car.gap_m = gap_m;
                    car.body_kg = body_fraction * mass_kg;
                    car.hung_kg = mass_kg - car.body_kg;
                    let m_pair = car.body_kg * car.hung_kg / mass_kg;
                    let omega = std::f64::consts::TAU * frequency_hz;
                    car.k = m_pair * omega * omega;
                    car.c = 2.0 * damping_ratio * m_pair * omega;
                }
                TrueEffect::TireForces {
                    vehicle,
                    kinetic_n,
                    static_n,
                } if vehicle == who => {
                    car.kinetic_n = kinetic_n;
                    car.static_n = static_n;
                }
                _ => {}
            }
        }
        car
    }

    /// Body acceleration and hung-mass acceleration under `push` on the body; applies
    /// stick-slip friction to the whole car through the body.
    fn accelerations(&self, push: f64) -> (f64, f64) {
        let mount = if self.hung_kg > 0.0 {
            // A mount with free play carries nothing until the play is taken up.
            let d = self.y - self.x;
            let engaged = d.signum() * (d.abs() - self.gap_m).max(0.0);
            let damping = if engaged != 0.0 {
                self.c * (self.w - self.v)
            } else {
                0.0
            };
            self.k * engaged + damping
        } else {
            0.0
        };
        let mut friction = 0.0;
        if self.kinetic_n > 0.0 {
            if self.v.abs() > 1e-6 {
                friction = -self.kinetic_n * self.v.signum();
            } else {
                let applied = push + mount;
                friction = if applied.abs() <= self.static_n {
                    -applied
                } else {
                    -self.kinetic_n * applied.signum()
                };
            }
        }
        let a_body = (push + mount + friction) / self.body_kg;
        let a_hung = if self.hung_kg > 0.0 {
            -mount / self.hung_kg
        } else {
            0.0
        };
        (a_body, a_hung)
    }

    /// Semi-implicit Euler step; a sliding vehicle that would reverse stops instead.
    fn step(&mut self, push: f64, h: f64) -> f64 {
        let (a, b) = self.accelerations(push);
        let v_new = self.v + a * h;
        if self.kinetic_n > 0.0 && self.v != 0.0 && v_new * self.v < 0.0 {
            self.v = 0.0;
        } else {
            self.v = v_new;
        }
        self.x += self.v * h;
        if self.hung_kg > 0.0 {
            self.w += b * h;
            self.y += self.w * h;
        } else {
            self.w = self.v;
            self.y = self.x;
        }
        a
    }
}

/// Runs the truth model of `s` and samples it every `s.sample_dt_s` from first contact for
/// `samples` samples.
pub fn run(s: &Scenario, samples: usize) -> TruthSamples {
    let effects = s.effects();
    let effect = effects.as_slice();
    let true_mass = |who: Role, stated: f64| {
        effect.iter().fold(stated, |m, e| match *e {
            TrueEffect::MassError {
                vehicle,
                true_mass_kg,
            } if vehicle == who => true_mass_kg,
            _ => m,
        })
    };
    let mut bullet = Car::new(
        true_mass(Role::Bullet, s.bullet_mass_kg),
        s.impact_speed_mps,
        Role::Bullet,
        effect,
    );
    let mut target = Car::new(
        true_mass(Role::Target, s.target_mass_kg),
        0.0,
        Role::Target,
        effect,
    );
    let mut bumper = Bumper {
        curve: &s.curve,
        two_stage: match s.out_of_vocabulary {
            Some(OutOfVocabulary::TwoStage {
                deformation_m,
                gap_m,
                stiffening,
            }) => Some((deformation_m, gap_m, stiffening)),
            _ => None,
        },
        restitution: s.restitution,
        largest_m: 0.0,
        absorbed_j: 0.0,
        force_at_largest_n: 0.0,
        failed_progress: 0.0,
    };
    let per_sample = (s.sample_dt_s / STEP_S).round() as usize;
    let h = s.sample_dt_s / per_sample as f64;
    let mut out = TruthSamples::default();
    // Yaw: the force turns away from x as the impulse builds up.
    let (yaw_final, expected_impulse) = match s.out_of_vocabulary {
        Some(OutOfVocabulary::Yaw { final_angle_rad }) => {
            let mu = s.bullet_mass_kg * s.target_mass_kg / (s.bullet_mass_kg + s.target_mass_kg);
            (
                final_angle_rad,
                mu * s.impact_speed_mps * (1.0 + s.restitution),
            )
        }
        _ => (0.0, 1.0),
    };
    let mut impulse = 0.0;
    let along_x = |impulse: f64| (yaw_final * (impulse / expected_impulse).min(1.0)).cos();
    for _ in 0..samples {
        let chi = bullet.x - target.x;
        let f = bumper.force(chi, bullet.v - target.v, effect);
        let fx = f * along_x(impulse);
        out.force_n.push(f);
        out.bullet_accel_mps2.push(bullet.accelerations(-fx).0);
        out.target_accel_mps2.push(target.accelerations(fx).0);
        out.deformation_m.push(chi);
        for _ in 0..per_sample {
            let chi = bullet.x - target.x;
            let f = bumper.force(chi, bullet.v - target.v, effect);
            let fx = f * along_x(impulse);
            impulse += f * h;
            bullet.step(-fx, h);
            target.step(fx, h);
            bumper.advance(bullet.x - target.x, effect);
        }
    }
    out
}

/// The bullet's accelerometer before impact: a braked bullet is already decelerating.
pub fn pre_impact_bullet_accel(s: &Scenario) -> f64 {
    s.effects()
        .iter()
        .map(|e| match *e {
            TrueEffect::TireForces {
                vehicle: Role::Bullet,
                kinetic_n,
                ..
            } => -kinetic_n / s.bullet_mass_kg,
            _ => 0.0,
        })
        .sum()
}
