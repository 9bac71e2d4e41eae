//! The `Effect` trait: one piece of physics the paper's model leaves out, with named, bounded
//! parameters and a way to add it to the model. The candidate library (the effects), the fitting
//! ([`super::fit`]) and the selection ([`super::select`]) are separate parts.

use super::augmented_model::{AugmentedModel, Prediction};
use super::collinearity::Collinearity;
use super::evidence::Evidence;
use super::observation::Observation;
use super::prediction_test::UnfittedChannel;
use fender_core::Role;

/// A named parameter with physical bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Name in the JSON `parameters` object (SI unit in the suffix).
    pub name: &'static str,
    /// Smallest physical value.
    pub lower: f64,
    /// Largest physical value.
    pub upper: f64,
}

/// What an effect may look at to set its bounds and starting points.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    /// The recording, prepared.
    pub observation: &'a Observation,
    /// The paper's model for this case.
    pub baseline: &'a AugmentedModel,
    /// Its prediction on the comparison time base.
    pub baseline_prediction: &'a Prediction,
    /// The recording's internal-consistency figures.
    pub evidence: &'a Evidence,
    /// Whether the crash was collinear (`None`: no lateral accelerometer to tell).
    pub collinearity: Option<&'a Collinearity>,
    /// The recording's channels that no fit uses ([`super::prediction`]).
    pub unfitted: &'a [UnfittedChannel],
    /// A vehicle's mass as the other member of a pair fitted it (a mass error), kg, in place of
    /// the stated one: what a member of a pair reports of that vehicle's parts. `None` in fits.
    pub fitted_mass: Option<(Role, f64)>,
}

impl Context<'_> {
    /// Mass of `vehicle`, kg (the bullet's for a barrier): the stated one, or
    /// [`Context::fitted_mass`] where that gives one.
    pub fn mass_of(&self, vehicle: Role) -> f64 {
        match (self.fitted_mass, vehicle) {
            (Some((v, m)), _) if v == vehicle => m,
            (_, Role::Bullet) => self.observation.bullet_mass_kg,
            (_, Role::Target) => self.observation.target_mass_kg.unwrap_or(0.0),
        }
    }

    /// This context with `fitted_mass` in place of a stated mass.
    fn with_fitted_mass(&self, fitted_mass: Option<(Role, f64)>) -> Self {
        Context {
            fitted_mass,
            ..*self
        }
    }
}

/// Which physics of the interchange vocabulary an effect is. Its [`EffectId::name`] is the JSON
/// `effect` value; the variants of one kind in the library (a sprung mass with or without free
/// play, or as an engine stack; rate dependence linear or as a power) share it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum EffectId {
    /// The paper's model as it stands.
    None,
    /// A part of a vehicle moving on its own against the instrumented body.
    SprungMass,
    /// A bumper force that grows with the deformation rate.
    RateDependence,
    /// A bumper component that breaks and sheds force.
    Fracture,
    /// Braking or rolling resistance at the tyres.
    TireForces,
    /// A vehicle mass other than stated.
    MassError,
    /// An accelerometer's zero offset.
    SensorBias,
}

impl EffectId {
    /// The interchange effect name (`none`, `sprung_mass`, `rate_dependence`, ...).
    pub fn name(self) -> &'static str {
        match self {
            EffectId::None => "none",
            EffectId::SprungMass => "sprung_mass",
            EffectId::RateDependence => "rate_dependence",
            EffectId::Fracture => "fracture",
            EffectId::TireForces => "tire_forces",
            EffectId::MassError => "mass_error",
            EffectId::SensorBias => "sensor_bias",
        }
    }
}

