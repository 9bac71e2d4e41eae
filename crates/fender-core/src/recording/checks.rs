//! Consistency checks on a recorded test: the paper's three (maximum deformation at the common
//! velocity; IF_LC, IF_T and IF_B agree; E_afc and E_afcm agree) and the ones a careful analyst
//! adds (momentum balance, pre-impact accelerometer offset, sampling rate and filter class,
//! clipped or flat-lined channels, header facts against the case).

use super::RecordingFormat;
use crate::constants::STANDARD_GRAVITY_MPS2;
use crate::recording::quantities::{
    energy_available_for_crush, DeformationSource, PaperQuantities, TestInputs, IF_B_SOURCE,
    IF_LC_SOURCE, IF_T_SOURCE,
};
use crate::recording::Recording;
use serde::Serialize;
use std::collections::BTreeMap;

/// Thresholds at which a check warns.
pub mod warn_thresholds {
    /// Maximum deformation and common velocity more than this far apart, s (or 5 % of contact).
    pub const COMMON_VELOCITY_S: f64 = 0.002;
    /// Impact forces whose rms difference over the contact exceeds this fraction of the peak.
    pub const FORCE_RMS_FRACTION: f64 = 0.10;
    /// |E_afcm − E_afc|/E_afc above this, percent (Table 4's worst is 7.5 %).
    pub const ENERGY_PERCENT: f64 = 10.0;
    /// Impulse and momentum change differing by more than this fraction.
    pub const MOMENTUM_FRACTION: f64 = 0.05;
    /// A pre-impact offset whose velocity error over the contact exceeds this fraction of V_impact.
    pub const OFFSET_VELOCITY_FRACTION: f64 = 0.01;
    /// Sampling slower than this multiple of the filter class's F_N (5/3 × CFC).
    pub const RATE_PER_F_N: f64 = 10.0;
    /// A run of identical samples longer than this fraction of the record.
    pub const FLAT_FRACTION: f64 = 0.02;
    /// More than this fraction of samples at the channel's extreme value.
    pub const EXTREME_FRACTION: f64 = 0.001;
    /// Case mass or speed differing from the file's header by more than this fraction.
    pub const FACT_FRACTION: f64 = 0.005;
}

/// The outcome of one check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Status {
    /// Consistent within the stated limit.
    Pass,
    /// Inconsistent: look at the figures.
    Warn,
    /// The recording lacks what the check needs.
    Skipped,
}

/// One check: its name, outcome, the figures behind it and a sentence saying what they mean.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// Stable machine name, e.g. `momentum_balance`.
    pub name: &'static str,
    /// Pass, warn or skipped.
    pub status: Status,
    /// The figures, SI units in the key names.
    pub figures: BTreeMap<String, f64>,
    /// One sentence for the reader.
    pub message: String,
}

impl Check {
    fn new<K: AsRef<str>>(
        name: &'static str,
        pass: bool,
        figures: &[(K, f64)],
        message: String,
    ) -> Self {
        Check {
            name,
            status: if pass { Status::Pass } else { Status::Warn },
            figures: figures
                .iter()
                .map(|(k, v)| (k.as_ref().to_string(), *v))
                .collect(),
            message,
        }
    }

    fn skipped(name: &'static str, why: &str) -> Self {
        Check {
            name,
            status: Status::Skipped,
            figures: BTreeMap::new(),
            message: why.to_string(),
        }
    }
}

/// Runs every check on `recording` of a test with `inputs` (masses, speed, M_BP).
pub fn run_checks(inputs: &TestInputs, recording: &Recording) -> Vec<Check> {
    let inputs = *inputs;
    let q = PaperQuantities::from_trace(&recording.trace, &inputs);
    let dt = recording.trace.dt_s;
    vec![
        common_velocity(&q),
        forces_agree(&q),
        crush_energy(&q, &inputs),
        momentum_balance(&q, &inputs, dt),
        pre_impact_offset(&q, &inputs),
        sampling_and_filter(recording),
        clipped_or_flat(recording),
        header_facts(recording, &inputs),
    ]
}

fn common_velocity(q: &PaperQuantities) -> Check {
    const NAME: &str = "max_deformation_at_common_velocity";
    let (Some(i_d), Some(i_v)) = (q.max_deformation_index(), q.common_velocity_index()) else {
        return Check::skipped(
            NAME,
            "needs χ (or accelerations to integrate it) and both velocities",
        );
    };
    let (t_d, t_v) = (q.time_s[i_d], q.time_s[i_v]);
    let contact_s = q.time_s[q.end_index] - q.time_s[q.contact_index];
    let limit = warn_thresholds::COMMON_VELOCITY_S.max(0.05 * contact_s);
    let difference = t_d - t_v;
    let by_construction = if q.deformation_source == Some(DeformationSource::DoubleIntegrated) {
        " χ was double-integrated from the same accelerations, so this holds by construction and tests nothing."
    } else {
        ""
    };
    Check::new(
        NAME,
        difference.abs() <= limit,
        &[("max_deformation_time_s", t_d), ("common_velocity_time_s", t_v), ("difference_s", difference), ("limit_s", limit)],
        format!(
            "maximum deformation at {:.1} ms, common velocity at {:.1} ms ({:+.1} ms apart; limit {:.1} ms).{by_construction}",
            t_d * 1e3, t_v * 1e3, difference * 1e3, limit * 1e3
        ),
    )
}

