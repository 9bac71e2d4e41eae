//! `QsMeasurement`: a quasi-static bumper-crusher record split into its compression and rebound
//! branches, read from the interchange CSV (`deformation_m,force_n`).

use super::curve::PiecewiseLinear;
use super::DEFORMATION_RESOLUTION;
use crate::csv_input;
use crate::error::{Error, InputError, Result};
use crate::inputs::Inputs;
use std::path::{Path, PathBuf};

/// Below this many points per bin a raw record is used as it stands.
const SAMPLES_PER_BIN: usize = 8;
/// Upper bound on bins when a raw, non-monotonic record is regularised.
const MAX_BINS: usize = 1000;

/// A quasi-static F-D measurement of one bumper system.
#[derive(Debug, Clone)]
pub struct QsMeasurement {
    /// The compression branch, from zero deformation to the measured maximum.
    pub compression: PiecewiseLinear,
    /// The rebound branch (deformation increasing, force from zero to its top), when recorded.
    pub rebound: Option<PiecewiseLinear>,
    /// Number of rows the file held.
    pub raw_rows: usize,
    /// True when the compression rows were not monotonic and were regularised by binning.
    pub regularised: bool,
    /// The data rows (1 for the first row after the header) after the maximum deformation that
    /// the rebound branch leaves out because they do not lower both the deformation and the
    /// force (the scatter of a raw record, or rows out of order).
    pub dropped_rebound_rows: Vec<usize>,
    /// The file it came from.
    pub source: PathBuf,
}

impl QsMeasurement {
    /// Reads a QS curve CSV as docs/formats.md specifies.
    ///
    /// # Errors
    ///
    /// An input error when the file is missing, or as [`QsMeasurement::parse_csv`].
    pub fn read_csv(inputs: &Inputs, path: &Path) -> Result<Self> {
        Self::parse_csv(path, &inputs.read_text(path)?)
    }

    /// Parses QS curve CSV text; `path` names the file in messages.
    ///
    /// # Errors
    ///
    /// An input error naming the row and column of a malformed, non-finite or out-of-range cell,
    /// or as [`QsMeasurement::from_rows`].
    pub fn parse_csv(path: &Path, text: &str) -> Result<Self> {
        let rows = parse_rows(path, text)?;
        Self::from_rows(path, &rows)
    }

    /// Builds the measurement from rows in recording order (compression, then optional rebound).
    ///
    /// # Errors
    ///
    /// An input error when the rows do not make a usable compression branch (fewer than two rows,
    /// or no increasing deformation).
    pub fn from_rows(path: &Path, rows: &[(f64, f64)]) -> Result<Self> {
        if rows.len() < 2 {
            return Err(InputError::new(
                path,
                format!(
                    "the curve has {} data rows; at least 2 are needed",
                    rows.len()
                ),
                "give the compression phase as deformation_m,force_n rows",
            )
            .into());
        }
        let peak = rows
            .iter()
            .enumerate()
            .fold(0, |best, (i, r)| if r.0 > rows[best].0 { i } else { best });
        if rows[peak].0 <= 0.0 {
            return Err(InputError::new(
                path,
                "the deformation never rises above zero",
                "deformation_m is in metres and positive in compression",
            )
            .into());
        }
        if peak == 0 {
            return Err(InputError::at(
                path,
                format!("row {}", DATA_ROW_OFFSET + 1),
                format!(
                    "the deformation falls from the first row on ({} m, then {} m): there are no \
                     compression rows",
                    rows[0].0, rows[1].0
                ),
                "give the compression rows first, deformation increasing from zero, then the \
                 rebound rows",
            )
            .into());
        }
        // Compressive force is positive by definition; negative readings are noise about zero.
        let compression_rows: Vec<(f64, f64)> = rows[..=peak]
            .iter()
            .map(|&(d, f)| (d, f.max(0.0)))
            .collect();
        let compression_rows = compression_rows.as_slice();
        let monotonic = compression_rows.windows(2).all(|w| w[1].0 > w[0].0);
        let (compression_points, regularised) = if monotonic {
            (with_origin(compression_rows.to_vec()), false)
        } else {
            (bin_by_deformation(compression_rows), true)
        };
        let compression = PiecewiseLinear::new(&compression_points)
            .map_err(|e| Error::Input(InputError::new(path, e, "check the compression rows")))?;
        check_resolution(path, "compression", &compression)?;
        let (rebound, dropped) = rebound_branch(&rows[peak..]);
        let dropped_rebound_rows: Vec<usize> = dropped.into_iter().map(|j| peak + j + 1).collect();
        if !regularised {
            check_below_loading(path, rows, &compression, &dropped_rebound_rows)?;
        }
        if let Some(r) = &rebound {
            check_resolution(path, "rebound", r)?;
            check_rebound(path, &compression, r)?;
        }
        Ok(QsMeasurement {
            compression,
            rebound,
            raw_rows: rows.len(),
            regularised,
            dropped_rebound_rows,
            source: path.to_path_buf(),
        })
    }

