//! Fitting an effect's parameters: Levenberg-Marquardt (MINPACK) on the normalised residual,
//! with the parameters kept inside their physical bounds by a sine transform, from several
//! starting points.

use super::augmented_model::{AugmentedModel, Prediction};
use super::effect::{Context, Effect, Parameter};
use super::observation::Observation;
use super::residual::{fit_residuals, rms, Subset};
use super::sensor_lag;
use fender_core::law::ReboundRule;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;

/// The best fit of one effect.
#[derive(Debug, Clone)]
pub struct Fit {
    /// Fitted parameter values, in the order of [`Effect::parameters`].
    pub values: Vec<f64>,
    /// The refined restitution (`None` when the rebound follows the QS branch).
    pub restitution: Option<f64>,
    /// Combined normalised residual after the fit.
    pub rms: f64,
    /// The augmented model's prediction at the fitted values.
    pub prediction: Prediction,
}

/// Maps unbounded `u` into `[lower, upper]`.
fn to_bounded(p: &Parameter, u: f64) -> f64 {
    p.lower + (p.upper - p.lower) * 0.5 * (1.0 + u.sin())
}

/// The parameter values at unbounded `u`.
fn bounded_values(bounds: &[Parameter], u: &DVector<f64>) -> Vec<f64> {
    bounds
        .iter()
        .zip(u.iter())
        .map(|(p, &u)| to_bounded(p, u))
        .collect()
}

/// Inverse of [`to_bounded`].
fn to_unbounded(p: &Parameter, x: f64) -> f64 {
    let s = 2.0 * (x - p.lower) / (p.upper - p.lower) - 1.0;
    s.clamp(-0.999, 0.999).asin()
}

/// Bounds of the restitution, refined in every candidate (including `none`) as a nuisance
/// parameter: Eq. 8 measured from velocities that the effect itself disturbs is only a start.
const RESTITUTION: Parameter = Parameter {
    name: "restitution",
    lower: 0.02,
    upper: 1.0,
};

/// The restitution of the baseline's rebound line, if it uses one.
fn baseline_restitution(ctx: &Context) -> Option<f64> {
    match ctx.baseline.law.rule() {
        ReboundRule::RestitutionLine { restitution } => Some(restitution),
        ReboundRule::QsBranch => None,
    }
}

/// The effect's model at parameter values `x` (the effect's, then the restitution when the
/// rebound rule has one).
pub fn augmented(ctx: &Context, effect: &dyn Effect, x: &[f64]) -> AugmentedModel {
    let mut model = ctx.baseline.clone();
    let k = effect.parameters(ctx).len();
    effect.augment(&mut model, &x[..k]);
    if let Some(&restitution) = x.get(k) {
        if let Ok(law) = model
            .law
            .with_rule(ReboundRule::RestitutionLine { restitution })
        {
            model.law = law;
        }
    }
    model
}

/// Runs `model` on the recording's time base, aligned with the recording's sensor lags.
pub fn predict(ctx: &Context, model: &AugmentedModel) -> Prediction {
    predict_on(ctx, model, None)
}

/// [`predict`], with the sensor lags fitted on `subset` only.
pub fn predict_on(ctx: &Context, model: &AugmentedModel, subset: Subset) -> Prediction {
    let o = ctx.observation;
    let mut p = model.predict(o.start_s, o.dt_s, o.len, &o.model_filters);
    eq1_reads_accelerometer_offset(o, model, &mut p);
    sensor_lag::align(o, &mut p, subset);
    p
}

/// When IF comes from Eq. 1, F_LC − M_BP·A_B, an offset of the bullet's accelerometer enters
/// the force channel too (before impact as well): the predicted force channel carries
/// −M_BP·offset.
fn eq1_reads_accelerometer_offset(o: &Observation, model: &AugmentedModel, p: &mut Prediction) {
    let offset = model.bullet.accel_offset_mps2;
    let Some(m_bp) = o.eq1_plate_mass_kg.filter(|_| offset != 0.0) else {
        return;
    };
    for f in &mut p.force_n {
        *f -= m_bp * offset;
    }
}

/// Starting points descended from, after screening all of them by their initial residual.
const DESCENTS: usize = 2;

