//! `CrashWorld`: the rapier3d-f64 world of one crash — ground, gravity, the two vehicles as rigid
//! bodies (wheels on spring-damper suspension, or locked to the chassis) with their brakes and
//! rolling resistance, and the bumper parts and body shapes, which rapier never sees: fender
//! measures their contact at the current poses and applies the forces itself. The suspension
//! spring-dampers are fender's forces too (rapier's joints only guide the wheels), so that
//! their work is measured like every other force's.

use super::bumper_contact::{BumperContact, PlacedPart};
use super::urdf_geometry::{local_points, part_rotation};
use super::vehicle::{BumperFace, PartShape, Vehicle, VehicleBox, Wheel};
use fender_core::STANDARD_GRAVITY_MPS2;
use rapier3d_f64::glamx::EulerRot;
use rapier3d_f64::parry::shape::{ConvexPolyhedron, Cuboid, SharedShape};
use rapier3d_f64::prelude::*;

/// How the wheels are attached to the chassis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Suspension {
    /// Wheels are separate bodies on the spring-damper suspension the URDF declares; they roll
    /// on the ground with tyre friction.
    Sprung,
    /// Wheels are rigidly part of the chassis and slide on a frictionless ground: no suspension
    /// travel and no rolling resistance (the 1-D-equivalent configuration).
    Locked,
}

/// Settings of the 3-D world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldOptions {
    /// Wheel attachment.
    pub suspension: Suspension,
    /// Crash time step, s.
    pub step_s: f64,
    /// Tyre-ground friction coefficient with sprung wheels.
    pub tyre_friction: f64,
    /// Brake the target's wheels (sprung only): they cannot turn and slide on the ground.
    pub target_braked: bool,
    /// Brake the bullet's wheels (sprung only).
    pub bullet_braked: bool,
}

/// Energy held by the world at one instant, J.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WorldEnergy {
    /// Translational kinetic energy of the chassis bodies and the wheel bodies' centres.
    pub translational_j: f64,
    /// Rotational kinetic energy of the chassis bodies (pitch, roll, yaw).
    pub rotational_j: f64,
    /// Rotational kinetic energy of the wheels (spin).
    pub wheels_j: f64,
    /// Gravitational potential energy relative to first contact plus spring energy.
    pub potential_j: f64,
}

impl WorldEnergy {
    /// Kinetic plus potential energy, J.
    pub fn total_j(&self) -> f64 {
        self.translational_j + self.rotational_j + self.wheels_j + self.potential_j
    }
}

impl Default for WorldOptions {
    fn default() -> Self {
        WorldOptions {
            suspension: Suspension::Sprung,
            step_s: 4e-4,
            tyre_friction: 0.9,
            target_braked: false,
            bullet_braked: false,
        }
    }
}

/// Where the bullet's bumper is relative to the matched orientation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Offsets {
    /// The bullet's bumper raised (+) or lowered (−), m.
    pub vertical_m: f64,
    /// The bullet shifted to its left (+) or right (−), m.
    pub lateral_m: f64,
}

/// Braking and rolling resistance of one vehicle, applied at its wheels.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drivetrain {
    /// Friction coefficient the brakes develop at the tyres (0: rolling free): the brake
    /// torque at each wheel is `brake_mu` × its static load × tyre radius.
    pub brake_mu: f64,
    /// When the braking starts, relative to first contact, s (negative: before it).
    pub brake_onset_s: f64,
    /// Rolling-resistance coefficient: a force `rolling_resistance` × static load at each tyre's
    /// contact patch, against the wheel's motion.
    pub rolling_resistance: f64,
}

/// One wheel of a vehicle in the world.
#[derive(Debug, Clone, Copy)]
pub struct WheelBody {
    /// The wheel body (sprung) or `None` when the wheel is locked to the chassis.
    pub body: Option<RigidBodyHandle>,
    /// Wheel centre in the vehicle frame at the design ride height, m.
    pub center_m: Vector,
    /// Tyre radius, m.
    pub radius_m: f64,
    /// Static tyre load (spring load plus the wheel's weight), N.
    pub load_n: f64,
    /// Suspension spring rate and damping, and the spring's rest target (sprung only).
    pub spring: (f64, f64, f64),
}

/// The bodies of one vehicle in the world.
#[derive(Debug, Clone)]
pub struct VehicleBodies {
    /// The chassis body (carries body box and bumpers, and the wheels when locked).
    pub chassis: RigidBodyHandle,
    /// The wheels.
    pub wheel_bodies: Vec<WheelBody>,
    /// Wheel bodies with their tyre radius (sprung suspension only).
    pub wheels: Vec<(RigidBodyHandle, f64)>,
    /// The parts of the bumper that meets the other vehicle, with their poses on the chassis.
    pub bumper_parts: Vec<(SharedShape, Pose)>,
    /// The body shape, with its pose on the chassis (none for a barrier).
    pub body_shape: Option<(SharedShape, Pose)>,
    /// Total mass of all its bodies, kg.
    pub mass_kg: f64,
    /// Its brakes and rolling resistance.
    pub drivetrain: Drivetrain,
}

/// One wheel's suspension force for the current step, split into spring and damper parts, N.
#[derive(Debug, Clone, Copy)]
struct SuspensionForce {
    chassis: RigidBodyHandle,
    wheel: RigidBodyHandle,
    spring_on_wheel: Vector,
    damper_on_wheel: Vector,
}

