//! The step phase of a 3-D crash: each step the bumper contact and the body contact are
//! measured at the current poses, the law, the face friction and the body law give the forces,
//! rapier steps, and the energy ledger, the peaks and the override events are kept. After
//! separation, once the bodies are apart, the run steps coarsely.

use super::bumper_contact::BumperContact;
use super::crash_recorder::{Recorder, StepForces};
use super::crash_world::{attitude, CrashWorld, WorldEnergy};
use super::energy_ledger::WorkMeter;
use super::face_friction::FaceFriction;
use fender_core::law::{BumperLaw, LawState};
use fender_core::model::EnergyLedger;
use fender_core::{Error, Result};
use rapier3d_f64::math::Vector;
use serde::{Deserialize, Serialize};

/// Stiffness of the body-to-body contact, N/m: stiff enough that 5 kJ of closing energy is
/// stopped within 2.2 cm (the bodies are not a crush model; they keep the vehicles from
/// passing through each other).
pub const BODY_STIFFNESS_NPM: f64 = 2.0e7;
/// Damping of the body-to-body contact, N·s/m (about 0.3 of critical for 300 kg).
pub const BODY_DAMPING_NSPM: f64 = 5.0e4;
/// Default coarse step once the bodies move freely after separation, s.
pub const COARSE_STEP_S: f64 = 2e-3;
/// Default solver iterations per coarse step.
pub const COARSE_ITERATIONS: usize = 2;
/// Gap beyond which the faces (from their permanent set) and the bodies count as apart for
/// coarse stepping, m.
const APART_GAP_M: f64 = 0.003;
/// A contact normal tilted more than this from the horizontal means the bumpers ride over
/// each other rather than push (45°).
const RIDE_OVER_NORMAL_Z: f64 = std::f64::consts::FRAC_1_SQRT_2;
/// Longest crash the run will wait for before giving up, s.
const MAX_TIME_S: f64 = 3.0;

/// One bumper riding over the other.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Override {
    /// When engagement was lost (0: the bumpers missed each other at impact), s.
    pub time_s: f64,
    /// `"bullet"` or `"target"`: whose bumper is above.
    pub rider: &'static str,
    /// Height of the bullet's bumper parts above the target's at that time, m.
    pub offset_m: f64,
}

/// An [`Override`] as its JSON reads back, before its rider is known to be one of the two.
#[derive(Deserialize)]
struct OverrideRecord {
    time_s: f64,
    rider: String,
    offset_m: f64,
}

impl<'de> Deserialize<'de> for Override {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let r = OverrideRecord::deserialize(d)?;
        let rider = ["bullet", "target"]
            .into_iter()
            .find(|rider| *rider == r.rider)
            .ok_or_else(|| {
                serde::de::Error::custom(format!("rider `{}` is not bullet or target", r.rider))
            })?;
        Ok(Override {
            time_s: r.time_s,
            rider,
            offset_m: r.offset_m,
        })
    }
}

/// What the step phase measured.
#[derive(Debug)]
pub struct StepRecord {
    /// The samples for trace and replay.
    pub recorder: Recorder,
    /// Largest deformation before separation, its time, and the force there.
    pub max_deformation: (f64, f64, f64),
    /// The deepest deformation the bumper law was loaded to while engaged, m.
    pub law_max_deformation_m: f64,
    /// Peak law (normal) force, N, and when it acted, s.
    pub peak_force_n: f64,
    /// Time of the peak law force, s.
    pub peak_force_time_s: f64,
    /// Peak chassis accelerations [bullet, target], m/s².
    pub peak_accel: [f64; 2],
    /// Separation time and the vehicles' x-velocities then, s and m/s.
    pub separation: (f64, f64, f64),
    /// The vehicles' x-velocities at first contact, m/s.
    pub initial_velocity: [f64; 2],
    /// The energy ledger.
    pub ledger: EnergyLedger,
    /// The first loss of engagement, if any.
    pub override_event: Option<Override>,
    /// When the face overlap fell to zero during contact, s.
    pub overlap_lost_s: Option<f64>,
    /// Deepest interpenetration of the body shapes, m.
    pub max_body_penetration_m: f64,
    /// Steps taken at the crash step and at the coarse step.
    pub steps: [usize; 2],
}

