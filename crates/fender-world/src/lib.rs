//! The 3-D model: vehicles from URDF with bumper geometry, a rapier3d-f64 world with ground,
//! gravity and suspension, and the bumper-system law applied along the bumper contact.
//!
//! The bumpers are sets of convex parts that rapier never sees. Each step parry's contact query
//! between the parts at the current poses gives the normal, the contact point and the
//! penetration ([`BumperContact`]); the same [`fender_core::law::BumperLaw`] the 1-D model uses gives
//! the force along the normal, regularised Coulomb friction ([`FaceFriction`]) the tangential
//! force, and a stiff law the body-to-body force once the bumpers ride over each other.

mod answer_bounds;
mod bumper_contact;
mod crash_recorder;
mod crash_run;
mod crash_steps;
mod crash_world;
mod energy_ledger;
mod face_friction;
mod orientation;
mod sweep;
mod urdf_extension;
mod urdf_geometry;
mod urdf_loader;
mod urdf_robot;
mod vehicle;
mod vehicle_catalog;

pub use answer_bounds::{
    bounds_3d, simulate_3d_checked, ENERGY_TOLERANCE, MAX_BODY_OVERLAP_M, MOMENTUM_TOLERANCE,
};
pub use bumper_contact::BumperContact;
pub use crash_run::{simulate_3d, Capture, Crash3d, Options3d, Results3d, Simulation3d};
pub use crash_steps::Override;
pub use crash_world::{CrashWorld, Drivetrain, Offsets, Suspension, WorldOptions};

pub use face_friction::{FaceFriction, DEFAULT_FACE_FRICTION};
pub use orientation::{OrientationRule, OrientationSet};
pub use sweep::{
    describe_rule, require_axis, run_sweep, sweep_csv, sweep_grid, OffsetRange, SweepReport,
    SweepRow,
};
pub use urdf_loader::{load_vehicle, parse_vehicle};
pub use vehicle::{Bumper, BumperFace, BumperPart, PartShape, Vehicle, VehicleBox, Wheel};
