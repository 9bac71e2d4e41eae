//! Visual replay and headless inspection: rerun `.rrd` files and PNG reports.
//!
//! Both read the same [`RunView`] (a run's trace, replay, law, recording and diagnosis) and the
//! same [`series`] table, so a quantity has one name, unit and colour everywhere.

pub mod report;
pub mod rrd;
pub mod rrd_layout;
pub mod rrd_read;
pub mod rrd_stream;
pub mod run_view;
pub mod series;
pub mod sweep_plot;
pub mod uncertainty_plot;

pub use run_view::{DiagnosisNote, MismatchWindow, RunView};