/// Settings of the step phase.
#[derive(Debug, Clone, Copy)]
pub struct StepSettings {
    /// The law's force multiplier (overlap-area or width scaling).
    pub scale: f64,
    /// Face friction coefficient.
    pub face_friction: f64,
    /// Trace sampling interval, s.
    pub sample_dt_s: f64,
    /// Trace length, s; `None` for max(0.3 s, 1.5 × pulse duration).
    pub duration_s: Option<f64>,
    /// Step and solver iterations once the bodies move freely after separation (`None`: the
    /// crash step throughout).
    pub coarse: Option<(f64, usize)>,
    /// The bumpers miss each other at the design heights and offsets (override at impact).
    pub missed: bool,
    /// Overlap area of the bumpers in the matched orientation, m² (for the overlap channel).
    pub reference_overlap_m2: f64,
}

/// The forces of one step and where they act.
struct Forces {
    step: StepForces,
    /// (point, force on the target) of the law with friction, and of the body contact.
    applied: [(Vector, Vector); 2],
}

/// Runs the step phase from first contact until the trace is complete.
///
/// Each step passes the same stages: measure the contacts and the law at the current poses,
/// watch for a loss of engagement, form the forces, keep the peaks, detect separation (closing
/// the ledger there), apply the forces and step while integrating the works, then choose the
/// next step.
pub fn run_steps(
    world: &mut CrashWorld,
    law: &BumperLaw,
    settings: &StepSettings,
) -> Result<StepRecord> {
    let mut run = StepRun::start(world, settings)?;
    loop {
        let probe = run.probe(world, law, settings);
        run.watch_engagement(world, &probe);
        let slip = world.relative_velocity_at(probe.contact.point);
        let friction_force =
            run.friction
                .update(probe.contact.normal, probe.normal_n, slip, probe.dt);
        let forces = body_and_total(
            probe.body.as_ref(),
            &probe.contact,
            probe.normal_n,
            friction_force,
            world,
        );
        run.track_peaks(&probe, &forces);
        run.detect_separation(world, law, &probe, &forces);
        run.advance(world, settings, &probe, &forces);
        if run.schedule(world, settings, &probe)? {
            break;
        }
    }
    world.set_step_s(run.fine_step, run.fine_iterations);
    Ok(run.into_record())
}

/// One step's measurement at the current poses: the contacts and the law's force.
struct Probe {
    t: f64,
    dt: f64,
    contact: BumperContact,
    /// The deepest body contact pair, and the deepest geometric interpenetration, m.
    body: Option<BumperContact>,
    geometric_penetration: f64,
    chi: f64,
    overlap_m2: f64,
    engaged: bool,
    normal_n: f64,
    /// The law's largest force within the step (the compression peak crossed, if any), N.
    crossed_peak: f64,
}

/// What the step phase carries from one step to the next.
struct StepRun {
    fine_step: f64,
    fine_iterations: usize,
    /// Steps between trace samples at the crash step.
    sample_every: usize,
    start: BumperContact,
    plane_x: f64,
    initial_velocity: [f64; 2],
    attitude0: [[f64; 2]; 2],
    energy0: [WorldEnergy; 2],
    potential: f64,
    recorder: Recorder,
    state: LawState,
    friction: FaceFriction,
    works: Works,
    max_deformation: (f64, f64, f64),
    peak_force_n: f64,
    peak_force_time_s: f64,
    peak_accel: [f64; 2],
    separation: Option<(f64, f64, f64)>,
    override_event: Option<Override>,
    overlap_lost_s: Option<f64>,
    max_body_penetration_m: f64,
    joining: JoiningPairs,
    /// A force has acted since first contact.
    loaded: bool,
    /// Time and deformation of the previous step.
    previous: (f64, f64),
    ledger_at_separation: Option<EnergyLedger>,
    /// The crushed faces' permanent set at separation (where the rebound branch reaches zero
    /// force), m: the law's faces are apart once the geometric deformation is below it.
    permanent_set_m: f64,
    step: usize,
    coarse_steps: usize,
}