/// Collision groups: bodies and wheels meet only the ground (bumpers are not rapier colliders).
const GROUND: Group = Group::GROUP_1;
const BODY: Group = Group::GROUP_2;

/// Speed below which brake and rolling-resistance forces are regularised (scaled down
/// linearly), m/s: a vehicle at rest is held, not pushed back.
const TYRE_REGULARISATION_MPS: f64 = 0.02;

/// Settling before the crash: time step and duration, s. The vehicles are built at rest on
/// their tyres ([`rest_on_tyres`]); the settle only lets rapier make the tyre contacts and
/// their impulses before the crash.
const SETTLE_STEP_S: f64 = 1e-3;
const SETTLE_TIME_S: f64 = 0.01;
/// Solver substeps per crash step.
const CRASH_SUBSTEPS: usize = 1;
/// Gap between the bumpers while the bullet brakes before contact, m.
const RUN_UP_GAP_M: f64 = 2.0;

/// The world of one crash, positioned at first contact.
pub struct CrashWorld {
    world: PhysicsWorld,
    /// The striking vehicle.
    pub bullet: VehicleBodies,
    /// The struck vehicle (a fixed body when it is a rigid barrier).
    pub target: VehicleBodies,
    /// The target is a rigid barrier.
    pub barrier: bool,
    /// Overlap area of the bumper faces in the matched orientation, m².
    pub reference_overlap_area_m2: f64,
    /// Overlap width of the bumper faces in the matched orientation, m.
    pub reference_overlap_width_m: f64,
    /// Overlap (width, height) of the faces at the crash's offsets, design ride heights, m.
    pub offset_overlap_m: (f64, f64),
    /// Bullet pitch at first contact relative to its attitude settled at rest, rad (+: nose
    /// down; the brake dive of pre-impact braking).
    pub bullet_dive_rad: f64,
    /// Potential energy of the world at first contact (the reference for [`WorldEnergy`]).
    potential_zero_j: f64,
    /// The suspension forces applied for the current step.
    suspension_forces: Vec<SuspensionForce>,
    time_s: f64,
}

