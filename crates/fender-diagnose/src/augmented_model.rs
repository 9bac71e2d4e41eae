//! `AugmentedModel`: the paper's two-mass model plus the optional blocks that the effects switch
//! on — a second, separately moving mass in a vehicle (extra degree of freedom), a tire or brake
//! force (extra force), a rate term and a failure in the bumper law (changed law), and an
//! accelerometer offset (changed sensor reading). With every block off it is the paper's model.
//!
//! The model is integrated with [`fender_core::model::rk4_step_from`] on the comparison time
//! base, each step starting from the derivative its last sample evaluated, and its channels pass
//! through the same filters as the recording (the recording's own class, then the comparison
//! band; see [`super::observation`]) before comparison.

use fender_core::law::{BumperLaw, LawState};
use fender_core::model::rk4_step_from;
use fender_core::recording::integrate;
use fender_core::recording::{cfc_filter_many, Cfc};
use fender_core::{names, Trace};

/// A vehicle that is two masses joined by a spring and damper (body on suspension, engine on
/// mounts) instead of one rigid mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondMass {
    /// Fraction of the vehicle's mass rigidly attached to the accelerometer, 0..1.
    pub instrumented_fraction: f64,
    /// Natural frequency of the two-mass mode, Hz.
    pub frequency_hz: f64,
    /// Damping ratio of that mode.
    pub damping_ratio: f64,
    /// True when the bumper force acts on the instrumented part (a body on its suspension);
    /// false when it acts on the other part (an engine stack loaded ahead of the accelerometer).
    pub force_on_instrumented: bool,
    /// `None`: an elastic mount (suspension, engine mounts) that carries tension and compression.
    /// `Some(ε)`: a crushing coupling (front structure collapsing between an engine stack and the
    /// body) that carries compression only, unloads returning ε² of its stored energy and keeps
    /// its permanent set.
    pub coupling_restitution: Option<f64>,
    /// Free play of an elastic mount: it carries nothing until the two parts have moved this far
    /// apart (either way), m; 0 for a mount without play.
    pub free_play_m: f64,
    /// Largest force an elastic mount carries before it yields (slides at that force), N;
    /// `None` for a mount that does not yield.
    pub yield_force_n: Option<f64>,
    /// The other part meets the other vehicle (or the barrier) itself after a free travel: a
    /// second crush path that engages late. `None`: it only acts through the coupling.
    pub stack: Option<Stack>,
}

/// A second crush path: the non-instrumented part (an engine and the radiator stack ahead of it)
/// meets the other vehicle or the barrier after a free travel and crushes against it. The
/// bumper law then stands for the total force, the stack's share included: the structure that
/// loads the instrumented body carries the law's force less the stack's (never below zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stack {
    /// Travel of the part towards the other vehicle before the stack engages, m.
    pub gap_m: f64,
    /// Frequency of the part on the stack's stiffness, √(k/m)/2π, Hz.
    pub frequency_hz: f64,
    /// Restitution of the stack's crush (unloading returns ε² of the stored energy).
    pub restitution: f64,
}

impl SecondMass {
    /// An elastic or crushing coupling without play, yield or stack.
    pub fn coupling(
        instrumented_fraction: f64,
        frequency_hz: f64,
        damping_ratio: f64,
        force_on_instrumented: bool,
        coupling_restitution: Option<f64>,
    ) -> Self {
        SecondMass {
            instrumented_fraction,
            frequency_hz,
            damping_ratio,
            force_on_instrumented,
            coupling_restitution,
            free_play_m: 0.0,
            yield_force_n: None,
            stack: None,
        }
    }
}

/// A longitudinal tire or brake force on a vehicle (Coulomb friction, regularised near rest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TireForce {
    /// Force while the tires slide, N.
    pub kinetic_force_n: f64,
    /// Largest force the tires hold at rest, N (≥ kinetic).
    pub static_force_n: f64,
    /// When the force starts to build, s from first contact (`f64::NEG_INFINITY`: it always
    /// acts in full).
    pub onset_s: f64,
    /// How long it takes to build linearly to full, s (0: at once).
    pub ramp_s: f64,
}

impl TireForce {
    /// A force acting in full throughout (a vehicle held on its brakes, a tire drag).
    pub fn constant(kinetic_force_n: f64, static_force_n: f64) -> Self {
        TireForce {
            kinetic_force_n,
            static_force_n,
            onset_s: f64::NEG_INFINITY,
            ramp_s: 0.0,
        }
    }

