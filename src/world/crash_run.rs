//! `simulate_3d`: runs one crash in the 3-D world and produces the same [`Summary`] and
//! [`Trace`] channels as the 1-D model, plus a [`Replay`].

use super::crash_world::{CrashWorld, Offsets, Suspension, VehicleBodies, WorldOptions};
use super::orientation::OrientationRule;
use super::vehicle::{BumperFace, Vehicle, VehicleBox};
use super::vehicle_catalog::{vehicle_for, BUCKS, TARGETS};
use crate::case::Case;
use crate::error::{Error, Result};
use crate::law::{BumperLaw, LawState, ReboundRule};
use crate::model::summary::{mean_accel_g, Summary, STANDARD_GRAVITY};
use crate::model::Collision;
use crate::replay::{BodyTrack, BoxShape, ContactSample, Pose as ReplayPose, Replay};
use crate::trace::{names, Trace};
use rapier3d_f64::glamx::EulerRot;
use rapier3d_f64::math::{Pose, Vector};

/// Extra trace channels of the 3-D model (the 1-D channels are all present too).
pub mod channels {
    /// Bullet chassis pitch from its initial attitude, degrees (+: nose down).
    pub const BULLET_PITCH: &str = "bullet_pitch_deg";
    /// Target chassis pitch from its initial attitude, degrees (+: nose down).
    pub const TARGET_PITCH: &str = "target_pitch_deg";
    /// Bullet chassis yaw from its initial heading, degrees (+: nose to the left).
    pub const BULLET_YAW: &str = "bullet_yaw_deg";
    /// Target chassis yaw from its initial heading, degrees (+: nose to the left).
    pub const TARGET_YAW: &str = "target_yaw_deg";
    /// Vertical (z) component of the bumper force on the target, N.
    pub const VERTICAL_FORCE: &str = "vertical_force_n";
    /// Current face overlap area relative to the matched orientation.
    pub const OVERLAP_FRACTION: &str = "overlap_fraction";
    /// Pitching moment of the bumper force about the bullet chassis centre of mass, N·m (+: nose down).
    pub const BULLET_PITCH_MOMENT: &str = "bullet_pitch_moment_nm";
    /// Pitching moment of the bumper force about the target chassis centre of mass, N·m (+: nose down).
    pub const TARGET_PITCH_MOMENT: &str = "target_pitch_moment_nm";
}

/// One crash for the 3-D model: the two vehicles, the impact speed and the orientation.
#[derive(Debug, Clone)]
pub struct Crash3d {
    /// The striking vehicle.
    pub bullet: Vehicle,
    /// The struck vehicle; `None` for a rigid barrier.
    pub target: Option<Vehicle>,
    /// Closing speed at first contact, m/s.
    pub impact_speed_mps: f64,
    /// The bullet's bumper relative to the matched orientation.
    pub offsets: Offsets,
    /// Things the user should know about how the crash was set up (default vehicles, masses).
    pub notes: Vec<String>,
}

impl Crash3d {
    /// The crash a case describes. A case without URDFs gets the shipped vehicles closest in
    /// mass (the buck for the bullet, a production car for the target), and says so in `notes`.
    pub fn from_case(case: &Case) -> Result<Crash3d> {
        let mut notes = Vec::new();
        let (bullet, note) = vehicle_for(
            "bullet",
            case.bullet.urdf.as_deref(),
            &BUCKS,
            case.bullet.mass_kg,
        )?;
        notes.extend(note);
        let target = match case.target_mass() {
            Some(mass) => {
                let (t, note) = vehicle_for("target", case.target.urdf.as_deref(), &TARGETS, mass)?;
                notes.extend(note);
                Some(t)
            }
            None => None,
        };
        Ok(Crash3d {
            bullet,
            target,
            impact_speed_mps: case.bullet.impact_speed_mps,
            offsets: Offsets {
                vertical_m: case.bullet.vertical_offset_m,
                lateral_m: case.bullet.lateral_offset_m,
            },
            notes,
        })
    }

    /// The same crash with other offsets.
    pub fn with_offsets(&self, offsets: Offsets) -> Crash3d {
        Crash3d {
            offsets,
            ..self.clone()
        }
    }

