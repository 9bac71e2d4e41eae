//! The `[uncertainty]` table of a case (docs/formats.md): which inputs are
//! uncertain, how each is distributed, and how they are correlated. Every problem is reported as
//! one line naming the key and the fix.

use super::distribution::{Distribution, Problem};
use super::unit;
use fender_core::Case;
use fender_core::{Error, InputError, Result};
use std::path::PathBuf;

/// Pseudo-key: multiplies the QS curve's force (case value 1).
pub const FORCE_SCALE: &str = "bumper_system.force_scale";
/// Pseudo-key: multiplies the QS curve's deformation (case value 1).
pub const DEFORMATION_SCALE: &str = "bumper_system.deformation_scale";
/// Extension pseudo-key: position between the case's curve (0) and a second measured curve of
/// the same bumper system (1), named by the entry's `curve`; forces blended at equal deformation.
pub const CURVE_ENVELOPE: &str = "bumper_system.curve_envelope";
/// Pseudo-key: the maximum deformation of reconstruct mode (centred on `--max-deformation`).
pub const MAX_DEFORMATION: &str = "max_deformation_m";
/// The table's key for declared correlations.
const CORRELATIONS: &str = "correlations";

/// Smallest and largest probability a design may feed a quantile function, so that unbounded
/// distributions stay finite (Φ⁻¹ of it is ±5.2).
pub const U_MIN: f64 = 1e-7;

/// What an uncertain input changes.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Target {
    /// A numeric key of the case file, by its path of table names; `integer` when the case holds
    /// an integer there.
    CaseKey {
        /// The dotted key split at the dots.
        path: Vec<String>,
        /// The case's value is an integer.
        integer: bool,
    },
    /// The pseudo-key `bumper_system.force_scale`: multiplies the QS curve's force.
    ForceScale,
    /// The pseudo-key `bumper_system.deformation_scale`: multiplies the QS curve's deformation.
    DeformationScale,
    /// The pseudo-key `bumper_system.curve_envelope`: the position between the case's curve
    /// (0) and a second measured curve (1).
    CurveEnvelope,
    /// The pseudo-key `max_deformation_m`: the maximum deformation of reconstruct mode.
    MaxDeformation,
}

/// One uncertain input.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    /// The dotted key as written.
    pub key: String,
    /// Its distribution, in SI units.
    pub distribution: Distribution,
    /// What it changes.
    pub target: Target,
}

/// A declared correlation between two inputs (Gaussian copula).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Correlation {
    /// The two keys.
    pub keys: [String; 2],
    /// The correlation coefficient of their normal scores, in (−1, 1).
    pub rho: f64,
}

/// The parsed `[uncertainty]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    /// The inputs, in key order.
    pub inputs: Vec<Input>,
    /// Declared correlations.
    pub correlations: Vec<Correlation>,
    /// The second measured curve of `CURVE_ENVELOPE`, resolved against the case file.
    pub envelope_curve: Option<PathBuf>,
}

/// An error at `[uncertainty] key` of the case.
pub fn key_error(
    case: &Case,
    key: &str,
    problem: impl Into<String>,
    fix: impl Into<String>,
) -> Error {
    InputError::at(&case.path, format!("[uncertainty] {key}"), problem, fix).into()
}

fn from_problem(case: &Case, key: &str, p: Problem) -> Error {
    key_error(case, key, p.problem, p.fix)
}

/// The value at a dotted path in a TOML table.
pub fn lookup<'a>(table: &'a toml::Table, path: &[String]) -> Option<&'a toml::Value> {
    let (last, parents) = path.split_last()?;
    let mut t = table;
    for name in parents {
        t = t.get(name)?.as_table()?;
    }
    t.get(last)
}

/// Sets the value at a dotted path, creating the tables on the way.
pub fn set(table: &mut toml::Table, path: &[String], value: toml::Value) {
    let (last, parents) = path.split_last().expect("a key has a name");
    let mut t = table;
    for name in parents {
        t = t
            .entry(name.clone())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .expect("case tables are tables");
    }
    t.insert(last.clone(), value);
}

/// The TOML value a sampled number is written as: an integer where the case holds one and the
/// value is whole (an integer key drawn from a `list`), else a float (which the case's own
/// checks reject for an integer key).
pub fn toml_number(x: f64, integer: bool) -> toml::Value {
    match integer && x.fract() == 0.0 && x.abs() < 9e15 {
        true => toml::Value::Integer(x as i64),
        false => toml::Value::Float(x),
    }
}