/// How an accelerometer-based force departs from the reference impact force over the contact.
struct ForceComparison {
    /// rms of the difference over the contact, as a fraction of the reference's peak.
    rms_fraction: f64,
    /// Reference peak, N.
    peak_n: f64,
    /// Largest excess of the reference over the other force: (time s, reference N, other N).
    reference_above: (f64, f64, f64),
    /// Largest shortfall of the reference under the other force: (time s, reference N, other N).
    reference_below: (f64, f64, f64),
    /// First and last time the two differ by more than the rms limit × peak, s.
    window_s: Option<(f64, f64)>,
}

fn compare(q: &PaperQuantities, reference: &[f64], other: &[f64]) -> ForceComparison {
    let range = q.contact_index..=q.end_index;
    let peak = range
        .clone()
        .map(|i| reference[i])
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let (mut sq, mut above, mut below) = (0.0, q.contact_index, q.contact_index);
    let mut window: Option<(f64, f64)> = None;
    for i in range.clone() {
        let d = reference[i] - other[i];
        sq += d * d;
        if d > reference[above] - other[above] {
            above = i;
        }
        if d < reference[below] - other[below] {
            below = i;
        }
        if d.abs() > warn_thresholds::FORCE_RMS_FRACTION * peak {
            let t = q.time_s[i];
            window = Some(window.map_or((t, t), |(a, _)| (a, t)));
        }
    }
    let at = |i: usize| (q.time_s[i], reference[i], other[i]);
    ForceComparison {
        rms_fraction: (sq / range.count() as f64).sqrt() / peak,
        peak_n: peak,
        reference_above: at(above),
        reference_below: at(below),
        window_s: window,
    }
}

fn forces_agree(q: &PaperQuantities) -> Check {
    const NAME: &str = "impact_forces_agree";
    let Some(reference) = q.impact_force_n.as_ref() else {
        return Check::skipped(
            NAME,
            "needs a force channel (contact_force_n or loadcell_force_n)",
        );
    };
    let mut figures = Vec::new();
    let mut parts = Vec::new();
    let mut pass = true;
    let mut others = Vec::new();
    if q.impact_force_source != IF_B_SOURCE {
        others.push(("if_b", q.if_b_n.as_ref(), "IF_B = M_B·(−A_B)"));
    }
    if q.impact_force_source != IF_T_SOURCE {
        others.push(("if_t", q.if_t_n.as_ref(), "IF_T = M_T·A_T"));
    }
    if q.impact_force_source != IF_LC_SOURCE {
        others.push(("if_lc", q.if_lc_n.as_ref(), "IF_LC (Eq. 1)"));
    }
    for (key, force, label) in others {
        let Some(force) = force else { continue };
        let c = compare(q, reference, force);
        pass &= c.rms_fraction <= warn_thresholds::FORCE_RMS_FRACTION;
        let (ta, ra, oa) = c.reference_above;
        let (tb, rb, ob) = c.reference_below;
        figures.extend([
            (
                format!("{key}_rms_difference_fraction_of_peak"),
                c.rms_fraction,
            ),
            ("reference_peak_n".to_string(), c.peak_n),
            (format!("{key}_reference_above_time_s"), ta),
            (format!("{key}_reference_above_n"), ra - oa),
            (format!("{key}_reference_below_time_s"), tb),
            (format!("{key}_reference_below_n"), rb - ob),
        ]);
        let window = match c.window_s {
            Some((a, b)) => {
                figures.push((format!("{key}_disagreement_from_s"), a));
                figures.push((format!("{key}_disagreement_to_s"), b));
                format!(
                    "they differ by more than {:.0} % of the peak from {:.1} to {:.1} ms",
                    warn_thresholds::FORCE_RMS_FRACTION * 100.0,
                    a * 1e3,
                    b * 1e3
                )
            }
            None => "they never differ by more than the limit".to_string(),
        };
        parts.push(format!(
            "{label} against {}: rms difference {:.0} % of the {:.0} kN peak; {window}; the force exceeds it most at {:.1} ms ({:.0} kN against {:.0} kN) and falls short most at {:.1} ms ({:.0} kN against {:.0} kN)",
            q.impact_force_source, c.rms_fraction * 100.0, c.peak_n / 1e3, ta * 1e3, ra / 1e3, oa / 1e3, tb * 1e3, rb / 1e3, ob / 1e3
        ));
    }
    if parts.is_empty() {
        return Check::skipped(
            NAME,
            "needs an accelerometer channel to compare with the force",
        );
    }
    Check::new(
        NAME,
        pass,
        &figures,
        format!(
            "{} (limit {:.0} %).",
            parts.join("; "),
            warn_thresholds::FORCE_RMS_FRACTION * 100.0
        ),
    )
}