    /// The force at time `t`, s: both limits scaled by how far the build-up has come.
    fn at(self, t: f64) -> Self {
        let share = if t < self.onset_s {
            0.0
        } else if self.ramp_s > 0.0 {
            ((t - self.onset_s) / self.ramp_s).min(1.0)
        } else {
            1.0
        };
        TireForce {
            kinetic_force_n: share * self.kinetic_force_n,
            static_force_n: share * self.static_force_n,
            ..self
        }
    }
}

/// The blocks of one vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleBlocks {
    /// The mass that moves, kg (the stated mass unless a mass error is modelled).
    pub mass_kg: f64,
    /// A separately moving part, if any.
    pub second_mass: Option<SecondMass>,
    /// A tire or brake force, if any.
    pub tire: Option<TireForce>,
    /// Zero offset of the vehicle's accelerometer, m/s².
    pub accel_offset_mps2: f64,
}

impl VehicleBlocks {
    /// A rigid vehicle of `mass_kg` with an ideal accelerometer.
    pub fn rigid(mass_kg: f64) -> Self {
        VehicleBlocks {
            mass_kg,
            second_mass: None,
            tire: None,
            accel_offset_mps2: 0.0,
        }
    }
}

/// A failure of a bumper component: past `deformation_m` the force keeps only a fraction of
/// the law's, less the load the failed component carried.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    /// Deformation at which the component fails, m.
    pub deformation_m: f64,
    /// Fraction of the law's force retained after the failure, 0..1.
    pub retained_fraction: f64,
    /// Force the failed component carried and no longer does, N.
    pub shed_force_n: f64,
}

/// Changes to the bumper law.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactBlocks {
    /// Multiplicative rate term: F = F_law·(1 + k·χ̇) + c·χ̇, k in s/m.
    pub rate_coefficient_s_per_m: f64,
    /// Additive viscous term c of the rate law, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Power-law rate term while compressing: F_law·g·(χ̇/v_ref)^p joins the multiplicative
    /// term for χ̇ > 0 (a plastic flow stress; the elastic unloading has none); g.
    pub rate_power_gain: f64,
    /// Its exponent p.
    pub rate_power_exponent: f64,
    /// Its reference rate v_ref (the impact speed), m/s.
    pub rate_reference_mps: f64,
    /// A component failure, if any.
    pub failure: Option<Failure>,
}

/// The paper's model with optional blocks.
#[derive(Debug, Clone)]
pub struct AugmentedModel {
    /// The bumper-system law (QS compression curve and rebound rule).
    pub law: BumperLaw,
    /// Closing speed at first contact, m/s.
    pub impact_speed_mps: f64,
    /// The bullet's blocks.
    pub bullet: VehicleBlocks,
    /// The target's blocks; `None` for a rigid barrier.
    pub target: Option<VehicleBlocks>,
    /// The law's blocks.
    pub contact: ContactBlocks,
}

/// What the model's instruments read, on the comparison time base, filtered like the recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// Time at which the model's bumpers stop touching (the contact force has returned to zero
    /// after its peak while the bumpers part), s; the end of the record when they never separate.
    pub contact_end_s: f64,
    /// Impact force at the contact, N.
    pub force_n: Vec<f64>,
    /// Bullet accelerometer, m/s².
    pub bullet_accel_mps2: Vec<f64>,
    /// Target accelerometer, m/s² (zeros for a barrier).
    pub target_accel_mps2: Vec<f64>,
    /// Deformation χ, m.
    pub deformation_m: Vec<f64>,
    /// Bullet velocity integrated from its accelerometer (Eq. 4), m/s.
    pub bullet_velocity_mps: Vec<f64>,
    /// Target velocity integrated from its accelerometer (Eq. 5), m/s.
    pub target_velocity_mps: Vec<f64>,
    /// Acceleration of the bullet's other part (the one its accelerometer is not on; the whole
    /// vehicle when rigid), m/s²: what an accelerometer on that part would read.
    pub bullet_other_accel_mps2: Vec<f64>,
    /// The same for the target, m/s².
    pub target_other_accel_mps2: Vec<f64>,
    /// The lag of each recorded channel the prediction was aligned by (`super::sensor_lag`), s;
    /// empty before alignment.
    pub sensor_lags_s: Vec<(&'static str, f64)>,
    /// What the model did over its first contact, unfiltered, for the answer check.
    pub contact: ContactFigures,
}

