//! Reader and writer for the interchange recording CSV (`time_s` plus known channels).

use crate::csv_input;
use crate::error::{InputError, Result};
use crate::inputs::Inputs;
use crate::recording::uniform_time_base;
use crate::trace::{names, Trace};
use std::path::Path;

/// The channels the interchange recording CSV defines, with their units.
pub const KNOWN_CHANNELS: [(&str, &str); 5] = [
    (names::BULLET_ACCEL, "m/s^2"),
    (names::TARGET_ACCEL, "m/s^2"),
    (names::LOADCELL_FORCE, "N"),
    (names::DEFORMATION, "m"),
    (names::CONTACT_FORCE, "N"),
];

/// Relative tolerance on the time step before sampling counts as non-uniform (beyond the
/// resolution the time column was printed at).
const UNIFORM_TOLERANCE: f64 = 1e-3;

/// Reads a recording CSV into a [`Trace`]; unknown columns are ignored.
///
/// # Errors
///
/// An input error when the file is missing, or as [`parse_recording_csv`].
pub fn read_recording_csv(inputs: &Inputs, path: &Path) -> Result<Trace> {
    let text = inputs.read_text(path)?;
    parse_recording_csv(path, &text)
}

/// Parses recording CSV text; `path` is used in messages.
///
/// # Errors
///
/// An input error naming the header, row or column: no `time_s` or known channel column, a
/// malformed or out-of-range cell, or a time column that is not uniformly sampled.
pub fn parse_recording_csv(path: &Path, text: &str) -> Result<Trace> {
    let table = csv_input::open(path, text)?;
    let time_col = table.require(path, "time_s", "the first column must be time_s in seconds")?;
    let columns: Vec<(usize, &str, &str)> = KNOWN_CHANNELS
        .iter()
        .filter_map(|&(name, unit)| table.find(name).map(|i| (i, name, unit)))
        .collect();
    if columns.is_empty() {
        return Err(InputError::at(
            path,
            "header",
            "no known channel columns",
            "add at least one of bullet_accel_mps2, target_accel_mps2, loadcell_force_n, deformation_m, contact_force_n",
        )
        .into());
    }
    let mut wanted = vec![(time_col, "time_s")];
    wanted.extend(columns.iter().map(|&(col, name, _)| (col, name)));
    let rows = table.numeric_rows(path, &wanted)?;
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let mut values: Vec<Vec<f64>> = (0..columns.len())
        .map(|k| rows.iter().map(|r| r[k + 1]).collect())
        .collect();
    if times.len() < 2 {
        return Err(
            InputError::new(path, "fewer than 2 data rows", "give the recorded samples").into(),
        );
    }
    if !(times[times.len() - 1] > times[0]) {
        return Err(InputError::at(
            path,
            "column time_s",
            "time does not increase",
            "rows must be in time order",
        )
        .into());
    }
    let (start_s, dt) = uniform_time_base(
        path,
        &times,
        UNIFORM_TOLERANCE,
        |i| format!("row {}, column time_s", i + 2),
        "resample the recording to a uniform rate",
    )?;
    let mut trace = Trace::new(start_s, dt);
    for (k, (_, name, unit)) in columns.into_iter().enumerate() {
        trace.set_channel(name, unit, std::mem::take(&mut values[k]));
    }
    Ok(trace)
}

/// Writes the trace's interchange channels as a recording CSV (full precision, lossless).
pub fn recording_csv_text(trace: &Trace) -> String {
    let columns: Vec<&str> = KNOWN_CHANNELS
        .iter()
        .map(|c| c.0)
        .filter(|n| trace.channel(n).is_some())
        .collect();
    csv_text(trace, &columns)
}

/// Writes every channel of the trace, in its order, as CSV after the `time_s` column (full
/// precision, lossless). Its interchange channels read back as a recording; the reader ignores
/// the others (a model's velocities and positions).
pub fn trace_csv_text(trace: &Trace) -> String {
    let columns: Vec<&str> = trace.channels.iter().map(|c| c.name.as_str()).collect();
    csv_text(trace, &columns)
}

/// `time_s` and the named channels of `trace`, one row per sample, in `{:e}` notation.
fn csv_text(trace: &Trace, columns: &[&str]) -> String {
    use std::fmt::Write;
    let mut out = String::from("time_s");
    for c in columns {
        out.push(',');
        out.push_str(c);
    }
    out.push('\n');
    let values: Vec<&[f64]> = columns
        .iter()
        .map(|c| trace.values(c).expect("a channel of the trace"))
        .collect();
    for i in 0..trace.len() {
        // Writing into a String cannot fail.
        let _ = write!(out, "{:e}", trace.time(i));
        for v in &values {
            let _ = write!(out, ",{:e}", v[i]);
        }
        out.push('\n');
    }
    out
}