impl CrashWorld {
    /// Builds the world: vehicles at rest on their tyres under gravity, bumper faces just
    /// touching, target at rest and the bullet at `impact_speed_mps`. A bullet braking before
    /// contact (`brake_onset_s` < 0) brakes for that long on its approach, so that its nose has
    /// dipped when the faces touch.
    pub fn new(
        bullet: &Vehicle,
        target: Option<&Vehicle>,
        impact_speed_mps: f64,
        offsets: Offsets,
        options: &WorldOptions,
        drivetrains: [Drivetrain; 2],
    ) -> CrashWorld {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -STANDARD_GRAVITY_MPS2);
        let ground_friction = match options.suspension {
            Suspension::Sprung => options.tyre_friction,
            Suspension::Locked => 0.0,
        };
        world.insert(
            RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.5)),
            ColliderBuilder::cuboid(500.0, 50.0, 0.5)
                .friction(ground_friction)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(InteractionGroups::new(
                    GROUND,
                    BODY,
                    InteractionTestMode::And,
                )),
        );
        // Bullet behind the origin with a 5 cm gap; placed exactly after settling.
        let bullet_front = bullet.front_bumper.face_x_m();
        let bullet_origin = Vector::new(-bullet_front - 0.05, offsets.lateral_m, 0.0);
        let mut bullet_bodies = add_vehicle(
            &mut world,
            bullet,
            BumperFace::Front,
            bullet_origin,
            offsets.vertical_m,
            options,
            options.bullet_braked,
        );
        bullet_bodies.drivetrain = drivetrains[0];
        let (target_bodies, barrier) = match target {
            Some(t) => {
                let origin = Vector::new(-t.rear_bumper.face_x_m(), 0.0, 0.0);
                let mut bodies = add_vehicle(
                    &mut world,
                    t,
                    BumperFace::Rear,
                    origin,
                    0.0,
                    options,
                    options.target_braked,
                );
                bodies.drivetrain = drivetrains[1];
                (bodies, false)
            }
            None => (add_barrier(&mut world, &bullet.front_bumper.shape), true),
        };
        let target_box = match target {
            Some(t) => t.rear_bumper.shape,
            None => barrier_box(&bullet.front_bumper.shape),
        };
        let (reference_width, reference_height) =
            matched_overlap(&bullet.front_bumper.shape, &target_box);
        let mut offset_box = bullet.front_bumper.shape;
        offset_box.center_m[1] += offsets.lateral_m;
        offset_box.center_m[2] += offsets.vertical_m;
        let offset_overlap_m = matched_overlap(&offset_box, &target_box);
        let mut crash = CrashWorld {
            world,
            bullet: bullet_bodies,
            target: target_bodies,
            barrier,
            reference_overlap_area_m2: reference_width * reference_height,
            reference_overlap_width_m: reference_width,
            offset_overlap_m,
            bullet_dive_rad: 0.0,
            potential_zero_j: 0.0,
            suspension_forces: Vec::new(),
            time_s: 0.0,
        };
        crash.settle();
        let settled = attitude(&crash.chassis_pose(&crash.bullet))[0];
        crash.world.integration_parameters.dt = options.step_s;
        // The crash step is already small: one solver substep per step (rapier's default of
        // four substeps would only divide an already converged step; see the convergence test).
        crash.world.integration_parameters.num_solver_iterations = CRASH_SUBSTEPS;
        let approached = crash.approach(impact_speed_mps);
        crash.place_at_contact(impact_speed_mps, approached);
        crash.bullet_dive_rad = attitude(&crash.chassis_pose(&crash.bullet))[0] - settled;
        crash.potential_zero_j = 0.0;
        let [b, t] = crash.energy();
        crash.potential_zero_j = b.potential_j + t.potential_j;
        crash
    }

    /// Steps both vehicles, built at rest, for `SETTLE_TIME_S` so that rapier's tyre contacts
    /// carry their loads before the crash.
    fn settle(&mut self) {
        let dt = self.world.integration_parameters.dt;
        self.world.integration_parameters.dt = SETTLE_STEP_S;
        self.world.integration_parameters.num_solver_iterations = 2;
        let steps = (SETTLE_TIME_S / SETTLE_STEP_S).round() as usize;
        for _ in 0..steps {
            self.apply_contact_forces(&[]);
            self.world.step();
        }
        self.world.integration_parameters.dt = dt;
    }

    /// When the bullet brakes before contact, runs its approach: it starts `RUN_UP_GAP_M`
    /// behind, braking for −`brake_onset_s`, so that it arrives pitched on its suspension.
    /// Returns whether there was an approach.
    fn approach(&mut self, impact_speed_mps: f64) -> bool {
        let onset = self.bullet.drivetrain.brake_onset_s;
        if onset >= 0.0 || self.bullet.drivetrain.brake_mu <= 0.0 {
            return false;
        }
        let speed =
            impact_speed_mps + self.bullet.drivetrain.brake_mu * STANDARD_GRAVITY_MPS2 * -onset;
        self.stop_all();
        self.shift_bullet(-(RUN_UP_GAP_M + speed * -onset), speed);
        self.time_s = onset;
        while self.time_s < -0.5 * self.step_s() {
            self.apply_contact_forces(&[]);
            self.step();
        }
        true
    }

    fn stop_all(&mut self) {
        let handles: Vec<RigidBodyHandle> = self
            .all_bodies(&self.bullet)
            .chain(self.all_bodies(&self.target))
            .collect();
        for h in handles {
            let body = &mut self.world.bodies[h];
            body.set_linvel(Vector::ZERO, true);
            body.set_angvel(Vector::ZERO, true);
        }
    }

    /// Moves every bullet body by `dx` along x and sets its forward speed to `speed` (wheels
    /// rolling without slip), keeping the other velocity components (pitch and heave).
    fn shift_bullet(&mut self, dx: f64, speed: f64) {
        for h in self.all_bodies(&self.bullet).collect::<Vec<_>>() {
            let body = &mut self.world.bodies[h];
            let mut pose = *body.position();
            pose.translation += Vector::X * dx;
            body.set_position(pose, true);
            let mut v = body.linvel();
            v.x = speed;
            body.set_linvel(v, true);
        }
        for &(h, radius) in &self.bullet.wheels {
            let body = &mut self.world.bodies[h];
            let mut w = body.angvel();
            w.y = speed / radius;
            body.set_angvel(w, true);
        }
    }

    /// Moves the bullet along x until the bumper faces just touch, and gives it the impact
    /// speed (wheels rolling without slip). Without an approach every body starts at rest.
    fn place_at_contact(&mut self, impact_speed_mps: f64, approached: bool) {
        if !approached {
            self.stop_all();
        }
        let gap = -BumperContact::along(
            &self.placed(&self.bullet, &self.bullet.bumper_parts),
            &self.placed(&self.target, &self.target.bumper_parts),
            self.forward(),
        );
        self.shift_bullet(gap, impact_speed_mps);
        self.time_s = 0.0;
    }

    fn all_bodies<'a>(
        &self,
        v: &'a VehicleBodies,
    ) -> impl Iterator<Item = RigidBodyHandle> + use<'a> {
        std::iter::once(v.chassis).chain(v.wheels.iter().map(|w| w.0))
    }

    /// Time since first contact, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Current crash time step, s.
    pub fn step_s(&self) -> f64 {
        self.world.integration_parameters.dt
    }

    /// Solver iterations per step.
    pub fn solver_iterations(&self) -> usize {
        self.world.integration_parameters.num_solver_iterations
    }

    /// Sets the time step, s, and the solver iterations per step.
    pub fn set_step_s(&mut self, step_s: f64, iterations: usize) {
        self.world.integration_parameters.dt = step_s;
        self.world.integration_parameters.num_solver_iterations = iterations;
    }

    fn placed<'a>(
        &self,
        v: &VehicleBodies,
        shapes: &'a [(SharedShape, Pose)],
    ) -> Vec<PlacedPart<'a>> {
        let body = *self.world.bodies[v.chassis].position();
        shapes
            .iter()
            .map(|(shape, local)| PlacedPart {
                shape: shape.as_ref(),
                pose: body * *local,
            })
            .collect()
    }

    /// The bumper contact at the current poses (`None` if a side has no bumper part).
    pub fn bumper_contact(&self) -> Option<BumperContact> {
        BumperContact::between(
            &self.placed(&self.bullet, &self.bullet.bumper_parts),
            &self.placed(&self.target, &self.target.bumper_parts),
            self.forward(),
        )
    }

    /// The overlap (width, height) of the two bumpers' parts across the bullet's forward axis
    /// at the current poses, m.
    pub fn bumper_overlap_m(&self) -> (f64, f64) {
        BumperContact::envelope_overlap(
            &self.placed(&self.bullet, &self.bullet.bumper_parts),
            &self.placed(&self.target, &self.target.bumper_parts),
            self.forward(),
        )
    }

    /// The contacts of the two body shapes at the current poses: [body with body, the bullet's
    /// bumper parts with the target's body, the bullet's body with the target's bumper parts]
    /// (all `None` for a barrier). The bumper pairs only with `with_bumpers` (after an
    /// override). A pair whose extents are more than `within_m` apart along the bullet's forward
    /// axis is `None`: its deformation is at most minus that gap ([`BumperContact::between`]).
    pub fn body_contacts(&self, with_bumpers: bool, within_m: f64) -> [Option<BumperContact>; 3] {
        let (b, t) = (
            self.placed(&self.bullet, self.bullet.body_shape.as_slice()),
            self.placed(&self.target, self.target.body_shape.as_slice()),
        );
        let forward = self.forward();
        let meet = |first: &[PlacedPart], second: &[PlacedPart]| {
            if BumperContact::along(first, second, forward) < -within_m {
                None
            } else {
                BumperContact::between(first, second, forward)
            }
        };
        let body_with_body = meet(&b, &t);
        if !with_bumpers {
            return [body_with_body, None, None];
        }
        let bullet_bumper = self.placed(&self.bullet, &self.bullet.bumper_parts);
        let target_bumper = self.placed(&self.target, &self.target.bumper_parts);
        [
            body_with_body,
            meet(&bullet_bumper, &t),
            meet(&b, &target_bumper),
        ]
    }

    /// The bullet chassis' forward axis in the world.
    fn forward(&self) -> Vector {
        self.world.bodies[self.bullet.chassis].position().rotation * Vector::X
    }

    /// Velocity of the bullet's chassis relative to the target's at a world point, m/s.
    pub fn relative_velocity_at(&self, point: Vector) -> Vector {
        let at = |v: &VehicleBodies| self.world.bodies[v.chassis].velocity_at_point(point);
        at(&self.bullet) - at(&self.target)
    }

    /// Sets the contact forces for the next step: each (point, force on the target) is applied
    /// on the target's chassis and the opposite on the bullet's, together with the suspension
    /// spring-dampers and the brake and rolling-resistance forces at the wheels. Earlier forces
    /// and torques are cleared (rapier keeps user forces until reset). Returns the power of the
    /// brake and rolling-resistance forces, W (≤ 0).
    pub fn apply_contact_forces(&mut self, forces: &[(Vector, Vector)]) -> f64 {
        for v in [&self.bullet, &self.target] {
            for handle in std::iter::once(v.chassis).chain(v.wheels.iter().map(|w| w.0)) {
                let body = &mut self.world.bodies[handle];
                body.reset_forces(true);
                body.reset_torques(true);
            }
        }
        for &(point, on_target) in forces {
            for (handle, force) in [
                (self.bullet.chassis, -on_target),
                (self.target.chassis, on_target),
            ] {
                let body = &mut self.world.bodies[handle];
                if body.is_dynamic() {
                    body.add_force_at_point(force, point, true);
                }
            }
        }
        self.apply_suspension();
        self.apply_wheel_forces(false) + self.apply_wheel_forces(true)
    }

    /// Applies each sprung wheel's spring-damper force between wheel and chassis at the wheel
    /// centre, along the chassis' vertical axis, and keeps it for the power of the step.
    fn apply_suspension(&mut self) {
        self.suspension_forces.clear();
        for v in [&self.bullet, &self.target] {
            let chassis = &self.world.bodies[v.chassis];
            let pose = *chassis.position();
            let up = pose.rotation * Vector::Z;
            for wheel in &v.wheel_bodies {
                let (Some(h), (k, c, rest)) = (wheel.body, wheel.spring) else {
                    continue;
                };
                let centre = self.world.bodies[h].translation();
                let travel = (pose.inverse() * centre - wheel.center_m).z;
                let rate =
                    (self.world.bodies[h].linvel() - chassis.velocity_at_point(centre)).dot(up);
                self.suspension_forces.push(SuspensionForce {
                    chassis: v.chassis,
                    wheel: h,
                    spring_on_wheel: -up * (k * (travel - rest)),
                    damper_on_wheel: -up * (c * rate),
                });
            }
        }
        for f in &self.suspension_forces {
            let centre = self.world.bodies[f.wheel].translation();
            let on_wheel = f.spring_on_wheel + f.damper_on_wheel;
            self.world.bodies[f.wheel].add_force(on_wheel, true);
            self.world.bodies[f.chassis].add_force_at_point(-on_wheel, centre, true);
        }
    }

    /// Power of the conservative forces at the current velocities, W: gravity on every body
    /// and the suspension springs as applied for the current step. Their work is the potential
    /// energy the motion itself converts.
    pub fn conservative_power_w(&self) -> f64 {
        let gravity: f64 = self
            .all_bodies(&self.bullet)
            .chain(self.all_bodies(&self.target))
            .map(|h| {
                let b = &self.world.bodies[h];
                -b.mass() * STANDARD_GRAVITY_MPS2 * b.linvel().z
            })
            .sum();
        gravity
            + self
                .suspension_forces
                .iter()
                .map(|f| f.spring_on_wheel.dot(self.suspension_rate(f)))
                .sum::<f64>()
    }

    /// Power dissipated in the suspension dampers as applied for the current step, at the
    /// current velocities, W (≥ 0 while the damper force opposes the motion).
    pub fn damper_power_w(&self) -> f64 {
        -self
            .suspension_forces
            .iter()
            .map(|f| f.damper_on_wheel.dot(self.suspension_rate(f)))
            .sum::<f64>()
    }

    /// Velocity of a suspension force's wheel relative to its chassis at the wheel centre.
    fn suspension_rate(&self, f: &SuspensionForce) -> Vector {
        let w = &self.world.bodies[f.wheel];
        w.linvel() - self.world.bodies[f.chassis].velocity_at_point(w.translation())
    }

    /// Brakes (once `brake_onset_s` is reached) and rolling resistance of the bullet or (with
    /// `of_target`) the target.
    fn apply_wheel_forces(&mut self, of_target: bool) -> f64 {
        let v = if of_target {
            &self.target
        } else {
            &self.bullet
        };
        let d = v.drivetrain;
        let braking = d.brake_mu > 0.0 && self.time_s >= d.brake_onset_s;
        if (!braking && d.rolling_resistance <= 0.0) || !self.world.bodies[v.chassis].is_dynamic() {
            return 0.0;
        }
        let chassis_handle = v.chassis;
        let wheel_bodies = &v.wheel_bodies;
        let chassis_pose = *self.world.bodies[chassis_handle].position();
        let forward = chassis_pose.rotation * Vector::X;
        let axle = chassis_pose.rotation * Vector::Y;
        let regularised = |speed: f64| (speed / TYRE_REGULARISATION_MPS).clamp(-1.0, 1.0);
        let mut power = 0.0;
        for wheel in wheel_bodies {
            let brake = if braking {
                d.brake_mu * wheel.load_n
            } else {
                0.0
            };
            let rolling = d.rolling_resistance * wheel.load_n;
            match wheel.body {
                None => {
                    // Locked wheels: both forces act at the contact patch on the chassis.
                    let patch = chassis_pose * (wheel.center_m - Vector::Z * wheel.radius_m);
                    let chassis = &mut self.world.bodies[chassis_handle];
                    let speed = chassis.velocity_at_point(patch).dot(forward);
                    let force = -forward * ((brake + rolling) * regularised(speed));
                    power += force.dot(chassis.velocity_at_point(patch));
                    chassis.add_force_at_point(force, patch, true);
                }
                Some(h) => {
                    // Sprung wheels: the brake is a torque between wheel and chassis, the tyre
                    // friction passes it to the ground; rolling resistance acts at the patch.
                    let (wheel_spin, chassis_spin) = (
                        self.world.bodies[h].angvel(),
                        self.world.bodies[chassis_handle].angvel(),
                    );
                    let slip = (wheel_spin - chassis_spin).dot(axle) * wheel.radius_m;
                    let torque = -axle * (brake * wheel.radius_m * regularised(slip));
                    power += torque.dot(wheel_spin - chassis_spin);
                    let centre = self.world.bodies[h].translation();
                    let patch = centre - Vector::Z * wheel.radius_m;
                    let body = &mut self.world.bodies[h];
                    let speed = body.linvel().dot(forward);
                    let force = -forward * (rolling * regularised(speed));
                    power += force.dot(body.velocity_at_point(patch));
                    body.add_torque(torque, true);
                    body.add_force_at_point(force, patch, true);
                    self.world.bodies[chassis_handle].add_torque(-torque, true);
                }
            }
        }
        power
    }

    /// Advances the world by one crash step.
    pub fn step(&mut self) {
        self.world.step();
        self.time_s += self.world.integration_parameters.dt;
    }

    /// The pose of a vehicle's chassis body.
    pub fn chassis_pose(&self, v: &VehicleBodies) -> Pose {
        *self.world.bodies[v.chassis].position()
    }

    /// The chassis velocity at its centre of mass, m/s.
    pub fn chassis_velocity(&self, v: &VehicleBodies) -> Vector {
        self.world.bodies[v.chassis].linvel()
    }

    /// The chassis centre of mass in the world, m.
    pub fn chassis_com(&self, v: &VehicleBodies) -> Vector {
        self.world.bodies[v.chassis].center_of_mass()
    }

    /// Velocity of the vehicle's centre of mass (all its bodies), m/s.
    pub fn vehicle_velocity(&self, v: &VehicleBodies) -> Vector {
        let momentum = self
            .all_bodies(v)
            .map(|h| {
                let b = &self.world.bodies[h];
                b.linvel() * b.mass()
            })
            .fold(Vector::ZERO, |a, b| a + b);
        if v.mass_kg > 0.0 {
            momentum / v.mass_kg
        } else {
            Vector::ZERO
        }
    }

    /// Centre-of-mass height of a vehicle's bumper parts' bounding box, world z, m.
    pub fn bumper_height_m(&self, v: &VehicleBodies) -> f64 {
        let placed = self.placed(v, &v.bumper_parts);
        let n = placed.len().max(1) as f64;
        placed.iter().map(|p| p.pose.translation.z).sum::<f64>() / n
    }

    /// The world poses of a vehicle's wheel bodies (sprung suspension only).
    pub fn wheel_poses(&self, v: &VehicleBodies) -> Vec<Pose> {
        v.wheels
            .iter()
            .map(|(h, _)| *self.world.bodies[*h].position())
            .collect()
    }

    /// The energy [bullet, target] hold now: kinetic (chassis translation and rotation, wheel
    /// spin), gravity and the suspension springs (potential relative to first contact, summed
    /// over both in the bullet's entry).
    pub fn energy(&self) -> [WorldEnergy; 2] {
        let mut both = [
            self.vehicle_energy(&self.bullet),
            self.vehicle_energy(&self.target),
        ];
        both[0].potential_j -= self.potential_zero_j;
        both
    }

    /// The potential energy (gravity and suspension springs) of both vehicles now, J.
    pub fn potential_j(&self) -> f64 {
        let [b, t] = self.energy();
        b.potential_j + t.potential_j
    }

    /// The energy one vehicle holds now (potential from the world's zero), J.
    fn vehicle_energy(&self, v: &VehicleBodies) -> WorldEnergy {
        let mut e = WorldEnergy::default();
        let g = STANDARD_GRAVITY_MPS2;
        let chassis = &self.world.bodies[v.chassis];
        if !chassis.is_dynamic() {
            return e;
        }
        let (t, r) = split_kinetic(chassis);
        e.translational_j += t;
        e.rotational_j += r;
        e.potential_j += chassis.mass() * g * chassis.center_of_mass().z;
        let pose = *chassis.position();
        for wheel in &v.wheel_bodies {
            let (Some(h), (k, _, target)) = (wheel.body, wheel.spring) else {
                continue;
            };
            let body = &self.world.bodies[h];
            let (t, r) = split_kinetic(body);
            e.translational_j += t;
            e.wheels_j += r;
            e.potential_j += body.mass() * g * body.translation().z;
            let travel = (pose.inverse() * body.translation() - wheel.center_m).z;
            e.potential_j += 0.5 * k * (travel - target).powi(2);
        }
        e
    }
}

