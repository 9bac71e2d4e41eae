//! The paper's 1-D model: exact piecewise solution, summary, and the inverse solve.

mod collision;
mod energy;
pub(crate) mod numeric;
mod paper_model;
mod piecewise;
pub(crate) mod reconstruct;
pub(crate) mod replay_1d;
mod resistance;
mod segment_motion;
pub(crate) mod summary;

pub use collision::Collision;
pub use energy::EnergyLedger;
pub use numeric::{rk4_step_from, simulate_numeric, NumericResult};
pub use paper_model::summarise_contact;
pub use paper_model::{simulate, simulate_with_resistance, SimOptions, Simulation};
pub use reconstruct::{
    mer_delta_v, reconstruct, reconstruct_with_resistance, MerDeltaV, Reconstruction,
};
pub use replay_1d::replay_1d;
pub use resistance::Resistance;
pub use summary::{FirstContact, Summary};
