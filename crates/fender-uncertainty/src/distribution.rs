//! The distributions an uncertain input may follow, each drawn by its quantile function from a
//! uniform number in (0, 1), so that any sampling design (Sobol, Latin hypercube, plain Monte
//! Carlo) and the Gaussian copula can drive it.
//!
//! Parameters (all in the key's unit unless `unit` says otherwise; see `docs/uncertainty.md`):
//! - `normal`: `mean` (default: the case value), `sd` or `rel_sd` (sd as a fraction of the
//!   mean); optional `low`/`high` truncate it.
//! - `uniform`: `low`, `high`.
//! - `triangular`: `low`, `mode` (default: the case value), `high`.
//! - `lognormal`: `median` (default: the case value) and `sd`, the standard deviation of the
//!   natural log (so 0.1 is about ±10 %); optional `low`/`high` truncate it.
//! - `list`: `values = [...]`, each drawn with equal probability.

use super::normal;
use serde::Serialize;

/// What is wrong with a distribution and how to fix it.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// What is wrong.
    pub problem: String,
    /// How to fix it.
    pub fix: String,
}

fn problem(problem: impl Into<String>, fix: impl Into<String>) -> Problem {
    Problem {
        problem: problem.into(),
        fix: fix.into(),
    }
}

/// One input's distribution, in SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "dist", rename_all = "lowercase")]
#[non_exhaustive]
pub enum Distribution {
    /// Normal, optionally truncated to [low, high].
    Normal {
        /// Mean of the untruncated normal.
        mean: f64,
        /// Standard deviation of the untruncated normal.
        sd: f64,
        /// Lower truncation (−∞ when none; serialised as null).
        #[serde(serialize_with = "finite_or_null")]
        low: f64,
        /// Upper truncation (+∞ when none).
        #[serde(serialize_with = "finite_or_null")]
        high: f64,
    },
    /// Uniform on [low, high].
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end.
        high: f64,
    },
    /// Triangular on [low, high] with its peak at mode.
    Triangular {
        /// Lower end.
        low: f64,
        /// Most likely value.
        mode: f64,
        /// Upper end.
        high: f64,
    },
    /// Lognormal: ln X is normal with mean ln(median) and standard deviation `sd`; optionally
    /// truncated to [low, high].
    Lognormal {
        /// Median (= exp of the log-mean).
        median: f64,
        /// Standard deviation of ln X.
        sd: f64,
        /// Lower truncation (0 when none).
        low: f64,
        /// Upper truncation (+∞ when none).
        #[serde(serialize_with = "finite_or_null")]
        high: f64,
    },
    /// A discrete list of equally likely values.
    List {
        /// The values.
        values: Vec<f64>,
    },
}

fn finite_or_null<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    match v.is_finite() {
        true => s.serialize_f64(*v),
        false => s.serialize_none(),
    }
}

/// The parameters a distribution table may hold, besides `dist` and `unit`.
const PARAMETERS: [&str; 8] = [
    "mean", "sd", "rel_sd", "low", "high", "mode", "median", "values",
];

/// Reads parameters from one `[uncertainty]` entry.
struct Entry<'a> {
    table: &'a toml::Table,
    /// Factor from the entry's unit to SI.
    to_si: f64,
}