/// One candidate piece of missing physics.
pub trait Effect: Send + Sync {
    /// Which physics it is.
    fn id(&self) -> EffectId;
    /// The interchange effect name, [`EffectId::name`] of its identity.
    fn name(&self) -> &'static str {
        self.id().name()
    }
    /// The vehicle it acts on, if it belongs to one.
    fn vehicle(&self) -> Option<Role>;
    /// Whether it is a candidate for this recording at all (physics it cannot show is not tried).
    fn applies(&self, _obs: &Observation) -> bool {
        true
    }
    /// Its parameters with bounds for this case.
    fn parameters(&self, ctx: &Context) -> Vec<Parameter>;
    /// Starting points for the fit (multi-start), each inside the bounds.
    fn starts(&self, ctx: &Context) -> Vec<Vec<f64>>;
    /// Adds the effect with parameter `values` to `model`.
    fn augment(&self, model: &mut AugmentedModel, values: &[f64]);
    /// The reported parameters, SI units, under their documented names.
    fn reported(&self, ctx: &Context, values: &[f64]) -> Vec<(&'static str, f64)> {
        self.parameters(ctx)
            .iter()
            .zip(values)
            .map(|(p, v)| (p.name, *v))
            .collect()
    }
    /// One or two sentences: what the fitted effect means physically, with its values.
    fn meaning(&self, ctx: &Context, values: &[f64]) -> String;
    /// What the recording itself shows for this effect, before any model (from the evidence).
    fn observed(&self, _ctx: &Context) -> String {
        String::new()
    }
    /// Limits of the attribution with the channels this recording has (one sentence each).
    fn caveats(&self, _ctx: &Context) -> Vec<String> {
        Vec::new()
    }
    /// The figure this effect reports of itself for the materiality test
    /// ([`super::materiality`]): its name, its relative size at `values` and its tolerance.
    /// `None` when the figures every model reports say all there is.
    fn own_size(&self, _ctx: &Context, _values: &[f64]) -> Option<super::materiality::OwnSize> {
        None
    }
    /// The mass it gives a vehicle in place of the stated one at `values`, kg (a mass error);
    /// `None` when it leaves the masses as stated.
    fn fitted_mass(&self, _values: &[f64]) -> Option<(Role, f64)> {
        None
    }
    /// What this effect cannot be told apart from when the recording has no force channel and
    /// the impact force is inferred from an accelerometer (`None`: it still can).
    fn confounded_without_force(&self) -> Option<&'static str> {
        None
    }
}

/// Two effects acting at once: the parameters of the first, then of the second.
#[derive(Clone, Copy)]
pub struct Pair<'a> {
    /// The first effect.
    pub first: &'a dyn Effect,
    /// The second effect.
    pub second: &'a dyn Effect,
    /// How many parameters the second has in this case.
    second_parameters: usize,
}

impl Effect for Pair<'_> {
    fn id(&self) -> EffectId {
        self.first.id()
    }

    fn vehicle(&self) -> Option<Role> {
        self.first.vehicle()
    }

    fn parameters(&self, ctx: &Context) -> Vec<Parameter> {
        let mut p = self.first.parameters(ctx);
        p.extend(self.second.parameters(ctx));
        p
    }

    fn starts(&self, ctx: &Context) -> Vec<Vec<f64>> {
        let a = self.first.starts(ctx);
        let b = self.second.starts(ctx);
        a.iter()
            .take(3)
            .flat_map(|x| {
                b.iter()
                    .take(3)
                    .map(move |y| [x.clone(), y.clone()].concat())
            })
            .collect()
    }

    fn augment(&self, model: &mut AugmentedModel, values: &[f64]) {
        let (a, b) = values.split_at(values.len() - self.second_len());
        self.first.augment(model, a);
        self.second.augment(model, b);
    }

    fn reported(&self, ctx: &Context, values: &[f64]) -> Vec<(&'static str, f64)> {
        self.members_reported(ctx, values).concat()
    }

    fn meaning(&self, ctx: &Context, values: &[f64]) -> String {
        let (a, b) = values.split_at(values.len() - self.second_len());
        let (for_first, for_second) = self.member_contexts(ctx, a, b);
        format!(
            "Two effects act at once. {} {}",
            self.first.meaning(&for_first, a),
            self.second.meaning(&for_second, b)
        )
    }

    fn fitted_mass(&self, values: &[f64]) -> Option<(Role, f64)> {
        let (a, b) = values.split_at(values.len() - self.second_len());
        self.first.fitted_mass(a).or(self.second.fitted_mass(b))
    }

    /// What the first member's evidence shows (the second's may describe a recording without
    /// the first).
    fn observed(&self, ctx: &Context) -> String {
        self.first.observed(ctx)
    }

    fn caveats(&self, ctx: &Context) -> Vec<String> {
        let mut c = self.first.caveats(ctx);
        for more in self.second.caveats(ctx) {
            if !c.contains(&more) {
                c.push(more);
            }
        }
        c
    }
}