/// A descent stops when a step changes the sum of squares by less than this fraction of it
/// (MINPACK's `ftol`). The gates read that sum through BIC, N·ln(rms²): an error δ in it moves
/// the BIC by N·δ, under one unit (a tenth of [`super::select::BIC_MARGIN`]) for up to 10 000
/// independent samples, and every residual ratio the gates compare by under 10⁻⁴. A tighter
/// stop (10⁻⁵) buys nothing those figures can show, for about 1.5 times the predictions on
/// NHTSA 10146.
const SUM_OF_SQUARES_TOLERANCE: f64 = 1e-4;
/// A descent also stops when a step moves the (unbounded) parameters by less than this
/// fraction of their size (MINPACK's `xtol`).
const PARAMETER_TOLERANCE: f64 = 1e-5;

/// The model run at one point of the fit: the (unbounded) parameters, its prediction and the
/// fit's residuals.
struct Evaluated {
    u: DVector<f64>,
    prediction: Prediction,
    residuals: Vec<f64>,
}

impl Evaluated {
    /// `effect` within `bounds` run at unbounded `u`, its residuals on `subset`.
    fn at(
        ctx: &Context,
        effect: &dyn Effect,
        bounds: &[Parameter],
        subset: Subset,
        u: DVector<f64>,
    ) -> Self {
        let (prediction, residuals) =
            evaluate_at_values(ctx, effect, &bounded_values(bounds, &u), subset);
        Evaluated {
            u,
            prediction,
            residuals,
        }
    }
}

struct Problem<'a> {
    ctx: &'a Context<'a>,
    effect: &'a dyn Effect,
    bounds: Vec<Parameter>,
    subset: Subset,
    /// The point the minimiser last set, and the one before: a rejected step returns to it.
    current: Evaluated,
    previous: Option<Evaluated>,
}

impl<'a> Problem<'a> {
    /// The problem of fitting `effect` within `bounds` to the samples of `subset`, evaluated at
    /// its start `u0`.
    fn at_start(
        ctx: &'a Context<'a>,
        effect: &'a dyn Effect,
        bounds: Vec<Parameter>,
        subset: Subset,
        u0: DVector<f64>,
    ) -> Self {
        Problem {
            current: Evaluated::at(ctx, effect, &bounds, subset, u0),
            ctx,
            effect,
            bounds,
            subset,
            previous: None,
        }
    }

    fn values(&self, u: &DVector<f64>) -> Vec<f64> {
        bounded_values(&self.bounds, u)
    }

    fn cost(&self) -> f64 {
        self.current.residuals.iter().map(|r| r * r).sum()
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, u: &DVector<f64>) {
        if self.current.u == *u {
            return;
        }
        let next = match self.previous.take() {
            Some(p) if p.u == *u => p,
            _ => Evaluated::at(self.ctx, self.effect, &self.bounds, self.subset, u.clone()),
        };
        self.previous = Some(std::mem::replace(&mut self.current, next));
    }