impl Spec {
    /// Parses and checks the case's `[uncertainty]` table. `raw` is the case file as TOML;
    /// `max_deformation_m` is the command's `--max-deformation`, when given.
    ///
    /// # Errors
    ///
    /// An input error naming the `[uncertainty]` key that is unknown, not a number of the case,
    /// or whose distribution is invalid or reaches outside the key's physical range.
    pub fn parse(case: &Case, raw: &toml::Table, max_deformation_m: Option<f64>) -> Result<Spec> {
        let Some(table) = &case.uncertainty else {
            return Err(InputError::at(
                &case.path,
                "[uncertainty]",
                "the case declares no uncertain inputs",
                "add an [uncertainty] table, e.g. \"bullet.mass_kg\" = { dist = \"normal\", sd = 20.0 }",
            )
            .into());
        };
        let mut spec = Spec {
            inputs: Vec::new(),
            correlations: Vec::new(),
            envelope_curve: None,
        };
        for (key, value) in table {
            if key == CORRELATIONS {
                continue;
            }
            let Some(entry) = value.as_table() else {
                return Err(key_error(
                    case,
                    key,
                    format!("must be a distribution table, got {}", value.type_str()),
                    "write \"KEY\" = { dist = \"normal\", sd = ... }",
                ));
            };
            let input = spec.parse_input(case, raw, key, entry, max_deformation_m)?;
            spec.inputs.push(input);
        }
        if spec.inputs.is_empty() {
            return Err(InputError::at(
                &case.path,
                "[uncertainty]",
                "the table names no uncertain input",
                "add at least one dotted case key with a distribution",
            )
            .into());
        }
        if let Some(value) = table.get(CORRELATIONS) {
            spec.correlations = parse_correlations(case, &spec.inputs, value)?;
        }
        Ok(spec)
    }

    fn parse_input(
        &mut self,
        case: &Case,
        raw: &toml::Table,
        key: &str,
        entry: &toml::Table,
        max_deformation_m: Option<f64>,
    ) -> Result<Input> {
        let mut entry = entry.clone();
        let to_si = match entry.remove("unit") {
            Some(toml::Value::String(u)) => {
                unit::factor_to_si(key, &u).map_err(|p| key_error(case, key, p, "fix `unit`"))?
            }
            Some(_) => {
                return Err(key_error(
                    case,
                    key,
                    "`unit` must be a string",
                    format!("write unit = \"{}\"", unit::si_unit(key)),
                ))
            }
            None => 1.0,
        };
        let (target, center, range) = match key {
            FORCE_SCALE => (Target::ForceScale, Some(1.0), Range::CurveScale),
            DEFORMATION_SCALE => (Target::DeformationScale, Some(1.0), Range::CurveScale),
            MAX_DEFORMATION => {
                let Some(m) = max_deformation_m else {
                    return Err(key_error(
                        case,
                        key,
                        "max_deformation_m distributes --max-deformation, which was not given",
                        "run with --max-deformation M (reconstruct mode), or remove the key",
                    ));
                };
                (Target::MaxDeformation, Some(m), Range::Positive)
            }
            CURVE_ENVELOPE => {
                let curve =
                    match entry.remove("curve") {
                        Some(toml::Value::String(p)) => p,
                        _ => return Err(key_error(
                            case,
                            key,
                            "the envelope needs the second measured curve",
                            "add curve = \"../systems/<second QS curve>.csv\" (same bumper system)",
                        )),
                    };
                let base = case.path.parent().unwrap_or(std::path::Path::new("."));
                self.envelope_curve = Some(base.join(curve));
                (Target::CurveEnvelope, None, Range::UnitInterval)
            }
            _ => case_key_target(case, raw, key)?,
        };
        let distribution =
            Distribution::parse(&entry, center, to_si).map_err(|p| from_problem(case, key, p))?;
        let input = Input {
            key: key.to_string(),
            distribution,
            target,
        };
        check_support(case, raw, &input, range)?;
        Ok(input)
    }
}

/// The range of a factor on the measured curve's force or deformation. A curve off by more than
/// a factor of 100 is another bumper system's (or the wrong unit), and a factor far below it
/// brings the curve's rows closer than the solver resolves (a deformation scale of 10⁻³⁰⁶ made
/// the rebound line's force not a number).
const CURVE_SCALE: [f64; 2] = [0.01, 100.0];

/// The physical range a pseudo-key's values must stay in.
#[derive(Debug, Clone, Copy)]
enum Range {
    /// > 0.
    Positive,
    /// Within [`CURVE_SCALE`].
    CurveScale,
    /// [0, 1].
    UnitInterval,
    /// Whatever the case file accepts (checked by loading the case).
    CaseRules,
}

fn case_key_target(
    case: &Case,
    raw: &toml::Table,
    key: &str,
) -> Result<(Target, Option<f64>, Range)> {
    let path: Vec<String> = key.split('.').map(str::to_string).collect();
    if path.len() < 2 || path.iter().any(String::is_empty) {
        return Err(key_error(
            case,
            key,
            "not a dotted case key",
            format!(
                "use a key such as \"bullet.mass_kg\", or one of {MAX_DEFORMATION}, {FORCE_SCALE}, {DEFORMATION_SCALE}, {CURVE_ENVELOPE}"
            ),
        ));
    }
    let (center, integer) = match lookup(raw, &path) {
        Some(toml::Value::Float(x)) => (Some(*x), false),
        Some(toml::Value::Integer(i)) => (Some(*i as f64), true),
        Some(other) => {
            return Err(key_error(
                case,
                key,
                format!("the case's value is a {}, not a number", other.type_str()),
                "only numeric keys can be uncertain",
            ))
        }
        None => (None, false),
    };
    Ok((Target::CaseKey { path, integer }, center, Range::CaseRules))
}