impl<'a> Pair<'a> {
    /// `first` and `second` together, for the case of `ctx`.
    pub fn new(ctx: &Context, first: &'a dyn Effect, second: &'a dyn Effect) -> Self {
        Pair {
            first,
            second,
            second_parameters: second.parameters(ctx).len(),
        }
    }

    fn second_len(&self) -> usize {
        self.second_parameters
    }

    /// What each member reports at the pair's `values`, each with the mass the other fitted.
    pub fn members_reported(&self, ctx: &Context, values: &[f64]) -> [Vec<(&'static str, f64)>; 2] {
        let (a, b) = values.split_at(values.len() - self.second_len());
        let (for_first, for_second) = self.member_contexts(ctx, a, b);
        [
            self.first.reported(&for_first, a),
            self.second.reported(&for_second, b),
        ]
    }

    /// The contexts each member reports in (values `a` and `b`): with the mass the other member
    /// fitted, so that a part's mass is its share of the vehicle's fitted mass.
    fn member_contexts<'c>(
        &self,
        ctx: &Context<'c>,
        a: &[f64],
        b: &[f64],
    ) -> (Context<'c>, Context<'c>) {
        (
            ctx.with_fitted_mass(self.second.fitted_mass(b)),
            ctx.with_fitted_mass(self.first.fitted_mass(a)),
        )
    }
}

/// The vehicles a per-vehicle effect can be fitted to in this case: the bullet, and the target
/// when there is one with an accelerometer.
pub fn instrumented_vehicles(obs: &Observation) -> Vec<Role> {
    use super::observation::ChannelKind;
    let mut v = Vec::new();
    if obs.channel(ChannelKind::BulletAccel).is_some() {
        v.push(Role::Bullet);
    }
    if obs.target_mass_kg.is_some() && obs.channel(ChannelKind::TargetAccel).is_some() {
        v.push(Role::Target);
    }
    v
}

/// Mutable blocks of `vehicle` in `model`.
pub fn blocks_mut(
    model: &mut AugmentedModel,
    vehicle: Role,
) -> &mut super::augmented_model::VehicleBlocks {
    match vehicle {
        Role::Bullet => &mut model.bullet,
        Role::Target => model.target.as_mut().expect("target present"),
    }
}

/// The caveat of an effect that shows before impact and after separation alike, when the
/// recording has no pre-impact samples.
pub fn without_pre_impact(ctx: &Context) -> Vec<String> {
    let has_pre = ctx
        .evidence
        .vehicles
        .iter()
        .any(|v| v.pre_impact_accel_mps2.is_some());
    if has_pre {
        Vec::new()
    } else {
        vec!["Without pre-impact samples an accelerometer offset and a tire force look alike after separation.".into()]
    }
}

/// The caveat of a bumper-law effect when χ was not recorded.
pub fn deformation_integrated(ctx: &Context) -> Vec<String> {
    use super::observation::ChannelKind;
    if ctx.observation.channel(ChannelKind::Deformation).is_some() {
        Vec::new()
    } else {
        vec!["Deformation was not recorded; it was integrated from the accelerometers.".into()]
    }
}
