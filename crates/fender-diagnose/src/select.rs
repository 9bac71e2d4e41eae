//! Model selection and the three verdicts.
//!
//! - `none`: the paper's model (with its restitution refined) fits within the noise.
//! - A named effect (or a pair): it passes the gates — the baseline misfits by more than
//!   [`NOISE_GATE`] noise floors, the effect lowers the residual below [`MIN_IMPROVEMENT`] of the
//!   baseline's and beats it on BIC by [`BIC_MARGIN`] plus the price of the structures tried —
//!   and it is **adequate**: in every channel its residual is within [`ADEQUATE_NOISE`] of that
//!   channel's noise floors or below [`ADEQUATE_FRACTION`] of the baseline's residual there (or,
//!   where a channel stays above that, the part the candidate moves on its own is confirmed by
//!   its own accelerometer, a channel no fit used: [`super::confirmation`]), and on the held-out
//!   blocks it predicts better than the paper's model with no channel clearly worse
//!   ([`WORSE_CHANNEL`]);
//! - and it is **material**: it changes a figure a reconstruction reports by more than that
//!   figure's tolerance ([`super::materiality`]). An adequate effect that is not material leaves
//!   `none` (verdict `immaterial`); a pair's member that is not material is not named beside the
//!   other, nor is one that adequacy needs but the evidence does not: a pair that beats the best
//!   single, its other member, by less than the BIC margin names that single's effect alone.
//! - `unexplained`: the baseline misfits by more than [`UNEXPLAINED_GATE`] noise floors (or one
//!   channel by more than [`GROSS_MISFIT`] of its scale, or above [`NOISE_GATE`] in a crash that
//!   was not collinear) and no candidate, alone or in a pair, is adequate. In a crash that was
//!   not collinear ([`super::collinearity`]) no candidate is adequate.
//!
//! Every threshold here was set on development seeds only; results are reported from other
//! seeds (tests/independent/README.md states the protocol). The direct confirmation names NHTSA
//! 10146, the one real recording here with an engine accelerometer, so that recording is no
//! independent evidence for it; its only threshold is [`MIN_IMPROVEMENT`], and no generator
//! writes channels no fit uses.

use super::augmented_model::Prediction;
use super::confirmation::DirectEvidence;
use super::effect::{Context, Effect, Pair};
use super::fit::{self, Fit};
use super::materiality::{self, Materiality};
use super::observation::{Observation, ObservedChannel};
use super::residual::{channel_rms, channel_rms_on, rms_on, Fold};
use rayon::prelude::*;
use serde::Serialize;

/// The baseline must misfit by more than this many noise floors before any effect is named.
pub const NOISE_GATE: f64 = 2.0;
/// An effect must bring the residual below this fraction of the baseline's.
pub const MIN_IMPROVEMENT: f64 = 0.9;
/// An effect must beat `none` by at least this much BIC ("very strong" evidence), plus
/// 2·ln(structures tried).
pub const BIC_MARGIN: f64 = 10.0;
/// A channel is explained when its residual is within this many of its noise floors, ...
pub const ADEQUATE_NOISE: f64 = 3.0;
/// ... or below this fraction of the baseline's residual in that channel.
pub const ADEQUATE_FRACTION: f64 = 0.35;
/// A held-out channel is clearly worse when its residual exceeds this factor of the paper's
/// model's, plus two of its noise floors.
pub const WORSE_CHANNEL: f64 = 1.25;
/// `unexplained` needs the baseline to misfit by more than this many noise floors.
pub const UNEXPLAINED_GATE: f64 = 4.0;
/// ... or when one channel misfits by more than this fraction of its scale (and
/// [`UNEXPLAINED_GATE`] of its noise floors).
pub const GROSS_MISFIT: f64 = 0.05;
/// Candidates of another effect whose residual is within this relative distance of the best
/// cannot be told apart from it with the channels present.
pub const INDISTINGUISHABLE: f64 = 0.1;
/// How many of the best single effects are each tried with every other effect in a pair.
const PAIR_SEEDS: usize = 2;
/// Length of a cross-validation block, s.
pub const HELD_OUT_BLOCK_S: f64 = 0.02;