/// The model's first contact as it integrated it (no filter, no sensor): the vehicles' motion
/// at its end and where their kinetic energy went, for the answer check (`super::answer_check`).
/// Vectors are `[bullet, target]`; a vehicle's velocity is its centre of mass's (both parts).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactFigures {
    /// The end of the first contact, s from first contact: the sample where the bumpers parted,
    /// or the record's last when they did not.
    pub end_s: f64,
    /// True when the bumpers parted within the record.
    pub separated: bool,
    /// The vehicles' velocities at the end, m/s.
    pub velocity_mps: [f64; 2],
    /// The largest deformation and its time, (m, s).
    pub max_deformation: (f64, f64),
    /// The peak contact force and its time, (N, s).
    pub peak_force: (f64, f64),
    /// The largest acceleration magnitude of each vehicle's loaded part, m/s².
    pub peak_accel_mps2: [f64; 2],
    /// The vehicles' kinetic energy at first contact, J.
    pub initial_kinetic_j: f64,
    /// Each vehicle's kinetic energy at the end (both parts), J.
    pub final_kinetic_j: [f64; 2],
    /// Work taken from the vehicles' motion by the contact (the bumper law and a stack) while it
    /// loads, and given back while it unloads, J.
    pub contact_work_j: (f64, f64),
    /// Work taken by the couplings between a vehicle's parts (stored in a mount's spring, or
    /// dissipated by its damper or its crush), J.
    pub mounts_work_j: f64,
    /// Work taken by the tyre or brake forces, J.
    pub tyres_work_j: f64,
    /// The integration step, s.
    pub step_s: f64,
}

impl Prediction {
    /// The prediction as a [`Trace`] in interchange channel names, on the given time base.
    pub fn to_trace(&self, start_s: f64, dt_s: f64) -> Trace {
        let mut trace = Trace::new(start_s, dt_s);
        trace.set_channel(names::CONTACT_FORCE, "N", self.force_n.clone());
        trace.set_channel(names::BULLET_ACCEL, "m/s^2", self.bullet_accel_mps2.clone());
        trace.set_channel(names::TARGET_ACCEL, "m/s^2", self.target_accel_mps2.clone());
        trace.set_channel(names::DEFORMATION, "m", self.deformation_m.clone());
        trace.set_channel(
            names::BULLET_VELOCITY,
            "m/s",
            self.bullet_velocity_mps.clone(),
        );
        trace.set_channel(
            names::TARGET_VELOCITY,
            "m/s",
            self.target_velocity_mps.clone(),
        );
        trace
    }
}

/// Standard gravity, m/s².
use fender_core::STANDARD_GRAVITY_MPS2 as G;
/// Velocity scale of the friction regularisation, m/s.
const FRICTION_SLIP_MPS: f64 = 0.01;
/// Largest integration step, s.
const MAX_STEP_S: f64 = 2e-4;

/// Per-vehicle constants derived from the blocks.
#[derive(Clone, Copy)]
struct Body {
    /// Mass of the part the bumper force acts on, kg.
    loaded_kg: f64,
    /// Mass of the other part, kg (0 when rigid).
    other_kg: f64,
    stiffness_npm: f64,
    damping_nspm: f64,
    instrument_on_loaded: bool,
    /// Restitution of a crushing coupling; `None` for an elastic one.
    crush_restitution: Option<f64>,
    /// Free play of an elastic coupling, m.
    free_play_m: f64,
    /// Yield force of an elastic coupling, N (infinite when it does not yield).
    yield_force_n: f64,
    /// The second crush path of the other part: (gap, stiffness, restitution).
    stack: Option<(f64, f64, f64)>,
    /// +1 for the bullet, −1 for the target: the sign that makes coupling compression positive
    /// when the other part closes on the loaded part from behind.
    direction: f64,
    tire: Option<TireForce>,
    /// Accelerometer zero offset, m/s².
    offset: f64,
}