impl StepRun {
    /// The state at first contact.
    fn start(world: &CrashWorld, settings: &StepSettings) -> Result<StepRun> {
        let fine_step = world.step_s();
        // Every step is sampled when the trace is finer than the step; the recorder interpolates.
        let sample_every = ((settings.sample_dt_s / fine_step + 1e-9).floor() as usize).max(1);
        let start = world
            .bumper_contact()
            .ok_or_else(|| Error::Solver("the bumpers have no parts to meet".into()))?;
        Ok(StepRun {
            fine_step,
            fine_iterations: world.solver_iterations(),
            sample_every,
            start,
            plane_x: start.point.x,
            initial_velocity: [
                world.vehicle_velocity(&world.bullet).x,
                world.vehicle_velocity(&world.target).x,
            ],
            attitude0: [
                attitude(&world.chassis_pose(&world.bullet)),
                attitude(&world.chassis_pose(&world.target)),
            ],
            energy0: world.energy(),
            potential: world.potential_j(),
            recorder: Recorder::default(),
            state: LawState::new(),
            friction: FaceFriction::new(settings.face_friction),
            works: Works::default(),
            max_deformation: (0.0, 0.0, 0.0),
            peak_force_n: 0.0,
            peak_force_time_s: 0.0,
            peak_accel: [0.0; 2],
            separation: None,
            override_event: settings.missed.then(|| override_at(world, 0.0)),
            overlap_lost_s: None,
            max_body_penetration_m: 0.0,
            joining: JoiningPairs::default(),
            loaded: false,
            previous: (0.0, start.deformation_m),
            ledger_at_separation: None,
            permanent_set_m: 0.0,
            step: 0,
            coarse_steps: 0,
        })
    }

    /// Measures the contacts at the current poses and evaluates the law.
    fn probe(&mut self, world: &CrashWorld, law: &BumperLaw, settings: &StepSettings) -> Probe {
        let contact = world.bumper_contact().unwrap_or(self.start);
        let (body, geometric_penetration) = self
            .joining
            .deepest(world.body_contacts(self.override_event.is_some(), APART_GAP_M));
        let chi = contact.deformation_m;
        let (width, height) = world.bumper_overlap_m();
        let overlap_m2 = width.max(0.0) * height.max(0.0);
        let engaged = !settings.missed
            && overlap_m2 > 0.0
            && contact.overlap_area_m2() > 0.0
            && contact.normal.z.abs() < RIDE_OVER_NORMAL_Z;
        let reached = self.state.max_deformation();
        let normal_n = if engaged {
            settings.scale * law.update(chi, &mut self.state)
        } else {
            0.0
        };
        // The peak of the compression curve crossed within this step (a corner between two
        // evaluations would otherwise be missed by up to one step of deformation).
        let crossed_peak = if engaged && chi > reached {
            settings.scale * compression_peak(law, reached.max(self.previous.1), chi)
        } else {
            normal_n
        };
        Probe {
            t: world.time_s(),
            dt: world.step_s(),
            contact,
            body,
            geometric_penetration,
            chi,
            overlap_m2,
            engaged,
            normal_n,
            crossed_peak,
        }
    }

    /// Notes the first loss of engagement and of face overlap during contact.
    fn watch_engagement(&mut self, world: &CrashWorld, probe: &Probe) {
        let in_contact = self.loaded && probe.chi > 0.0 && self.separation.is_none();
        if in_contact && self.override_event.is_none() && !probe.engaged {
            self.override_event = Some(override_at(world, probe.t));
        }
        if in_contact && self.overlap_lost_s.is_none() && probe.overlap_m2 <= 0.0 {
            self.overlap_lost_s = Some(probe.t);
        }
    }

