//! Uncertainty analysis (`fender uncertainty`): the case's `[uncertainty]` inputs are sampled by
//! a seeded design, each sample is run by the 1-D or 3-D model (or reconstructed from a maximum
//! deformation), and the outputs are summarised with percentiles, their precision and Sobol'
//! sensitivity indices. The method is in docs/uncertainty.md.

pub(crate) mod analysis;
pub(crate) mod copula;
pub(crate) mod design;
pub(crate) mod distribution;
pub(crate) mod normal;
pub(crate) mod runner;
pub(crate) mod sensitivity;
pub(crate) mod spec;
pub(crate) mod stats;
pub(crate) mod unit;

pub use analysis::{analyse, Analysis, Settings};
pub use design::Sampler;
pub use runner::{ModelRun, Runner, OUTPUTS};
pub use spec::Spec;