impl Body {
    fn new(v: &VehicleBlocks, direction: f64) -> Self {
        let (loaded_kg, other_kg, k, c, on_loaded) = match v.second_mass {
            Some(s) => {
                let m_i = s.instrumented_fraction * v.mass_kg;
                let m_o = v.mass_kg - m_i;
                let (loaded, other) = if s.force_on_instrumented {
                    (m_i, m_o)
                } else {
                    (m_o, m_i)
                };
                let m_eff = loaded * other / v.mass_kg;
                let omega = 2.0 * std::f64::consts::PI * s.frequency_hz;
                let k = m_eff * omega * omega;
                let c = 2.0 * s.damping_ratio * (k * m_eff).sqrt();
                (loaded, other, k, c, s.force_on_instrumented)
            }
            None => (v.mass_kg, 0.0, 0.0, 0.0, true),
        };
        Body {
            loaded_kg,
            other_kg,
            stiffness_npm: k,
            damping_nspm: c,
            instrument_on_loaded: on_loaded,
            crush_restitution: v.second_mass.and_then(|s| s.coupling_restitution),
            free_play_m: v.second_mass.map_or(0.0, |s| s.free_play_m),
            yield_force_n: v
                .second_mass
                .and_then(|s| s.yield_force_n)
                .unwrap_or(f64::INFINITY),
            stack: v.second_mass.and_then(|s| {
                let st = s.stack?;
                let omega = 2.0 * std::f64::consts::PI * st.frequency_hz;
                Some((st.gap_m, other_kg * omega * omega, st.restitution))
            }),
            direction,
            tire: v.tire,
            offset: v.accel_offset_mps2,
        }
    }

    /// Compression of the coupling for state (x, v, y, w).
    fn compression(&self, s: &[f64]) -> f64 {
        self.direction * (s[2] - s[0])
    }

    /// Force of the coupling on the loaded part along +x; `largest` is the largest compression
    /// reached so far (used by a crushing coupling).
    fn coupling(&self, s: &[f64], largest: f64) -> f64 {
        let (x, v, y, w) = (s[0], s[1], s[2], s[3]);
        let (k, c) = (self.stiffness_npm, self.damping_nspm);
        match self.crush_restitution {
            None => {
                // Free play: nothing until the parts have moved `free_play_m` apart; a yielding
                // mount slides at its yield force.
                let d = y - x;
                let engaged = d.signum() * (d.abs() - self.free_play_m).max(0.0);
                if engaged == 0.0 {
                    return 0.0;
                }
                (k * engaged + c * (w - v)).clamp(-self.yield_force_n, self.yield_force_n)
            }
            Some(e) => {
                let d = self.compression(s);
                let rate = self.direction * (w - v);
                let elastic = crush(k, e, d, largest);
                if elastic <= 0.0 {
                    return 0.0;
                }
                self.direction * (elastic + c * rate).max(0.0)
            }
        }
    }

    /// Penetration of the stack into the other vehicle whose loaded part is at `x_other`: the
    /// other part's travel towards it beyond the gap (negative before it engages), m.
    fn stack_penetration(&self, s: &[f64], x_other: f64) -> f64 {
        match self.stack {
            Some((gap, _, _)) => self.direction * (s[2] - x_other) - gap,
            None => f64::NEG_INFINITY,
        }
    }

    /// Magnitude of the stack's crush force at penetration `p`, `largest` the largest so far.
    fn stack_force(&self, p: f64, largest: f64) -> f64 {
        match self.stack {
            Some((_, k, e)) if p > 0.0 => crush(k, e, p, largest),
            _ => 0.0,
        }
    }

    /// The forces on the parts for state (x, v, y, w) under contact force `f` along +x on the
    /// loaded part and `f_other` on the other part; `largest` as in [`Body::coupling`].
    fn loads(&self, s: &[f64], f: f64, f_other: f64, largest: f64, time: f64) -> Loads {
        let tire = self
            .tire
            .map_or(0.0, |t| friction(t.at(time), s[1], f + f_other));
        let coupling = if self.other_kg > 0.0 {
            self.coupling(s, largest)
        } else {
            0.0
        };
        Loads {
            contact: [f, f_other],
            tire,
            coupling,
        }
    }

    /// Accelerations (loaded part, other part) under `loads`.
    fn accelerations(&self, l: &Loads) -> (f64, f64) {
        if self.other_kg <= 0.0 {
            return ((l.contact[0] + l.contact[1] + l.tire) / self.loaded_kg, 0.0);
        }
        (
            (l.contact[0] + l.tire + l.coupling) / self.loaded_kg,
            (l.contact[1] - l.coupling) / self.other_kg,
        )
    }

    /// The power `loads` give the parts at state (x, v, y, w), by route: [contact, coupling,
    /// tyres], W.
    fn powers(&self, s: &[f64], l: &Loads) -> [f64; 3] {
        let v = s[1];
        let w = if self.other_kg > 0.0 { s[3] } else { v };
        [
            l.contact[0] * v + l.contact[1] * w,
            l.coupling * (v - w),
            l.tire * v,
        ]
    }