/// (pitch, yaw) of a pose, rad; pitch positive nose down (about +y), yaw positive to the left.
pub fn attitude(pose: &Pose) -> [f64; 2] {
    let (yaw, pitch, _roll) = pose.rotation.to_euler(EulerRot::ZYX);
    [pitch, yaw]
}

/// (translational, rotational) kinetic energy of a body, J.
fn split_kinetic(body: &RigidBody) -> (f64, f64) {
    let translational = 0.5 * body.mass() * body.linvel().length_squared();
    (translational, body.kinetic_energy() - translational)
}

fn rapier_box(b: &VehicleBox) -> (Vector, [f64; 3]) {
    (Vector::from(b.center_m), b.half_extents_m)
}

/// The parry shapes of a bumper's parts with their poses on the chassis (raised by
/// `raise_m`).
fn part_shapes(vehicle: &Vehicle, face: BumperFace, raise_m: f64) -> Vec<(SharedShape, Pose)> {
    vehicle
        .bumper(face)
        .parts
        .iter()
        .map(|part| {
            let shape = match &part.shape {
                PartShape::Box { half_extents_m: h } => SharedShape::cuboid(h[0], h[1], h[2]),
                PartShape::Hull { .. } => {
                    let points: Vec<Vector> = local_points(&part.shape)
                        .into_iter()
                        .map(Vector::from)
                        .collect();
                    let hull = ConvexPolyhedron::from_convex_hull(&points)
                        .expect("the loader checked that the mesh has a solid hull");
                    SharedShape::new(hull)
                }
            };
            let mut origin = Vector::from(part.origin_m);
            origin.z += raise_m;
            (shape, Pose::from_parts(origin, part_rotation(part.rpy_rad)))
        })
        .collect()
}

