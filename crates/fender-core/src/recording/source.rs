//! Source channels of multi-channel test files (EV5, ISO-MME) and how a case's
//! `[recording.channels]` mapping turns them into interchange channels.

use super::{ChannelMap, Combine};
use crate::error::{InputError, Result};
use crate::recording::unit_conversion::{interchange_unit, to_si};
use std::path::{Path, PathBuf};

/// One channel as a test file's header declares it.
#[derive(Debug, Clone)]
pub struct SourceChannel {
    /// Channel number (EV5 curve number; position in an MME channel list).
    pub number: u32,
    /// Human description (EV5 comment field; MME channel name).
    pub description: String,
    /// Machine code, when the format has one (ISO-MME channel code); empty otherwise.
    pub code: String,
    /// The unit as the file writes it.
    pub unit: String,
    /// Where the unit is declared: file, and a location naming line and field.
    pub unit_at: (PathBuf, String),
    /// The first and last valid sample numbers the header declares (EV5 fields 15 and 16;
    /// sample 0 is time zero), when both are integers: a channel may stop holding valid data
    /// early. `None` when the format declares none.
    pub valid_samples: Option<(i64, i64)>,
}

/// A channel's samples on its own time base, in the file's unit.
#[derive(Debug, Clone)]
pub struct SampledChannel {
    /// Time of the first sample on the file's clock, s.
    pub start_s: f64,
    /// Sampling interval, s.
    pub dt_s: f64,
    /// The samples.
    pub values: Vec<f64>,
    /// The data file the samples came from.
    pub file: PathBuf,
}

impl SampledChannel {
    /// True when this channel has `len` samples every `dt_s` from `start_s` (to a hundredth of
    /// a sample in time, a millionth in interval).
    fn on_base(&self, start_s: f64, dt_s: f64, len: usize) -> bool {
        self.values.len() == len
            && (self.start_s - start_s).abs() <= 0.01 * dt_s
            && (self.dt_s - dt_s).abs() <= 1e-6 * dt_s
    }

    /// Time of the last sample, s.
    fn end_s(&self) -> f64 {
        self.start_s + (self.values.len().max(1) - 1) as f64 * self.dt_s
    }
}

/// Data-quality figures of one source channel, for the checks.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SourceStats {
    /// `number: description` of the channel.
    pub label: String,
    /// Longest run of identical consecutive samples, as a fraction of the record.
    pub longest_flat_fraction: f64,
    /// Fraction of samples equal to the channel's maximum or minimum (a clipped channel sits
    /// at its extreme for many samples).
    pub at_extreme_fraction: f64,
}

impl SourceStats {
    /// Figures of `values` for the channel called `label`.
    pub fn of(label: String, values: &[f64]) -> Self {
        let n = values.len().max(1) as f64;
        let mut longest = 0usize;
        let mut run = 0usize;
        for (i, v) in values.iter().enumerate() {
            run = if i > 0 && *v == values[i - 1] {
                run + 1
            } else {
                1
            };
            longest = longest.max(run);
        }
        let max = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let min = values.iter().cloned().fold(f64::INFINITY, f64::min);
        let at_max = values.iter().filter(|v| **v == max).count();
        let at_min = values.iter().filter(|v| **v == min).count();
        SourceStats {
            label,
            longest_flat_fraction: longest as f64 / n,
            at_extreme_fraction: at_max.max(at_min) as f64 / n,
        }
    }
}

/// True when `text` matches `pattern` in full, ignoring case; `*` matches any run of characters.
pub fn matches_pattern(pattern: &str, text: &str) -> bool {
    let p: Vec<char> = pattern.to_uppercase().chars().collect();
    let t: Vec<char> = text.trim().to_uppercase().chars().collect();
    let (mut pi, mut ti) = (0, 0);
    let (mut star, mut mark) = (None, 0);
    while ti < t.len() {
        if pi < p.len() && p[pi] != '*' && p[pi] == t[ti] {
            pi += 1;
            ti += 1;
        } else if pi < p.len() && p[pi] == '*' {
            star = Some(pi);
            mark = ti;
            pi += 1;
        } else if let Some(s) = star {
            pi = s + 1;
            mark += 1;
            ti = mark;
        } else {
            return false;
        }
    }
    p[pi..].iter().all(|c| *c == '*')
}

