//! Generators of crash recordings with concealed effects, for proving the diagnosis blind, and
//! the blind evaluation itself.
//!
//! `scenario` randomises a test, `truth_model` integrates its physics (a separate code path
//! from the diagnosis), and `recording_writer` turns the truth into a recording like a real
//! test's and writes the case, its QS curve, its recording and, apart, the truth. `blind`, apart
//! from the generators, runs the diagnosis on such cases and scores it.

mod blind;
mod recording_writer;
mod scenario;
mod truth_model;

pub use blind::{evaluate, evaluate_with, BlindReport, CaseResult, Generator};
pub use recording_writer::{qs_rows, record, write_case, GeneratedCase};
pub use scenario::{
    harder_scenario, random_scenario, DeformationOutside, OutOfVocabulary, Scenario, TrueEffect,
    EFFECTS,
};
