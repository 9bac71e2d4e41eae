//! `none`: the paper's model as it stands. Fitted like the others (only the restitution is
//! refined), so that every effect is judged against the best the paper's model can do.

use crate::augmented_model::AugmentedModel;
use crate::effect::{Context, Effect, EffectId, Parameter};
use fender_core::Role;

/// No added physics.
#[derive(Debug, Clone, Copy)]
pub struct NoEffect;

impl Effect for NoEffect {
    fn id(&self) -> EffectId {
        EffectId::None
    }

    fn vehicle(&self) -> Option<Role> {
        None
    }

    fn parameters(&self, _ctx: &Context) -> Vec<Parameter> {
        Vec::new()
    }

    fn starts(&self, _ctx: &Context) -> Vec<Vec<f64>> {
        vec![Vec::new()]
    }

    fn augment(&self, _model: &mut AugmentedModel, _values: &[f64]) {}

    fn meaning(&self, _ctx: &Context, _values: &[f64]) -> String {
        "The paper's rigid two-mass model with the QS curve explains the recording.".into()
    }
}
