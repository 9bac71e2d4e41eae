//! `BumperLaw`: the bumper-system contact law shared by the 1-D and 3-D models — compression
//! along the QS curve, rebound by a [`ReboundRule`], hysteresis through [`LawState`].

use super::curve::PiecewiseLinear;
use super::rebound::{rebound_curve, ReboundRule};

/// The force-deformation law of one bumper system.
#[derive(Debug, Clone)]
pub struct BumperLaw {
    compression: PiecewiseLinear,
    qs_rebound: Option<PiecewiseLinear>,
    rule: ReboundRule,
    /// The curve's rebound rows that the QS rebound branch leaves out, in words.
    rebound_rows_note: Option<String>,
}

/// Hysteresis state: the largest deformation reached so far and its cached rebound branch.
#[derive(Debug, Clone, Default)]
pub struct LawState {
    max_deformation_m: f64,
    rebound: Option<PiecewiseLinear>,
}

impl LawState {
    /// A virgin bumper system, never loaded.
    pub fn new() -> Self {
        Self::default()
    }

    /// Largest deformation reached so far, m.
    pub fn max_deformation(&self) -> f64 {
        self.max_deformation_m
    }
}

impl BumperLaw {
    /// A law from a compression curve, an optional measured rebound branch, and a rebound rule.
    /// Returns an error if the rule is [`ReboundRule::QsBranch`] and no branch is given.
    ///
    /// # Errors
    ///
    /// The reason in words when `rule` is [`ReboundRule::QsBranch`] and no rebound branch is given.
    pub fn new(
        compression: PiecewiseLinear,
        qs_rebound: Option<PiecewiseLinear>,
        rule: ReboundRule,
    ) -> Result<Self, String> {
        if rule == ReboundRule::QsBranch && qs_rebound.is_none() {
            return Err("the QS rebound rule needs a curve with a rebound phase".to_string());
        }
        if let ReboundRule::RestitutionLine { restitution } = rule {
            if !(restitution > 0.0 && restitution <= 1.0) {
                return Err(format!("restitution {restitution} is outside (0, 1]"));
            }
        }
        Ok(BumperLaw {
            compression,
            qs_rebound,
            rule,
            rebound_rows_note: None,
        })
    }

    /// The same law, saying `note` (the curve's rebound rows its QS rebound branch leaves out,
    /// [`super::QsMeasurement::dropped_rows_note`]) whenever it follows that branch.
    pub fn with_rebound_rows_note(mut self, note: Option<String>) -> Self {
        self.rebound_rows_note = note;
        self
    }

    /// The rebound rows of the curve that this law leaves out, in words: only while the rebound
    /// follows the QS curve's rebound branch (the restitution line uses no rebound rows).
    pub fn rebound_rows_note(&self) -> Option<&str> {
        match self.rule {
            ReboundRule::QsBranch => self.rebound_rows_note.as_deref(),
            ReboundRule::RestitutionLine { .. } => None,
        }
    }

    /// The compression curve.
    pub fn compression(&self) -> &PiecewiseLinear {
        &self.compression
    }

    /// The measured QS rebound branch, if any.
    pub fn qs_rebound(&self) -> Option<&PiecewiseLinear> {
        self.qs_rebound.as_ref()
    }

    /// The rebound rule.
    pub fn rule(&self) -> ReboundRule {
        self.rule
    }

    /// The same law with another rebound rule.
    ///
    /// # Errors
    ///
    /// As [`BumperLaw::new`].
    pub fn with_rule(&self, rule: ReboundRule) -> Result<Self, String> {
        BumperLaw::new(self.compression.clone(), self.qs_rebound.clone(), rule)
            .map(|law| law.with_rebound_rows_note(self.rebound_rows_note.clone()))
    }

    /// Energy absorbed by compression up to `max_deformation_m`, J (E_afc when that is D_max).
    pub fn energy_absorbed(&self, max_deformation_m: f64) -> f64 {
        self.compression.work(max_deformation_m)
    }

