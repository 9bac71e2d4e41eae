//! The collinearity check of the diagnosis: an accelerometer-only vehicle-to-vehicle test in EV5
//! whose unmapped lateral accelerometers show an oblique impact, or whose yaw-rate sensor shows
//! an impulse far off the centre of gravity, is not explained by any one-dimensional effect; the
//! same test with little lateral motion or yaw is.

use crate::common::{self, Ev5TestChannel};
use fender::case::Case;
use fender::diagnose::{diagnose_case, Diagnosis, ECCENTRIC_LIMIT, OBLIQUE_LIMIT_DEG};
use fender::synthetic::{random_scenario, write_case};
use fender::trace::names;
use std::path::Path;

const G: f64 = 9.80665;

/// What the unmapped sensors of [`v2v_case`] show besides the mapped x accelerations.
#[derive(Clone, Copy)]
enum Sideways {
    /// Lateral accelerometers on both vehicles reading this fraction of the x acceleration plus
    /// a 0.5 m/s² zero offset.
    Lateral(f64),
    /// A yaw-rate sensor on the bullet reading the yaw of an impulse acting this far from its
    /// centre of gravity, m (the EV5 header gives a length of [`LENGTH_M`]), plus a 0.3°/s
    /// zero offset.
    Yaw(f64),
}

/// The vehicle length [`common::write_ev5`] writes, m.
const LENGTH_M: f64 = 4.6;

/// A synthetic accelerometer-only crash with a concealed effect (`effect`, `seed`), rewritten as
/// an EV5 vehicle-to-vehicle test: x accelerometers of both vehicles (mapped by the case) and the
/// unmapped sensors `sideways` describes. Returns the case.
fn v2v_case(dir: &Path, effect: &str, seed: u64, sideways: Sideways) -> Case {
    let mut s = random_scenario(seed, effect);
    s.has_force = false;
    s.has_deformation = false;
    s.pre_impact_s = 0.03;
    let files = write_case(&s, seed, dir).unwrap();
    let generated = Case::load(&files.case).unwrap();
    let trace = fender::recording::load(generated.recording.as_ref().unwrap()).unwrap();
    let x = |name| trace.values(name).unwrap().to_vec();
    let (bullet_x, target_x) = (x(names::BULLET_ACCEL), x(names::TARGET_ACCEL));
    let channel = |vehicle, axis, description, values: Vec<f64>| Ev5TestChannel {
        vehicle,
        sensor_type: "AC",
        location: "FLRR",
        axis,
        unit: "G'S",
        description,
        values,
    };
    let in_g = |a: &[f64]| a.iter().map(|v| v / G).collect::<Vec<f64>>();
    let mut channels = vec![
        channel(1, "XG", "BULLET RIGHT REAR SILL X", in_g(&bullet_x)),
        channel(2, "XG", "TARGET RIGHT REAR SILL X", in_g(&target_x)),
    ];
    match sideways {
        Sideways::Lateral(fraction) => {
            let lateral =
                |a: &[f64]| -> Vec<f64> { a.iter().map(|v| (fraction * v + 0.5) / G).collect() };
            channels.push(channel(
                1,
                "YG",
                "BULLET RIGHT REAR SILL Y",
                lateral(&bullet_x),
            ));
            channels.push(channel(
                2,
                "YG",
                "TARGET RIGHT REAR SILL Y",
                lateral(&target_x),
            ));
        }
        Sideways::Yaw(lever_arm_m) => {
            // An impulse J at lever arm e: Δω = J·e/(M·k²) = ΔV·e/k², k = length/√12.
            let k2 = LENGTH_M * LENGTH_M / 12.0;
            let mut delta_v = 0.0;
            let yaw_dps = bullet_x
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    if trace.time(i) >= 0.0 {
                        delta_v += a * trace.dt_s;
                    }
                    (delta_v * lever_arm_m / k2).to_degrees() + 0.3
                })
                .collect();
            channels.push(Ev5TestChannel {
                vehicle: 1,
                sensor_type: "AV",
                location: "VECG",
                axis: "ZG",
                unit: "DPS",
                description: "BULLET CG YAW RATE",
                values: yaw_dps,
            });
        }
    }
    common::write_ev5(
        dir,
        "v2v",
        &[
            (s.bullet_mass_kg, s.impact_speed_mps * 3.6),
            (s.target_mass_kg, 0.0),
        ],
        &channels,
        trace.start_s,
        trace.dt_s,
    );
    let toml = format!(
        "name = \"v2v\"\n\n[bullet]\nmass_kg = {:.1}\nimpact_speed_mps = {:.4}\n\n[target]\nmass_kg = {:.1}\n\n[bumper_system]\ncurve = \"{}_qs.csv\"\n\n[recording]\nformat = \"ev5\"\nfile = \"v2v.EV5\"\nfilter_cfc = 60\n\n[recording.channels.bullet_accel_mps2]\nnumbers = [1]\n\n[recording.channels.target_accel_mps2]\nnumbers = [2]\n",
        s.bullet_mass_kg, s.impact_speed_mps, s.target_mass_kg, s.name
    );
    let case = dir.join("v2v.toml");
    std::fs::write(&case, toml).unwrap();
    Case::load(&case).unwrap()
}

