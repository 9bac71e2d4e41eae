//! Uncertainty analysis (`fender uncertainty`): the case's `[uncertainty]` inputs are sampled by
//! a seeded design, each sample is run by the 1-D or 3-D model (or reconstructed from a maximum
//! deformation), and the outputs are summarised with percentiles, their precision and Sobol'
//! sensitivity indices. The method is in docs/uncertainty.md.

mod analysis;
mod copula;
mod design;
mod distribution;
mod normal;
mod plan;
mod runner;
mod sensitivity;
mod stats;
mod uncertainty_table;
mod unit;

pub use analysis::{analyse, analyse_from, percentile_key, run_planned};
pub use analysis::{Analysis, Outcome, OutputSummary, Source};
pub use design::Sampler;
pub use distribution::Distribution;
pub use plan::{Plan, Settings, MAX_RUNS};
pub use runner::{ModelRun, Runner, OUTPUTS};
pub use sensitivity::Indices;
pub use stats::Sorted;
pub use uncertainty_table::{Correlation, Input, Spec, Target};