    /// The velocity of the vehicle's centre of mass and its kinetic energy at state
    /// (x, v, y, w).
    fn motion(&self, s: &[f64]) -> (f64, f64) {
        let (m, m_o) = (self.loaded_kg, self.other_kg);
        let w = if m_o > 0.0 { s[3] } else { 0.0 };
        (
            (m * s[1] + m_o * w) / (m + m_o),
            0.5 * (m * s[1] * s[1] + m_o * w * w),
        )
    }

    /// The accelerometer's reading before impact, moving at `v`: the offset, plus the brake
    /// deceleration of a braked vehicle that is already moving.
    fn pre_impact_reading(&self, v: f64, time: f64) -> f64 {
        let m = self.loaded_kg + self.other_kg;
        let brake = match self.tire.map(|t| t.at(time)) {
            Some(t) if v.abs() > FRICTION_SLIP_MPS => -t.kinetic_force_n * v.signum() / m,
            _ => 0.0,
        };
        self.offset + brake
    }

    /// What an accelerometer on the part without the vehicle's accelerometer reads (the same
    /// as [`Body::reading`] for a rigid vehicle).
    fn other_reading(&self, a_loaded: f64, a_other: f64) -> f64 {
        let a = if self.other_kg <= 0.0 || !self.instrument_on_loaded {
            a_loaded
        } else {
            a_other
        };
        a + self.offset
    }

    /// The accelerometer's reading given the two accelerations.
    fn reading(&self, a_loaded: f64, a_other: f64) -> f64 {
        let a = if self.instrument_on_loaded || self.other_kg <= 0.0 {
            a_loaded
        } else {
            a_other
        };
        a + self.offset
    }
}

/// The forces along +x on a vehicle's two parts at one state, N.
#[derive(Debug, Clone, Copy)]
struct Loads {
    /// Contact forces (the bumpers, a stack) on the loaded part and on the other part.
    contact: [f64; 2],
    /// The tyre or brake force on the loaded part.
    tire: f64,
    /// The coupling's force on the loaded part (its reaction acts on the other part).
    coupling: f64,
}

/// A crushing element of stiffness `k` at compression `d` (≥ 0), `largest` the largest so far:
/// it loads along k·d and unloads on a line that returns ε² of the stored energy; never pulls.
fn crush(k: f64, e: f64, d: f64, largest: f64) -> f64 {
    if d >= largest {
        k * d
    } else {
        (k * largest - k / (e * e) * (largest - d)).max(0.0)
    }
}

/// Regularised Coulomb friction opposing velocity `v`; near rest up to the static limit
/// balances the applied force `applied`.
fn friction(t: TireForce, v: f64, applied: f64) -> f64 {
    let z = v / FRICTION_SLIP_MPS;
    let sliding = -t.kinetic_force_n * z.tanh();
    // Near rest the tires resist whatever is applied, up to the static limit.
    let hold = (-applied).clamp(-t.static_force_n, t.static_force_n);
    // exp(−z²) is exactly 0 in f64 beyond z² ≈ 745.13; it is not called there, as its
    // underflow path is slow.
    let near_rest = if z * z > 745.2 { 0.0 } else { (-z * z).exp() };
    near_rest * hold + (1.0 - near_rest) * sliding
}

impl AugmentedModel {
    /// The contact force for deformation `chi`, rate `rate`, law state and whether the component
    /// has failed.
    fn contact_force(&self, chi: f64, rate: f64, state: &LawState, failed: bool) -> f64 {
        let base = self.law.force(chi, state);
        if base <= 0.0 {
            return 0.0;
        }
        let c = &self.contact;
        let (retained, shed) = match c.failure {
            Some(f) if failed || chi > f.deformation_m => (f.retained_fraction, f.shed_force_n),
            _ => (1.0, 0.0),
        };
        let power = if c.rate_power_gain > 0.0 && rate > 0.0 {
            c.rate_power_gain * (rate / c.rate_reference_mps).powf(c.rate_power_exponent)
        } else {
            0.0
        };
        let f = (base * retained - shed).max(0.0)
            * (1.0 + c.rate_coefficient_s_per_m * rate + power)
            + c.damping_n_s_per_m * rate;
        f.max(0.0)
    }

