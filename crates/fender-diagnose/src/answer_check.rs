//! The answer check of the models a diagnosis reports ([`fender_core::bounds`]): the paper's
//! model it starts from, the refined paper's model and the chosen (or best partial) model must
//! each obey the physics of a collision over their first contact, as every other command's
//! answer must, before the diagnosis reports them.
//!
//! A diagnosis's model is the paper's model integrated with RK4 on the comparison time base
//! (step ≤ 0.2 ms) plus the effect's blocks, so the bounds are those of a time-stepped model:
//! - **momentum**: the bumper law, a stack and a mount act equally and oppositely on the parts,
//!   so the vehicles' momentum changes only by the tyre or brake forces of a `tire_forces`
//!   block (at most its static force over the contact), + 10⁻⁶ of the bullet's momentum;
//! - **restitution**: each ΔV between the perfectly plastic and the perfectly elastic
//!   collision's, widened by those forces. The lower bound (the vehicles no longer close when the
//!   contact ends) is not applied to a model with a two-mass vehicle, or whose bumpers had not
//!   parted by the end of the record: there the second part (an engine on its mounts, a body on
//!   its suspension) still carries momentum towards the other vehicle when the bumpers part, and
//!   the vehicles' centres of mass may still close. The upper bound, which the energy implies,
//!   holds for every model;
//! - **energy**: the ledger of the integration (the kinetic energy at first contact against the
//!   kinetic energy at the end of the contact plus the work of the contact, the mounts and the
//!   tyres, each integrated with the motion) closes within [`ENERGY_TOLERANCE`], and the vehicles
//!   leave with no more kinetic energy than they brought.
//!
//! The curve's extent is not checked here: a recording may load the bumpers beyond the case's
//! curve, and where the paper's model then misfits is what the diagnosis reports.

use super::augmented_model::{AugmentedModel, ContactFigures, Prediction, VehicleBlocks};
use fender_core::bounds::{check_physics, stiffest_slope, AnswerBounds};
use fender_core::model::{EnergyLedger, FirstContact, Summary};
use fender_core::Result;
use std::path::Path;

/// The largest |energy balance error| of a diagnosis model's first contact, as of a 3-D run's:
/// a time-stepped model whose law's state is held over each step.
pub const ENERGY_TOLERANCE: f64 = 0.01;
/// The momentum accuracy of the integration, as a share of the bullet's momentum at first
/// contact: every force between the parts is applied equally and oppositely at each stage.
const MOMENTUM_TOLERANCE: f64 = 1e-6;

/// Checks the first contact of `model`, whose prediction is `p`, reported as `label` (e.g. "the
/// paper's model") for the case file `case`.
///
/// # Errors
///
/// A solver error naming the model, the broken bounds with their figures and the likely cause.
pub fn check_reported(
    case: &Path,
    label: &str,
    model: &AugmentedModel,
    p: &Prediction,
) -> Result<()> {
    let c = &p.contact;
    let summary = summary(model, c);
    check_physics(case, &bounds(label, model, c), &model.law, &summary)
}

/// The headline figures and the energy ledger of the first contact `c` of `model`.
fn summary(model: &AugmentedModel, c: &ContactFigures) -> Summary {
    let v0 = model.impact_speed_mps;
    let (m_b, m_t) = (model.bullet.mass_kg, model.target.map(|t| t.mass_kg));
    let [ke_b, ke_t] = c.final_kinetic_j;
    let ledger = EnergyLedger {
        initial_kinetic_j: c.initial_kinetic_j,
        final_kinetic_j: ke_b + ke_t,
        final_kinetic_bullet_j: ke_b,
        final_kinetic_target_j: ke_t,
        final_translational_j: ke_b + ke_t,
        absorbed_by_law_j: c.contact_work_j.0,
        returned_by_law_j: c.contact_work_j.1,
        tyre_j: c.tyres_work_j,
        suspension_j: c.mounts_work_j,
        ..EnergyLedger::default()
    };
    Summary::of_first_contact(
        &model.law,
        FirstContact {
            model: "1d",
            impact_speed_mps: v0,
            barrier: m_t.is_none(),
            initial_velocity_mps: [v0, 0.0],
            separation_velocity_mps: c.velocity_mps,
            pulse_duration_s: c.end_s,
            max_deformation_m: c.max_deformation.0,
            common_velocity_time_s: c.max_deformation.1,
            force_at_max_deformation_n: model.law.compression().force(c.max_deformation.0),
            peak_force_n: c.peak_force.0,
            time_to_peak_force_s: c.peak_force.1,
            peak_accel_mps2: c.peak_accel_mps2,
            law_scale: 1.0,
            energy_available_eq6_j: m_t.map_or(0.5 * m_b * v0 * v0, |m_t| {
                0.5 * m_b * m_t / (m_b + m_t) * v0 * v0
            }),
            ledger,
            warnings: Vec::new(),
        },
    )
}