    fn collision(&self) -> Collision {
        Collision {
            bullet_mass_kg: self.bullet.total_mass_kg(),
            target_mass_kg: self.target.as_ref().map(|t| t.total_mass_kg()),
            impact_speed_mps: self.impact_speed_mps,
        }
    }
}

/// Settings of a 3-D run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options3d {
    /// The world.
    pub world: WorldOptions,
    /// Trace sampling interval, s (rounded to a whole number of steps).
    pub sample_dt_s: f64,
    /// Trace length, s; `None` for max(0.3 s, 1.5 × pulse duration).
    pub duration_s: Option<f64>,
}

impl Default for Options3d {
    fn default() -> Self {
        Options3d {
            world: WorldOptions::default(),
            sample_dt_s: 2e-4,
            duration_s: None,
        }
    }
}

impl Options3d {
    /// The 1-D-equivalent configuration: locked suspension, frictionless ground (no rolling
    /// resistance), gravity on.
    pub fn one_d_equivalent() -> Options3d {
        Options3d {
            world: WorldOptions {
                suspension: Suspension::Locked,
                ..WorldOptions::default()
            },
            ..Options3d::default()
        }
    }
}

/// The result of a 3-D run.
#[derive(Debug, Clone)]
pub struct Simulation3d {
    /// Headline results (the 1-D fields plus the 3-D ones).
    pub summary: Summary,
    /// The 1-D channels plus [`channels`].
    pub trace: Trace,
    /// Bodies and contact per trace sample.
    pub replay: Replay,
    /// How many steps rapier offered the bumper pair and the hook switched its response off.
    pub bumper_pair_filtered: usize,
}

/// The overlap-area scaling assumption in words.
pub fn area_scaling_assumption_text() -> String {
    "ASSUMPTION: the bumper force is the measured QS law scaled by the face overlap area relative to the measured orientation; the QS curve was measured in one orientation only and this scaling is not validated by the paper".to_string()
}

/// The statement printed whenever overlap-area scaling is used, with the fraction.
pub fn area_scaling_assumption(fraction: f64) -> String {
    format!(
        "{} (overlap fraction {fraction:.3})",
        area_scaling_assumption_text()
    )
}

/// Below this departure from 1 an overlap counts as exactly the measured one.
const MATCHED_TOLERANCE: f64 = 1e-9;

/// Longest crash the run will wait for before giving up, s.
const MAX_TIME_S: f64 = 3.0;