fn crush_energy(q: &PaperQuantities, inputs: &TestInputs) -> Check {
    const NAME: &str = "crush_energy_agrees";
    let Some(e_afcm) = q.measured_crush_energy_j() else {
        return Check::skipped(NAME, "needs a force and χ (measured or double-integrated)");
    };
    let e_afc = energy_available_for_crush(
        inputs.bullet_mass_kg,
        inputs.target_mass_kg,
        inputs.impact_speed_mps,
    );
    let percent = (e_afcm - e_afc) / e_afc * 100.0;
    Check::new(
        NAME,
        percent.abs() <= warn_thresholds::ENERGY_PERCENT,
        &[("e_afc_j", e_afc), ("e_afcm_j", e_afcm), ("difference_percent", percent)],
        format!(
            "E_afc (Eq. 6) {e_afc:.0} J, E_afcm (Eq. 7, χ {}) {e_afcm:.0} J: {percent:+.1} % as in Table 4 (limit ±{:.0} %).",
            match q.deformation_source { Some(DeformationSource::Measured) => "measured", _ => "double-integrated" },
            warn_thresholds::ENERGY_PERCENT
        ),
    )
}

fn momentum_balance(q: &PaperQuantities, inputs: &TestInputs, dt: f64) -> Check {
    const NAME: &str = "momentum_balance";
    let end = q.end_index;
    let dv_b = q
        .bullet_velocity_mps
        .as_ref()
        .map(|v| v[end] - inputs.impact_speed_mps);
    let dv_t = match inputs.target_mass_kg {
        Some(_) => q.target_velocity_mps.as_ref().map(|v| v[end]),
        None => Some(0.0),
    };
    let impulse = q.impulse_ns(dt);
    let mut figures = vec![("contact_end_time_s", q.time_s[end])];
    let mut parts = Vec::new();
    let mut pass = true;
    // An IF inferred from an accelerometer is that accelerometer's momentum: comparing them
    // would check nothing.
    let impulse = impulse.filter(|_| !q.impact_force_inferred());
    if let (Some(j), Some(dv)) = (impulse, dv_b) {
        let p = -inputs.bullet_mass_kg * dv;
        let rel = (j - p) / p;
        pass &= rel.abs() <= warn_thresholds::MOMENTUM_FRACTION;
        figures.extend([
            ("impulse_ns", j),
            ("bullet_momentum_change_ns", p),
            ("bullet_difference_fraction", rel),
            ("bullet_delta_v_mps", dv),
        ]);
        parts.push(format!(
            "impulse {j:.0} N·s against M_B·|ΔV_B| {p:.0} N·s ({:+.1} %)",
            rel * 100.0
        ));
    }
    if let (Some(m_t), Some(dvt), Some(dvb)) = (inputs.target_mass_kg, dv_t, dv_b) {
        let (pt, pb) = (m_t * dvt, -inputs.bullet_mass_kg * dvb);
        let rel = (pt - pb) / pb;
        pass &= rel.abs() <= warn_thresholds::MOMENTUM_FRACTION;
        figures.extend([
            ("target_momentum_change_ns", pt),
            ("target_vs_bullet_fraction", rel),
            ("target_delta_v_mps", dvt),
        ]);
        parts.push(format!(
            "M_T·ΔV_T {pt:.0} N·s against M_B·|ΔV_B| {pb:.0} N·s ({:+.1} %)",
            rel * 100.0
        ));
    }
    if parts.is_empty() {
        return Check::skipped(
            NAME,
            "needs a force channel and an accelerometer, or both accelerometers",
        );
    }
    Check::new(
        NAME,
        pass,
        &figures,
        format!(
            "to the end of contact at {:.1} ms: {} (limit ±{:.0} %).",
            q.time_s[end] * 1e3,
            parts.join("; "),
            warn_thresholds::MOMENTUM_FRACTION * 100.0
        ),
    )
}