/// The bounds of the first contact `c` of `model`, reported as `label`.
fn bounds(label: &str, model: &AugmentedModel, c: &ContactFigures) -> AnswerBounds {
    let impulse = |v: Option<&VehicleBlocks>| {
        v.and_then(|v| v.tire).map_or(0.0, |t| {
            t.static_force_n.max(t.kinetic_force_n) * c.end_s.max(0.0)
        })
    };
    let two_part =
        model.bullet.second_mass.is_some() || model.target.is_some_and(|t| t.second_mass.is_some());
    AnswerBounds {
        model: label.to_string(),
        bullet_mass_kg: model.bullet.mass_kg,
        target_mass_kg: model.target.map(|t| t.mass_kg),
        impact_speed_mps: model.impact_speed_mps,
        external_impulse_ns: [impulse(Some(&model.bullet)), impulse(model.target.as_ref())],
        momentum_tolerance: MOMENTUM_TOLERANCE,
        energy_tolerance: ENERGY_TOLERANCE,
        body_penetration_m: None,
        stiffest_contact_npm: stiffest_slope(&model.law),
        time_step_s: Some(c.step_s),
        law_max_deformation_m: c.max_deformation.0,
        known_causes: Vec::new(),
        vehicles_part: c.separated && !two_part,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::augmented_model::{ContactBlocks, SecondMass, TireForce};
    use fender_core::law::{BumperLaw, PiecewiseLinear, ReboundRule};

    fn model(bullet_kg: f64, target_kg: f64, stiffness_npm: f64) -> AugmentedModel {
        let c = PiecewiseLinear::new(&[(0.0, 0.0), (0.1, 0.1 * stiffness_npm)]).unwrap();
        AugmentedModel {
            law: BumperLaw::new(c, None, ReboundRule::RestitutionLine { restitution: 0.5 })
                .unwrap(),
            impact_speed_mps: 2.0,
            bullet: VehicleBlocks::rigid(bullet_kg),
            target: Some(VehicleBlocks::rigid(target_kg)),
            contact: ContactBlocks::default(),
        }
    }

    fn check(m: &AugmentedModel, p: &Prediction) -> String {
        check_reported(Path::new("c.toml"), "paper's model", m, p)
            .err()
            .map_or(String::new(), |e| e.to_string())
    }

    #[test]
    fn a_resolved_contact_passes_and_a_tampered_or_unresolved_one_is_refused() {
        let m = model(1500.0, 1200.0, 8e5);
        let p = m.predict(-0.01, 2.5e-4, 1200, &[]);
        assert!(p.contact.separated);
        assert_eq!(check(&m, &p), "");
        let mut slow = p.clone();
        slow.contact.velocity_mps[1] *= 0.5;
        let e = check(&m, &slow);
        assert!(
            e.starts_with("c.toml: the paper's model answer breaks physics")
                && e.contains("ΔV of the target"),
            "{e}"
        );
        let mut leak = p.clone();
        leak.contact.contact_work_j.0 *= 0.9;
        assert!(check(&m, &leak).contains("the energy balance error"));
        // 1 kg against a 3·10⁸ N/m bumper: the contact lasts 0.13 ms, less than a step.
        let stiff = model(1.0, 1.0, 3e8);
        let e = check(&stiff, &stiff.predict(0.0, 2e-4, 400, &[]));
        assert!(e.contains("the step cannot resolve the contact"), "{e}");
    }

    #[test]
    fn a_braked_or_two_mass_vehicle_is_judged_by_what_its_blocks_can_do() {
        let mut m = model(1500.0, 1200.0, 8e5);
        m.target.as_mut().unwrap().tire = Some(TireForce::constant(8e3, 9e3));
        let p = m.predict(0.0, 2.5e-4, 1200, &[]);
        assert_eq!(check(&m, &p), "");
        let unbraked = model(1500.0, 1200.0, 8e5);
        assert!(check(&unbraked, &p).contains("momentum"));
        let mut sprung = model(1500.0, 1200.0, 8e5);
        sprung.target.as_mut().unwrap().second_mass =
            Some(SecondMass::coupling(0.6, 8.0, 0.05, true, None));
        let p = sprung.predict(0.0, 2.5e-4, 1200, &[]);
        assert_eq!(check(&sprung, &p), "");
    }
}
