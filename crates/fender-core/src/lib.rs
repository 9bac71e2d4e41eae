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
mod constants;
mod csv_input;
mod error;
mod inputs;
mod median;
mod replay;
mod role;
mod trace;

pub use case::{Bullet, BumperSystem, Case, Instrumentation, Target};
pub use constants::STANDARD_GRAVITY_MPS2;
pub use error::{parse_finite, Error, InputError, Result};
pub use inputs::{sha256_hex, shipped_path, FileIdentity, Inputs, ShippedFiles};
pub use inputs::{MAX_INPUT_BYTES, SHIPPED_ROOT};
pub use median::median;
pub use replay::{BodyTrack, BoxShape, ContactSample, Pose, Replay};
pub use role::Role;
pub use trace::{names, Channel, Trace};