    /// The rebound rows the rebound branch leaves out, in words (`None` when it keeps them all):
    /// said as a warning where the rebound follows the QS branch.
    pub fn dropped_rows_note(&self) -> Option<String> {
        let rows = &self.dropped_rebound_rows;
        let shown: Vec<String> = rows.iter().take(5).map(usize::to_string).collect();
        let more = if rows.len() > shown.len() {
            ", ..."
        } else {
            ""
        };
        (!rows.is_empty()).then(|| {
            format!(
                "{}: {} of the rebound rows are left out of the QS rebound branch (data rows {}{more}): \
                 the branch keeps only rows that lower both the deformation and the force",
                self.source.display(),
                rows.len(),
                shown.join(", ")
            )
        })
    }

    /// A passive bumper system returns at most the energy its compression absorbed: an error
    /// when the rebound rows return more (ε > 1 on the QS rebound branch). Checked where the
    /// rows are used; a raw crusher record of a nearly elastic system can exceed it by its
    /// scatter, and the restitution line does not use the rows.
    ///
    /// # Errors
    ///
    /// An input error naming the curve file when the rebound rows return more energy than the
    /// compression absorbed.
    pub fn check_rebound_energy(&self) -> Result<()> {
        let Some(rebound) = &self.rebound else {
            return Ok(());
        };
        let absorbed = self.compression.total_work();
        let returned = rebound.total_work();
        if returned > absorbed {
            return Err(InputError::at(
                &self.source,
                "rebound rows",
                format!(
                    "the rebound returns {returned:.0} J, more than the compression absorbs \
                     ({absorbed:.0} J): that would make ε > 1"
                ),
                REBOUND_FIX,
            )
            .into());
        }
        Ok(())
    }

    /// Permanent deformation of the measurement (rebound branch's zero-force end), when recorded.
    pub fn permanent_deformation(&self) -> Option<f64> {
        self.rebound.as_ref().map(|r| r.first_deformation())
    }
}

/// The file row of data row 0 (after the header line).
const DATA_ROW_OFFSET: usize = 2;

/// What to check in a curve's rebound rows.
const REBOUND_FIX: &str =
    "check the curve's rebound rows (deformation in metres, positive in compression)";

/// A bumper's rebound ends at a deformation of zero or more: it cannot end longer than it
/// started (1 % of the maximum deformation is allowed for the sensor's zero).
fn check_rebound(
    path: &Path,
    compression: &PiecewiseLinear,
    rebound: &PiecewiseLinear,
) -> Result<()> {
    let permanent = rebound.first_deformation();
    if permanent < -0.01 * compression.last_deformation() {
        return Err(InputError::at(
            path,
            "rebound rows",
            format!("the rebound reaches zero force at a negative deformation ({permanent:.4} m)"),
            REBOUND_FIX,
        )
        .into());
    }
    Ok(())
}

/// Refuses a branch with two points closer in deformation than the solver resolves
/// ([`DEFORMATION_RESOLUTION`] of the deformation, at least 1 nm): the law could not tell the
/// segment between them from the vertical drops it builds itself, and its slope would be
/// beyond any structure's.
fn check_resolution(path: &Path, branch: &str, curve: &PiecewiseLinear) -> Result<()> {
    let points = curve.breakpoints();
    let Some(w) = points
        .windows(2)
        .find(|w| w[1] - w[0] < DEFORMATION_RESOLUTION * w[1].abs().max(1.0))
    else {
        return Ok(());
    };
    Err(InputError::at(
        path,
        format!("{branch} rows"),
        format!(
            "two points lie {:e} m apart in deformation (at {:e} m and {:e} m), closer than the 1 nm the solver resolves",
            w[1] - w[0],
            w[0],
            w[1]
        ),
        "give deformation_m in metres and merge rows closer than a micrometre",
    )
    .into())
}

/// Parses `deformation_m,force_n` rows, naming the row and column of any bad cell.
fn parse_rows(path: &Path, text: &str) -> Result<Vec<(f64, f64)>> {
    let table = csv_input::open(path, text)?;
    let fix = "the header must be `deformation_m,force_n`";
    let d_col = table.require(path, "deformation_m", fix)?;
    let f_col = table.require(path, "force_n", fix)?;
    let rows = table.numeric_rows(path, &[(d_col, "deformation_m"), (f_col, "force_n")])?;
    Ok(rows.into_iter().map(|r| (r[0], r[1])).collect())
}

/// Makes the curve start at zero deformation: drops rows at negative deformation and prepends
/// (0, 0) when the first row is above zero.
fn with_origin(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.retain(|p| p.0 >= 0.0);
    if points.first().is_none_or(|p| p.0 > 0.0) {
        points.insert(0, (0.0, 0.0));
    }
    points
}

