//! Reader for ISO 13499 (ISO-MME) tests: the `.mme` file, the `Channel/` folder with its `.chn`
//! channel list, and one data file per channel (`<stem>.001`, ...) whose `Name :value` header
//! gives the channel's name, code, unit, time of first sample and sampling interval, followed by
//! one value per line.

use crate::error::{parse_finite, Error, InputError, Result};
use crate::inputs::Inputs;
use crate::recording::source::{SampledChannel, SourceChannel};
use std::path::{Path, PathBuf};

/// An MME test's channel list.
#[derive(Debug, Clone)]
pub struct MmeTest {
    /// The `.mme` file.
    pub path: PathBuf,
    /// The `.chn` channel list.
    pub chn: PathBuf,
    /// The channels, numbered as in the `.chn` list.
    pub channels: Vec<SourceChannel>,
    /// The data file of each channel, in the same order.
    pub files: Vec<PathBuf>,
}

/// Splits an MME `Name :value` line into its trimmed name and value.
fn key_value(line: &str) -> Option<(&str, &str)> {
    let (k, v) = line.split_once(':')?;
    Some((k.trim(), v.trim()))
}

/// Finds `name` in `dir`, ignoring case (MME files are often written on case-blind systems).
fn find_ignoring_case(dir: &Path, name: &str) -> Option<PathBuf> {
    let exact = dir.join(name);
    if exact.exists() {
        return Some(exact);
    }
    std::fs::read_dir(dir)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .find(|p| {
            p.file_name()
                .map(|f| f.to_string_lossy().eq_ignore_ascii_case(name))
                .unwrap_or(false)
        })
}

/// One `Name of channel NNN :CODE / NAME` line of a `.chn` list.
#[derive(Debug, Clone, PartialEq)]
pub struct ListedChannel {
    /// The channel number NNN.
    pub number: u32,
    /// The ISO channel code.
    pub code: String,
    /// The channel name (may be empty).
    pub name: String,
    /// Where the line is (`line N, field ...`), for messages.
    pub location: String,
}

/// Parses the text of a `.chn` channel list; `chn` names the file in messages.
///
/// # Errors
///
/// An input error naming the line of a malformed channel list entry.
pub fn parse_channel_list(chn: &Path, text: &str) -> Result<Vec<ListedChannel>> {
    let mut listed = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let Some((key, value)) = key_value(line) else {
            continue;
        };
        let Some(number) = key.strip_prefix("Name of channel").map(str::trim) else {
            continue;
        };
        let location = format!("line {}, field `{key}`", index + 1);
        let number: u32 = number.parse().map_err(|_| {
            InputError::at(
                chn,
                location.clone(),
                format!("`{number}` is not a channel number"),
                "write it as 001, 002, ...",
            )
        })?;
        let (code, name) = match value.split_once(" / ") {
            Some((c, n)) => (c.trim().to_string(), n.trim().to_string()),
            None => (value.to_string(), String::new()),
        };
        listed.push(ListedChannel {
            number,
            code,
            name,
            location,
        });
    }
    Ok(listed)
}