    /// Runs the model on a time base of `n` samples from `start_s` every `dt_s` (first contact at
    /// zero) and returns what the instruments read, passed through `filters` in turn.
    ///
    /// Stages: the instruments' readings before impact, the integration of the contact from
    /// sample to sample, then the filters and the integrated velocities.
    pub fn predict(&self, start_s: f64, dt_s: f64, n: usize, filters: &[Cfc]) -> Prediction {
        let substeps = (dt_s / MAX_STEP_S).ceil().max(1.0) as usize;
        let h = dt_s / substeps as f64;
        let v0 = self.impact_speed_mps;
        let mut run = Integration::new(self);
        let mut force = Vec::with_capacity(n);
        let mut readings: [Vec<f64>; 4] = std::array::from_fn(|_| Vec::with_capacity(n));
        let mut chi = Vec::with_capacity(n);
        let mut peak_force = 0.0f64;
        let mut contact_end_s = start_s + (n.saturating_sub(1)) as f64 * dt_s;
        let mut separated = false;
        let mut watch = ContactFigures {
            step_s: h,
            ..ContactFigures::default()
        };
        let mut contact = None;
        for i in 0..n {
            let t = start_s + i as f64 * dt_s;
            let (f, r, d) = if t < -0.5 * dt_s {
                let rest_b = run.bullet.pre_impact_reading(v0, t);
                let rest_t = run
                    .target
                    .as_ref()
                    .map_or(0.0, |b| b.pre_impact_reading(0.0, t));
                (0.0, [rest_b, rest_t, rest_b, rest_t], 0.0)
            } else {
                run.advance_to(t, h);
                let (f, r) = run.sample();
                peak_force = peak_force.max(f);
                if contact.is_none() {
                    run.watch(&mut watch, t, f);
                }
                // Separation is the force's return to zero while the bumpers part, not a zero
                // of a curve's toe or dip during compression.
                let parting = run.s[1] - run.s[5] < 0.0;
                if !separated && peak_force > 0.0 && f <= 0.0 && parting {
                    separated = true;
                    contact_end_s = t;
                    contact = Some(run.figures(&watch, t, true));
                }
                (f, r, run.s[0] - run.s[4])
            };
            force.push(f);
            for (out, v) in readings.iter_mut().zip(r) {
                out.push(v);
            }
            chi.push(d);
        }
        let has_other = |b: Option<&Body>| b.is_some_and(|b| b.other_kg > 0.0);
        let moving = Moving {
            target: run.target.is_some(),
            bullet_other: has_other(Some(&run.bullet)),
            target_other: has_other(run.target.as_ref()),
        };
        let contact = contact.unwrap_or_else(|| run.figures(&watch, contact_end_s.max(0.0), false));
        let channels = filtered(force, readings, chi, moving, dt_s, filters);
        let zero = contact_index(start_s, dt_s, n);
        let velocity = |a: &[f64], initial: f64| {
            let zero = zero.min(a.len());
            let mut v = vec![initial; zero];
            v.extend(integrate(&a[zero..], dt_s, initial));
            v
        };
        let bullet_velocity_mps = velocity(&channels.bullet_accel_mps2, v0);
        // Without a target (a rigid barrier) its acceleration is zero throughout, and so is its
        // velocity.
        let target_velocity_mps = if moving.target {
            velocity(&channels.target_accel_mps2, 0.0)
        } else {
            vec![0.0; n]
        };
        Prediction {
            contact_end_s,
            force_n: channels.force_n,
            bullet_accel_mps2: channels.bullet_accel_mps2,
            target_accel_mps2: channels.target_accel_mps2,
            deformation_m: channels.deformation_m,
            bullet_velocity_mps,
            target_velocity_mps,
            bullet_other_accel_mps2: channels.bullet_other_accel_mps2,
            target_other_accel_mps2: channels.target_other_accel_mps2,
            sensor_lags_s: Vec::new(),
            contact,
        }
    }
}

/// Which channels can move: a channel that cannot (no target, a rigid vehicle's other part) is
/// not filtered.
#[derive(Debug, Clone, Copy)]
struct Moving {
    target: bool,
    bullet_other: bool,
    target_other: bool,
}

/// The model's channels after the filters (units as in [`Prediction`]).
struct Filtered {
    force_n: Vec<f64>,
    bullet_accel_mps2: Vec<f64>,
    target_accel_mps2: Vec<f64>,
    deformation_m: Vec<f64>,
    bullet_other_accel_mps2: Vec<f64>,
    target_other_accel_mps2: Vec<f64>,
}