/// The indices into `channels` that `map` (the case key `key`) selects.
pub fn select(
    case_file: &Path,
    key: &str,
    map: &ChannelMap,
    channels: &[SourceChannel],
) -> Result<Vec<usize>> {
    let chosen: Vec<usize> = if let Some(pattern) = &map.description {
        channels
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                matches_pattern(pattern, &c.description)
                    || (!c.code.is_empty() && matches_pattern(pattern, &c.code))
            })
            .map(|(i, _)| i)
            .collect()
    } else {
        let mut chosen = Vec::new();
        for n in &map.numbers {
            let i = channels
                .iter()
                .position(|c| c.number == *n)
                .ok_or_else(|| {
                    InputError::at(
                        case_file,
                        format!("{key}.numbers"),
                        format!("the recording has no channel {n}"),
                        "use a channel number from the recording's header",
                    )
                })?;
            chosen.push(i);
        }
        chosen
    };
    if chosen.is_empty() {
        return Err(InputError::at(
            case_file,
            format!("{key}.description"),
            format!(
                "no channel's description matches `{}`",
                map.description.as_deref().unwrap_or("")
            ),
            "check the pattern against the header's descriptions; `*` matches any text",
        )
        .into());
    }
    if chosen.len() > 1 && map.combine.is_none() {
        return Err(InputError::at(
            case_file,
            format!("{key}.combine"),
            format!(
                "{} channels are selected but not how to combine them",
                chosen.len()
            ),
            "set combine = \"sum\" (load cells) or \"mean\" (accelerometers)",
        )
        .into());
    }
    Ok(chosen)
}

/// Combines the selected source channels into interchange channel `name`, all on one time base
/// ([`common_time_base`]): converts each to SI, checks that the SI unit is the channel's, then
/// sums or averages and applies the scale. Returns the time base and values.
pub fn combine(
    key: &str,
    name: &str,
    map: &ChannelMap,
    sources: &[(&SourceChannel, &SampledChannel)],
) -> Result<(f64, f64, Vec<f64>)> {
    let want = interchange_unit(name).unwrap_or("");
    let (_, first) = sources[0];
    let mut out = vec![0.0; first.values.len()];
    for (meta, data) in sources {
        let conversion = to_si(&meta.unit).ok_or_else(|| {
            InputError::at(
                &meta.unit_at.0,
                meta.unit_at.1.clone(),
                format!("unknown unit `{}`", meta.unit),
                "fender knows G'S, g, m/s^2, NWT, N, kN, MM, mm, m, ...; convert the channel or report the unit",
            )
        })?;
        if conversion.si_unit != want {
            return Err(InputError::at(
                &meta.unit_at.0,
                meta.unit_at.1.clone(),
                format!(
                    "channel {} is in `{}` ({}), but {name} needs {want}",
                    meta.number, meta.unit, conversion.si_unit
                ),
                format!("map a {want} channel to {name} in the case's {key}"),
            )
            .into());
        }
        debug_assert!(
            data.on_base(first.start_s, first.dt_s, first.values.len()),
            "assemble puts every source on one time base first"
        );
        for (o, v) in out.iter_mut().zip(&data.values) {
            *o += v * conversion.factor;
        }
    }
    let divisor = match map.combine {
        Some(Combine::Mean) => sources.len() as f64,
        _ => 1.0,
    };
    let factor = map.scale / divisor;
    for o in &mut out {
        *o *= factor;
    }
    let range = crate::limits::of_channel(name);
    if let Some((i, problem)) = out
        .iter()
        .enumerate()
        .find_map(|(i, v)| range.check(*v).err().map(|p| (i, p)))
    {
        return Err(InputError::at(
            &first.file,
            format!("sample {} (as {name}, in SI units)", i + 1),
            format!("the value {problem}"),
            format!("check the channel's unit and the scale in the case's {key}"),
        )
        .into());
    }
    Ok((first.start_s, first.dt_s, out))
}