/// BIC of a model with `k` fitted parameters and combined normalised residual `rms`:
/// N·ln(rms²) + k·ln(N), N the effective independent samples of the recording.
pub fn bic(ctx: &Context, rms: f64, k: usize) -> f64 {
    let n = ctx.observation.independent_samples();
    n * (rms * rms).max(1e-300).ln() + k as f64 * n.ln()
}

/// The BIC margin for `structures` tried: [`BIC_MARGIN`] + 2·ln(structures).
pub fn margin(structures: usize) -> f64 {
    BIC_MARGIN + 2.0 * (structures.max(1) as f64).ln()
}

/// The verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Verdict {
    /// An effect (or pair) passed every gate and is adequate.
    Effect,
    /// The baseline already fits within the noise.
    WithinNoise,
    /// The baseline misfits a little, but no effect improves it enough to be named.
    TooLittleImprovement,
    /// The best candidate did not beat `none` on BIC.
    NotSignificant,
    /// The best candidate passed the gates but did not make the fit adequate, or did not hold on
    /// the held-out blocks.
    NotAdequate,
    /// The baseline misfits well above the noise and nothing in the vocabulary is adequate.
    Unexplained,
    /// The best candidate is adequate, but it changes no reported figure by more than that
    /// figure's tolerance (see [`crate::Materiality`]): the paper's model stands.
    Immaterial,
}

/// The held-out residuals of one model (JSON `fit.held_out`).
#[derive(Debug, Clone, Serialize)]
pub struct HeldOut {
    /// How the held-out figure was made.
    pub method: String,
    /// The paper's model (nothing fitted) on the held-out samples.
    pub rms_before: f64,
    /// The model fitted without those samples, predicting them.
    pub rms_after: f64,
    /// Per channel, the same two figures.
    pub channels: Vec<HeldOutChannel>,
}

/// Held-out residuals of one channel.
#[derive(Debug, Clone, Serialize)]
pub struct HeldOutChannel {
    /// Channel name.
    pub channel: String,
    /// The paper's model.
    pub rms_before: f64,
    /// The fitted model predicting what it did not see.
    pub rms_after: f64,
    /// True when the channel is clearly worse than with the paper's model.
    pub worse: bool,
}

impl HeldOut {
    /// True when the model predicts the held-out samples better by the margin it must improve
    /// the fitted ones (`MIN_IMPROVEMENT` of the selection) and no channel is clearly worse.
    pub fn passes(&self) -> bool {
        self.rms_after <= MIN_IMPROVEMENT * self.rms_before
            && !self.channels.iter().any(|c| c.worse)
    }
}

/// The two folds of the blocked cross-validation.
fn folds(ctx: &Context) -> [Fold; 2] {
    let block = ((HELD_OUT_BLOCK_S / ctx.observation.dt_s).round() as usize).max(1);
    [0, 1].map(|parity| Fold {
        block_samples: block,
        parity,
    })
}

/// The paper's model with its sensor lags fitted on each fold in turn (nothing else fitted): what
/// the held-out figures measure every model against.
fn fold_baselines(ctx: &Context) -> [Prediction; 2] {
    folds(ctx).map(|f| fit::predict_on(ctx, ctx.baseline, Some(f)))
}