/// Reads the `.mme` file's channel list and every channel's header (not yet the samples).
///
/// # Errors
///
/// An input error when the `.mme` file, its `Channel` folder, its channel list or a listed
/// channel file is missing or malformed.
pub fn read_test(inputs: &Inputs, path: &Path) -> Result<MmeTest> {
    inputs.read_text(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let channel_dir = find_ignoring_case(dir, "Channel").ok_or_else(|| {
        InputError::new(
            path,
            "no `Channel` folder beside the .mme file",
            "keep the test's folder structure as written",
        )
    })?;
    let chn = find_ignoring_case(&channel_dir, &format!("{stem}.chn")).ok_or_else(|| {
        InputError::new(
            path,
            format!("no channel list {stem}.chn in {}", channel_dir.display()),
            "keep the test's folder structure as written",
        )
    })?;
    let text = inputs.read_text(&chn)?;
    let mut channels = Vec::new();
    let mut files = Vec::new();
    for listed in parse_channel_list(&chn, &text)? {
        let file = find_ignoring_case(&channel_dir, &format!("{stem}.{:03}", listed.number))
            .ok_or_else(|| -> Error {
                InputError::at(
                    &chn,
                    listed.location.clone(),
                    format!(
                        "channel file {} not found",
                        channel_dir
                            .join(format!("{stem}.{:03}", listed.number))
                            .display()
                    ),
                    "keep every channel file in the Channel folder, or map a channel that exists",
                )
                .into()
            })?;
        channels.push(SourceChannel {
            number: listed.number,
            description: listed.name,
            code: listed.code,
            unit: String::new(),
            unit_at: (file.clone(), String::new()),
            valid_samples: None,
        });
        files.push(file);
    }
    if channels.is_empty() {
        return Err(InputError::new(
            &chn,
            "no `Name of channel NNN` lines",
            "list the test's channels",
        )
        .into());
    }
    for (channel, file) in channels.iter_mut().zip(&files) {
        let header = inputs.read_text(file)?;
        for (index, line) in header.lines().enumerate() {
            let Some((key, value)) = key_value(line) else {
                break;
            };
            match key {
                "Unit" => {
                    channel.unit = value.to_string();
                    channel.unit_at.1 = format!("line {}, field `Unit`", index + 1);
                }
                "Name of the channel" if channel.description.is_empty() => {
                    channel.description = value.to_string()
                }
                "Channel code" if channel.code.is_empty() => channel.code = value.to_string(),
                _ => {}
            }
        }
        if channel.unit_at.1.is_empty() {
            return Err(InputError::at(
                file,
                "header, field `Unit`",
                "missing",
                "give the channel's unit",
            )
            .into());
        }
    }
    Ok(MmeTest {
        path: path.to_path_buf(),
        chn,
        channels,
        files,
    })
}

/// Reads the samples of channel file `file`.
///
/// # Errors
///
/// An input error when the channel file is missing, or as [`parse_channel`].
pub fn read_channel(inputs: &Inputs, file: &Path) -> Result<SampledChannel> {
    let text = inputs.read_text(file)?;
    parse_channel(file, &text)
}

/// Parses a channel data file; `file` is used in messages.
///
/// # Errors
///
/// An input error naming the line of a malformed header entry or sample.
pub fn parse_channel(file: &Path, text: &str) -> Result<SampledChannel> {
    let mut start_s = None;
    let mut dt_s = None;
    let mut count = None;
    let mut values = Vec::new();
    let header_value = |line: usize, key: &str, value: &str| -> Result<f64> {
        parse_finite(
            file,
            value,
            || format!("line {line}, field `{key}`"),
            "fender reads channels with an implicit time base: give a number of seconds",
        )
    };
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            continue;
        }
        if let Some((key, value)) = key_value(trimmed) {
            match key {
                "Time of first sample" => start_s = Some(header_value(line, key, value)?),
                "Sampling interval" => dt_s = Some(header_value(line, key, value)?),
                "Number of samples" => {
                    count = Some((line, header_value(line, key, value)? as usize))
                }
                _ => {}
            }
            continue;
        }
        values.push(parse_finite(
            file,
            trimmed,
            || format!("line {line}, field `value`"),
            "remove or repair the sample; fender does not fill gaps",
        )?);
    }
    let missing = |key: &str| -> Error {
        InputError::at(
            file,
            format!("header, field `{key}`"),
            "missing",
            "give it in seconds",
        )
        .into()
    };
    let start_s = start_s.ok_or_else(|| missing("Time of first sample"))?;
    let dt_s = dt_s.ok_or_else(|| missing("Sampling interval"))?;
    if dt_s.is_nan() || dt_s <= 0.0 {
        return Err(InputError::at(
            file,
            "header, field `Sampling interval`",
            "must be > 0",
            "give it in seconds",
        )
        .into());
    }
    if let Some((line, n)) = count {
        if n != values.len() {
            return Err(InputError::at(
                file,
                format!("line {line}, field `Number of samples`"),
                format!("declares {n} samples, the file holds {}", values.len()),
                "the file is truncated or its header is wrong",
            )
            .into());
        }
    }
    Ok(SampledChannel {
        start_s,
        dt_s,
        values,
        file: file.to_path_buf(),
    })
}