/// The span, on the file's clock (s), over which `meta`'s header declares `data` valid, when
/// that is narrower than its record. The samples outside it are then set to the nearest valid
/// one, so that no filter rings on whatever the sensor wrote there. An error when no sample of
/// the record is declared valid.
pub fn hold_outside_validity(
    meta: &SourceChannel,
    data: &mut SampledChannel,
    label: &str,
) -> Result<Option<[f64; 2]>> {
    let Some((first, last)) = meta.valid_samples else {
        return Ok(None);
    };
    let len = data.values.len() as i64;
    let origin = (data.start_s / data.dt_s).round() as i64;
    let (a, b) = ((first - origin).max(0), (last - origin).min(len - 1));
    if a > b {
        return Err(InputError::at(
            &meta.unit_at.0,
            format!("channel {label}, fields 15-16"),
            format!(
                "the header declares samples {first} to {last} valid, none of the {len} recorded (from sample {origin})"
            ),
            "leave the channel out of the case's mapping",
        )
        .into());
    }
    if a == 0 && b == len - 1 {
        return Ok(None);
    }
    let (a, b) = (a as usize, b as usize);
    let (held_before, held_after) = (data.values[a], data.values[b]);
    data.values[..a].fill(held_before);
    data.values[b + 1..].fill(held_after);
    let time = |k: usize| data.start_s + k as f64 * data.dt_s;
    Ok(Some([time(a), time(b)]))
}

/// Puts the channels of a multi-file test on one time base when they were sampled on several
/// (two data recorders, one in each vehicle, at other rates or with other pre-trigger records):
/// the finest interval among them, over the span every one of them covers, starting on a sample
/// of the finest channel. A channel off that base is linearly interpolated onto it (none is
/// decimated, so nothing aliases; the comparison band, CFC 60, lies far below any recorder's
/// Nyquist frequency); one on it is only trimmed. Returns a warning for each channel changed;
/// channels that already share one base are left untouched. `label` names channel `i`.
pub fn common_time_base(
    data: &mut [(usize, SampledChannel)],
    label: impl Fn(usize) -> String,
) -> Result<Vec<String>> {
    let Some(((_, first), rest)) = data.split_first() else {
        return Ok(Vec::new());
    };
    if rest
        .iter()
        .all(|(_, d)| d.on_base(first.start_s, first.dt_s, first.values.len()))
    {
        return Ok(Vec::new());
    }
    let finest = data
        .iter()
        .map(|(_, d)| d)
        .min_by(|a, b| a.dt_s.total_cmp(&b.dt_s))
        .expect("at least one channel");
    let dt = finest.dt_s;
    let latest_start = data.iter().map(|(_, d)| d.start_s).fold(f64::MIN, f64::max);
    let earliest_end = data.iter().map(|(_, d)| d.end_s()).fold(f64::MAX, f64::min);
    let start = finest.start_s + ((latest_start - finest.start_s) / dt - 1e-6).ceil() * dt;
    if earliest_end - start < dt {
        let spans: Vec<String> = data
            .iter()
            .map(|(i, d)| format!("{} {:.4} to {:.4} s", label(*i), d.start_s, d.end_s()))
            .collect();
        return Err(InputError::new(
            &first.file,
            format!(
                "the mapped channels share no span of time: {}",
                spans.join(", ")
            ),
            "map channels recorded over the same crash",
        )
        .into());
    }
    let n = ((earliest_end - start) / dt + 1e-6).floor() as usize + 1;
    let mut warnings = Vec::new();
    for (i, d) in data.iter_mut() {
        if d.on_base(start, dt, n) {
            continue;
        }
        let before = format!(
            "{:.0} Hz, {:.4} to {:.4} s",
            1.0 / d.dt_s,
            d.start_s,
            d.end_s()
        );
        let last = d.values.len() - 1;
        let values = (0..n)
            .map(|k| {
                let p = ((start + k as f64 * dt - d.start_s) / d.dt_s).max(0.0);
                let j = (p.floor() as usize).min(last);
                let frac = p - j as f64;
                if frac < 1e-6 || j == last {
                    d.values[j]
                } else if frac > 1.0 - 1e-6 {
                    d.values[j + 1]
                } else {
                    d.values[j] + frac * (d.values[j + 1] - d.values[j])
                }
            })
            .collect();
        let interpolated = ((d.dt_s - dt).abs() > 1e-6 * dt)
            || (((start - d.start_s) / d.dt_s).fract().abs() > 1e-6);
        d.values = values;
        d.start_s = start;
        d.dt_s = dt;
        warnings.push(format!(
            "{}: channel {} was sampled otherwise than the others ({before}); it is {} the common time base, {:.0} Hz from {:.4} to {:.4} s",
            d.file.display(),
            label(*i),
            if interpolated { "interpolated linearly onto" } else { "trimmed to" },
            1.0 / dt,
            start,
            d.end_s()
        ));
    }
    Ok(warnings)
}

