//! How the bumper law changes when the bumpers meet in another orientation than the one the
//! QS curve was measured in.
//!
//! A QS curve belongs to the orientation it was measured in. fender supports two rules:
//! - **(a) overlap-area scaling** ([`OrientationRule::AreaScaling`]): the force is the measured
//!   law times the overlap area of the bumper faces relative to the measured orientation. This
//!   is an *assumption* (the structure behind the faces does not scale with area), and every
//!   result that uses it says so.
//! - **(b) a measured curve set** ([`OrientationSet`]): curves measured at several vertical
//!   offsets, interpolated linearly in offset at equal deformation. Lateral offsets are still
//!   handled by scaling with the overlap width, which is again stated as an assumption.
//!
//! Curve-set file format (TOML, paths relative to the file):
//! ```toml
//! description = "System A at two face-bar heights"   # optional
//! [[curve]]
//! vertical_offset_m = 0.0        # the bullet's bumper raised (+) from the matched orientation
//! file = "A_qs.csv"              # interchange QS CSV
//! [[curve]]
//! vertical_offset_m = 0.076
//! file = "A_raised_qs.csv"
//! ```
//! Offsets must increase strictly; at least two curves are needed. Outside the listed range the
//! nearest curve is used and a warning says so.

use fender_core::law::{BumperLaw, PiecewiseLinear, QsMeasurement, ReboundRule};
use fender_core::Inputs;
use fender_core::{InputError, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The rule that adapts the law to the crash orientation.
#[derive(Debug, Clone)]
pub enum OrientationRule {
    /// (a) Scale the law by the faces' overlap area relative to the measured orientation.
    AreaScaling,
    /// (b) Interpolate a set of curves measured at several vertical offsets.
    CurveSet(OrientationSet),
}

impl OrientationRule {
    /// The rule a case asks for: its `bumper_system.orientations` curve set when given, else
    /// overlap-area scaling.
    ///
    /// # Errors
    ///
    /// As [`OrientationSet::load`].
    pub fn for_case(inputs: &Inputs, case: &fender_core::Case) -> Result<OrientationRule> {
        Ok(match &case.bumper_system.orientations {
            Some(path) => OrientationRule::CurveSet(OrientationSet::load(inputs, path)?),
            None => OrientationRule::AreaScaling,
        })
    }
}

/// Curves measured at several vertical offsets of the bullet's bumper.
#[derive(Debug, Clone)]
pub struct OrientationSet {
    /// The set file.
    pub path: PathBuf,
    /// (vertical offset m, measurement), offsets strictly increasing.
    pub curves: Vec<(f64, QsMeasurement)>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SetFile {
    #[allow(dead_code)]
    description: Option<String>,
    curve: Vec<SetEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SetEntry {
    vertical_offset_m: f64,
    file: PathBuf,
}

impl OrientationSet {
    /// Reads a curve-set file and the curves it lists.
    ///
    /// # Errors
    ///
    /// An input error naming the curve-set file, its `[[curve]]` entry or a listed curve when the
    /// set is malformed, lists fewer than two curves, an offset that is not a number within
    /// [`fender_core::limits::OFFSET_M`], or offsets that do not increase.
    pub fn load(inputs: &Inputs, path: &Path) -> Result<OrientationSet> {
        let text = inputs.read_text(path)?;
        let raw: SetFile = toml::from_str(&text).map_err(|e| {
            InputError::new(
                path,
                e.message().replace('\n', " "),
                "see src/world/orientation.rs for the curve-set format",
            )
        })?;
        if raw.curve.len() < 2 {
            return Err(InputError::at(
                path,
                "[[curve]]",
                format!(
                    "{} curve(s) listed; interpolation needs at least 2",
                    raw.curve.len()
                ),
                "list curves at two or more vertical offsets",
            )
            .into());
        }
        let base = path.parent().unwrap_or(Path::new("."));
        let mut curves = Vec::new();
        for (i, entry) in raw.curve.iter().enumerate() {
            if let Err(problem) = fender_core::limits::OFFSET_M.check(entry.vertical_offset_m) {
                return Err(InputError::at(
                    path,
                    format!("[[curve]] {}, vertical_offset_m", i + 1),
                    format!("the offset {problem}"),
                    "give the vertical offset of the curve's test in metres",
                )
                .into());
            }
            if let Some((previous, _)) = curves.last() {
                if entry.vertical_offset_m <= *previous {
                    return Err(InputError::at(
                        path,
                        format!("[[curve]] {}, vertical_offset_m", i + 1),
                        "offsets must increase strictly",
                        "list the curves from the lowest to the highest offset",
                    )
                    .into());
                }
            }
            let m = QsMeasurement::read_csv(inputs, &base.join(&entry.file))?;
            curves.push((entry.vertical_offset_m, m));
        }
        Ok(OrientationSet {
            path: path.to_path_buf(),
            curves,
        })
    }

    /// The law at `vertical_offset_m` with rebound rule `rule`, and a warning when the offset
    /// lies outside the set.
    ///
    /// # Errors
    ///
    /// An input error when the interpolated curve does not make a valid law with `rule`.
    pub fn law_at(
        &self,
        vertical_offset_m: f64,
        rule: ReboundRule,
    ) -> Result<(BumperLaw, Option<String>)> {
        let n = self.curves.len();
        let (lo, hi) = (self.curves[0].0, self.curves[n - 1].0);
        let clamped = vertical_offset_m.clamp(lo, hi);
        let warning = (clamped != vertical_offset_m).then(|| {
            format!(
                "vertical offset {:.3} m is outside the curve set {} ({lo:.3}..{hi:.3} m); the nearest curve is used, not extrapolated",
                vertical_offset_m,
                self.path.display()
            )
        });
        let i = (0..n - 1)
            .find(|&i| clamped <= self.curves[i + 1].0)
            .unwrap_or(n - 2);
        let (o0, m0) = &self.curves[i];
        let (o1, m1) = &self.curves[i + 1];
        if rule == ReboundRule::QsBranch {
            m0.check_rebound_energy()?;
            m1.check_rebound_energy()?;
        }
        let w = (clamped - o0) / (o1 - o0);
        let compression = blend(&m0.compression, &m1.compression, w, false);
        let rebound = match (&m0.rebound, &m1.rebound) {
            (Some(r0), Some(r1)) => Some(blend(r0, r1, w, true)),
            _ => None,
        };
        let law = BumperLaw::new(compression, rebound, rule)
            .map_err(|e| InputError::new(&self.path, e, ""))?;
        Ok((law, warning))
    }
}

/// (1−w)·a + w·b at equal deformation. For rebound branches (`align_tops`) the curves are first
/// aligned at their tops (the maximum deformation), blended in distance below the top, and
/// placed at the blended top.
fn blend(a: &PiecewiseLinear, b: &PiecewiseLinear, w: f64, align_tops: bool) -> PiecewiseLinear {
    let (shift_a, shift_b) = if align_tops {
        (a.last_deformation(), b.last_deformation())
    } else {
        (0.0, 0.0)
    };
    let mut xs: Vec<f64> = a
        .breakpoints()
        .iter()
        .map(|d| d - shift_a)
        .chain(b.breakpoints().iter().map(|d| d - shift_b))
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|x, y| (*x - *y).abs() < 1e-9);
    let top = (1.0 - w) * shift_a + w * shift_b;
    let points: Vec<(f64, f64)> = xs
        .iter()
        .map(|&x| {
            let f = (1.0 - w) * a.force(x + shift_a) + w * b.force(x + shift_b);
            (x + top, f.max(0.0))
        })
        .collect();
    PiecewiseLinear::new(&points).expect("merged breakpoints increase strictly")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blend_is_exact_at_the_ends_and_linear_between() {
        let a = PiecewiseLinear::new(&[(0.0, 0.0), (0.1, 10e3)]).unwrap();
        let b = PiecewiseLinear::new(&[(0.0, 0.0), (0.05, 10e3), (0.15, 20e3)]).unwrap();
        for d in [0.02, 0.05, 0.08] {
            assert!((blend(&a, &b, 0.0, false).force(d) - a.force(d)).abs() < 1e-9);
            assert!((blend(&a, &b, 1.0, false).force(d) - b.force(d)).abs() < 1e-9);
            let mid = 0.5 * (a.force(d) + b.force(d));
            assert!((blend(&a, &b, 0.5, false).force(d) - mid).abs() < 1e-9);
        }
    }
}