    /// Keeps the deepest interpenetration, the largest deformation and the peak law force.
    fn track_peaks(&mut self, probe: &Probe, forces: &Forces) {
        self.max_body_penetration_m = self.max_body_penetration_m.max(probe.geometric_penetration);
        if forces.step.total_on_target.length() > 0.0 {
            self.loaded = true;
        }
        if probe.chi > self.max_deformation.0 && self.separation.is_none() {
            self.max_deformation = (probe.chi, probe.t, probe.normal_n);
        }
        let step_peak = probe.normal_n.max(probe.crossed_peak);
        if step_peak > self.peak_force_n {
            (self.peak_force_n, self.peak_force_time_s) = (step_peak, probe.t);
        }
    }

    /// Separation: the force vanished after loading (and the vehicles no longer close after an
    /// override). Its time is where the deformation crossed the permanent set within the last
    /// step; the ledger is closed there.
    fn detect_separation(
        &mut self,
        world: &CrashWorld,
        law: &BumperLaw,
        probe: &Probe,
        forces: &Forces,
    ) {
        let closing =
            world.vehicle_velocity(&world.bullet).x - world.vehicle_velocity(&world.target).x;
        let unloaded = self.loaded && forces.step.total_on_target.length() == 0.0;
        let may_separate = self.override_event.is_none() || closing <= 0.0;
        if !(unloaded && self.separation.is_none() && may_separate) {
            return;
        }
        let permanent = law
            .rebound_branch(self.state.max_deformation())
            .first_deformation();
        let (t_prev, chi_prev) = self.previous;
        let (t, chi) = (probe.t, probe.chi);
        let w = if chi_prev > chi {
            ((chi_prev - permanent) / (chi_prev - chi)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        self.separation = Some((
            t_prev + w * (t - t_prev),
            world.vehicle_velocity(&world.bullet).x,
            world.vehicle_velocity(&world.target).x,
        ));
        self.ledger_at_separation = Some(close_ledger(world, &self.energy0, &self.works));
        self.permanent_set_m = permanent.max(0.0);
    }

    /// Applies the forces, samples the trace, steps the world and integrates the works.
    fn advance(
        &mut self,
        world: &mut CrashWorld,
        settings: &StepSettings,
        probe: &Probe,
        forces: &Forces,
    ) {
        let (fine_step, dt) = (self.fine_step, probe.dt);
        let power_before = powers(world, forces);
        let wheel_power = world.apply_contact_forces(&forces.applied);
        let sampled = dt > fine_step * 1.5 || self.step.is_multiple_of(self.sample_every);
        let chassis_v = [
            world.chassis_velocity(&world.bullet).x,
            world.chassis_velocity(&world.target).x,
        ];
        if sampled {
            let overlap = probe.overlap_m2 / settings.reference_overlap_m2;
            self.recorder.sample(
                world,
                &probe.contact,
                &forces.step,
                (self.plane_x, overlap),
                &self.attitude0,
            );
        }
        let damper_before = world.damper_power_w();
        let potential_before = self.potential;
        world.step();
        self.potential = world.potential_j();
        let power_after = powers(world, forces);
        let works = &mut self.works;
        works.law.add(power_before[0], power_after[0], dt);
        works.friction.add(power_before[1], power_after[1], dt);
        works.body.add(power_before[2], power_after[2], dt);
        works.tyre_j -= wheel_power * dt;
        works.damper_j += 0.5 * (damper_before + world.damper_power_w()) * dt;
        // The potential energy the step's motion converted is minus the conservative forces'
        // work along the integrated velocities; what else changed it is rapier's position
        // correction, which moves bodies without velocity.
        works.correction_j += self.potential - potential_before + world.conservative_power_w() * dt;
        let accel = [
            (world.chassis_velocity(&world.bullet).x - chassis_v[0]) / dt,
            (world.chassis_velocity(&world.target).x - chassis_v[1]) / dt,
        ];
        if dt <= fine_step * 1.5 {
            self.peak_accel[0] = self.peak_accel[0].max(accel[0].abs());
            self.peak_accel[1] = self.peak_accel[1].max(accel[1].abs());
        }
        if sampled {
            self.recorder.set_accel(accel);
        }
        self.previous = (probe.t, probe.chi);
        self.step += 1;
        if dt > fine_step * 1.5 {
            self.coarse_steps += 1;
        }
    }

    /// Sets the next step (coarse once the bodies are apart after separation); true when the
    /// trace is complete.
    ///
    /// # Errors
    ///
    /// When the vehicles have not separated within [`MAX_TIME_S`].
    fn schedule(
        &mut self,
        world: &mut CrashWorld,
        settings: &StepSettings,
        probe: &Probe,
    ) -> Result<bool> {
        let t_next = world.time_s();
        match self.separation {
            Some((t_sep, _, _)) => {
                let end = settings.duration_s.unwrap_or((1.5 * t_sep).max(0.3));
                if t_next > end + 0.5 * settings.sample_dt_s {
                    return Ok(true);
                }
                // The bumper faces are apart when the rigid shapes' overlap is more than the gap
                // below the crushed faces' permanent set (the law gives no force there); the
                // bodies, when the body contact's pairs are that far apart.
                let apart = self.permanent_set_m - probe.chi > APART_GAP_M
                    && probe.body.is_none_or(|b| -b.deformation_m > APART_GAP_M);
                let (next, iterations) = match settings.coarse {
                    Some((step_s, iterations)) if apart => (step_s.max(self.fine_step), iterations),
                    _ => (self.fine_step, self.fine_iterations),
                };
                world.set_step_s(next.min((end - t_next).max(self.fine_step)), iterations);
                Ok(false)
            }
            None if t_next > MAX_TIME_S => Err(Error::Solver(format!(
                "the vehicles did not separate within {MAX_TIME_S} s of 3-D simulation"
            ))),
            None => Ok(false),
        }
    }

    fn into_record(self) -> StepRecord {
        StepRecord {
            recorder: self.recorder,
            max_deformation: self.max_deformation,
            law_max_deformation_m: self.state.max_deformation(),
            peak_force_n: self.peak_force_n,
            peak_force_time_s: self.peak_force_time_s,
            peak_accel: self.peak_accel,
            separation: self.separation.expect("the loop ends after separation"),
            initial_velocity: self.initial_velocity,
            ledger: self
                .ledger_at_separation
                .expect("the ledger is closed at separation"),
            override_event: self.override_event,
            overlap_lost_s: self.overlap_lost_s,
            max_body_penetration_m: self.max_body_penetration_m,
            steps: [self.step - self.coarse_steps, self.coarse_steps],
        }
    }
}

/// The largest force of the law's compression curve between deformations `from` and `to`, N.
fn compression_peak(law: &BumperLaw, from: f64, to: f64) -> f64 {
    let curve = law.compression();
    curve
        .breakpoints()
        .iter()
        .filter(|&&d| d > from && d < to)
        .map(|&d| curve.force(d))
        .fold(curve.force(from.max(0.0)).max(curve.force(to)), f64::max)
}

/// The works integrated so far.
#[derive(Debug, Default)]
struct Works {
    law: WorkMeter,
    friction: WorkMeter,
    body: WorkMeter,
    tyre_j: f64,
    damper_j: f64,
    correction_j: f64,
}

/// The ledger from first contact (`energy0`) to now.
fn close_ledger(world: &CrashWorld, energy0: &[WorldEnergy; 2], works: &Works) -> EnergyLedger {
    let now = world.energy();
    let kinetic = |e: &WorldEnergy| e.translational_j + e.rotational_j + e.wheels_j;
    let sum = |f: fn(&WorldEnergy) -> f64| f(&now[0]) + f(&now[1]);
    EnergyLedger {
        initial_kinetic_j: kinetic(&energy0[0]) + kinetic(&energy0[1]),
        final_kinetic_j: kinetic(&now[0]) + kinetic(&now[1]),
        final_kinetic_bullet_j: kinetic(&now[0]),
        final_kinetic_target_j: kinetic(&now[1]),
        final_translational_j: sum(|e| e.translational_j),
        final_rotational_j: sum(|e| e.rotational_j),
        final_wheels_j: sum(|e| e.wheels_j),
        potential_change_j: sum(|e| e.potential_j)
            - energy0[0].potential_j
            - energy0[1].potential_j,
        absorbed_by_law_j: works.law.positive_j,
        returned_by_law_j: works.law.negative_j,
        tyre_j: works.tyre_j,
        contact_friction_j: works.friction.net_j(),
        body_contact_j: works.body.net_j(),
        suspension_j: works.damper_j,
        position_correction_j: works.correction_j,
    }
}

/// Which bumper is above when engagement is lost at time `t`.
fn override_at(world: &CrashWorld, t: f64) -> Override {
    let offset = world.bumper_height_m(&world.bullet) - world.bumper_height_m(&world.target);
    Override {
        time_s: t,
        rider: if offset >= 0.0 { "bullet" } else { "target" },
        offset_m: offset,
    }
}

/// The body contact's pairs that join it mid-crash (each bumper's parts against the other body,
/// after an override) start from the interpenetration they already have: what lies there is
/// crushed bumper, so only further closing is resisted, and a pair that joins deep does not
/// throw the vehicles apart with the stiff law's full force. The reference follows the pair as
/// it opens (never above its current interpenetration).
#[derive(Debug, Default)]
struct JoiningPairs {
    reference_m: [Option<f64>; 3],
}

impl JoiningPairs {
    /// The deepest of `pairs` with each joining pair's reference taken off, and the deepest
    /// geometric interpenetration among them, m.
    fn deepest(&mut self, pairs: [Option<BumperContact>; 3]) -> (Option<BumperContact>, f64) {
        let mut geometric = 0.0f64;
        let mut deepest: Option<BumperContact> = None;
        for (i, pair) in pairs.into_iter().enumerate() {
            let Some(mut c) = pair else { continue };
            geometric = geometric.max(c.deformation_m);
            if i > 0 {
                let reference = self.reference_m[i].get_or_insert(c.deformation_m.max(0.0));
                *reference = reference.min(c.deformation_m.max(0.0));
                c.deformation_m -= *reference;
            }
            if deepest
                .as_ref()
                .is_none_or(|d| c.deformation_m > d.deformation_m)
            {
                deepest = Some(c);
            }
        }
        (deepest, geometric)
    }
}

/// The body contact force (stiff law along the body contact normal) and the total.
fn body_and_total(
    body: Option<&BumperContact>,
    contact: &BumperContact,
    normal_n: f64,
    friction_on_target: Vector,
    world: &CrashWorld,
) -> Forces {
    let (body_point, body_on_target) = match body {
        Some(b) if b.deformation_m > 0.0 => {
            let closing = world.relative_velocity_at(b.point).dot(b.normal);
            let size =
                (BODY_STIFFNESS_NPM * b.deformation_m + BODY_DAMPING_NSPM * closing).max(0.0);
            (b.point, b.normal * size)
        }
        _ => (contact.point, Vector::ZERO),
    };
    let law_on_target = contact.normal * normal_n + friction_on_target;
    Forces {
        step: StepForces {
            normal_n,
            total_on_target: law_on_target + body_on_target,
            friction_on_target,
            body_on_target,
            body_point,
        },
        applied: [(contact.point, law_on_target), (body_point, body_on_target)],
    }
}

/// Power absorbed from the vehicles' motion by [law normal force, face friction, body contact], W.
fn powers(world: &CrashWorld, forces: &Forces) -> [f64; 3] {
    let [(point, law_and_friction), (body_point, body)] = forces.applied;
    let friction = forces.step.friction_on_target;
    let v = world.relative_velocity_at(point);
    [
        (law_and_friction - friction).dot(v),
        friction.dot(v),
        body.dot(world.relative_velocity_at(body_point)),
    ]
}