/// Adds one vehicle with its vehicle-frame origin at `origin`. Returns its bodies.
fn add_vehicle(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    contact_face: BumperFace,
    origin: Vector,
    bumper_raise_m: f64,
    options: &WorldOptions,
    braked: bool,
) -> VehicleBodies {
    let chassis_mass = MassProperties::new(
        Vector::from(vehicle.chassis_com_m),
        vehicle.chassis_mass_kg,
        Vector::from(vehicle.chassis_inertia_kgm2),
    );
    let chassis = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(origin)
            .additional_mass_properties(chassis_mass)
            .can_sleep(false),
    );
    let (center, h) = rapier_box(&vehicle.body);
    let body_shape = (
        SharedShape::cuboid(h[0], h[1], h[2]),
        Pose::from_translation(center),
    );
    let mut wheels = Vec::new();
    let mut wheel_bodies = Vec::new();
    let loads = static_wheel_loads(vehicle);
    // The tyres are rapier's soft contacts with the fixed ground: each acts as a spring of
    // stiffness m_eff·ω² (ω: the static contact softness' angular frequency, m_eff: the
    // effective mass of the body the contact pushes).
    let omega = world
        .integration_parameters
        .static_contact_softness
        .angular_frequency();
    // The chassis body's mass properties (with locked wheels, the wheels' too).
    let rigid_mass = if options.suspension == Suspension::Locked {
        lock_wheels(world, vehicle, chassis, chassis_mass)
    } else {
        chassis_mass
    };
    let rest = Pose::from_translation(origin)
        * rest_on_tyres(
            vehicle,
            &loads,
            rigid_mass,
            options.suspension,
            omega * omega,
        );
    world.bodies[chassis].set_position(rest, true);
    for (wheel, load_n) in vehicle.wheels.iter().zip(loads) {
        let center = Vector::from(wheel.center_m);
        let tyre_load = load_n + wheel.mass_kg * STANDARD_GRAVITY_MPS2;
        match options.suspension {
            Suspension::Locked => {
                wheel_bodies.push(WheelBody {
                    body: None,
                    center_m: center,
                    radius_m: wheel.radius_m,
                    load_n: tyre_load,
                    spring: (0.0, 0.0, 0.0),
                });
            }
            Suspension::Sprung => {
                let (handle, preload_m) =
                    add_sprung_wheel(world, wheel, chassis, rest, load_n, options, braked);
                wheels.push((handle, wheel.radius_m));
                wheel_bodies.push(WheelBody {
                    body: Some(handle),
                    center_m: center,
                    radius_m: wheel.radius_m,
                    load_n: tyre_load,
                    spring: (wheel.stiffness_npm, wheel.damping_nspm, preload_m),
                });
            }
        }
    }
    VehicleBodies {
        chassis,
        wheel_bodies,
        wheels,
        bumper_parts: part_shapes(vehicle, contact_face, bumper_raise_m),
        body_shape: Some(body_shape),
        mass_kg: vehicle.total_mass_kg(),
        drivetrain: Drivetrain::default(),
    }
}

