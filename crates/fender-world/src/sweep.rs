//! Orientation sweeps: the same crash at a grid of vertical and lateral bumper offsets, run in
//! parallel with rayon, tabulated for CSV and JSON.

use super::answer_bounds::simulate_3d_checked;
use super::crash_run::{Capture, Crash3d, Options3d, Results3d};
use super::crash_world::Offsets;
use super::orientation::OrientationRule;
use fender_core::law::BumperLaw;
use fender_core::model::Summary;
use fender_core::Replay;
use fender_core::Trace;
use fender_core::{InputError, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// An inclusive range of offsets `A..B:STEP`, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OffsetRange {
    /// First value, m.
    pub start_m: f64,
    /// Last value, m.
    pub end_m: f64,
    /// Step, m (> 0).
    pub step_m: f64,
}

/// The most values one offset range may have (checked before any allocation).
pub const MAX_SWEEP_VALUES: usize = 10_000;

impl OffsetRange {
    /// Parses `A..B:STEP` (metres), e.g. `-0.05..0.05:0.005`.
    ///
    /// # Errors
    ///
    /// The problem in words when `text` is not `A..B:STEP` with finite numbers, a positive step
    /// and a range within the offsets' physical range.
    pub fn parse(text: &str) -> std::result::Result<OffsetRange, String> {
        let usage =
            || format!("`{text}` is not a range A..B:STEP in metres (e.g. -0.05..0.05:0.005)");
        let (range, step) = text.split_once(':').ok_or_else(usage)?;
        let (a, b) = range.split_once("..").ok_or_else(usage)?;
        let number = |s: &str| s.trim().parse::<f64>().map_err(|_| usage());
        let r = OffsetRange {
            start_m: number(a)?,
            end_m: number(b)?,
            step_m: number(step)?,
        };
        let valid =
            r.step_m > 0.0 && r.start_m.is_finite() && r.end_m.is_finite() && r.end_m >= r.start_m;
        if !valid {
            return Err(format!("{}: need STEP > 0 and B ≥ A", usage()));
        }
        for end in [r.start_m, r.end_m] {
            fender_core::limits::OFFSET_M
                .check(end)
                .map_err(|problem| format!("`{text}`: an offset {problem}"))?;
        }
        if r.count() > MAX_SWEEP_VALUES as f64 {
            return Err(format!(
                "`{text}` has more than 10 000 values; use a larger STEP"
            ));
        }
        Ok(r)
    }

    /// The number of values, computed without allocating them.
    fn count(&self) -> f64 {
        ((self.end_m - self.start_m) / self.step_m + 1e-9).floor() + 1.0
    }

    /// The values A, A+STEP, … up to B (B included when it falls on the grid within 1e-9).
    pub fn values(&self) -> Vec<f64> {
        let n = (self.count() as usize).saturating_sub(1);
        (0..=n)
            .map(|i| self.start_m + i as f64 * self.step_m)
            .collect()
    }
}

/// One sweep point: its offsets and either the summary or why it could not be simulated. It
/// reads back from its JSON (a partial result of a sharded sweep), all but `run`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepRow {
    /// The bullet's bumper raised (+) or lowered (−), m.
    pub vertical_offset_m: f64,
    /// The bullet shifted to its left (+) or right (−), m.
    pub lateral_offset_m: f64,
    /// The 3-D summary, when the run succeeded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub summary: Option<Summary>,
    /// The 3-D results beyond the summary (signed forces and pitches, override, energy).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub results: Option<Results3d>,
    /// The error, when it did not (e.g. the bumpers miss each other).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The run's trace and replay, kept only when the sweep is asked to (for `--rrd`).
    #[serde(skip)]
    pub run: Option<(Trace, Replay)>,
}

/// The grid of every combination of `vertical` and `lateral` offsets (m), vertical outer,
/// lateral inner: the order of a sweep's rows.
pub fn sweep_grid(vertical: &[f64], lateral: &[f64]) -> Vec<(f64, f64)> {
    vertical
        .iter()
        .flat_map(|&v| lateral.iter().map(move |&l| (v, l)))
        .collect()
}

/// Runs `crash` at each point (vertical, lateral offset, m) of `grid`, in parallel.
/// `on_done` is called once per finished point (for progress display). Rows are in the order of
/// `grid`, independent of scheduling; each point's row does not depend on the others, so any
/// part of a grid gives the rows the whole grid gives there. With `keep_runs` each row also
/// keeps its trace and replay.
pub fn run_sweep(
    crash: &Crash3d,
    law: &BumperLaw,
    rule: &OrientationRule,
    options: &Options3d,
    grid: &[(f64, f64)],
    keep_runs: bool,
    on_done: &(dyn Fn() + Sync),
) -> Vec<SweepRow> {
    // Each run keeps its trace and replay only when they are wanted.
    let options = Options3d {
        capture: if keep_runs {
            Capture::Full
        } else {
            Capture::SummaryOnly
        },
        ..*options
    };
    grid.par_iter()
        .map(|&(v, l)| {
            let offsets = Offsets {
                vertical_m: v,
                lateral_m: l,
            };
            let result = simulate_3d_checked(&crash.with_offsets(offsets), law, rule, &options);
            on_done();
            let (summary, results, error, run) = match result {
                Ok(sim) => (
                    Some(sim.summary),
                    Some(sim.results),
                    None,
                    sim.trace.zip(sim.replay),
                ),
                Err(e) => (None, None, Some(e.to_string()), None),
            };
            SweepRow {
                vertical_offset_m: v,
                lateral_offset_m: l,
                summary,
                results,
                error,
                run,
            }
        })
        .collect()
}