/// Blocked cross-validation of `effect` (fitted as `fit` on the whole record): refitted on each
/// fold, it predicts the other; the residuals over the predicted samples are combined. The paper's
/// model it is measured against (`baselines`, from [`fold_baselines`]) has nothing fitted but its
/// sensor lags, and those too only on the fold that predicts.
pub fn held_out(
    ctx: &Context,
    effect: &dyn Effect,
    fit: &Fit,
    baselines: &[Prediction; 2],
) -> HeldOut {
    let obs = ctx.observation;
    let [a, b] = folds(ctx);
    let (fa, fb) = rayon::join(
        || fit::refit_on(ctx, effect, fit, Some(a)),
        || fit::refit_on(ctx, effect, fit, Some(b)),
    );
    let [base_a, base_b] = baselines;
    // Each fold's fit predicts the other fold.
    let combine = |x: f64, y: f64| ((x * x + y * y) / 2.0).sqrt();
    let after = combine(
        rms_on(obs, &fa.prediction, Some(b)),
        rms_on(obs, &fb.prediction, Some(a)),
    );
    let before = combine(rms_on(obs, base_a, Some(b)), rms_on(obs, base_b, Some(a)));
    let per = |p: &Fit, f: Fold| channel_rms_on(obs, &p.prediction, Some(f));
    let (ab, ba) = (per(&fa, b), per(&fb, a));
    let (bb, baa) = (
        channel_rms_on(obs, base_a, Some(b)),
        channel_rms_on(obs, base_b, Some(a)),
    );
    let channels = obs
        .channels
        .iter()
        .enumerate()
        .filter(|(i, _)| ab[*i].1.is_finite() && ba[*i].1.is_finite())
        .map(|(i, c)| {
            let after = combine(ab[i].1, ba[i].1);
            let before = combine(bb[i].1, baa[i].1);
            HeldOutChannel {
                channel: c.kind.name().into(),
                rms_before: before,
                rms_after: after,
                worse: clearly_worse(after, before, c.noise / c.scale),
            }
        })
        .collect();
    HeldOut {
        method: format!(
            "2-fold blocked cross-validation in time: the record cut into {:.0} ms blocks, the model fitted on the even blocks predicts the odd ones and the other way round; rms over the predicted samples, against the paper's model (nothing fitted) on the same samples",
            HELD_OUT_BLOCK_S * 1e3
        ),
        rms_before: before,
        rms_after: after,
        channels,
    }
}

/// One scored candidate: a library effect (`second` = None) or a pair of them.
#[derive(Clone)]
pub struct Scored {
    /// Index of the (first) effect in the library.
    pub first: usize,
    /// Index of the second effect of a pair.
    pub second: Option<usize>,
    /// The fit.
    pub fit: Fit,
    /// Its BIC.
    pub bic: f64,
}

/// The outcome of the selection.
pub struct Selection {
    /// Every single candidate, best variant per (effect, vehicle), best BIC first.
    pub singles: Vec<Scored>,
    /// The chosen model (a single or a pair) when the verdict is `Effect`; for `Unexplained`,
    /// the best partial explanation.
    pub chosen: Option<Scored>,
    /// The held-out figures of the chosen (or, for `none`, of the refined paper's model).
    pub held_out: HeldOut,
    /// The verdict.
    pub verdict: Verdict,
    /// The paper's model with its restitution refined.
    pub none: Fit,
    /// How much the chosen candidate (or, for [`Verdict::Immaterial`], the adequate one that was
    /// not named) changes the reported figures.
    pub materiality: Option<Materiality>,
    /// A chosen pair's member that is not named beside the other, and why.
    pub unnamed_member: Option<UnnamedMember>,
    /// For a chosen model that leaves a fitted channel above its noise, the channels no fit used
    /// that confirm it directly.
    pub confirmation: Option<DirectEvidence>,
}

/// How a candidate passes the adequacy test on the samples it was fitted to.
enum InSample {
    /// Within the noise in every fitted channel.
    WithinNoise,
    /// A fitted channel stays above its noise, but the part the candidate moves on its own is
    /// confirmed by its own accelerometer, a channel no fit used.
    Confirmed(DirectEvidence),
}

/// A candidate the selection accepts as adequate.
struct Accepted {
    /// Its held-out figures (they pass).
    held_out: HeldOut,
    /// `None` when it is within the noise in every fitted channel; otherwise the direct evidence
    /// that confirms it.
    confirmation: Option<DirectEvidence>,
}