/// Fixes locked wheels to the chassis as ball colliders without tyre friction (the tyres are
/// modelled by the wheel forces); returns the chassis body's mass properties with the wheels'.
fn lock_wheels(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    chassis: RigidBodyHandle,
    chassis_mass: MassProperties,
) -> MassProperties {
    let wheel_groups = wheel_groups();
    let mut rigid_mass = chassis_mass;
    for wheel in &vehicle.wheels {
        let center = Vector::from(wheel.center_m);
        rigid_mass += wheel_mass(wheel).transform_by(&Pose::from_translation(center));
        world.insert_collider(
            ColliderBuilder::ball(wheel.radius_m)
                .translation(center)
                .mass_properties(wheel_mass(wheel))
                .friction(0.0)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(wheel_groups),
            Some(chassis),
        );
    }
    rigid_mass
}

/// Adds a sprung wheel as its own body on a joint that guides it vertically (its spin locked
/// when `braked`), at the chassis pose `rest`; returns its body and the spring's preload
/// deflection under the static load `load_n`, m.
fn add_sprung_wheel(
    world: &mut PhysicsWorld,
    wheel: &Wheel,
    chassis: RigidBodyHandle,
    rest: Pose,
    load_n: f64,
    options: &WorldOptions,
    braked: bool,
) -> (RigidBodyHandle, f64) {
    let center = Vector::from(wheel.center_m);
    let wheel_groups = wheel_groups();
    let (handle, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .pose(rest * Pose::from_translation(center))
            .can_sleep(false),
        ColliderBuilder::ball(wheel.radius_m)
            .mass_properties(wheel_mass(wheel))
            .friction(options.tyre_friction)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .collision_groups(wheel_groups),
    );
    let mut locked =
        JointAxesMask::LIN_X | JointAxesMask::LIN_Y | JointAxesMask::ANG_X | JointAxesMask::ANG_Z;
    if braked {
        locked |= JointAxesMask::ANG_Y;
    }
    // Spring preloaded so that the design ride height is the static equilibrium.
    // fender applies the spring-damper force itself (`apply_suspension`), so that
    // its work is measured like every other force; the joint only guides the wheel.
    let preload_m = -load_n / wheel.stiffness_npm;
    let joint = GenericJointBuilder::new(locked)
        .local_anchor1(center)
        .local_anchor2(Vector::ZERO)
        .build();
    world.impulse_joints.insert(chassis, handle, joint, true);
    (handle, preload_m)
}