/// Reads one headline number from a run.
type Field = fn(&Summary, &Results3d) -> f64;

/// CSV columns after the two offsets, with the field each one shows.
const COLUMNS: [(&str, Field); 18] = [
    ("delta_v_bullet_mps", |s, _| s.delta_v_bullet_mps),
    ("delta_v_target_mps", |s, _| s.delta_v_target_mps),
    ("peak_force_n", |s, _| s.peak_force_n),
    ("vertical_force_target_n", |_, r| r.vertical_force_target_n),
    ("max_deformation_m", |s, _| s.max_deformation_m),
    ("pulse_duration_s", |s, _| s.pulse_duration_s),
    ("restitution", |s, _| s.restitution),
    ("pitch_bullet_deg", |_, r| r.pitch_bullet_deg),
    ("pitch_target_deg", |_, r| r.pitch_target_deg),
    ("peak_yaw_bullet_deg", |s, _| {
        s.peak_yaw_bullet_deg.unwrap_or(f64::NAN)
    }),
    ("peak_yaw_target_deg", |s, _| {
        s.peak_yaw_target_deg.unwrap_or(f64::NAN)
    }),
    ("peak_vertical_force_n", |s, _| {
        s.peak_vertical_force_n.unwrap_or(f64::NAN)
    }),
    ("overlap_fraction", |s, _| {
        s.overlap_fraction.unwrap_or(f64::NAN)
    }),
    ("override_time_s", |_, r| {
        r.override_event.map_or(f64::NAN, |o| o.time_s)
    }),
    ("override_rider_is_bullet", |_, r| {
        r.override_event
            .map_or(f64::NAN, |o| if o.rider == "bullet" { 1.0 } else { 0.0 })
    }),
    ("override_offset_m", |_, r| {
        r.override_event.map_or(f64::NAN, |o| o.offset_m)
    }),
    ("max_body_penetration_m", |_, r| r.max_body_penetration_m),
    ("energy_balance_error", |s, _| {
        s.energy_balance_error.unwrap_or(f64::NAN)
    }),
];

/// The sweep as CSV text: offsets, status, then one column per headline result (empty cells
/// for points that could not be simulated).
pub fn sweep_csv(rows: &[SweepRow]) -> String {
    let mut out = String::from("vertical_offset_m,lateral_offset_m,status");
    for (name, _) in COLUMNS {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for row in rows {
        out.push_str(&format!(
            "{},{},{}",
            row.vertical_offset_m,
            row.lateral_offset_m,
            if row.summary.is_some() { "ok" } else { "error" }
        ));
        for (_, value) in COLUMNS {
            out.push(',');
            if let (Some(s), Some(r)) = (&row.summary, &row.results) {
                let v = value(s, r);
                if v.is_finite() {
                    out.push_str(&v.to_string());
                }
            }
        }
        out.push('\n');
    }
    out
}

/// The sweep as JSON: the case, the settings and every row.
#[derive(Debug, Clone, Serialize)]
pub struct SweepReport<'a> {
    /// Case name.
    pub case: &'a str,
    /// Always `"3d"`.
    pub model: &'static str,
    /// `sprung` or `locked`.
    pub suspension: &'a str,
    /// How the law follows the orientation, with the assumption it makes.
    pub orientation_rule: String,
    /// The points.
    pub rows: &'a [SweepRow],
}

/// A description of `rule` for reports.
pub fn describe_rule(rule: &OrientationRule) -> String {
    match rule {
        OrientationRule::AreaScaling => super::crash_run::area_scaling_assumption_text(),
        OrientationRule::CurveSet(set) => format!(
            "curve set {} interpolated in vertical offset; lateral offsets scale the law with the face overlap width (ASSUMPTION)",
            set.path.display()
        ),
    }
}

/// Checks that a sweep has at least one axis.
///
/// # Errors
///
/// An input error naming the case when neither offset range is given.
pub fn require_axis(case_path: &Path, vertical: bool, lateral: bool) -> Result<()> {
    if vertical || lateral {
        Ok(())
    } else {
        Err(InputError::new(
            case_path,
            "nothing to sweep",
            "give --vertical-offset A..B:STEP and/or --lateral-offset A..B:STEP",
        )
        .into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_both_ends() {
        let r = OffsetRange::parse("-0.05..0.05:0.005").unwrap();
        let v = r.values();
        assert_eq!(v.len(), 21);
        assert!((v[20] - 0.05).abs() < 1e-12);
        assert!(OffsetRange::parse("0.1..0:0.01").is_err());
        assert!(OffsetRange::parse("0..0.1").is_err());
    }
}