/// Runs `crash` with `law` in the 3-D world. `rule` says how the law follows the orientation.
pub fn simulate_3d(
    crash: &Crash3d,
    law: &BumperLaw,
    rule: &OrientationRule,
    options: &Options3d,
) -> Result<Simulation3d> {
    let mut world = CrashWorld::new(
        &crash.bullet,
        crash.target.as_ref(),
        crash.impact_speed_mps,
        crash.offsets,
        &options.world,
    );
    let start = world.contact();
    // The orientation of the crash is that of the design ride heights and the offsets (the
    // few-tenths-of-a-millimetre settling of the suspension does not change the system).
    let (offset_width, offset_height) = world.offset_overlap_m;
    let area_fraction = offset_width * offset_height / world.reference_overlap_area_m2;
    let width_fraction = offset_width / world.reference_overlap_width_m;
    let mut warnings: Vec<String> = crash.notes.clone();
    let offset_given = crash.offsets.vertical_m != 0.0 || crash.offsets.lateral_m != 0.0;
    let (law, scale) = match rule {
        OrientationRule::AreaScaling => {
            if offset_given || (area_fraction - 1.0).abs() > MATCHED_TOLERANCE {
                warnings.push(area_scaling_assumption(area_fraction));
                (law.clone(), area_fraction)
            } else {
                (law.clone(), 1.0)
            }
        }
        OrientationRule::CurveSet(set) => {
            let (l, warning) = set.law_at(crash.offsets.vertical_m, law.rule())?;
            warnings.extend(warning);
            warnings.push(format!(
                "law interpolated from the curve set {} at vertical offset {:.3} m",
                set.path.display(),
                crash.offsets.vertical_m
            ));
            if (width_fraction - 1.0).abs() > MATCHED_TOLERANCE {
                warnings.push(format!(
                    "ASSUMPTION: the lateral offset is handled by scaling the law with the face overlap width (fraction {width_fraction:.3}); this is not validated by the paper"
                ));
                (l, width_fraction)
            } else {
                (l, 1.0)
            }
        }
    };
    if scale.is_nan() || scale <= 0.0 || start.overlap_area_m2() <= 0.0 {
        return Err(Error::Solver(format!(
            "the bumper faces do not overlap at vertical offset {:.3} m, lateral offset {:.3} m: there is no bumper-to-bumper crash to simulate",
            crash.offsets.vertical_m, crash.offsets.lateral_m
        )));
    }
    let step_s = world.step_s();
    let sample_every = ((options.sample_dt_s / step_s).round() as usize).max(1);
    let sample_dt = sample_every as f64 * step_s;
    let plane_x = start.point.x;
    let v_bullet0 = world.vehicle_velocity(&world.bullet).x;
    let v_target0 = world.vehicle_velocity(&world.target).x;
    let attitude0 = [
        attitude(&world.chassis_pose(&world.bullet)),
        attitude(&world.chassis_pose(&world.target)),
    ];
    let mut recorder = Recorder::default();
    let mut state = LawState::new();
    let mut peak = Peaks::default();
    let mut separation: Option<(f64, f64, f64)> = None; // (t, v_bullet, v_target)
    let mut loaded = false;
    let mut previous = (0.0, start.deformation_m);
    let mut step = 0usize;
    loop {
        let t = world.time_s();
        let contact = world.contact();
        let chi = contact.deformation_m;
        let force = if contact.overlap_area_m2() > 0.0 {
            scale * law.update(chi, &mut state)
        } else {
            0.0
        };
        if force > 0.0 {
            loaded = true;
        }
        if chi > peak.deformation_m && separation.is_none() {
            peak.deformation_m = chi;
            peak.deformation_time_s = t;
            peak.force_at_max_deformation_n = force;
        }
        if force > peak.force_n {
            (peak.force_n, peak.force_time_s) = (force, t);
        }
        if loaded && force == 0.0 && separation.is_none() {
            // Separation: the deformation crossed the permanent set within the last step.
            let permanent = law
                .rebound_branch(state.max_deformation())
                .first_deformation();
            let (t_prev, chi_prev) = previous;
            let w = ((chi_prev - permanent) / (chi_prev - chi)).clamp(0.0, 1.0);
            separation = Some((
                t_prev + w * (t - t_prev),
                world.vehicle_velocity(&world.bullet).x,
                world.vehicle_velocity(&world.target).x,
            ));
        }
        world.set_bumper_force(&contact, force);
        let sampled = step.is_multiple_of(sample_every);
        let chassis_v = [
            world.chassis_velocity(&world.bullet).x,
            world.chassis_velocity(&world.target).x,
        ];
        if sampled {
            recorder.sample(&world, &contact, force, plane_x, &attitude0);
        }
        world.step();
        let accel = [
            (world.chassis_velocity(&world.bullet).x - chassis_v[0]) / step_s,
            (world.chassis_velocity(&world.target).x - chassis_v[1]) / step_s,
        ];
        peak.accel_bullet = peak.accel_bullet.max(accel[0].abs());
        peak.accel_target = peak.accel_target.max(accel[1].abs());
        if sampled {
            recorder.accel.push(accel);
        }
        previous = (t, chi);
        step += 1;
        let t_next = world.time_s();
        match separation {
            Some((t_sep, _, _)) => {
                let end = options.duration_s.unwrap_or((1.5 * t_sep).max(0.3));
                if t_next > end + 0.5 * sample_dt {
                    break;
                }
            }
            None if t_next > MAX_TIME_S => {
                return Err(Error::Solver(format!(
                    "the bumpers did not separate within {MAX_TIME_S} s of 3-D simulation"
                )))
            }
            None => {}
        }
    }
    let (t_sep, v_bullet_sep, v_target_sep) = separation.expect("loop ends after separation");
    let d_max = peak.deformation_m;
    warnings.extend(law.range_warning(d_max));
    let overhang = bumper_overhang(&crash.bullet, BumperFace::Front)
        + crash
            .target
            .as_ref()
            .map_or(f64::INFINITY, |t| bumper_overhang(t, BumperFace::Rear));
    if d_max > overhang {
        warnings.push(format!(
            "deformation {:.1} mm exceeds the bumpers' overhang beyond the bodies ({:.1} mm); body-to-body contact is not modelled",
            d_max * 1e3,
            overhang * 1e3
        ));
    }
    let collision = crash.collision();
    let branch = law.rebound_branch(d_max);
    let peak_angles = recorder.peak_angles();
    let summary = Summary {
        model: "3d".into(),
        delta_v_bullet_mps: v_bullet_sep - v_bullet0,
        delta_v_target_mps: if world.barrier {
            0.0
        } else {
            v_target_sep - v_target0
        },
        max_deformation_m: d_max,
        peak_force_n: peak.force_n,
        pulse_duration_s: t_sep,
        common_velocity_time_s: peak.deformation_time_s,
        restitution: (v_target_sep - v_bullet_sep) / crash.impact_speed_mps,
        energy_absorbed_j: scale * law.energy_absorbed(d_max),
        impact_speed_mps: crash.impact_speed_mps,
        energy_returned_j: scale * branch.total_work(),
        energy_available_eq6_j: collision.energy_available(),
        force_at_max_deformation_n: peak.force_at_max_deformation_n,
        permanent_deformation_m: branch.first_deformation(),
        peak_accel_bullet_g: peak.accel_bullet / STANDARD_GRAVITY,
        peak_accel_target_g: if world.barrier {
            0.0
        } else {
            peak.accel_target / STANDARD_GRAVITY
        },
        rebound_rule: match law.rule() {
            ReboundRule::RestitutionLine { .. } => "line".into(),
            ReboundRule::QsBranch => "qs".into(),
        },
        warnings,
        mean_accel_bullet_g: mean_accel_g(v_bullet_sep - v_bullet0, t_sep),
        mean_accel_target_g: if world.barrier {
            0.0
        } else {
            mean_accel_g(v_target_sep - v_target0, t_sep)
        },
        time_to_peak_force_s: peak.force_time_s,
        energy_balance_error: None,
        energy: None,
        peak_pitch_bullet_deg: Some(peak_angles[0]),
        peak_pitch_target_deg: Some(peak_angles[1]),
        peak_yaw_bullet_deg: Some(peak_angles[2]),
        peak_yaw_target_deg: Some(peak_angles[3]),
        peak_vertical_force_n: Some(recorder.peak_vertical_force()),
        overlap_fraction: Some(area_fraction),
    };
    let replay = recorder.replay(crash, &world, sample_dt);
    let trace = recorder.trace(sample_dt);
    Ok(Simulation3d {
        summary,
        trace,
        replay,
        bumper_pair_filtered: world.bumper_pair_filtered(),
    })
}

