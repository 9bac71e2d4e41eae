//! `ReboundRule`: how the bumper system unloads from its maximum deformation (paper Eqs. 8–10 or
//! the shifted QS rebound branch).

use super::curve::PiecewiseLinear;
use serde::{Deserialize, Serialize};

/// The rule that builds the rebound branch from the point of maximum deformation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ReboundRule {
    /// A straight line from (D_max, IF_maxd) whose slope IF_maxd²/(2·ε²·E_afc) returns ε²·E_afc
    /// (Eqs. 9 and 10).
    RestitutionLine {
        /// Coefficient of restitution ε, in (0, 1].
        restitution: f64,
    },
    /// The measured QS rebound branch, shifted in deformation so that its point at force IF_maxd
    /// lies on D_max (paper's Discussion, Figure 28). The restitution this implies is reported.
    QsBranch,
}

/// Slope of the restitution line of Eq. 10, N/m: IF_maxd²/(2·E*), with E* = ε²·E_afc (Eq. 9).
pub fn restitution_line_slope(force_at_max_n: f64, restitution: f64, absorbed_j: f64) -> f64 {
    let returned = restitution * restitution * absorbed_j;
    force_at_max_n * force_at_max_n / (2.0 * returned)
}

/// The rebound branch as a curve from the permanent deformation (force 0) up to (D_max, IF_maxd).
///
/// `qs_rebound` is the measured branch (deformation increasing, force rising from zero); it is
/// needed for [`ReboundRule::QsBranch`].
pub fn rebound_curve(
    rule: ReboundRule,
    max_deformation_m: f64,
    force_at_max_n: f64,
    absorbed_j: f64,
    qs_rebound: Option<&PiecewiseLinear>,
) -> PiecewiseLinear {
    let top = (max_deformation_m, force_at_max_n);
    let steepest = just_below(max_deformation_m);
    if force_at_max_n <= 0.0 || absorbed_j <= 0.0 {
        // Nothing stored: the system unloads at once.
        return PiecewiseLinear::new(&[(steepest, 0.0), top]).expect("two increasing points");
    }
    match rule {
        ReboundRule::RestitutionLine { restitution } => {
            let slope = restitution_line_slope(force_at_max_n, restitution, absorbed_j);
            // A vanishing stored energy makes the line (numerically) vertical: it stays a very
            // steep segment, so that deformation still increases along it.
            let permanent = max_deformation_m - force_at_max_n / slope;
            let permanent = if permanent.is_finite() {
                permanent.min(steepest)
            } else {
                steepest
            };
            PiecewiseLinear::new(&[(permanent, 0.0), top]).expect("two increasing points")
        }
        ReboundRule::QsBranch => {
            let branch = qs_rebound.expect("QsBranch needs a measured rebound branch");
            shifted_branch(branch, max_deformation_m, force_at_max_n)
        }
    }
}

/// The solver's resolution in deformation, relative to the deformation (at least 1 nm): the width
/// of the vertical drops the rebound branch is built with.
pub(crate) const DEFORMATION_RESOLUTION: f64 = 1e-9;

/// A deformation just below `d` that floating point still tells apart from it (1 nm at the
/// scale of a bumper).
fn just_below(d: f64) -> f64 {
    d - DEFORMATION_RESOLUTION * d.abs().max(1.0)
}

/// The part of the measured rebound branch below `force_at_max_n`, shifted so that it ends at
/// (D_max, IF_maxd). If the measured branch never reaches that force, its top is placed at D_max
/// and the force drops vertically from IF_maxd to the branch's top.
fn shifted_branch(
    branch: &PiecewiseLinear,
    max_deformation_m: f64,
    force_at_max_n: f64,
) -> PiecewiseLinear {
    let mut points: Vec<(f64, f64)> = Vec::new();
    for (d, f) in branch.points() {
        if f < force_at_max_n {
            points.push((d, f));
        } else {
            // Crossing point on the segment that reaches the force; a branch whose first point
            // already reaches it (IF_maxd at or below the branch's start) keeps only that point.
            let crossing = match points.last() {
                Some(&(d0, f0)) => {
                    let w = (force_at_max_n - f0) / (f - f0);
                    (d0 + w * (d - d0), force_at_max_n)
                }
                None => (d, force_at_max_n),
            };
            points.push(crossing);
            break;
        }
    }
    let end = *points.last().expect("a curve has at least two points");
    let shift = max_deformation_m - end.0;
    let mut shifted: Vec<(f64, f64)> = points.iter().map(|&(d, f)| (d + shift, f)).collect();
    if end.1 < force_at_max_n {
        // Vertical drop at D_max, made a very steep segment so deformation stays increasing.
        let last = shifted.last_mut().unwrap();
        last.0 = just_below(last.0);
        shifted.push((max_deformation_m, force_at_max_n));
    }
    shifted.dedup_by(|b, a| b.0 <= a.0);
    if shifted.len() < 2 {
        // Nothing of the branch lies below IF_maxd: the force drops vertically at D_max.
        shifted.insert(0, (just_below(max_deformation_m), 0.0));
    }
    PiecewiseLinear::new(&shifted).expect("shifted branch stays increasing")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by the `simulate_1d` fuzz target: a measured rebound branch whose first point
    /// already carries more than IF_maxd has nothing below IF_maxd to follow, so the force drops
    /// at D_max and returns (almost) nothing, instead of panicking.
    #[test]
    fn a_branch_that_starts_above_the_force_at_max_deformation_drops_vertically() {
        let branch = PiecewiseLinear::new(&[(0.01, 5e3), (0.03, 20e3)]).unwrap();
        let c = rebound_curve(ReboundRule::QsBranch, 0.05, 4e3, 100.0, Some(&branch));
        let points = c.points().collect::<Vec<_>>();
        assert_eq!(points.last().copied(), Some((0.05, 4e3)));
        assert_eq!(points[0].1, 0.0);
        assert!(0.05 - points[0].0 < 1e-6, "{points:?}");
    }

    #[test]
    fn restitution_line_returns_epsilon_squared_of_the_energy() {
        let c = rebound_curve(
            ReboundRule::RestitutionLine { restitution: 0.54 },
            0.069,
            38.7e3,
            1060.0,
            None,
        );
        let returned = c.total_work();
        assert!((returned - 0.54f64.powi(2) * 1060.0).abs() < 1e-9);
    }

    #[test]
    fn qs_branch_ends_at_the_maximum() {
        let branch = PiecewiseLinear::new(&[(0.067, 0.0), (0.101, 38.7e3), (0.105, 76e3)]).unwrap();
        let c = rebound_curve(ReboundRule::QsBranch, 0.069, 38.7e3, 1060.0, Some(&branch));
        assert!((c.last_deformation() - 0.069).abs() < 1e-12);
        assert!((c.first_deformation() - 0.035).abs() < 1e-9);
    }
}
