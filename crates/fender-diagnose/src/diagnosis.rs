//! The diagnosis result as the interchange JSON, and the explanation a reconstructionist reads.

use super::augmented_model::Prediction;
use super::collinearity::Collinearity;
use super::effect::{Context, Effect, EffectId};
use super::evidence::Evidence;
use super::fit::{parameter_sd, Fit};
use super::materiality::Materiality;
use super::measurement_model::MeasurementModel;
use super::misfit::{describe, Misfit};
use super::observation::Observation;
use super::prediction_test::PredictionTest;
use super::residual::{channel_rms, locate, phases, rms, Phase};
use super::select::{
    bic, channels_left, effect_of, Chosen, HeldOut, Scored, Selection, Unnamed, Verdict,
    ADEQUATE_FRACTION, ADEQUATE_NOISE, INDISTINGUISHABLE, MIN_IMPROVEMENT,
};
use fender_core::Role;
use serde::Serialize;
use std::collections::BTreeMap;

/// `fit` figures of the JSON.
#[derive(Debug, Clone, Serialize)]
pub struct FitFigures {
    /// Combined normalised residual of the paper's model.
    pub rms_before: f64,
    /// The same for the augmented model (equal to `rms_before` for `none`).
    pub rms_after: f64,
    /// The same residual on data the fit did not use.
    pub held_out: HeldOut,
}

/// One candidate's result.
#[derive(Debug, Clone, Serialize)]
pub struct Candidate {
    /// Effect name.
    pub effect: String,
    /// Vehicle, or null.
    pub vehicle: Option<String>,
    /// Combined normalised residual after fitting it.
    pub rms_after: f64,
    /// Its BIC (lower is better).
    pub bic: f64,
    /// Its fitted parameters.
    pub parameters: BTreeMap<String, f64>,
}

/// One effect named.
#[derive(Debug, Clone, Serialize)]
pub struct NamedEffect {
    /// Effect name.
    pub effect: String,
    /// Vehicle, or null.
    pub vehicle: Option<String>,
    /// Its fitted parameters.
    pub parameters: BTreeMap<String, f64>,
}

/// The adequacy test.
#[derive(Debug, Clone, Serialize)]
pub struct Adequacy {
    /// The rule.
    pub test: String,
    /// The model's residual.
    pub rms_after: f64,
    /// The channels it leaves unexplained (empty for an adequate model).
    pub channels_left: Vec<String>,
    /// Whether the held-out check passed.
    pub held_out_passed: bool,
    /// For a named model that leaves `channels_left`, the accelerometers no fit used on the part
    /// it moves on its own, which confirm it directly (empty otherwise).
    pub confirmed_by: Vec<PredictionTest>,
}

/// Residuals of one channel.
#[derive(Debug, Clone, Serialize)]
pub struct ChannelFigures {
    /// Channel name.
    pub channel: String,
    /// Normalisation scale, in the channel's SI unit.
    pub scale: f64,
    /// Noise floor (standard deviation), in the channel's SI unit.
    pub noise: f64,
    /// Noise floor the adequacy test allows, in the channel's SI unit: the larger of `noise`
    /// and the scatter of the record's quiet tail after the last contact.
    pub adequacy_noise: f64,
    /// Normalised RMS residual of the paper's model.
    pub rms_before: f64,
    /// Normalised RMS residual of the chosen model.
    pub rms_after: f64,
}