/// How far a bumper face sticks out beyond the body box, m.
fn bumper_overhang(vehicle: &Vehicle, face: BumperFace) -> f64 {
    let b = &vehicle.body;
    match face {
        BumperFace::Front => {
            vehicle.front_bumper.face_x_m() - (b.center_m[0] + b.half_extents_m[0])
        }
        BumperFace::Rear => (b.center_m[0] - b.half_extents_m[0]) - vehicle.rear_bumper.face_x_m(),
    }
    .max(0.0)
}

/// (pitch, yaw) of a pose, rad; pitch positive nose down (about +y), yaw positive to the left.
fn attitude(pose: &Pose) -> [f64; 2] {
    let (yaw, pitch, _roll) = pose.rotation.to_euler(EulerRot::ZYX);
    [pitch, yaw]
}

#[derive(Debug, Default)]
struct Peaks {
    deformation_m: f64,
    deformation_time_s: f64,
    force_at_max_deformation_n: f64,
    force_n: f64,
    force_time_s: f64,
    accel_bullet: f64,
    accel_target: f64,
}

/// Samples collected during the run.
#[derive(Debug, Default)]
struct Recorder {
    /// [bullet face x, target face x] relative to the contact plane, m.
    faces: Vec<[f64; 2]>,
    /// Chassis x-velocities, m/s.
    velocity: Vec<[f64; 2]>,
    /// Chassis x-accelerations over the following step, m/s².
    accel: Vec<[f64; 2]>,
    force: Vec<f64>,
    deformation: Vec<f64>,
    vertical_force: Vec<f64>,
    overlap: Vec<f64>,
    /// [bullet pitch, target pitch, bullet yaw, target yaw], degrees.
    angles: Vec<[f64; 4]>,
    /// Pitching moments about [bullet, target] chassis centres of mass, N·m.
    moments: Vec<[f64; 2]>,
    /// Poses of [bullet, target] chassis, then their wheels.
    poses: Vec<Vec<Pose>>,
    contacts: Vec<Option<ContactSample>>,
}