impl Entry<'_> {
    fn number(&self, name: &str) -> Result<Option<f64>, Problem> {
        let Some(value) = self.table.get(name) else {
            return Ok(None);
        };
        let x = match value {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(problem(
                    format!("`{name}` must be a number, got {}", other.type_str()),
                    format!("write {name} = <number>"),
                ))
            }
        };
        if !x.is_finite() {
            return Err(problem(
                format!("`{name}` must be finite, got {x}"),
                "give a finite number",
            ));
        }
        Ok(Some(x))
    }

    /// A parameter in the key's unit, converted to SI.
    fn si(&self, name: &str) -> Result<Option<f64>, Problem> {
        Ok(self.number(name)?.map(|x| x * self.to_si))
    }

    fn required_si(&self, name: &str, dist: &str) -> Result<f64, Problem> {
        self.si(name)?.ok_or_else(|| {
            problem(
                format!("`{dist}` needs `{name}`"),
                format!("add {name} = <value> to the distribution"),
            )
        })
    }

    fn only(&self, dist: &str, allowed: &[&str]) -> Result<(), Problem> {
        for name in self.table.keys() {
            let known = name == "dist" || name == "unit" || PARAMETERS.contains(&name.as_str());
            if !known {
                return Err(problem(
                    format!("unknown parameter `{name}`"),
                    format!("a `{dist}` takes {}", allowed.join(", ")),
                ));
            }
            if name != "dist" && name != "unit" && !allowed.contains(&name.as_str()) {
                return Err(problem(
                    format!("`{dist}` takes no `{name}`"),
                    format!("remove it; a `{dist}` takes {}", allowed.join(", ")),
                ));
            }
        }
        Ok(())
    }
}

fn center_or(value: Option<f64>, center: Option<f64>, name: &str) -> Result<f64, Problem> {
    value.or(center).ok_or_else(|| {
        problem(
            "the case gives no value for this key to centre the distribution on",
            format!("give `{name}` in the distribution, or set the key in the case"),
        )
    })
}

fn positive(name: &str, x: f64) -> Result<f64, Problem> {
    match x > 0.0 {
        true => Ok(x),
        false => Err(problem(
            format!("`{name}` must be > 0, got {x}"),
            format!("give a positive {name}"),
        )),
    }
}

fn ordered(low: f64, high: f64) -> Result<(), Problem> {
    match low < high {
        true => Ok(()),
        false => Err(problem(
            format!("low ({low}) must be below high ({high})"),
            "swap or correct low and high",
        )),
    }
}

impl Distribution {
    /// Parses one `[uncertainty]` entry. `center` is the case's value of the key (the default
    /// mean, mode or median); `to_si` converts the entry's `unit` to the key's SI unit.
    ///
    /// # Errors
    ///
    /// The problem (key, what is wrong, how to fix it) when the table names no known distribution
    /// or its parameters are missing or out of range.
    pub fn parse(table: &toml::Table, center: Option<f64>, to_si: f64) -> Result<Self, Problem> {
        let entry = Entry { table, to_si };
        let dist =
            match table.get("dist") {
                Some(toml::Value::String(s)) => s.as_str(),
                Some(_) => {
                    return Err(problem(
                        "`dist` must be a string",
                        "write dist = \"normal\"",
                    ))
                }
                None => return Err(problem(
                    "missing `dist`",
                    "add dist = \"normal\", \"uniform\", \"triangular\", \"lognormal\" or \"list\"",
                )),
            };
        match dist {
            "normal" => Distribution::parse_normal(&entry, center),
            "uniform" => {
                entry.only(dist, &["low", "high"])?;
                let low = entry.required_si("low", dist)?;
                let high = entry.required_si("high", dist)?;
                ordered(low, high)?;
                Ok(Distribution::Uniform { low, high })
            }
            "triangular" => Distribution::parse_triangular(&entry, center),
            "lognormal" => Distribution::parse_lognormal(&entry, center),
            "list" => Distribution::parse_list(&entry),
            other => Err(problem(
                format!("unknown dist `{other}`"),
                "use \"normal\", \"uniform\", \"triangular\", \"lognormal\" or \"list\"",
            )),
        }
    }