/// The model's channels through the filters, in one sweep each.
fn filtered(
    force: Vec<f64>,
    readings: [Vec<f64>; 4],
    chi: Vec<f64>,
    moving: Moving,
    dt_s: f64,
    filters: &[Cfc],
) -> Filtered {
    let [acc_b, acc_t, other_b, other_t] = readings;
    let mut channels = vec![force, acc_b, chi];
    for (on, x) in [
        (moving.target, acc_t.clone()),
        (moving.bullet_other, other_b),
        (moving.target_other, other_t),
    ] {
        if on {
            channels.push(x);
        }
    }
    let mut filtered = filters
        .iter()
        .fold(channels, |xs, &class| cfc_filter_many(&xs, dt_s, class))
        .into_iter();
    let mut next = || filtered.next().expect("one filtered channel per input");
    let (force_n, bullet_accel_mps2, deformation_m) = (next(), next(), next());
    let target_accel_mps2 = if moving.target { next() } else { acc_t };
    // A rigid vehicle's other part is the vehicle itself.
    let bullet_other_accel_mps2 = if moving.bullet_other {
        next()
    } else {
        bullet_accel_mps2.clone()
    };
    let target_other_accel_mps2 = if moving.target_other {
        next()
    } else {
        target_accel_mps2.clone()
    };
    Filtered {
        force_n,
        bullet_accel_mps2,
        target_accel_mps2,
        deformation_m,
        bullet_other_accel_mps2,
        target_other_accel_mps2,
    }
}

/// The contact as the model integrates it: both vehicles' state, the law's, and how far the
/// parts have crushed.
struct Integration<'m> {
    model: &'m AugmentedModel,
    bullet: Body,
    target: Option<Body>,
    /// State: bullet (x, v, y, w), target (x, v, y, w) (x, v of the loaded part), then the work
    /// taken from the motion ([`WORK`]: contact loading, contact unloading, couplings, tyres).
    s: [f64; STATE],
    state: LawState,
    failed: bool,
    /// Largest coupling compression of (bullet, target) so far, then the largest stack
    /// penetration of (bullet, target).
    crushed: [f64; 4],
    stepped_to: f64,
    /// The derivative at the current state, when the last sample evaluated it there.
    at_sample: Option<[f64; STATE]>,
}

/// Length of the integrated state: eight of motion, four of work.
const STATE: usize = 12;
/// Where the work terms start in the state.
const WORK: usize = 8;