impl Recorder {
    fn sample(
        &mut self,
        world: &CrashWorld,
        contact: &super::BumperContact,
        force: f64,
        plane_x: f64,
        attitude0: &[[f64; 2]; 2],
    ) {
        let half = contact.normal * (0.5 * contact.deformation_m);
        self.faces.push([
            (contact.point + half).x - plane_x,
            (contact.point - half).x - plane_x,
        ]);
        self.velocity.push([
            world.chassis_velocity(&world.bullet).x,
            world.chassis_velocity(&world.target).x,
        ]);
        self.force.push(force);
        self.deformation.push(contact.deformation_m);
        let on_target = contact.normal * force;
        self.vertical_force.push(on_target.z);
        self.overlap
            .push(contact.overlap_area_m2() / world.reference_overlap_area_m2);
        let b = attitude(&world.chassis_pose(&world.bullet));
        let t = attitude(&world.chassis_pose(&world.target));
        self.angles.push([
            (b[0] - attitude0[0][0]).to_degrees(),
            (t[0] - attitude0[1][0]).to_degrees(),
            (b[1] - attitude0[0][1]).to_degrees(),
            (t[1] - attitude0[1][1]).to_degrees(),
        ]);
        let moment =
            |v: &VehicleBodies, f: Vector| (contact.point - world.chassis_com(v)).cross(f).y;
        self.moments.push([
            moment(&world.bullet, -on_target),
            moment(&world.target, on_target),
        ]);
        let mut poses = vec![
            world.chassis_pose(&world.bullet),
            world.chassis_pose(&world.target),
        ];
        poses.extend(world.wheel_poses(&world.bullet));
        poses.extend(world.wheel_poses(&world.target));
        self.poses.push(poses);
        self.contacts.push((force > 0.0).then(|| ContactSample {
            point_m: contact.point.to_array(),
            normal: contact.normal.to_array(),
            force_n: on_target.to_array(),
            deformation_m: contact.deformation_m,
        }));
    }

    fn peak_angles(&self) -> [f64; 4] {
        let mut peaks = [0.0f64; 4];
        for a in &self.angles {
            for (p, v) in peaks.iter_mut().zip(a) {
                *p = p.max(v.abs());
            }
        }
        peaks
    }

    fn peak_vertical_force(&self) -> f64 {
        self.vertical_force.iter().fold(0.0, |m, f| m.max(f.abs()))
    }