    /// A `normal`: mean (or the case's value), `sd` or `rel_sd`, optional truncation.
    fn parse_normal(entry: &Entry, center: Option<f64>) -> Result<Self, Problem> {
        entry.only("normal", &["mean", "sd", "rel_sd", "low", "high"])?;
        let mean = center_or(entry.si("mean")?, center, "mean")?;
        let sd = match (entry.si("sd")?, entry.number("rel_sd")?) {
            (Some(sd), None) => sd,
            (None, Some(rel)) => positive("rel_sd", rel)? * mean.abs(),
            _ => {
                return Err(problem(
                    "a `normal` needs exactly one of `sd` and `rel_sd`",
                    "give sd (in the key's unit) or rel_sd (a fraction of the mean)",
                ))
            }
        };
        let sd = positive("sd", sd)?;
        let low = entry.si("low")?.unwrap_or(f64::NEG_INFINITY);
        let high = entry.si("high")?.unwrap_or(f64::INFINITY);
        ordered(low, high)?;
        let d = Distribution::Normal {
            mean,
            sd,
            low,
            high,
        };
        d.check_mass()?;
        Ok(d)
    }

    /// A `triangular`: low, high and a mode (or the case's value) between them.
    fn parse_triangular(entry: &Entry, center: Option<f64>) -> Result<Self, Problem> {
        let dist = "triangular";
        entry.only(dist, &["low", "mode", "high"])?;
        let low = entry.required_si("low", dist)?;
        let high = entry.required_si("high", dist)?;
        ordered(low, high)?;
        let mode = center_or(entry.si("mode")?, center, "mode")?;
        if !(low..=high).contains(&mode) {
            return Err(problem(
                format!("mode {mode} lies outside [low, high] = [{low}, {high}]"),
                "give a mode between low and high",
            ));
        }
        Ok(Distribution::Triangular { low, mode, high })
    }

    /// A `lognormal`: a positive median (or the case's value), the log's `sd`, optional
    /// truncation at or above zero.
    fn parse_lognormal(entry: &Entry, center: Option<f64>) -> Result<Self, Problem> {
        entry.only("lognormal", &["median", "sd", "low", "high"])?;
        let median = positive("median", center_or(entry.si("median")?, center, "median")?)?;
        let sd = entry.number("sd")?.ok_or_else(|| {
            problem(
                "a `lognormal` needs `sd`",
                "add sd = <standard deviation of the natural log>, e.g. 0.1 for about 10 %",
            )
        })?;
        let sd = positive("sd", sd)?;
        let low = entry.si("low")?.unwrap_or(0.0);
        if low < 0.0 {
            return Err(problem(
                format!("a lognormal is positive; low = {low}"),
                "give low ≥ 0",
            ));
        }
        let high = entry.si("high")?.unwrap_or(f64::INFINITY);
        ordered(low, high)?;
        let d = Distribution::Lognormal {
            median,
            sd,
            low,
            high,
        };
        d.check_mass()?;
        Ok(d)
    }

    /// A `list`: a non-empty array of finite values.
    fn parse_list(entry: &Entry) -> Result<Self, Problem> {
        entry.only("list", &["values"])?;
        let values = match entry.table.get("values") {
            Some(toml::Value::Array(items)) if !items.is_empty() => items
                .iter()
                .map(|v| match v {
                    toml::Value::Float(x) if x.is_finite() => Ok(*x * entry.to_si),
                    toml::Value::Integer(i) => Ok(*i as f64 * entry.to_si),
                    _ => Err(problem(
                        "`values` must hold finite numbers only",
                        "write values = [1.0, 2.0, ...]",
                    )),
                })
                .collect::<Result<Vec<f64>, Problem>>()?,
            _ => {
                return Err(problem(
                    "a `list` needs a non-empty `values` array",
                    "write values = [1.0, 2.0, ...]",
                ))
            }
        };
        Ok(Distribution::List { values })
    }

    /// Truncation must leave some probability.
    fn check_mass(&self) -> Result<(), Problem> {
        let (u0, u1) = self.truncation();
        match u1 - u0 > 1e-12 {
            true => Ok(()),
            false => Err(problem(
                "the truncation [low, high] leaves no probability",
                "widen low/high so that they include values the distribution takes",
            )),
        }
    }