    /// The rebound branch that unloading from `max_deformation_m` follows.
    pub fn rebound_branch(&self, max_deformation_m: f64) -> PiecewiseLinear {
        rebound_curve(
            self.rule,
            max_deformation_m,
            self.compression.force(max_deformation_m),
            self.energy_absorbed(max_deformation_m),
            self.qs_rebound.as_ref(),
        )
    }

    /// Energy returned in rebound after unloading from `max_deformation_m`, J.
    pub fn energy_returned(&self, max_deformation_m: f64) -> f64 {
        self.rebound_branch(max_deformation_m).total_work()
    }

    /// A warning when `max_deformation_m` lies past the measured compression curve, whose last
    /// segment was then extended.
    pub fn range_warning(&self, max_deformation_m: f64) -> Option<String> {
        let measured = self.compression.last_deformation();
        (max_deformation_m > measured * (1.0 + 1e-9)).then(|| {
            format!(
                "maximum deformation {:.1} mm exceeds the measured curve ({:.1} mm); the last segment was extended",
                max_deformation_m * 1e3,
                measured * 1e3
            )
        })
    }

    /// Restitution implied by the rule at `max_deformation_m`: √(returned/absorbed).
    pub fn implied_restitution(&self, max_deformation_m: f64) -> f64 {
        let absorbed = self.energy_absorbed(max_deformation_m);
        if absorbed <= 0.0 {
            return 0.0;
        }
        (self.energy_returned(max_deformation_m) / absorbed).sqrt()
    }

    /// Force at deformation `d` for the given state, N; never negative. Does not change the state.
    pub fn force(&self, d: f64, state: &LawState) -> f64 {
        if d <= 0.0 && state.max_deformation_m <= 0.0 {
            return 0.0;
        }
        if d >= state.max_deformation_m {
            return self.compression.force(d).max(0.0);
        }
        let owned;
        let branch = match &state.rebound {
            Some(branch) => branch,
            None => {
                owned = self.rebound_branch(state.max_deformation_m);
                &owned
            }
        };
        if d <= branch.first_deformation() {
            0.0
        } else {
            branch.force(d).max(0.0)
        }
    }

    /// Advances the state to deformation `d` and returns the force there, N.
    ///
    /// Beyond the earlier maximum the law follows the compression curve; below it, the rebound
    /// branch from that maximum, both when unloading and reloading.
    pub fn update(&self, d: f64, state: &mut LawState) -> f64 {
        if d > state.max_deformation_m {
            state.max_deformation_m = d;
            state.rebound = None;
        } else if state.rebound.is_none() && state.max_deformation_m > 0.0 {
            state.rebound = Some(self.rebound_branch(state.max_deformation_m));
        }
        self.force(d, state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> BumperLaw {
        let c = PiecewiseLinear::new(&[(0.0, 0.0), (0.05, 30e3), (0.1, 80e3)]).unwrap();
        BumperLaw::new(c, None, ReboundRule::RestitutionLine { restitution: 0.5 }).unwrap()
    }

    #[test]
    fn unload_and_reload_follow_the_rebound_branch_then_compression() {
        let law = law();
        let mut s = LawState::new();
        let f_peak = law.update(0.06, &mut s);
        assert!((f_peak - 40e3).abs() < 1e-6);
        let f_down = law.update(0.055, &mut s);
        assert!(f_down < law.compression().force(0.055));
        // Reloading retraces the same branch.
        assert_eq!(law.update(0.058, &mut s), law.force(0.058, &s));
        let f_up = law.update(0.058, &mut s);
        assert!(f_up < law.compression().force(0.058));
        // Past the old maximum it is back on the compression curve.
        assert!((law.update(0.07, &mut s) - 50e3).abs() < 1e-6);
    }

    #[test]
    fn rejects_restitution_out_of_range() {
        let c = PiecewiseLinear::new(&[(0.0, 0.0), (0.05, 30e3)]).unwrap();
        assert!(
            BumperLaw::new(c, None, ReboundRule::RestitutionLine { restitution: 1.5 }).is_err()
        );
    }
}