/// Regularises a raw crusher record whose deformation jitters: the running maximum of deformation
/// is binned on a uniform grid and each bin's force averaged. Bins are narrow enough (a few
/// samples each) to keep real dips and drops.
fn bin_by_deformation(rows: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let d_max = rows.iter().map(|r| r.0).fold(0.0, f64::max);
    let bins = (rows.len() / SAMPLES_PER_BIN).clamp(8, MAX_BINS);
    let width = d_max / bins as f64;
    let mut sum = vec![0.0; bins];
    let mut count = vec![0usize; bins];
    let mut running = 0.0f64;
    for &(d, f) in rows {
        running = running.max(d);
        if running <= 0.0 {
            continue;
        }
        let k = ((running / width) as usize).min(bins - 1);
        sum[k] += f;
        count[k] += 1;
    }
    let mut points = vec![(0.0, 0.0)];
    for k in 0..bins {
        if count[k] > 0 {
            points.push(((k as f64 + 0.5) * width, sum[k] / count[k] as f64));
        }
    }
    let last_force = rows
        .iter()
        .rev()
        .find(|r| r.0 >= d_max)
        .map_or(0.0, |r| r.1);
    points.push((d_max, last_force));
    points.dedup_by(|b, a| b.0 <= a.0);
    points
}

/// How far a rebound row of a tabulated curve may lie above the loading curve, as a share of the
/// peak force: a force sensor's scatter. A passive bumper system unloads below its loading
/// curve; a row further above it is a typing, ordering or sign error.
const REBOUND_ABOVE_LOADING: f64 = 0.05;

/// Refuses a rebound row of a tabulated curve (`rows`, `dropped` among them as data rows) that
/// lies above the loading curve by more than [`REBOUND_ABOVE_LOADING`] of the peak force.
fn check_below_loading(
    path: &Path,
    rows: &[(f64, f64)],
    compression: &PiecewiseLinear,
    dropped: &[usize],
) -> Result<()> {
    let allowance = REBOUND_ABOVE_LOADING * compression.max_force();
    let Some((row, d, f)) = dropped
        .iter()
        .map(|&row| (row, rows[row - 1].0, rows[row - 1].1))
        .find(|&(_, d, f)| f > compression.force(d) + allowance)
    else {
        return Ok(());
    };
    Err(InputError::at(
        path,
        format!("data row {row}"),
        format!(
            "the rebound force {f} N at {d} m lies above the loading curve there ({:.0} N): a \
             passive bumper system unloads below its loading curve",
            compression.force(d)
        ),
        "check the row's order and sign, and that the rebound rows follow the maximum \
         deformation",
    )
    .into())
}

/// The rebound branch from the rows after maximum deformation (`rows[0]` is that row):
/// deformation and force both fall. Noise is removed by keeping only rows that lower both; if the
/// record stops before the force reaches zero, the last segment is extended to zero force.
/// Returns the branch and the indices in `rows` of the rows left out.
fn rebound_branch(rows: &[(f64, f64)]) -> (Option<PiecewiseLinear>, Vec<usize>) {
    let mut kept: Vec<(f64, f64)> = vec![rows[0]];
    let mut dropped = Vec::new();
    for (i, &(d, f)) in rows.iter().enumerate().skip(1) {
        let last = *kept.last().unwrap();
        if d < last.0 && f <= last.1 {
            kept.push((d, f.max(0.0)));
        } else {
            dropped.push(i);
        }
        if f <= 0.0 {
            break;
        }
    }
    (branch_to_zero(kept), dropped)
}

/// The kept rebound rows (deformation falling) as a branch from zero force; `None` with fewer
/// than two rows.
fn branch_to_zero(mut kept: Vec<(f64, f64)>) -> Option<PiecewiseLinear> {
    if kept.len() < 2 {
        return None;
    }
    let end = *kept.last().unwrap();
    if end.1 > 0.0 {
        let before = kept[kept.len() - 2];
        let slope = (before.1 - end.1) / (before.0 - end.0);
        if slope > 0.0 {
            kept.push((end.0 - end.1 / slope, 0.0));
        }
    }
    kept.reverse();
    PiecewiseLinear::new(&kept).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_branches_and_extends_rebound_to_zero() {
        let rows = [
            (0.0, 0.0),
            (0.05, 40e3),
            (0.10, 76e3),
            (0.098, 40e3),
            (0.09, 20e3),
        ];
        let m = QsMeasurement::from_rows(Path::new("t.csv"), &rows).unwrap();
        assert_eq!(m.compression.len(), 3);
        let reb = m.rebound.unwrap();
        assert!((reb.first_deformation() - 0.082).abs() < 1e-12);
        assert_eq!(reb.force(reb.first_deformation()), 0.0);
    }

    #[test]
    fn noisy_record_is_binned_and_keeps_a_drop() {
        // Rising force with a drop at 5 cm, deformation jittering backwards by 0.1 mm.
        let mut rows = Vec::new();
        for i in 0..4000 {
            let d = i as f64 * 2.5e-5 - if i % 3 == 0 { 1e-4 } else { 0.0 };
            let f = if d < 0.05 {
                600e3 * d
            } else {
                10e3 + 100e3 * (d - 0.05)
            };
            rows.push((d, f + if i % 2 == 0 { 200.0 } else { -200.0 }));
        }
        let m = QsMeasurement::from_rows(Path::new("t.csv"), &rows).unwrap();
        assert!(m.regularised);
        assert!(m.compression.force(0.049) > 25e3);
        assert!(m.compression.force(0.052) < 15e3);
    }
}