/// The one sampling rule of every recording reader: refuses a time base (a recording's, or one
/// channel's of a multi-file test before the channels are put on a common base) whose sampling
/// interval `dt_s` or first-sample time `start_s` lies outside its physical range
/// ([`crate::limits::RECORDING_DT_S`], [`crate::limits::TIME_S`]), naming `file`.
pub fn check_time_base(file: &Path, start_s: f64, dt_s: f64) -> Result<()> {
    for (what, value, range) in [
        ("sampling interval", dt_s, crate::limits::RECORDING_DT_S),
        ("time of the first sample", start_s, crate::limits::TIME_S),
    ] {
        if let Err(problem) = range.check(value) {
            return Err(InputError::at(
                file,
                "time base",
                format!("the {what} {problem}"),
                "check the time column or header (seconds)",
            )
            .into());
        }
    }
    Ok(())
}

/// Removes the channels of `trace` that hold one value throughout (a dead or unconnected
/// sensor: no crash leaves a measured quantity exactly constant) and returns a warning for each,
/// naming `file`. It is an error when no channel is left.
pub fn drop_constant_channels(trace: &mut crate::trace::Trace, file: &Path) -> Result<Vec<String>> {
    let mut warnings = Vec::new();
    trace.channels.retain(|c| {
        let constant = c
            .values
            .first()
            .is_some_and(|v0| c.values.iter().all(|v| v == v0));
        if constant {
            warnings.push(format!(
                "{}: channel {} is {} in every one of its {} samples; it carries no measurement \
                 and is ignored (check the sensor, or remove the channel)",
                file.display(),
                c.name,
                c.values[0],
                c.values.len()
            ));
        }
        !constant
    });
    if trace.channels.is_empty() {
        return Err(InputError::new(
            file,
            "every channel is constant: the recording carries no measurement",
            "give a recording of the crash",
        )
        .into());
    }
    Ok(warnings)
}

#[cfg(test)]
mod tests {
    use super::matches_pattern;

    #[test]
    fn patterns_match_whole_descriptions_ignoring_case() {
        assert!(matches_pattern("BARRIER *Fx", "BARRIER K-01 Fx"));
        assert!(matches_pattern(
            "* rear seat crossmember x",
            "LEFT REAR SEAT CROSSMEMBER X"
        ));
        assert!(!matches_pattern(
            "* REAR SEAT CROSSMEMBER X",
            "LEFT REAR SEAT CROSSMEMBER XR"
        ));
        assert!(!matches_pattern("BARRIER *Fx", "BARRIER K-01 My"));
        assert!(matches_pattern("*", "anything"));
    }
}
