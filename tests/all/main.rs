//! fender's integration tests, in one test binary (each binary links rapier and rerun, so one
//! binary builds and links once). One module per subject.

mod collinearity;
mod common;
mod confirmation;
mod diagnosis;
mod function_length;
mod hardening;
mod hostile_inputs;
mod in_memory;
mod paper_model;
mod paper_tables;
mod physics_bounds;
mod product_text;
mod real_tests;
mod recordings;
mod replay;
mod shard_refusals;
mod shards;
mod uncertainty;
mod world3d;