fn pre_impact_offset(q: &PaperQuantities, inputs: &TestInputs) -> Check {
    const NAME: &str = "pre_impact_offset";
    let contact_s = q.time_s[q.end_index] - q.time_s[q.contact_index];
    let mut figures = Vec::new();
    let mut parts = Vec::new();
    let mut pass = true;
    for (key, bias) in [
        ("bullet", q.bullet_bias_mps2),
        ("target", q.target_bias_mps2),
    ] {
        let Some(b) = bias else { continue };
        let dv = b * contact_s;
        pass &= dv.abs() <= warn_thresholds::OFFSET_VELOCITY_FRACTION * inputs.impact_speed_mps;
        figures.push((format!("{key}_offset_mps2"), b));
        figures.push((format!("{key}_velocity_error_over_contact_mps"), dv));
        parts.push(format!(
            "{key} {:+.3} g, {:+.3} m/s over the contact (removed before integrating)",
            b / STANDARD_GRAVITY_MPS2,
            dv
        ));
    }
    if parts.is_empty() {
        return Check::skipped(
            NAME,
            "no accelerometer with at least 10 samples before contact",
        );
    }
    Check::new(
        NAME,
        pass,
        &figures,
        format!(
            "mean before contact: {} (limit {:.0} % of V_impact).",
            parts.join("; "),
            warn_thresholds::OFFSET_VELOCITY_FRACTION * 100.0
        ),
    )
}

fn sampling_and_filter(recording: &Recording) -> Check {
    const NAME: &str = "sampling_and_filter";
    let rate = recording.trace.sample_rate_hz();
    let (class, how) = match (recording.filter, recording.format) {
        (Some(c), _) => (
            Some(c.class()),
            format!("filtered to CFC {} on reading", c.class()),
        ),
        (None, RecordingFormat::Csv) => (
            Some(60.0),
            "CFC 60 assumed, as the interchange CSV specifies".to_string(),
        ),
        (None, _) => (
            None,
            "unfiltered: set recording.filter_cfc (60 for vehicle and barrier channels)"
                .to_string(),
        ),
    };
    let needed = class.map_or(0.0, |c| warn_thresholds::RATE_PER_F_N * c * 5.0 / 3.0);
    let pass = class.is_some() && rate >= needed;
    Check::new(
        NAME,
        pass,
        &[
            ("sample_rate_hz", rate),
            ("filter_cfc", class.unwrap_or(0.0)),
            ("minimum_rate_hz", needed),
        ],
        format!(
            "{rate:.0} Hz, {how}; at least {needed:.0} Hz wanted ({}× F_N).",
            warn_thresholds::RATE_PER_F_N
        ),
    )
}

fn clipped_or_flat(recording: &Recording) -> Check {
    const NAME: &str = "clipped_or_flat_channels";
    let bad: Vec<String> = recording
        .source_stats
        .iter()
        .filter(|s| {
            s.longest_flat_fraction > warn_thresholds::FLAT_FRACTION
                || s.at_extreme_fraction > warn_thresholds::EXTREME_FRACTION
        })
        .map(|s| {
            format!(
                "{} ({:.1} % flat, {:.2} % at its extreme)",
                s.label,
                s.longest_flat_fraction * 100.0,
                s.at_extreme_fraction * 100.0
            )
        })
        .collect();
    let worst_flat = recording
        .source_stats
        .iter()
        .map(|s| s.longest_flat_fraction)
        .fold(0.0, f64::max);
    let worst_extreme = recording
        .source_stats
        .iter()
        .map(|s| s.at_extreme_fraction)
        .fold(0.0, f64::max);
    Check::new(
        NAME,
        bad.is_empty(),
        &[
            ("channels", recording.source_stats.len() as f64),
            ("suspect_channels", bad.len() as f64),
            ("worst_flat_fraction", worst_flat),
            ("worst_at_extreme_fraction", worst_extreme),
        ],
        if bad.is_empty() {
            format!(
                "none of the {} source channels is clipped or flat-lined.",
                recording.source_stats.len()
            )
        } else {
            format!("suspect: {}.", bad.join("; "))
        },
    )
}

fn header_facts(recording: &Recording, inputs: &TestInputs) -> Check {
    const NAME: &str = "header_facts";
    let facts = &recording.facts;
    if facts.test_mass_kg.is_none() && facts.impact_speed_mps.is_none() {
        return Check::skipped(NAME, "the recording's format states no test mass or speed");
    }
    let mut figures = Vec::new();
    let mut pass = true;
    let mut parts = Vec::new();
    for (key, file, case) in [
        ("mass_kg", facts.test_mass_kg, inputs.bullet_mass_kg),
        (
            "impact_speed_mps",
            facts.impact_speed_mps,
            inputs.impact_speed_mps,
        ),
    ] {
        let Some(file) = file else { continue };
        let rel = (case - file) / file;
        pass &= rel.abs() <= warn_thresholds::FACT_FRACTION;
        figures.push((format!("header_{key}"), file));
        figures.push((format!("case_{key}"), case));
        parts.push(format!("{key}: header {file:.3}, case {case:.3}"));
    }
    Check::new(NAME, pass, &figures, format!("{}.", parts.join("; ")))
}