    /// The standard-normal CDF values of the truncation ends (0, 1 when untruncated).
    fn truncation(&self) -> (f64, f64) {
        match *self {
            Distribution::Normal {
                mean,
                sd,
                low,
                high,
            } => (
                normal::cdf((low - mean) / sd),
                normal::cdf((high - mean) / sd),
            ),
            Distribution::Lognormal {
                median,
                sd,
                low,
                high,
            } => (
                match low > 0.0 {
                    true => normal::cdf((low / median).ln() / sd),
                    false => 0.0,
                },
                normal::cdf((high / median).ln() / sd),
            ),
            _ => (0.0, 1.0),
        }
    }

    /// The value at probability `u` in (0, 1) (the inverse CDF).
    pub fn quantile(&self, u: f64) -> f64 {
        match self {
            Distribution::Normal { mean, sd, .. } => {
                let (u0, u1) = self.truncation();
                mean + sd * normal::quantile(u0 + u * (u1 - u0))
            }
            Distribution::Lognormal { median, sd, .. } => {
                let (u0, u1) = self.truncation();
                median * (sd * normal::quantile(u0 + u * (u1 - u0))).exp()
            }
            Distribution::Uniform { low, high } => low + u * (high - low),
            Distribution::Triangular { low, mode, high } => {
                let (a, c, b) = (*low, *mode, *high);
                let at_mode = (c - a) / (b - a);
                if u < at_mode {
                    a + (u * (b - a) * (c - a)).sqrt()
                } else {
                    b - ((1.0 - u) * (b - a) * (b - c)).sqrt()
                }
            }
            Distribution::List { values } => {
                let i = ((u * values.len() as f64) as usize).min(values.len() - 1);
                values[i]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str, center: Option<f64>) -> Result<Distribution, Problem> {
        let table: toml::Table = toml::from_str(text).unwrap();
        Distribution::parse(&table, center, 1.0)
    }

    #[test]
    fn quantiles_follow_each_definition() {
        let n = parse("dist = \"normal\"\nsd = 2.0", Some(10.0)).unwrap();
        assert!((n.quantile(0.5) - 10.0).abs() < 1e-12);
        assert!((n.quantile(normal::cdf(1.0)) - 12.0).abs() < 1e-9);
        let t = parse("dist = \"normal\"\nsd = 1.0\nlow = 0.0", Some(0.0)).unwrap();
        assert!(t.quantile(1e-9) >= 0.0);
        assert!((t.quantile(0.5) - normal::quantile(0.75)).abs() < 1e-9);
        let l = parse("dist = \"lognormal\"\nsd = 0.1", Some(2.0)).unwrap();
        assert!((l.quantile(0.5) - 2.0).abs() < 1e-12);
        let tri = parse("dist = \"triangular\"\nlow = 0.0\nhigh = 2.0", Some(1.0)).unwrap();
        assert!((tri.quantile(0.5) - 1.0).abs() < 1e-12);
        assert!((tri.quantile(0.125) - 0.5).abs() < 1e-12);
        let list = parse("dist = \"list\"\nvalues = [1, 2, 3]", None).unwrap();
        assert_eq!([0.1, 0.4, 0.9].map(|u| list.quantile(u)), [1.0, 2.0, 3.0]);
    }

    #[test]
    fn bad_parameters_are_named() {
        assert!(parse("dist = \"normal\"", Some(1.0))
            .unwrap_err()
            .problem
            .contains("sd"));
        assert!(parse("dist = \"gauss\"\nsd = 1.0", Some(1.0))
            .unwrap_err()
            .problem
            .contains("gauss"));
        assert!(parse("dist = \"uniform\"\nlow = 2.0\nhigh = 1.0", None)
            .unwrap_err()
            .problem
            .contains("below"));
        assert!(parse("dist = \"normal\"\nsd = 1.0\nspread = 2", Some(1.0))
            .unwrap_err()
            .problem
            .contains("spread"));
        assert!(parse("dist = \"normal\"\nsd = 1.0", None)
            .unwrap_err()
            .fix
            .contains("mean"));
    }
}