fn diagnose_v2v(sideways: Sideways) -> Diagnosis {
    let dir = tempfile::tempdir().unwrap();
    diagnose_case(&v2v_case(dir.path(), "mass_error", 11, sideways)).unwrap()
}

#[test]
fn an_oblique_crash_is_not_explained_by_a_one_dimensional_effect() {
    // Nearly collinear (lateral 5 % of x, 2.9°): the concealed mass error is named.
    let straight = diagnose_v2v(Sideways::Lateral(0.05));
    let check = straight
        .collinearity
        .as_ref()
        .expect("lateral channels read");
    assert!(check.collinear, "{:?}", check);
    assert_eq!(check.lateral.len(), 2);
    for m in &check.lateral {
        assert!(m.offset_removed, "{m:?}");
        assert!(
            (m.angle_deg - 0.05f64.atan().to_degrees()).abs() < 1.0,
            "{m:?}"
        );
    }
    assert_eq!(straight.effect, "mass_error", "{}", straight.explanation);
    // The same x record with the lateral accelerometers reading 60 % of it (31°): an oblique
    // impact, so the misfit is not put down to an effect of the vocabulary.
    let oblique = diagnose_v2v(Sideways::Lateral(0.6));
    let check = oblique
        .collinearity
        .as_ref()
        .expect("lateral channels read");
    assert!(!check.collinear);
    let worst = check
        .lateral
        .iter()
        .map(|m| m.angle_deg)
        .fold(0.0, f64::max);
    assert!(worst > OBLIQUE_LIMIT_DEG && (worst - 0.6f64.atan().to_degrees()).abs() < 1.0);
    assert_eq!(oblique.effect, "unexplained", "{}", oblique.explanation);
    assert!(oblique.explanation.contains("not collinear"));
    // The lateral channels are read, not fitted: the x channels' figures are the same.
    assert_eq!(oblique.fit.rms_before, straight.fit.rms_before);
}

#[test]
fn a_yawing_crash_is_not_explained_by_a_one_dimensional_effect() {
    // The impulse 0.1 m off the centre of gravity: rotation adds (0.1/k)² ≈ 0.6 % to the contact
    // point's velocity change, and the concealed mass error is named.
    let central = diagnose_v2v(Sideways::Yaw(0.1));
    let check = central.collinearity.as_ref().expect("yaw rate read");
    assert!(check.lateral.is_empty());
    assert_eq!(check.yaw.len(), 1, "{check:?}");
    let yaw = &check.yaw[0];
    assert!(!yaw.length_assumed && (yaw.vehicle_length_m - LENGTH_M).abs() < 1e-9);
    assert!((yaw.lever_arm_m - 0.1).abs() < 0.01, "{yaw:?}");
    assert!(check.collinear, "{check:?}");
    assert_eq!(central.effect, "mass_error", "{}", central.explanation);
    // 0.6 m off (an offset rear impact): rotation adds about 20 %, beyond the one-dimensional
    // model; the misfit is not put down to an effect of the vocabulary.
    let offset = diagnose_v2v(Sideways::Yaw(0.6));
    let check = offset.collinearity.as_ref().expect("yaw rate read");
    let yaw = &check.yaw[0];
    assert!((yaw.lever_arm_m - 0.6).abs() < 0.03, "{yaw:?}");
    assert!(yaw.rotation_share > ECCENTRIC_LIMIT && !check.collinear);
    assert_eq!(offset.effect, "unexplained", "{}", offset.explanation);
    assert!(
        offset.explanation.contains("yawing impact"),
        "{}",
        offset.explanation
    );
    // The yaw rate is read, not fitted or predicted.
    assert_eq!(offset.fit.rms_before, central.fit.rms_before);
    assert!(offset.prediction_test.is_empty());
}