/// A member of a chosen pair that is not named: the other member alone is.
#[derive(Debug, Clone, Copy)]
pub struct UnnamedMember {
    /// Its library index.
    pub index: usize,
    /// Why it is not named.
    pub why: Unnamed,
}

/// Why a member of an adequate pair is not named.
#[derive(Debug, Clone, Copy)]
pub enum Unnamed {
    /// It changes no reported figure by more than that figure's tolerance.
    Immaterial,
    /// The pair is adequate where the other member alone is not, but the pair beats that
    /// member's single fit by only `bic_gain`, under the selection's `margin`.
    NotSignificant {
        /// BIC of the other member's single fit less the pair's.
        bic_gain: f64,
        /// The BIC margin a second effect must clear.
        margin: f64,
    },
}

/// How much each member of a pair changes the reported figures: the pair against the pair's
/// fit with that member left out, or the member's own figure.
fn member_materiality(ctx: &Context, library: &[Box<dyn Effect>], p: &Scored) -> [Materiality; 2] {
    let second = p.second.expect("a pair");
    let split = library[p.first].parameters(ctx).len();
    let (first_values, second_values) = p.fit.values.split_at(split);
    let alone = |i: usize, values: &[f64]| {
        let x: Vec<f64> = values.iter().copied().chain(p.fit.restitution).collect();
        fit::predict(ctx, &fit::augmented(ctx, library[i].as_ref(), &x))
    };
    let assess = |member: usize, values: &[f64], other: usize, other_values: &[f64]| {
        materiality::assess(
            ctx.observation,
            &p.fit.prediction,
            &alone(other, other_values),
            library[member].own_size(ctx, values),
        )
    };
    [
        assess(p.first, first_values, second, second_values),
        assess(second, second_values, p.first, first_values),
    ]
}