    fn trace(&self, dt: f64) -> Trace {
        let col = |f: &dyn Fn(usize) -> f64| (0..self.force.len()).map(f).collect::<Vec<f64>>();
        let mut trace = Trace::new(0.0, dt);
        trace.set_channel(names::BULLET_POSITION, "m", col(&|i| self.faces[i][0]));
        trace.set_channel(names::TARGET_POSITION, "m", col(&|i| self.faces[i][1]));
        trace.set_channel(names::BULLET_VELOCITY, "m/s", col(&|i| self.velocity[i][0]));
        trace.set_channel(names::TARGET_VELOCITY, "m/s", col(&|i| self.velocity[i][1]));
        trace.set_channel(names::BULLET_ACCEL, "m/s^2", col(&|i| self.accel[i][0]));
        trace.set_channel(names::TARGET_ACCEL, "m/s^2", col(&|i| self.accel[i][1]));
        trace.set_channel(names::CONTACT_FORCE, "N", self.force.clone());
        trace.set_channel(names::DEFORMATION, "m", self.deformation.clone());
        trace.set_channel(channels::BULLET_PITCH, "deg", col(&|i| self.angles[i][0]));
        trace.set_channel(channels::TARGET_PITCH, "deg", col(&|i| self.angles[i][1]));
        trace.set_channel(channels::BULLET_YAW, "deg", col(&|i| self.angles[i][2]));
        trace.set_channel(channels::TARGET_YAW, "deg", col(&|i| self.angles[i][3]));
        trace.set_channel(channels::VERTICAL_FORCE, "N", self.vertical_force.clone());
        trace.set_channel(channels::OVERLAP_FRACTION, "1", self.overlap.clone());
        trace.set_channel(
            channels::BULLET_PITCH_MOMENT,
            "N*m",
            col(&|i| self.moments[i][0]),
        );
        trace.set_channel(
            channels::TARGET_PITCH_MOMENT,
            "N*m",
            col(&|i| self.moments[i][1]),
        );
        trace
    }

    fn replay(&self, crash: &Crash3d, world: &CrashWorld, dt: f64) -> Replay {
        let times_s = (0..self.poses.len()).map(|i| i as f64 * dt).collect();
        let to_replay = |p: &Pose| ReplayPose {
            translation_m: p.translation.to_array(),
            rotation_xyzw: p.rotation.to_array(),
        };
        let track = |name: String, boxes: Vec<BoxShape>, index: usize| BodyTrack {
            name,
            boxes,
            poses: self.poses.iter().map(|p| to_replay(&p[index])).collect(),
        };
        let sprung = !world.bullet.wheels.is_empty() || !world.target.wheels.is_empty();
        let mut bodies = vec![track(
            "bullet".into(),
            vehicle_boxes(&crash.bullet, crash.offsets.vertical_m, !sprung),
            0,
        )];
        bodies.push(match &crash.target {
            Some(t) => track("target".into(), vehicle_boxes(t, 0.0, !sprung), 1),
            None => track("barrier".into(), vec![], 1),
        });
        let mut index = 2;
        let mut add_wheels = |role: &str, v: Option<&Vehicle>, n: usize| {
            for wheel in v.map_or(&[][..], |v| &v.wheels[..]).iter().take(n) {
                let r = wheel.radius_m;
                let shape = BoxShape {
                    name: "wheel".into(),
                    half_extents_m: [r, 0.1, r],
                    center_m: [0.0; 3],
                };
                bodies.push(track(format!("{role}_{}", wheel.name), vec![shape], index));
                index += 1;
            }
        };
        add_wheels("bullet", Some(&crash.bullet), world.bullet.wheels.len());
        add_wheels("target", crash.target.as_ref(), world.target.wheels.len());
        Replay {
            times_s,
            bodies,
            contacts: self.contacts.clone(),
        }
    }
}

/// The boxes drawn for a vehicle: body, bumpers and (when locked to the chassis) wheels.
fn vehicle_boxes(vehicle: &Vehicle, front_raise_m: f64, with_wheels: bool) -> Vec<BoxShape> {
    let shape = |name: &str, b: &VehicleBox, raise: f64| BoxShape {
        name: name.into(),
        half_extents_m: b.half_extents_m,
        center_m: [b.center_m[0], b.center_m[1], b.center_m[2] + raise],
    };
    let mut boxes = vec![
        shape("body", &vehicle.body, 0.0),
        shape("front_bumper", &vehicle.front_bumper.shape, front_raise_m),
        shape("rear_bumper", &vehicle.rear_bumper.shape, 0.0),
    ];
    if with_wheels {
        for w in &vehicle.wheels {
            let r = w.radius_m;
            boxes.push(BoxShape {
                name: w.name.clone(),
                half_extents_m: [r, 0.1, r],
                center_m: w.center_m,
            });
        }
    }
    boxes
}