/// The extreme values a design can draw must be valid: inside the pseudo-key's range, or
/// accepted by the case file's own checks (which also rejects unknown keys).
fn check_support(case: &Case, raw: &toml::Table, input: &Input, range: Range) -> Result<()> {
    let key = &input.key;
    let ends = [U_MIN, 0.5, 1.0 - U_MIN].map(|u| input.distribution.quantile(u));
    let truncate_fix = "truncate the distribution with low/high inside the valid range";
    for x in ends {
        let bad = match range {
            Range::Positive => (x <= 0.0).then(|| format!("reaches {x:.6}, but must stay > 0")),
            Range::CurveScale => (!(CURVE_SCALE[0]..=CURVE_SCALE[1]).contains(&x)).then(|| {
                format!(
                    "reaches {x:e}, but a factor on the measured curve must stay within [{}, {}]",
                    CURVE_SCALE[0], CURVE_SCALE[1]
                )
            }),
            Range::UnitInterval => (!(0.0..=1.0).contains(&x))
                .then(|| format!("reaches {x:.6}, but must stay within [0, 1]")),
            Range::CaseRules => None,
        };
        if let Some(problem) = bad {
            return Err(key_error(case, key, problem, truncate_fix));
        }
    }
    let Target::CaseKey { path, integer } = &input.target else {
        return Ok(());
    };
    for x in ends {
        let mut trial = raw.clone();
        set(&mut trial, path, toml_number(x, *integer));
        let text = toml::to_string(&trial).expect("a TOML table serialises");
        if let Err(e) = Case::parse(&case.path, &text) {
            let (problem, fix) = match &e {
                Error::Input(i) => (i.problem.clone(), i.fix.clone()),
                other => (other.to_string(), String::new()),
            };
            return Err(if problem.contains("unknown field") {
                key_error(
                    case,
                    key,
                    "unknown case key",
                    "use a numeric case key (e.g. bullet.mass_kg; docs/formats.md lists them), or a pseudo-key of docs/uncertainty.md",
                )
            } else {
                key_error(
                    case,
                    key,
                    format!(
                        "the distribution reaches {x}, which the case rejects: {problem} ({fix})"
                    ),
                    truncate_fix,
                )
            });
        }
    }
    Ok(())
}

fn parse_correlations(
    case: &Case,
    inputs: &[Input],
    value: &toml::Value,
) -> Result<Vec<Correlation>> {
    let form =
        "write correlations = [{ keys = [\"bullet.mass_kg\", \"target.mass_kg\"], rho = 0.5 }]";
    let bad = |problem: String| key_error(case, CORRELATIONS, problem, form);
    let items = value
        .as_array()
        .ok_or_else(|| bad("must be an array of { keys, rho } tables".into()))?;
    let mut out: Vec<Correlation> = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let t = item
            .as_table()
            .ok_or_else(|| bad(format!("entry {} is not a table", i + 1)))?;
        if let Some(extra) = t.keys().find(|k| *k != "keys" && *k != "rho") {
            return Err(bad(format!("entry {}: unknown field `{extra}`", i + 1)));
        }
        let keys: Vec<String> = t
            .get("keys")
            .and_then(|k| k.as_array())
            .map(|a| {
                a.iter()
                    .filter_map(|k| k.as_str().map(str::to_string))
                    .collect()
            })
            .unwrap_or_default();
        if keys.len() != 2 || keys[0] == keys[1] {
            return Err(bad(format!(
                "entry {}: `keys` must name two different inputs",
                i + 1
            )));
        }
        for k in &keys {
            if !inputs.iter().any(|input| &input.key == k) {
                return Err(key_error(
                    case,
                    CORRELATIONS,
                    format!(
                        "entry {}: `{k}` is not an uncertain input of this table",
                        i + 1
                    ),
                    "give the key a distribution, or correct its name",
                ));
            }
        }
        let rho = match t.get("rho") {
            Some(toml::Value::Float(r)) => *r,
            Some(toml::Value::Integer(r)) => *r as f64,
            _ => return Err(bad(format!("entry {}: needs a numeric `rho`", i + 1))),
        };
        if !(rho > -1.0 && rho < 1.0) {
            return Err(bad(format!(
                "entry {}: rho must lie in (−1, 1), got {rho}",
                i + 1
            )));
        }
        let pair = [keys[0].clone(), keys[1].clone()];
        let same = |c: &Correlation| {
            (c.keys[0] == pair[0] && c.keys[1] == pair[1])
                || (c.keys[0] == pair[1] && c.keys[1] == pair[0])
        };
        if out.iter().any(same) {
            return Err(bad(format!("entry {}: the pair is declared twice", i + 1)));
        }
        out.push(Correlation { keys: pair, rho });
    }
    Ok(out)
}