/// The diagnosis of one case.
#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    /// The effect found (`none` when the paper's model explains the recording within noise,
    /// `unexplained` when nothing in the vocabulary does).
    pub effect: String,
    /// The vehicle it belongs to, or null.
    pub vehicle: Option<String>,
    /// Where the mismatch is largest, s (recording time).
    pub window_s: [f64; 2],
    /// The explanation.
    pub explanation: String,
    /// The fitted parameters, SI units.
    pub parameters: BTreeMap<String, f64>,
    /// Standard uncertainty of each fitted parameter, under the keys of `parameters`.
    pub parameter_sd: BTreeMap<String, f64>,
    /// Every effect named (two when a pair acts at once); empty for `none` and `unexplained`.
    pub effects: Vec<NamedEffect>,
    /// Residual before and after.
    pub fit: FitFigures,
    /// Every effect tried, best first (by BIC), `none` included.
    pub candidates: Vec<Candidate>,
    /// Extension: crash phases the window covers.
    pub phase: Vec<Phase>,
    /// Extension: combined normalised noise floor.
    pub noise_floor: f64,
    /// Extension: where the noise floor was estimated.
    pub noise_source: String,
    /// Extension: the scatter of the QS curve's points, N, whose effect on the model is part of
    /// every channel's `noise` (0 for a curve of straight lines).
    pub qs_curve_scatter_n: f64,
    /// Extension: effects that fit about as well and cannot be told apart with these channels.
    pub indistinguishable_from: Vec<String>,
    /// Extension: restitution of the paper's model (the case's value, or Eq. 8 with the
    /// velocities at separation).
    pub restitution_eq8: f64,
    /// Extension: restitution refined together with the chosen model.
    pub restitution: f64,
    /// Extension: per-channel residuals.
    pub channels: Vec<ChannelFigures>,
    /// Extension: the recording's internal-consistency figures.
    pub evidence: Evidence,
    /// Extension: why the verdict came out as it did.
    pub verdict: Verdict,
    /// Extension: the adequacy test the named model passed (or the best candidate failed).
    pub adequacy: Adequacy,
    /// Extension: how much the named effect (or, for verdict `immaterial`, the adequate
    /// candidate that was not named) changes the reported figures; `null` otherwise.
    pub materiality: Option<Materiality>,
    /// Extension: where and how the chosen (or best partial) model still misfits, when it does.
    pub misfit: Option<Misfit>,
    /// Extension: for `unexplained`, the best partial candidate, with its residual.
    pub best_partial: Option<Candidate>,
    /// Extension: the measurement model (filters, time base, conventions detected).
    pub measurement: MeasurementModel,
    /// Extension: each recorded channel's lag behind the reported model (positive: the channel
    /// runs late), s, fitted within the sensor-lag bound (`super::sensor_lag`).
    pub sensor_lag_s: BTreeMap<String, f64>,
    /// Extension: when the recording has no force channel, what each candidate can no longer
    /// be told apart from.
    pub confounded_without_force: Vec<String>,
    /// Extension: channels no fit used (an engine accelerometer, a redundant or vertical body
    /// accelerometer), each predicted by the paper's model and by the diagnosed model (for
    /// `unexplained`, the best partial candidate) inside its sensor's validity window.
    pub prediction_test: Vec<PredictionTest>,
    /// Extension: the recording's declared accelerometers that no fit uses and that could not be
    /// read for the prediction test, each `label: reason`.
    pub prediction_skipped: Vec<String>,
    /// Extension: whether the crash was collinear, from the lateral accelerometers the case does
    /// not map; `null` when the recording has none.
    pub collinearity: Option<Collinearity>,
    /// The paper's model's prediction (for plots; not serialised).
    #[serde(skip)]
    pub baseline: Prediction,
    /// The chosen model's prediction (for plots; not serialised).
    #[serde(skip)]
    pub augmented: Prediction,
    /// The prediction of the model the held-out figures are about: the chosen model, or for
    /// `unexplained` the best partial candidate (not serialised).
    #[serde(skip)]
    pub validated: Prediction,
    /// Start and interval of the predictions' time base (the comparison time base), s.
    #[serde(skip)]
    pub time_base_s: (f64, f64),
}

impl Diagnosis {
    /// Pretty JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("diagnosis serialises")
    }
}

/// Label of a candidate, e.g. `sprung_mass (target)`.
fn label(effect: &str, vehicle: Option<Role>) -> String {
    match vehicle {
        Some(v) => format!("{effect} ({})", v.name()),
        None => effect.to_string(),
    }
}

/// The label of a scored candidate (a pair as `a + b`).
fn scored_label(library: &[Box<dyn Effect>], s: &Scored) -> String {
    let one = |i: usize| label(library[i].name(), library[i].vehicle());
    match s.second {
        None => one(s.first),
        Some(j) => format!("{} + {}", one(s.first), one(j)),
    }
}

