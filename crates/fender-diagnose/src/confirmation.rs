//! Confirmation by a direct measurement. An effect that gives part of a vehicle a motion of its
//! own (an engine on its mounts, the stack ahead of the body's accelerometer) predicts what that
//! part's own accelerometer reads. When the recording has such a channel and no fit used it, the
//! channel observes the part directly: a model that predicts it much better than the paper's
//! model (which moves the part with the body), and predicts every other longitudinal channel no
//! fit used better too, has named physics that is there, even when a misfit the vocabulary lacks
//! (structural ringing of the body, an unloading path unlike the rebound line) keeps a fitted
//! channel above its noise floor. The selection ([`super::select`]) judges the figures gathered
//! here.

use super::augmented_model::{AugmentedModel, Prediction};
use super::effect::Context;
use super::prediction_test::{self, Measures, PredictionTest};
use fender_core::Role;

/// The channels no fit used, predicted by a model that moves part of a vehicle on its own.
#[derive(Debug, Clone)]
pub struct DirectEvidence {
    /// The accelerometers on the parts the model moves on their own (an engine accelerometer on
    /// a vehicle whose model has a second mass).
    pub direct: Vec<PredictionTest>,
    /// Every other longitudinal channel no fit used.
    pub others: Vec<PredictionTest>,
}

impl DirectEvidence {
    /// Predicts the channels no fit used with `model` (its prediction `prediction`) and the
    /// paper's model; `None` when the model moves no part on its own or no channel no fit used
    /// is an accelerometer on such a part.
    pub fn gather(ctx: &Context, model: &AugmentedModel, prediction: &Prediction) -> Option<Self> {
        let moves_on_its_own = |v: Role| match v {
            Role::Bullet => model.bullet.second_mass.is_some(),
            Role::Target => model
                .target
                .as_ref()
                .is_some_and(|t| t.second_mass.is_some()),
        };
        let time_base = (ctx.observation.start_s, ctx.observation.dt_s);
        let (mut direct, mut others) = (Vec::new(), Vec::new());
        for c in ctx.unfitted {
            let Some(t) =
                prediction_test::test_channel(c, ctx.baseline_prediction, prediction, time_base)
            else {
                continue;
            };
            match t.measures {
                Measures::EngineLongitudinal if moves_on_its_own(c.vehicle) => direct.push(t),
                Measures::EngineLongitudinal | Measures::BodyLongitudinal => others.push(t),
                Measures::OffAxis | Measures::Rotation => {}
            }
        }
        (!direct.is_empty()).then_some(DirectEvidence { direct, others })
    }

    /// True when every direct channel is predicted with a residual below `improvement` of the
    /// paper's model's, and every other longitudinal channel no fit used better than by the
    /// paper's model. A direct channel's residual must also be below its own peak (the
    /// normalisation): a model that misses a channel by as much as the channel moves predicts
    /// nothing of it, and a dead sensor, flat or noise only, confirms nothing (a soft-mounted
    /// engine's small predicted pulse would otherwise "predict" its silence better than the
    /// body's).
    pub fn confirms(&self, improvement: f64) -> bool {
        self.direct.iter().all(|t| {
            t.rms_diagnosed_model < improvement * t.rms_paper_model && t.rms_diagnosed_model < 1.0
        }) && self
            .others
            .iter()
            .all(|t| t.diagnosed_predicts_better == Some(true))
    }

    /// One sentence on the direct channels for the explanation.
    pub fn words(&self) -> String {
        let list: Vec<&str> = self.direct.iter().map(|t| t.channel.as_str()).collect();
        format!(
            "It is named because the accelerometer{} on the part it moves on its own ({}), which no fit used, confirm{} it directly (their figures close this explanation).",
            if list.len() == 1 { "" } else { "s" },
            list.join("; "),
            if list.len() == 1 { "s" } else { "" }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine(rms_paper_model: f64, rms_diagnosed_model: f64) -> PredictionTest {
        PredictionTest {
            channel: "95: TOP OF ENGINE X".into(),
            measures: Measures::EngineLongitudinal,
            compared_s: [0.0, 0.2],
            rms_paper_model,
            rms_diagnosed_model,
            diagnosed_predicts_better: Some(rms_diagnosed_model < rms_paper_model),
        }
    }

    /// An engine channel predicted well confirms; one both models miss by more than it moves
    /// (a dead sensor against a soft-mounted engine's small pulse) does not, however much
    /// smaller the diagnosed model's miss; nor does a redundant channel predicted worse.
    #[test]
    fn only_a_channel_the_model_predicts_confirms_it() {
        let evidence = |direct, others| DirectEvidence { direct, others };
        assert!(evidence(vec![engine(0.264, 0.078)], vec![]).confirms(0.9));
        assert!(!evidence(vec![engine(0.173, 0.160)], vec![]).confirms(0.9));
        assert!(!evidence(vec![engine(40.0, 12.0)], vec![]).confirms(0.9));
        let redundant = |paper, diagnosed| PredictionTest {
            measures: Measures::BodyLongitudinal,
            ..engine(paper, diagnosed)
        };
        assert!(evidence(vec![engine(0.264, 0.078)], vec![redundant(0.12, 0.06)]).confirms(0.9));
        assert!(!evidence(vec![engine(0.264, 0.078)], vec![redundant(0.12, 0.13)]).confirms(0.9));
    }
}
