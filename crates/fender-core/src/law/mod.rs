//! The bumper-system force-deformation law: curve from a QS measurement, rebound rules,
//! hysteresis and energy. Both the 1-D and the 3-D model use [`BumperLaw`].

mod bumper_law;
mod curve;
mod qs_measurement;
mod rebound;
pub(crate) mod segment_fit;

pub use bumper_law::{BumperLaw, LawState};
pub use curve::PiecewiseLinear;
pub use qs_measurement::QsMeasurement;
pub use rebound::ReboundRule;
pub(crate) use rebound::DEFORMATION_RESOLUTION;
pub use segment_fit::fit_segments;
