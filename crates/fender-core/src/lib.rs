//! fender-core: what every part of fender stands on — the case file ([`Case`]), the
//! bumper-system law ([`law`]), the paper's exact 1-D model ([`model`], SAE 2012-01-0598),
//! recordings and the paper's quantities ([`recording`]), traces and replays, the range of every
//! number read ([`limits`]), the paper's validated envelope ([`envelope`]), the physics every
//! answer is checked against ([`bounds`]), the error type, and the input registry ([`Inputs`])
//! that every reader reads through.

pub mod bounds;
pub mod envelope;
pub mod law;
pub mod limits;
pub mod model;
pub mod recording;

mod case;
mod csv_input;
mod error;
mod inputs;
mod replay;
mod trace;
mod units;

pub use case::{Bullet, BumperSystem, Case, Instrumentation, Target};
pub use error::{Error, InputError, Result};
pub use inputs::{shipped_path, FileIdentity, Inputs, ShippedFiles, MAX_INPUT_BYTES, SHIPPED_ROOT};
pub use replay::{BodyTrack, BoxShape, ContactSample, Pose, Replay};
pub use trace::{names, Channel, Trace};
pub use units::STANDARD_GRAVITY_MPS2;
