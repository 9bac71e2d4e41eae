//! The paper's 1-D model: exact piecewise solution, summary, and the inverse solve.

pub mod collision;
pub mod energy;
pub mod numeric;
pub mod paper_model;
pub mod piecewise;
pub mod reconstruct;
pub mod replay_1d;
pub mod resistance;
pub mod segment_motion;
pub mod summary;

pub use collision::Collision;
pub use energy::EnergyLedger;
pub use paper_model::{simulate, simulate_with_resistance, SimOptions, Simulation};
pub use resistance::Resistance;
pub use summary::Summary;