/// Applies the gates to the candidates; `library[0]` and `fits[0]` are `none`.
pub fn select(ctx: &Context, library: &[Box<dyn Effect>], fits: Vec<Fit>) -> Selection {
    let obs = ctx.observation;
    let k = |i: usize| library[i].parameters(ctx).len();
    let mut fits = fits.into_iter();
    let none = fits.next().expect("none is fitted");
    let none_bic = bic(ctx, none.rms, 0);
    let mut singles: Vec<Scored> = Vec::new();
    for (j, f) in fits.enumerate() {
        let i = j + 1;
        let b = bic(ctx, f.rms, k(i));
        let key = (library[i].name(), library[i].vehicle());
        match singles
            .iter_mut()
            .find(|s| (library[s.first].name(), library[s.first].vehicle()) == key)
        {
            Some(existing) if existing.bic <= b => {}
            Some(existing) => *existing = single(i, f, b),
            None => singles.push(single(i, f, b)),
        }
    }
    singles.sort_by(|a, b| a.bic.total_cmp(&b.bic));
    let best_rms = singles.first().map_or(none.rms, |s| s.fit.rms);
    // The sensors' part of the floor is capped by the best candidate's residual (a model that
    // fits below it shows the estimate held signal); the QS curve's part is not, since a
    // flexible effect can follow the curve's own scatter.
    let sensor_floor = (obs.noise_floor().powi(2) - obs.curve_floor.powi(2))
        .max(0.0)
        .sqrt();
    let floor = sensor_floor
        .min(best_rms)
        .hypot(obs.curve_floor)
        .max(f64::MIN_POSITIVE);
    let mut structures = library.len();
    let mut margin_now = margin(structures);
    let none_effect = library[0].as_ref();
    let baselines = fold_baselines(ctx);
    // The selection, with the held-out figures of the chosen model (computed here unless the
    // gates already did).
    let finish = |chosen: Option<Scored>,
                  verdict: Verdict,
                  accepted: Option<Accepted>,
                  material: Option<Materiality>,
                  unnamed_member: Option<UnnamedMember>| {
        let (held, confirmation) = match accepted {
            Some(a) => (Some(a.held_out), a.confirmation),
            None => (None, None),
        };
        let held_out = held.unwrap_or_else(|| match &chosen {
            Some(c) => held_out(ctx, effect_of(ctx, library, c).effect(), &c.fit, &baselines),
            None => held_out(ctx, none_effect, &none, &baselines),
        });
        Selection {
            singles: singles.clone(),
            chosen,
            held_out,
            verdict,
            none: none.clone(),
            materiality: material,
            unnamed_member,
            confirmation,
        }
    };
    let against_none = |s: &Scored| {
        let own = match s.second {
            None => library[s.first].own_size(ctx, &s.fit.values),
            Some(_) => None,
        };
        materiality::assess(obs, &s.fit.prediction, &none.prediction, own)
    };
    // Within the noise means in every channel too: the paper's model passes the per-channel
    // test any candidate must pass, on the channels' own noise floors (a quiet tail's larger
    // scatter lets a candidate's residual count as noise, not the paper's model's misfit).
    if none.rms <= NOISE_GATE * floor
        && channels_above(obs, &none.prediction, &none.prediction, |c| c.noise).is_empty()
    {
        return finish(None, Verdict::WithinNoise, None, None, None);
    }
    let gates = |s: &Scored, reference_rms: f64, reference_bic: f64, margin: f64| {
        if s.fit.rms > MIN_IMPROVEMENT * reference_rms {
            Some(Verdict::TooLittleImprovement)
        } else if reference_bic - s.bic < margin {
            Some(Verdict::NotSignificant)
        } else {
            None
        }
    };
    // Adequate in every channel (or confirmed by the accelerometer of the part it moves on its
    // own), and holding on the held-out blocks. An oblique or yawing crash lies outside the
    // one-dimensional vocabulary: nothing is adequate.
    let collinear = ctx.collinearity.is_none_or(|c| c.collinear);
    // `None` when not adequate in sample.
    let adequate = |s: &Scored| -> Option<InSample> {
        if !collinear {
            return None;
        }
        if channels_left(obs, &s.fit.prediction, &none.prediction).is_empty() {
            return Some(InSample::WithinNoise);
        }
        let x: Vec<f64> = s
            .fit
            .values
            .iter()
            .copied()
            .chain(s.fit.restitution)
            .collect();
        let model = fit::augmented(ctx, effect_of(ctx, library, s).effect(), &x);
        let evidence = DirectEvidence::gather(ctx, &model, &s.fit.prediction)?;
        evidence
            .confirms(MIN_IMPROVEMENT)
            .then_some(InSample::Confirmed(evidence))
    };
    let holds = |s: &Scored, in_sample: InSample| -> Option<Accepted> {
        let h = held_out(ctx, effect_of(ctx, library, s).effect(), &s.fit, &baselines);
        h.passes().then_some(Accepted {
            held_out: h,
            confirmation: match in_sample {
                InSample::WithinNoise => None,
                InSample::Confirmed(evidence) => Some(evidence),
            },
        })
    };
    let accepted = |s: &Scored| holds(s, adequate(s)?);
    // An adequate single effect that changes nothing reported leaves the paper's model.
    let name_single = |s: Scored, a: Accepted| {
        let m = against_none(&s);
        if m.material {
            finish(Some(s), Verdict::Effect, Some(a), Some(m), None)
        } else {
            finish(None, Verdict::Immaterial, None, Some(m), None)
        }
    };
    let best = singles.first().cloned();
    let mut first_failure = Verdict::TooLittleImprovement;
    // A single confirmed only directly is named when no pair is adequate (its held-out figures
    // are computed only then).
    let mut confirmed_single = None;
    if let Some(b) = &best {
        match gates(b, none.rms, none_bic, margin_now) {
            Some(v) => first_failure = v,
            None => {
                match adequate(b) {
                    Some(InSample::WithinNoise) => {
                        if let Some(a) = holds(b, InSample::WithinNoise) {
                            return name_single(b.clone(), a);
                        }
                    }
                    Some(confirmed) => confirmed_single = Some((b, confirmed)),
                    None => {}
                }
                first_failure = Verdict::NotAdequate;
            }
        }
    }
    // Pairs: each of the best singles together with every other effect of another name.
    let mut jobs: Vec<(&Scored, &Scored)> = Vec::new();
    for a in singles.iter().take(PAIR_SEEDS) {
        for b in &singles {
            let new = library[a.first].name() != library[b.first].name()
                && !jobs
                    .iter()
                    .any(|(x, y)| x.first == b.first && y.first == a.first);
            if new {
                jobs.push((a, b));
            }
        }
    }
    structures += jobs.len();
    margin_now = margin(structures);
    let mut pairs: Vec<Scored> = jobs
        .par_iter()
        .map(|(a, b)| {
            let pair = Pair::new(ctx, library[a.first].as_ref(), library[b.first].as_ref());
            let e = 0.5 * (a.fit.restitution.unwrap_or(0.5) + b.fit.restitution.unwrap_or(0.5));
            let mut start = [a.fit.values.clone(), b.fit.values.clone()].concat();
            if a.fit.restitution.is_some() {
                start.push(e);
            }
            let f = fit::fit_from(ctx, &pair, &[start], None, 1);
            let bic = bic(ctx, f.rms, k(a.first) + k(b.first));
            Scored {
                first: a.first,
                second: Some(b.first),
                fit: f,
                bic,
            }
        })
        .collect();
    pairs.sort_by(|a, b| a.bic.total_cmp(&b.bic));
    if let (Some(p), Some(b)) = (pairs.first(), &best) {
        let bic_gain = b.bic - p.bic;
        let beats_single = bic_gain >= margin_now;
        // The best single's effect is a member: without a significant gain the other member is
        // only what adequacy needed beside it.
        let with_best = p.first == b.first || p.second == Some(b.first);
        // A pair confirmed only directly does not displace a single so confirmed unless it beats
        // it by the margin.
        let displaces =
            |a: &Accepted| a.confirmation.is_none() || beats_single || confirmed_single.is_none();
        if gates(p, none.rms, none_bic, margin_now).is_none() && (beats_single || with_best) {
            if let Some(h) = accepted(p).filter(displaces) {
                let whole = against_none(p);
                let [first, second] = member_materiality(ctx, library, p);
                let chosen = Some(p.clone());
                let unnamed = |index: usize, why: Unnamed| Some(UnnamedMember { index, why });
                if !beats_single {
                    let (named, other) = if p.first == b.first {
                        (first, p.second.expect("a pair has two members"))
                    } else {
                        (second, p.first)
                    };
                    let why = Unnamed::NotSignificant {
                        bic_gain,
                        margin: margin_now,
                    };
                    return if named.material {
                        finish(
                            chosen,
                            Verdict::Effect,
                            Some(h),
                            Some(named),
                            unnamed(other, why),
                        )
                    } else {
                        finish(None, Verdict::Immaterial, None, Some(named), None)
                    };
                }
                // A member that changes nothing reported is not named beside the other.
                let immaterial = |index: usize| unnamed(index, Unnamed::Immaterial);
                return match (first.material, second.material) {
                    (true, true) => finish(chosen, Verdict::Effect, Some(h), Some(whole), None),
                    (true, false) => finish(
                        chosen,
                        Verdict::Effect,
                        Some(h),
                        Some(first),
                        p.second.and_then(immaterial),
                    ),
                    (false, true) => finish(
                        chosen,
                        Verdict::Effect,
                        Some(h),
                        Some(second),
                        immaterial(p.first),
                    ),
                    (false, false) if whole.material => {
                        finish(chosen, Verdict::Effect, Some(h), Some(whole), None)
                    }
                    (false, false) => finish(None, Verdict::Immaterial, None, Some(whole), None),
                };
            }
        }
    }
    if let Some(a) = confirmed_single.and_then(|(b, evidence)| Some((b, holds(b, evidence)?))) {
        return name_single(a.0.clone(), a.1);
    }
    // Above the noise: the combined residual, or one channel misfitting by a margin that no
    // imperfection of the QS curve explains.
    let gross = channel_rms(obs, &none.prediction)
        .iter()
        .zip(&obs.channels)
        .any(|((_, r), c)| *r > GROSS_MISFIT && *r > UNEXPLAINED_GATE * c.noise / c.scale);
    // An oblique crash misfitting above the noise is physics outside the vocabulary, however
    // small the misfit.
    if none.rms > UNEXPLAINED_GATE * floor || gross || !collinear {
        // Report the best partial explanation, single or pair.
        let partial = match (pairs.first(), &best) {
            (Some(p), Some(b)) if p.bic < b.bic => Some(p.clone()),
            (_, b) => b.clone(),
        };
        return finish(partial, Verdict::Unexplained, None, None, None);
    }
    finish(None, first_failure, None, None, None)
}