impl<'m> Integration<'m> {
    fn new(model: &'m AugmentedModel) -> Integration<'m> {
        let v0 = model.impact_speed_mps;
        Integration {
            model,
            bullet: Body::new(&model.bullet, 1.0),
            target: model.target.as_ref().map(|t| Body::new(t, -1.0)),
            s: [0.0, v0, 0.0, v0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            state: LawState::new(),
            failed: false,
            crushed: [0.0; 4],
            stepped_to: 0.0,
            at_sample: None,
        }
    }

    /// The state's derivative, the total contact force and the readings (bullet, target, each
    /// vehicle's other part) at state `s` and `time`.
    fn derivative(
        &self,
        s: &[f64; STATE],
        crushed: &[f64; 4],
        time: f64,
    ) -> ([f64; STATE], f64, [f64; 4]) {
        let (bullet, target) = (&self.bullet, &self.target);
        let chi = s[0] - s[4];
        let rate = s[1] - s[5];
        let law = self
            .model
            .contact_force(chi, rate, &self.state, self.failed);
        // A second crush path carries part of the law's total force.
        let stack_b = bullet.stack_force(bullet.stack_penetration(&s[0..4], s[4]), crushed[2]);
        let stack_t = target.as_ref().map_or(0.0, |t| {
            t.stack_force(t.stack_penetration(&s[4..8], s[0]), crushed[3])
        });
        let f = (law - stack_b - stack_t).max(0.0);
        let on_bullet = bullet.loads(&s[0..4], -f - stack_t, -stack_b, crushed[0], time);
        let (ab, ab2) = bullet.accelerations(&on_bullet);
        let mut power = bullet.powers(&s[0..4], &on_bullet);
        let (at, at2) = match target {
            Some(t) => {
                let on_target = t.loads(&s[4..8], f + stack_b, stack_t, crushed[1], time);
                for (p, q) in power.iter_mut().zip(t.powers(&s[4..8], &on_target)) {
                    *p += q;
                }
                t.accelerations(&on_target)
            }
            None => (0.0, 0.0),
        };
        // The work each route takes from the vehicles' motion.
        let [contact, mounts, tyres] = power.map(|p| -p);
        let ds = [
            s[1],
            ab,
            s[3],
            ab2,
            s[5],
            at,
            s[7],
            at2,
            contact.max(0.0),
            (-contact).max(0.0),
            mounts,
            tyres,
        ];
        let rb = bullet.reading(ab, ab2);
        let rt = target.as_ref().map_or(0.0, |t| t.reading(at, at2));
        let other_b = bullet.other_reading(ab, ab2);
        let other_t = target.as_ref().map_or(0.0, |t| t.other_reading(at, at2));
        (ds, f + stack_b + stack_t, [rb, rt, other_b, other_t])
    }

    /// Steps of `h` (RK4, the crush and the law's state held over a step) up to sample time `t`.
    fn advance_to(&mut self, t: f64, h: f64) {
        while self.stepped_to < t - 0.5 * h {
            let held = self.crushed;
            let first = match self.at_sample.take() {
                Some(k1) => k1,
                None => self.derivative(&self.s, &held, self.stepped_to).0,
            };
            let s = rk4_step_from(&self.s, &first, self.stepped_to, h, |x, time| {
                self.derivative(x, &held, time).0
            });
            self.s = s;
            let s = &mut self.s;
            if self.target.is_none() {
                s[4..8].fill(0.0);
            }
            let crushed = &mut self.crushed;
            crushed[0] = crushed[0].max(self.bullet.compression(&s[0..4]));
            crushed[2] = crushed[2].max(self.bullet.stack_penetration(&s[0..4], s[4]));
            if let Some(t) = &self.target {
                crushed[1] = crushed[1].max(t.compression(&s[4..8]));
                crushed[3] = crushed[3].max(t.stack_penetration(&s[4..8], s[0]));
            }
            let d = s[0] - s[4];
            self.model.law.update(d, &mut self.state);
            if let Some(f) = self.model.contact.failure {
                self.failed |= self.state.max_deformation() > f.deformation_m;
            }
            self.stepped_to += h;
        }
    }

    /// Notes the peaks of the first contact at sample time `t`, the contact force being `f`.
    fn watch(&self, w: &mut ContactFigures, t: f64, f: f64) {
        let chi = self.s[0] - self.s[4];
        if chi > w.max_deformation.0 {
            w.max_deformation = (chi, t);
        }
        if f > w.peak_force.0 {
            w.peak_force = (f, t);
        }
        if let Some(ds) = &self.at_sample {
            w.peak_accel_mps2[0] = w.peak_accel_mps2[0].max(ds[1].abs());
            w.peak_accel_mps2[1] = w.peak_accel_mps2[1].max(ds[5].abs());
        }
    }

    /// The first contact's figures, its peaks from `watch`, ending now at `t`.
    fn figures(&self, watch: &ContactFigures, t: f64, separated: bool) -> ContactFigures {
        let (v_b, ke_b) = self.bullet.motion(&self.s[0..4]);
        let (v_t, ke_t) = self
            .target
            .as_ref()
            .map_or((0.0, 0.0), |b| b.motion(&self.s[4..8]));
        let m_b = self.bullet.loaded_kg + self.bullet.other_kg;
        let v0 = self.model.impact_speed_mps;
        let work = &self.s[WORK..];
        ContactFigures {
            end_s: t,
            separated,
            velocity_mps: [v_b, v_t],
            initial_kinetic_j: 0.5 * m_b * v0 * v0,
            final_kinetic_j: [ke_b, ke_t],
            contact_work_j: (work[0], work[1]),
            mounts_work_j: work[2],
            tyres_work_j: work[3],
            ..*watch
        }
    }

    /// The contact force and the readings at the current state; the next step starts from it.
    fn sample(&mut self) -> (f64, [f64; 4]) {
        let (ds, f, r) = self.derivative(&self.s, &self.crushed, self.stepped_to);
        // The next step starts from this state at this time: its first stage is `ds`.
        self.at_sample = Some(ds);
        (f, r)
    }
}

/// Index of the first sample at or after first contact (the rule of [`fender_core::Trace::index_at`]).
pub fn contact_index(start_s: f64, dt_s: f64, n: usize) -> usize {
    let i = ((0.0 - start_s) / dt_s).ceil().max(0.0) as usize;
    i.min(n.saturating_sub(1))
}

/// Weight of a vehicle, N.
pub fn weight_n(mass_kg: f64) -> f64 {
    mass_kg * G
}