fn map(pairs: Vec<(&'static str, f64)>) -> BTreeMap<String, f64> {
    pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

/// The candidate entry of a scored fit.
fn candidate(ctx: &Context, library: &[Box<dyn Effect>], s: &Scored) -> Candidate {
    let chosen = effect_of(ctx, library, s);
    let e = chosen.effect();
    let mut parameters = map(e.reported(ctx, &s.fit.values));
    if let Some(r) = s.fit.restitution {
        parameters.insert("restitution".into(), r);
    }
    Candidate {
        effect: match s.second {
            None => e.name().into(),
            Some(j) => format!("{}+{}", e.name(), library[j].name()),
        },
        vehicle: e.vehicle().map(|v| v.name().into()),
        rms_after: s.fit.rms,
        bic: s.bic,
        parameters,
    }
}

/// Builds the diagnosis from the selection of the candidates in `library`.
///
/// Stages: the candidates ranked, what the verdict names (the named effect, or
/// `none` / `unexplained` with their explanation), the misfit left, the channels' figures and
/// the adequacy test.
pub fn build(ctx: &Context, library: &[Box<dyn Effect>], sel: Selection) -> Diagnosis {
    let obs = ctx.observation;
    let baseline = ctx.baseline_prediction.clone();
    let rms_before = rms(obs, &baseline);
    let none = &sel.none;
    let named = sel
        .chosen
        .as_ref()
        .filter(|_| sel.verdict == Verdict::Effect);
    let mismatch = locate(obs, &baseline, None);
    let answer = match named {
        Some(s) => named_answer(ctx, library, &sel, s, rms_before, mismatch),
        None => unnamed_answer(ctx, library, &sel, mismatch),
    };
    let misfit_of = match (&sel.chosen, sel.verdict) {
        (Some(s), Verdict::Effect | Verdict::Unexplained) => &s.fit.prediction,
        _ => &none.prediction,
    };
    let misfit = describe(obs, misfit_of);
    // An unexplained misfit is reported where it is left, not where the paper's model misfits.
    let window = match (&misfit, sel.verdict) {
        (Some(m), Verdict::Unexplained) => (m.window_s[0], m.window_s[1]),
        _ => answer.window,
    };
    let augmented = answer.prediction;
    let restitution = named
        .and_then(|s| s.fit.restitution)
        .or(none.restitution)
        .unwrap_or(f64::NAN);
    Diagnosis {
        effect: answer.effect,
        vehicle: answer.vehicle,
        window_s: [window.0, window.1],
        explanation: answer.explanation,
        parameters: answer.parameters,
        parameter_sd: answer.parameter_sd,
        effects: answer.effects,
        fit: FitFigures {
            rms_before,
            rms_after: rms(obs, &augmented),
            held_out: sel.held_out.clone(),
        },
        candidates: ranked_candidates(ctx, library, &sel),
        phase: phases(obs, window.0, window.1),
        noise_floor: obs.noise_floor(),
        noise_source: obs.noise_source.into(),
        qs_curve_scatter_n: obs.qs_curve_scatter_n,
        indistinguishable_from: answer.alike,
        restitution_eq8: match ctx.baseline.law.rule() {
            fender_core::law::ReboundRule::RestitutionLine { restitution } => restitution,
            fender_core::law::ReboundRule::QsBranch => f64::NAN,
        },
        restitution,
        channels: channel_figures(obs, &baseline, &augmented),
        evidence: ctx.evidence.clone(),
        verdict: sel.verdict,
        adequacy: adequacy(obs, &sel),
        materiality: sel.materiality.clone(),
        misfit,
        best_partial: sel
            .chosen
            .as_ref()
            .filter(|_| sel.verdict == Verdict::Unexplained)
            .map(|s| candidate(ctx, library, s)),
        measurement: obs.measurement.clone(),
        sensor_lag_s: augmented
            .sensor_lags_s
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect(),
        confounded_without_force: confounded_without_force(obs, library),
        prediction_test: Vec::new(),
        prediction_skipped: Vec::new(),
        collinearity: ctx.collinearity.cloned(),
        baseline,
        augmented,
        validated: misfit_of.clone(),
        time_base_s: (obs.start_s, obs.dt_s),
    }
}

/// Every candidate by BIC, `none` included (first when it is the verdict).
fn ranked_candidates(
    ctx: &Context,
    library: &[Box<dyn Effect>],
    sel: &Selection,
) -> Vec<Candidate> {
    let none = &sel.none;
    let mut candidates: Vec<Candidate> = sel
        .singles
        .iter()
        .map(|s| candidate(ctx, library, s))
        .collect();
    candidates.push(Candidate {
        effect: "none".into(),
        vehicle: None,
        rms_after: none.rms,
        bic: bic(ctx, none.rms, 0),
        parameters: none
            .restitution
            .map(|e| ("restitution".to_string(), e))
            .into_iter()
            .collect(),
    });
    candidates.sort_by(|a, b| a.bic.total_cmp(&b.bic));
    if sel.verdict != Verdict::Effect {
        // `none` heads the list when it is the verdict.
        let k = candidates.iter().position(|c| c.effect == "none").unwrap();
        let first = candidates.remove(k);
        candidates.insert(0, first);
    }
    candidates
}

/// Without a force channel, what each effect can no longer be told apart from (once each).
fn confounded_without_force(obs: &Observation, library: &[Box<dyn Effect>]) -> Vec<String> {
    let mut seen = Vec::new();
    if obs.force_measured {
        return seen;
    }
    for e in library.iter().filter(|e| e.id() != EffectId::None) {
        if let Some(t) = e.confounded_without_force() {
            let line = format!("{}: {t}", e.name());
            if !seen.contains(&line) {
                seen.push(line);
            }
        }
    }
    seen
}

/// What the verdict names: the JSON's effect fields and the prediction behind them.
struct Answer {
    effect: String,
    vehicle: Option<String>,
    parameters: BTreeMap<String, f64>,
    parameter_sd: BTreeMap<String, f64>,
    effects: Vec<NamedEffect>,
    prediction: Prediction,
    window: (f64, f64),
    explanation: String,
    alike: Vec<String>,
}

/// A member of the chosen model: its library index and its parameters' positions in the fit.
type Member = (usize, std::ops::Range<usize>);

/// The answer of verdict `effect`: the chosen model `s`, its members named (a member that
/// changes no reported figure is not), their parameters and uncertainties, and the
/// explanation.
fn named_answer(
    ctx: &Context,
    library: &[Box<dyn Effect>],
    sel: &Selection,
    s: &Scored,
    rms_before: f64,
    mismatch: Option<(f64, f64)>,
) -> Answer {
    let obs = ctx.observation;
    let chosen = effect_of(ctx, library, s);
    let pair = chosen.effect();
    let window = locate(obs, &s.fit.prediction, Some(&sel.none.prediction))
        .or(mismatch)
        .unwrap_or((0.0, obs.separation_s));
    let alike: Vec<String> = sel
        .singles
        .iter()
        .filter(|g| {
            g.first != s.first
                && library[g.first].id() != pair.id()
                && g.fit.rms <= s.fit.rms * (1.0 + INDISTINGUISHABLE)
        })
        .map(|g| scored_label(library, g))
        .collect();
    let split = library[s.first].parameters(ctx).len();
    let members: Vec<Member> = std::iter::once((s.first, 0..split))
        .chain(s.second.map(|j| (j, split..s.fit.values.len())))
        .collect();
    let (named, dropped): (Vec<Member>, Vec<Member>) = members
        .into_iter()
        .partition(|(i, _)| sel.unnamed_member.is_none_or(|u| u.index != *i));
    let sd = parameter_sd(ctx, pair, &s.fit);
    let parameter_sd: BTreeMap<String, f64> = named
        .iter()
        .flat_map(|(i, r)| {
            let names = library[*i].parameters(ctx);
            names
                .into_iter()
                .map(|p| p.name.to_string())
                .zip(sd[r.clone()].to_vec())
        })
        .collect();
    let effects = named_effects(ctx, library, &chosen, s, &named);
    let (explanation, e, values) = match (&dropped[..], &named[..]) {
        ([(d, dr)], [(i, r)]) => {
            let e = library[*i].as_ref();
            let member = Fit {
                values: s.fit.values[r.clone()].to_vec(),
                ..s.fit.clone()
            };
            let mut text = explain_effect(ctx, e, &member, rms_before, window, &alike, sel);
            text.push_str(&unnamed_member_note(ctx, library, sel, s, (*d, dr.clone())));
            (text, e, member.values)
        }
        _ => (
            explain_effect(ctx, pair, &s.fit, rms_before, window, &alike, sel),
            pair,
            s.fit.values.clone(),
        ),
    };
    Answer {
        effect: e.name().to_string(),
        vehicle: e.vehicle().map(|v| v.name().to_string()),
        parameters: map(e.reported(ctx, &values)),
        parameter_sd,
        effects,
        prediction: s.fit.prediction.clone(),
        window,
        explanation,
        alike,
    }
}

/// The named members with their reported parameters: both members of a pair report with the
/// mass the other fitted; one named alone reports by itself.
fn named_effects(
    ctx: &Context,
    library: &[Box<dyn Effect>],
    chosen: &Chosen,
    s: &Scored,
    named: &[Member],
) -> Vec<NamedEffect> {
    let reported: Vec<Vec<(&'static str, f64)>> = match chosen {
        Chosen::Pair(p) if named.len() == 2 => p.members_reported(ctx, &s.fit.values).into(),
        _ => named
            .iter()
            .map(|(i, r)| library[*i].reported(ctx, &s.fit.values[r.clone()]))
            .collect(),
    };
    named
        .iter()
        .zip(reported)
        .map(|((i, _), parameters)| NamedEffect {
            effect: library[*i].name().into(),
            vehicle: library[*i].vehicle().map(|v| v.name().into()),
            parameters: map(parameters),
        })
        .collect()
}

/// The explanation's note on a pair's member that is not named, and why.
fn unnamed_member_note(
    ctx: &Context,
    library: &[Box<dyn Effect>],
    sel: &Selection,
    s: &Scored,
    (d, dr): Member,
) -> String {
    let why = match sel.unnamed_member.map(|u| u.why) {
        Some(Unnamed::NotSignificant { bic_gain, margin }) => format!(
            "Only with it does the fit pass the adequacy test, but it lowers the BIC by {bic_gain:.1} against the {margin:.1} a second effect must clear, so it is not named."
        ),
        _ => "It changes no reported figure by more than its tolerance, so it is not named.".into(),
    };
    format!(
        " The fit that is adequate also holds a small {}: {} {why}",
        label(library[d].name(), library[d].vehicle()),
        library[d].meaning(ctx, &s.fit.values[dr])
    )
}

/// The answer of verdicts `none`, `immaterial` and `unexplained`: the refined paper's model
/// and the explanation.
fn unnamed_answer(
    ctx: &Context,
    library: &[Box<dyn Effect>],
    sel: &Selection,
    mismatch: Option<(f64, f64)>,
) -> Answer {
    let none = &sel.none;
    let window = mismatch.unwrap_or((0.0, ctx.observation.separation_s));
    let best = sel
        .singles
        .first()
        .map(|s| (scored_label(library, s), s.fit.rms));
    let (name, text) = if sel.verdict == Verdict::Unexplained {
        let partial = sel.chosen.as_ref().map(|s| {
            let meaning = effect_of(ctx, library, s)
                .effect()
                .meaning(ctx, &s.fit.values);
            (format!("{} ({meaning})", scored_label(library, s)), &s.fit)
        });
        (
            "unexplained",
            explain_unexplained(ctx, none.rms, partial, sel),
        )
    } else {
        ("none", explain_none(ctx, none.rms, sel, best, mismatch))
    };
    Answer {
        effect: name.to_string(),
        vehicle: None,
        parameters: BTreeMap::new(),
        parameter_sd: BTreeMap::new(),
        effects: Vec::new(),
        prediction: none.prediction.clone(),
        window,
        explanation: text,
        alike: Vec::new(),
    }
}

/// Each channel's scale, noise floors and residuals before and after.
fn channel_figures(
    obs: &Observation,
    baseline: &Prediction,
    augmented: &Prediction,
) -> Vec<ChannelFigures> {
    let before = channel_rms(obs, baseline);
    let after = channel_rms(obs, augmented);
    obs.channels
        .iter()
        .zip(before.iter().zip(&after))
        .map(|(c, (b, a))| ChannelFigures {
            channel: c.kind.name().into(),
            scale: c.scale,
            noise: c.noise,
            adequacy_noise: c.adequacy_noise,
            rms_before: b.1,
            rms_after: a.1,
        })
        .collect()
}

/// The adequacy test the chosen model passed (or the best candidate failed).
fn adequacy(obs: &Observation, sel: &Selection) -> Adequacy {
    let none = &sel.none;
    let adequacy_of = sel
        .chosen
        .as_ref()
        .map_or(&none.prediction, |s| &s.fit.prediction);
    Adequacy {
        test: format!(
            "named only if in every channel the residual is within {ADEQUATE_NOISE} of that channel's noise floors (its pre-impact floor, or its quiet tail's scatter after the last contact when that is larger) or below {ADEQUATE_FRACTION} of the paper's model's (refined ε) there, or, where a channel stays above that, the model moves part of a vehicle on its own and that part's accelerometer, which no fit used, is predicted below {MIN_IMPROVEMENT} of the paper's model's residual, with every other longitudinal channel no fit used predicted better; and held out it lowers the paper's model's residual below {MIN_IMPROVEMENT} of it with no channel clearly worse"
        ),
        rms_after: sel.chosen.as_ref().map_or(none.rms, |s| s.fit.rms),
        channels_left: channels_left(obs, adequacy_of, &none.prediction),
        held_out_passed: sel.held_out.passes(),
        confirmed_by: sel
            .confirmation
            .as_ref()
            .map_or_else(Vec::new, |c| c.direct.clone()),
    }
}

fn ms(t: f64) -> String {
    format!("{:.0}", t * 1e3)
}

fn span_words(ctx: &Context, w: (f64, f64)) -> String {
    let p: Vec<&str> = phases(ctx.observation, w.0, w.1)
        .iter()
        .map(|p| p.words())
        .collect();
    format!("from {} to {} ms ({})", ms(w.0), ms(w.1), p.join(", "))
}

/// Sentences about the measurement conventions that the reader should know.
fn measurement_words(ctx: &Context) -> String {
    let m = &ctx.observation.measurement;
    let mut s = String::new();
    if m.deformation_convention != super::measurement_model::DeformationConvention::Absent {
        s.push_str(&format!(
            " The deformation sensor {}; χ is compared only while the bumpers touch in both the model and the recording.",
            m.deformation_convention.words()
        ));
    }
    if !m.flipped_channels.is_empty() {
        s.push_str(&format!(
            " Channels recorded with the opposite sign convention were flipped: {}.",
            m.flipped_channels.join(", ")
        ));
    }
    if !m.clipped_channels.is_empty() {
        let c: Vec<String> = m
            .clipped_channels
            .iter()
            .map(|c| format!("{} ({} samples)", c.channel, c.samples))
            .collect();
        s.push_str(&format!(
            " Clipped samples were left out of the comparison: {}.",
            c.join(", ")
        ));
    }
    if ctx.observation.restitution_unmeasured {
        s.push_str(&format!(
            " Eq. 8 gives no restitution from this recording (its velocities at separation do not part) and the case states none: the rebound line started from {} and was refined with every fit.",
            super::UNMEASURED_RESTITUTION_START
        ));
    }
    if !ctx.observation.force_measured {
        s.push_str(&format!(
            " The recording has no force channel: the impact force is {}.",
            m.force_source
        ));
    }
    s
}

fn explain_effect(
    ctx: &Context,
    effect: &dyn Effect,
    fit: &Fit,
    rms_before: f64,
    window: (f64, f64),
    alike: &[String],
    sel: &Selection,
) -> String {
    let mut s = format!(
        "The paper's model departs from the recording {}.",
        span_words(ctx, window)
    );
    for part in [effect.observed(ctx), effect.meaning(ctx, &fit.values)] {
        if !part.is_empty() {
            s.push(' ');
            s.push_str(&part);
        }
    }
    s.push_str(&format!(
        " The fit with this effect lowers the normalised residual from {:.3} to {:.3} (noise floor {:.3}); held out, {:.3} to {:.3}.",
        rms_before,
        fit.rms,
        ctx.observation.noise_floor(),
        sel.held_out.rms_before,
        sel.held_out.rms_after
    ));
    if let Some(c) = &sel.confirmation {
        let left = channels_left(ctx.observation, &fit.prediction, &sel.none.prediction);
        s.push_str(&format!(
            " It does not bring {} within the noise: physics outside the vocabulary (structural ringing of the body, say) is left.",
            left.join(", ")
        ));
        if let Some(m) = describe(ctx.observation, &fit.prediction) {
            s.push(' ');
            s.push_str(&m.description);
        }
        s.push(' ');
        s.push_str(&c.words());
    }
    if !alike.is_empty() {
        s.push_str(&format!(
            " With the channels present it cannot be told apart from {}, which fit almost as well; treat the attribution as uncertain between them.",
            alike.join(", ")
        ));
    }
    for c in effect.caveats(ctx) {
        s.push(' ');
        s.push_str(&c);
    }
    if !ctx.observation.force_measured {
        if let Some(t) = effect.confounded_without_force() {
            s.push_str(&format!(
                " Without a force channel it cannot be told apart from {t}."
            ));
        }
    }
    s.push_str(&measurement_words(ctx));
    s
}

fn explain_unexplained(
    ctx: &Context,
    none_rms: f64,
    partial: Option<(String, &Fit)>,
    sel: &Selection,
) -> String {
    let floor = ctx.observation.noise_floor();
    let mut s = format!(
        "The paper's model does not fit the recording (normalised residual {none_rms:.3} against a noise floor of {floor:.3}), and no effect in the vocabulary, alone or in a pair, makes the fit adequate."
    );
    if let Some((name, f)) = partial {
        s.push_str(&format!(
            " The best partial candidate, {name}, leaves {:.3}{}; it is not named.",
            f.rms,
            if sel.held_out.passes() {
                format!(
                    " and predicts the held-out blocks better ({:.3} against the paper's model's {:.3}, no channel worse) but is not adequate in {}",
                    sel.held_out.rms_after,
                    sel.held_out.rms_before,
                    channels_left(ctx.observation, &f.prediction, &sel.none.prediction).join(", ")
                )
            } else {
                " and does not hold on the held-out blocks".into()
            }
        ));
    }
    let pred = sel
        .chosen
        .as_ref()
        .map_or(ctx.baseline_prediction, |c| &c.fit.prediction);
    if let Some(m) = describe(ctx.observation, pred) {
        s.push(' ');
        s.push_str(&m.description);
    }
    match ctx.collinearity.and_then(Collinearity::words) {
        Some(oblique) => s.push_str(&oblique),
        None => s.push_str(" Physics outside the vocabulary (for example yaw or an offset impact, several structural modes, a test artefact) is the likely cause."),
    }
    s.push_str(&measurement_words(ctx));
    s
}

fn explain_none(
    ctx: &Context,
    rms_before: f64,
    sel: &Selection,
    best: Option<(String, f64)>,
    mismatch: Option<(f64, f64)>,
) -> String {
    let floor = ctx.observation.noise_floor();
    let why = sel.verdict;
    let mut s = match why {
        Verdict::WithinNoise => format!(
            "The paper's model explains the recording: its normalised residual is {rms_before:.3} against a noise floor of {floor:.3}, within the noise, so no effect is named."
        ),
        _ => format!(
            "The paper's model matches the recording to {rms_before:.3} against a noise floor of {floor:.3}: a small misfit that no candidate effect explains well enough to be named (an imperfect QS curve does as much), so the answer is none."
        ),
    };
    let detail = match (why, best) {
        (Verdict::WithinNoise, _) | (_, None) => String::new(),
        (why, Some((name, r))) => format!(
            " The residual stands above the noise{}; the best candidate, {name}, lowers it to {r:.3} {}.",
            mismatch.map_or(String::new(), |w| format!(" {}", span_words(ctx, w))),
            match why {
                Verdict::NotAdequate => "but does not make the fit adequate (every channel explained, the held-out blocks predicted better)".to_string(),
                Verdict::NotSignificant => "but not by enough to pay its added parameters' BIC penalty".to_string(),
                Verdict::Immaterial => format!(
                    "and an effect makes the fit adequate, but {}: it changes nothing a reconstruction reports beyond what the inputs leave open, so the paper's model stands",
                    sel.materiality.as_ref().map_or_else(String::new, Materiality::words)
                ),
                _ => format!(
                    "only (an effect must bring it below {:.0} % and beat its added parameters' BIC penalty)",
                    100.0 * super::select::MIN_IMPROVEMENT
                ),
            }
        ),
    };
    s.push_str(&detail);
    if let Some(oblique) = ctx.collinearity.and_then(Collinearity::words) {
        s.push_str(&oblique);
    }
    for v in &ctx.evidence.vehicles {
        if (v.impulse_ratio - 1.0).abs() > 0.03 {
            s.push_str(&format!(
                " M·ΔV of the {} is {:.3} of the IF impulse.",
                v.vehicle, v.impulse_ratio
            ));
        }
    }
    s.push_str(&measurement_words(ctx));
    s
}