/// True when a channel's residual `after` is clearly worse than `before`, both normalised, the
/// channel's normalised noise floor `noise`: beyond [`WORSE_CHANNEL`] of it plus two floors.
fn clearly_worse(after: f64, before: f64, noise: f64) -> bool {
    after > WORSE_CHANNEL * before + 2.0 * noise
}

/// The channels a model leaves unexplained: its residual there is above [`ADEQUATE_NOISE`] of
/// the channel's adequacy noise floors (the pre-impact floor, or the quiet tail's when that is
/// larger) and above [`ADEQUATE_FRACTION`] of the refined paper's model's (`none`). Adequate
/// models leave none.
pub fn channels_left(obs: &Observation, model: &Prediction, none: &Prediction) -> Vec<String> {
    channels_above(obs, model, none, |c| c.adequacy_noise)
}

/// [`channels_left`] with each channel's noise floor, in its unit, given by `noise`.
fn channels_above(
    obs: &Observation,
    model: &Prediction,
    none: &Prediction,
    noise: impl Fn(&ObservedChannel) -> f64,
) -> Vec<String> {
    let after = channel_rms(obs, model);
    let before = channel_rms(obs, none);
    // A bystander channel carries little of the paper's model's misfit (below ADEQUATE_FRACTION
    // of the worst channel's): it need only not get clearly worse. The worst channel always
    // counts.
    let worst = before
        .iter()
        .map(|b| b.1)
        .filter(|b| b.is_finite())
        .fold(0.0f64, f64::max);
    obs.channels
        .iter()
        .zip(after.iter().zip(&before))
        .filter(|(c, (a, b))| {
            let bystander =
                b.1 <= ADEQUATE_FRACTION * worst && !clearly_worse(a.1, b.1, c.noise / c.scale);
            a.1.is_finite()
                && a.1 > ADEQUATE_NOISE * noise(c) / c.scale
                && a.1 > ADEQUATE_FRACTION * b.1
                && !bystander
        })
        .map(|(c, _)| c.kind.name().to_string())
        .collect()
}

fn single(i: usize, fit: Fit, bic: f64) -> Scored {
    Scored {
        first: i,
        second: None,
        fit,
        bic,
    }
}

/// The effect a scored candidate stands for: one of the library, or a pair of them.
pub enum Chosen<'a> {
    /// One effect.
    Single(&'a dyn Effect),
    /// Two at once.
    Pair(Pair<'a>),
}

impl Chosen<'_> {
    /// As an effect.
    pub fn effect(&self) -> &dyn Effect {
        match self {
            Chosen::Single(e) => *e,
            Chosen::Pair(p) => p,
        }
    }
}

/// The effect (single or pair) a scored candidate stands for.
pub fn effect_of<'a>(ctx: &Context, library: &'a [Box<dyn Effect>], s: &Scored) -> Chosen<'a> {
    match s.second {
        None => Chosen::Single(library[s.first].as_ref()),
        Some(j) => Chosen::Pair(Pair::new(
            ctx,
            library[s.first].as_ref(),
            library[j].as_ref(),
        )),
    }
}