/// The tyres' collision groups: a wheel meets the ground only.
fn wheel_groups() -> InteractionGroups {
    InteractionGroups::new(BODY, GROUND, InteractionTestMode::And)
}

/// A wheel's mass properties about its centre.
fn wheel_mass(wheel: &Wheel) -> MassProperties {
    MassProperties::new(
        Vector::ZERO,
        wheel.mass_kg,
        Vector::from(wheel.inertia_kgm2),
    )
}

/// The static spring force at each wheel: the chassis weight shared between the axles by the
/// lever rule on the centre of mass, and equally between the wheels of an axle, N.
fn static_wheel_loads(vehicle: &Vehicle) -> Vec<f64> {
    let weight = vehicle.chassis_mass_kg * STANDARD_GRAVITY_MPS2;
    let com_x = vehicle.chassis_com_m[0];
    let front: Vec<f64> = vehicle
        .wheels
        .iter()
        .map(|w| w.center_m[0])
        .filter(|&x| x > com_x)
        .collect();
    let rear: Vec<f64> = vehicle
        .wheels
        .iter()
        .map(|w| w.center_m[0])
        .filter(|&x| x <= com_x)
        .collect();
    if front.is_empty() || rear.is_empty() {
        let n = vehicle.wheels.len() as f64;
        return vec![weight / n; vehicle.wheels.len()];
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (xf, xr) = (mean(&front), mean(&rear));
    let front_share = (com_x - xr) / (xf - xr);
    vehicle
        .wheels
        .iter()
        .map(|w| {
            if w.center_m[0] > com_x {
                weight * front_share / front.len() as f64
            } else {
                weight * (1.0 - front_share) / rear.len() as f64
            }
        })
        .collect()
}

/// The chassis pose relative to its design pose (vehicle origin at the ground, wheel centres at
/// the design ride height) at rest on its tyres. The springs are preloaded to the design ride
/// height, so what remains is the sink of rapier's soft tyre contacts, each a spring of
/// stiffness m_eff·`omega_sq`:
/// - sprung: each wheel, pushed by its static tyre load, sinks load / (m_wheel·ω²) (its
///   contact passes through the wheel centre, so m_eff is the wheel's mass), and the chassis
///   follows its wheels (the plane of heave, pitch and roll nearest to their sinks);
/// - locked: the chassis (with its wheels) rests on the four contact springs, m_eff of each from
///   the chassis' mass and inertia at the contact point.
///
/// Starting at rest there saves the settling a dropped vehicle would need (its suspension
/// oscillates at 1–2 Hz, far longer than a crash).
fn rest_on_tyres(
    vehicle: &Vehicle,
    loads: &[f64],
    chassis: MassProperties,
    suspension: Suspension,
    omega_sq: f64,
) -> Pose {
    let com = chassis.local_com;
    let arms: Vec<Vector> = vehicle
        .wheels
        .iter()
        .map(|w| Vector::from(w.center_m) - Vector::Z * w.radius_m - com)
        .collect();
    // Down displacement of a point at arm r: h + θ·r_x − φ·r_y, for a sink h of the centre of
    // mass, a pitch θ (nose down, about +y) and a roll φ (about +x).
    let row = |r: &Vector| [1.0, r.x, -r.y];
    let (weights, rhs): (Vec<f64>, [f64; 3]) = match suspension {
        Suspension::Sprung => {
            let sinks = vehicle.wheels.iter().zip(loads).map(|(w, load)| {
                (load + w.mass_kg * STANDARD_GRAVITY_MPS2) / (w.mass_kg * omega_sq)
            });
            let mut rhs = [0.0; 3];
            for (r, sink) in arms.iter().zip(sinks) {
                for (b, a) in rhs.iter_mut().zip(row(r)) {
                    *b += a * sink;
                }
            }
            (vec![1.0; arms.len()], rhs)
        }
        Suspension::Locked => {
            let inverse_inertia = chassis.reconstruct_inverse_inertia_matrix();
            let stiffness = arms.iter().map(|r| {
                let w = r.cross(Vector::Z);
                omega_sq / (chassis.inv_mass + w.dot(inverse_inertia * w))
            });
            let weight = chassis.mass() * STANDARD_GRAVITY_MPS2;
            (stiffness.collect(), [weight, 0.0, 0.0])
        }
    };
    let mut normal = nalgebra::Matrix3::zeros();
    for (r, w) in arms.iter().zip(&weights) {
        let a = nalgebra::Vector3::from(row(r));
        normal += a * a.transpose() * *w;
    }
    let rhs = nalgebra::Vector3::from(rhs);
    let [h, pitch, roll] = match normal.try_inverse() {
        Some(inverse) => (inverse * rhs).into(),
        // Wheels on one line: heave only.
        None => [rhs[0] / weights.iter().sum::<f64>(), 0.0, 0.0],
    };
    let rotation = Rotation::from_scaled_axis(Vector::new(roll, pitch, 0.0));
    // The centre of mass moves down by h; the chassis turns about it.
    Pose::from_parts(com - rotation * com - Vector::Z * h, rotation)
}

/// The barrier face: a box taller and wider than the bullet's bumper, its rear face at x = 0.
fn barrier_box(bullet_bumper: &VehicleBox) -> VehicleBox {
    let z = bullet_bumper.center_m[2];
    VehicleBox {
        center_m: [0.25, 0.0, z],
        half_extents_m: [0.25, 2.0, 1.0],
    }
}

fn add_barrier(world: &mut PhysicsWorld, bullet_bumper: &VehicleBox) -> VehicleBodies {
    let b = barrier_box(bullet_bumper);
    let (center, h) = rapier_box(&b);
    let chassis = world.insert_body(RigidBodyBuilder::fixed());
    VehicleBodies {
        chassis,
        wheel_bodies: Vec::new(),
        wheels: Vec::new(),
        bumper_parts: vec![(
            SharedShape::new(Cuboid::new(Vector::from(h))),
            Pose::from_translation(center),
        )],
        body_shape: None,
        mass_kg: 0.0,
        drivetrain: Drivetrain::default(),
    }
}

/// Overlap (width, height) of two bumper faces with the vehicles on the ground, at their
/// design heights; with the bullet's box as placed (matched orientation when not offset), m.
fn matched_overlap(bullet: &VehicleBox, target: &VehicleBox) -> (f64, f64) {
    let overlap = |i: usize| {
        let lo = (bullet.center_m[i] - bullet.half_extents_m[i])
            .max(target.center_m[i] - target.half_extents_m[i]);
        let hi = (bullet.center_m[i] + bullet.half_extents_m[i])
            .min(target.center_m[i] + target.half_extents_m[i]);
        (hi - lo).max(0.0)
    };
    (overlap(1), overlap(2))
}