    fn params(&self) -> DVector<f64> {
        self.current.u.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let r = DVector::from_vec(self.current.residuals.clone());
        r.iter().all(|x| x.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        const STEP: f64 = 1e-3;
        let (u0, r0) = (&self.current.u, &self.current.residuals);
        // The columns are independent predictions: they run in parallel.
        let columns: Vec<Vec<f64>> = (0..u0.len())
            .into_par_iter()
            .map(|k| {
                let mut u = u0.clone();
                u[k] += STEP;
                evaluate_at_values(self.ctx, self.effect, &self.values(&u), self.subset).1
            })
            .collect();
        let mut j = DMatrix::zeros(r0.len(), u0.len());
        for (k, r) in columns.iter().enumerate() {
            for (i, (ri, r0i)) in r.iter().zip(r0).enumerate() {
                j[(i, k)] = (ri - r0i) / STEP;
            }
        }
        j.iter().all(|x| x.is_finite()).then_some(j)
    }
}

/// The prediction and the fit's residual vector at parameter values `x` (the effect's, then
/// the restitution).
fn evaluate_at_values(
    ctx: &Context,
    effect: &dyn Effect,
    x: &[f64],
    subset: Subset,
) -> (Prediction, Vec<f64>) {
    let prediction = predict_on(ctx, &augmented(ctx, effect, x), subset);
    let mut r = Vec::new();
    fit_residuals(ctx.observation, &prediction, subset, &mut r);
    (prediction, r)
}

/// The bounds fitted for `effect`: its own, then the restitution when the rebound uses one.
fn fitted_bounds(ctx: &Context, effect: &dyn Effect) -> Vec<Parameter> {
    let mut bounds = effect.parameters(ctx);
    if baseline_restitution(ctx).is_some() {
        bounds.push(RESTITUTION);
    }
    bounds
}

/// Fits `effect` from each of its starting points and keeps the best.
pub fn fit_effect(ctx: &Context, effect: &dyn Effect) -> Fit {
    let restitution = baseline_restitution(ctx);
    let starts: Vec<Vec<f64>> = effect
        .starts(ctx)
        .into_iter()
        .map(|mut start| {
            if let Some(e) = restitution {
                start.push(e.clamp(0.05, 0.95));
            }
            start
        })
        .collect();
    fit_from(ctx, effect, &starts, None, DESCENTS)
}

/// Refits `effect` on the samples of `subset` only, starting from `fit` (its full-record fit).
pub fn refit_on(ctx: &Context, effect: &dyn Effect, fit: &Fit, subset: Subset) -> Fit {
    let start: Vec<f64> = fit.values.iter().copied().chain(fit.restitution).collect();
    fit_from(ctx, effect, &[start], subset, 1)
}

/// Fits `effect` from `starts` (each with the restitution appended when it is fitted) to the
/// samples of `subset`, descending from the best `descents` of them.
pub fn fit_from(
    ctx: &Context,
    effect: &dyn Effect,
    starts: &[Vec<f64>],
    subset: Subset,
    descents: usize,
) -> Fit {
    let bounds = fitted_bounds(ctx, effect);
    let k = effect.parameters(ctx).len();
    let mut problems: Vec<(Problem, f64)> = starts
        .par_iter()
        .map(|start| {
            let u0 = DVector::from_iterator(
                bounds.len(),
                bounds.iter().zip(start).map(|(p, &x)| to_unbounded(p, x)),
            );
            let problem = Problem::at_start(ctx, effect, bounds.clone(), subset, u0);
            let cost = problem.cost();
            (problem, cost)
        })
        .collect();
    // Multi-start, screened: descend from the most promising starting points only.
    problems.sort_by(|a, b| a.1.total_cmp(&b.1));
    problems.truncate(descents.max(1));
    let descended: Vec<(Problem, f64)> = problems
        .into_par_iter()
        .map(|(problem, cost)| {
            if bounds.is_empty() {
                return (problem, cost);
            }
            let (solved, _report) = LevenbergMarquardt::new()
                .with_patience(15)
                .with_ftol(SUM_OF_SQUARES_TOLERANCE)
                .with_xtol(PARAMETER_TOLERANCE)
                .minimize(problem);
            let cost = solved.cost();
            (solved, cost)
        })
        .collect();
    // The first of the lowest cost, as the descents were ordered.
    let mut best: Option<(Problem, f64)> = None;
    for (problem, cost) in descended {
        if best.as_ref().is_none_or(|b| cost < b.1) {
            best = Some((problem, cost));
        }
    }
    let (solved, _) = best.expect("every effect has a start");
    let mut values = solved.values(&solved.current.u);
    let prediction = solved.current.prediction;
    let restitution = (values.len() > k).then(|| values[k]);
    values.truncate(k);
    Fit {
        rms: rms(ctx.observation, &prediction),
        values,
        restitution,
        prediction,
    }
}

/// Standard uncertainties of the effect's fitted parameters, from the Jacobian at the fit:
/// cov = s²/N_eff · (JᵀJ)⁻¹, with s the fit's residual (taken as the noise it leaves) and N_eff
/// the recording's effective number of independent samples. The restitution is fitted with
/// them and so widens them, but is not reported. NaN where JᵀJ is singular.
pub fn parameter_sd(ctx: &Context, effect: &dyn Effect, fit: &Fit) -> Vec<f64> {
    let bounds = fitted_bounds(ctx, effect);
    let k = fit.values.len();
    let x: Vec<f64> = fit.values.iter().copied().chain(fit.restitution).collect();
    if x.len() != bounds.len() || k == 0 {
        return vec![f64::NAN; k];
    }
    let r0 = evaluate_at_values(ctx, effect, &x, None).1;
    let mut j = DMatrix::zeros(r0.len(), x.len());
    for (col, p) in bounds.iter().enumerate() {
        let h = 1e-4 * (p.upper - p.lower);
        let mut xh = x.clone();
        let step = if xh[col] + h <= p.upper { h } else { -h };
        xh[col] += step;
        let r = evaluate_at_values(ctx, effect, &xh, None).1;
        for i in 0..r0.len() {
            j[(i, col)] = (r[i] - r0[i]) / step;
        }
    }
    let info = j.transpose() * &j;
    let scale = fit.rms * fit.rms / ctx.observation.independent_samples();
    match info.try_inverse() {
        Some(cov) => (0..k)
            .map(|i| (scale * cov[(i, i)]).max(0.0).sqrt())
            .collect(),
        None => vec![f64::NAN; k],
    }
}
