//! The paper's validated envelope: the speeds, masses and crush over which SAE 2012-01-0598
//! compared the model with crash tests. A case or an answer outside it is physically possible
//! and runs, with a warning that says which quantity lies outside and by how much; what is
//! impossible or cannot be computed is refused by its range ([`crate::limits`]) or by the answer
//! check ([`crate::bounds`]).

/// The highest impact speed of the paper's crash tests (B3, 4.2 m/s): above it, the bumpers'
/// rate dependence, fracture and the vehicles' structure behind the bumper were not tested.
pub const VALIDATED_SPEED_MPS: f64 = 4.2;
/// The mass from which a vehicle is a heavy truck (3.5 t, the heavy-vehicle class boundary):
/// its bumper or underride guard is not a car's bumper system like the paper's (977–2453 kg).
pub const VALIDATED_MASS_KG: f64 = 3500.0;
/// The deepest quasi-static crush the paper measured (System B, 23 cm): deeper deformation is
/// crush beyond bumper depths, into the vehicle's structure.
pub const VALIDATED_CRUSH_M: f64 = 0.23;

/// A warning for each quantity outside the validated envelope: the vehicles' masses (`None`
/// for a barrier), the impact speed and, when known, the maximum deformation.
pub fn warnings(
    bullet_mass_kg: f64,
    target_mass_kg: Option<f64>,
    impact_speed_mps: f64,
    max_deformation_m: Option<f64>,
) -> Vec<String> {
    let mut out = Vec::new();
    if impact_speed_mps > VALIDATED_SPEED_MPS {
        out.push(format!(
            "impact speed {impact_speed_mps:.2} m/s ({:.0} km/h) lies above the paper's validated \
             low-speed envelope (crash tests at 0.9-{VALIDATED_SPEED_MPS} m/s): the bumper law's \
             validity at this rate is not established",
            impact_speed_mps * 3.6
        ));
    }
    for (vehicle, mass) in [("bullet", Some(bullet_mass_kg)), ("target", target_mass_kg)] {
        if let Some(m) = mass.filter(|&m| m > VALIDATED_MASS_KG) {
            out.push(format!(
                "the {vehicle}'s mass {m:.0} kg is that of a heavy vehicle (above \
                 {VALIDATED_MASS_KG:.0} kg); the paper validated cars of 977-2453 kg"
            ));
        }
    }
    if let Some(d) = max_deformation_m.filter(|&d| d > VALIDATED_CRUSH_M) {
        out.push(format!(
            "maximum deformation {:.1} cm is crush beyond bumper depths (the paper's deepest QS \
             crush is {:.0} cm): the vehicles' structure, not the bumper system, is crushed",
            d * 1e2,
            VALIDATED_CRUSH_M * 1e2
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_cases_lie_inside_and_each_quantity_outside_is_named() {
        assert!(warnings(2453.0, Some(977.0), 4.2, Some(0.148)).is_empty());
        let w = warnings(40_000.0, None, 31.5, Some(0.5));
        assert_eq!(w.len(), 3, "{w:?}");
        assert!(w[0].contains("31.50 m/s") && w[1].contains("bullet's mass 40000 kg"));
        assert!(w[2].contains("50.0 cm"));
    }
}
