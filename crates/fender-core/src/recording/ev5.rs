//! Reader for NHTSA's ASCII EV5 tests: a `.EV5` header of pipe-separated sections (TEST,
//! VEHICLE, BARRIER, OCCUPANT, RESTRAINT, INSTRUMENTATION) and one `.NNN` file per channel, each
//! line `time<TAB>value` in seconds and the header's unit.

use crate::error::{parse_finite, Error, InputError, Result};
use crate::inputs::Inputs;
use crate::recording::source::{SampledChannel, SourceChannel};
use crate::recording::uniform_time_base;
use crate::recording::RecordingSpec;
use std::path::{Path, PathBuf};

/// Number of fields of an EV5 INSTRUMENTATION line.
const INSTRUMENTATION_FIELDS: usize = 20;
/// 1-based field positions used from an INSTRUMENTATION line.
const F_VEHICLE: usize = 1;
const F_CURVE: usize = 2;
const F_UNIT: usize = 8;
const F_DESCRIPTION: usize = 20;
const F_FIRST_SAMPLE: usize = 15;
const F_LAST_SAMPLE: usize = 16;
/// 1-based field positions used from the TEST and VEHICLE lines.
const F_TEST_CLOSING_SPEED: usize = 15;
const F_VEHICLE_TEST_WEIGHT: usize = 11;
const F_VEHICLE_LENGTH: usize = 14;
const F_VEHICLE_SPEED: usize = 42;

/// One vehicle of the VEHICLE section.
#[derive(Debug, Clone, PartialEq)]
pub struct Ev5Vehicle {
    /// Vehicle number (1, 2, ...).
    pub number: u32,
    /// Test weight, kg (field 11).
    pub test_mass_kg: f64,
    /// Impact speed, m/s (field 42, km/h in the file).
    pub speed_mps: f64,
    /// Overall length, m (field 14, mm in the file); `None` when the field is 0 (NHTSA's
    /// "unknown") or outside 1–30 m.
    pub length_m: Option<f64>,
}

/// The parts of an EV5 header that fender uses.
#[derive(Debug, Clone)]
pub struct Ev5Header {
    /// The header file.
    pub path: PathBuf,
    /// Test title (TEST field 2).
    pub title: String,
    /// Closing speed, m/s (TEST field 15, km/h in the file).
    pub closing_speed_mps: f64,
    /// The vehicles.
    pub vehicles: Vec<Ev5Vehicle>,
    /// The channels of the INSTRUMENTATION section.
    pub channels: Vec<Ev5Channel>,
}

/// One INSTRUMENTATION line.
#[derive(Debug, Clone)]
pub struct Ev5Channel {
    /// Vehicle number; 0 is the barrier.
    pub vehicle: u32,
    /// Sensor type (AC accelerometer, LC load cell, DS displacement, ...).
    pub sensor_type: String,
    /// Sensor attachment / location code (FLLR, ENGN, LC0115, ...).
    pub location: String,
    /// Axis (XG global x, XL local x, ...).
    pub axis: String,
    /// Occupant number for a dummy channel (field 4); `NA` for the vehicle structure.
    pub occupant: String,
    /// The generic description used for selection (with the valid samples, fields 15 and 16).
    pub source: SourceChannel,
}

/// Reads and parses an EV5 header file.
///
/// # Errors
///
/// An input error when the header file is missing, or as [`parse_header`].
pub fn read_header(inputs: &Inputs, path: &Path) -> Result<Ev5Header> {
    let text = inputs.read_text(path)?;
    parse_header(path, &text)
}

fn field_error(
    path: &Path,
    line: usize,
    field: usize,
    name: &str,
    problem: String,
    fix: &str,
) -> Error {
    InputError::at(
        path,
        format!("line {line}, field {field} ({name})"),
        problem,
        fix,
    )
    .into()
}

fn number(path: &Path, line: usize, fields: &[&str], field: usize, name: &str) -> Result<f64> {
    let text = fields.get(field - 1).map(|s| s.trim()).unwrap_or("");
    parse_finite(
        path,
        text,
        || format!("line {line}, field {field} ({name})"),
        "the EV5 header is damaged; compare it with the NHTSA original",
    )
}

/// Parses EV5 header text; `path` is used in messages and to find the channel files.
///
/// # Errors
///
/// An input error naming the line and field of a damaged header, or when it has no
/// INSTRUMENTATION section with channel lines.
pub fn parse_header(path: &Path, text: &str) -> Result<Ev5Header> {
    let mut section = String::new();
    let mut header = Ev5Header {
        path: path.to_path_buf(),
        title: String::new(),
        closing_speed_mps: f64::NAN,
        vehicles: Vec::new(),
        channels: Vec::new(),
    };
    let kmh = 1.0 / 3.6;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        if trimmed.starts_with("-----") {
            section = trimmed.trim_matches(|c| c == '-' || c == ' ').to_string();
            continue;
        }
        let fields: Vec<&str> = trimmed.split('|').collect();
        match section.as_str() {
            "TEST" => {
                header.title = fields.get(1).unwrap_or(&"").trim().to_string();
                header.closing_speed_mps = number(
                    path,
                    line,
                    &fields,
                    F_TEST_CLOSING_SPEED,
                    "closing speed, km/h",
                )? * kmh;
            }
            "VEHICLE" => header.vehicles.push(vehicle_line(path, line, &fields)?),
            "INSTRUMENTATION" => header.channels.push(channel_line(path, line, &fields)?),
            _ => {}
        }
    }
    if header.channels.is_empty() {
        return Err(InputError::new(
            path,
            "no INSTRUMENTATION section with channel lines",
            "give the test's .EV5 header file",
        )
        .into());
    }
    Ok(header)
}

/// One line of the VEHICLE section.
fn vehicle_line(path: &Path, line: usize, fields: &[&str]) -> Result<Ev5Vehicle> {
    let kmh = 1.0 / 3.6;
    if fields.len() < F_VEHICLE_SPEED {
        return Err(field_error(
            path,
            line,
            fields.len() + 1,
            "VEHICLE line",
            format!(
                "truncated VEHICLE line: {} fields, at least {F_VEHICLE_SPEED} expected",
                fields.len()
            ),
            "the EV5 header is damaged; compare it with the NHTSA original",
        ));
    }
    Ok(Ev5Vehicle {
        number: number(path, line, fields, 1, "vehicle number")? as u32,
        test_mass_kg: number(path, line, fields, F_VEHICLE_TEST_WEIGHT, "test weight, kg")?,
        speed_mps: number(path, line, fields, F_VEHICLE_SPEED, "vehicle speed, km/h")? * kmh,
        length_m: fields[F_VEHICLE_LENGTH - 1]
            .trim()
            .parse::<f64>()
            .ok()
            .map(|mm| mm / 1000.0)
            .filter(|m| (1.0..=30.0).contains(m)),
    })
}

/// One channel line of the INSTRUMENTATION section.
fn channel_line(path: &Path, line: usize, fields: &[&str]) -> Result<Ev5Channel> {
    if fields.len() < INSTRUMENTATION_FIELDS {
        return Err(field_error(
            path,
            line,
            fields.len() + 1,
            "INSTRUMENTATION line",
            format!(
                "truncated INSTRUMENTATION line: {} of {INSTRUMENTATION_FIELDS} fields",
                fields.len()
            ),
            "the EV5 header is damaged; each channel line has 20 `|`-separated fields",
        ));
    }
    let vehicle = number(path, line, fields, F_VEHICLE, "vehicle number")? as u32;
    let curve = number(path, line, fields, F_CURVE, "curve number")? as u32;
    let unit = fields[F_UNIT - 1].trim().to_string();
    Ok(Ev5Channel {
        vehicle,
        sensor_type: fields[2].trim().to_string(),
        location: fields[4].trim().to_string(),
        axis: fields[5].trim().to_string(),
        occupant: fields[3].trim().to_string(),
        source: SourceChannel {
            number: curve,
            description: fields[F_DESCRIPTION - 1].trim().to_string(),
            code: String::new(),
            unit,
            unit_at: (
                path.to_path_buf(),
                format!("line {line}, field {F_UNIT} (unit)"),
            ),
            valid_samples: fields[F_FIRST_SAMPLE - 1]
                .trim()
                .parse()
                .ok()
                .zip(fields[F_LAST_SAMPLE - 1].trim().parse().ok()),
        },
    })
}

/// The data file of channel `number` next to the header: `<stem>.NNN`.
pub fn channel_file(header: &Path, number: u32) -> PathBuf {
    let stem = header
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    header.with_file_name(format!("{stem}.{number:03}"))
}

/// Reads the data file of `channel`, declared in `header`.
///
/// # Errors
///
/// An input error naming the header line when the channel file is missing, or as
/// [`parse_channel`].
pub fn read_channel(
    inputs: &Inputs,
    header: &Ev5Header,
    channel: &SourceChannel,
) -> Result<SampledChannel> {
    let file = channel_file(&header.path, channel.number);
    if std::fs::symlink_metadata(&file).is_err() {
        let declared = channel
            .unit_at
            .1
            .split(',')
            .next()
            .unwrap_or("")
            .to_string();
        return Err(InputError::at(
            &header.path,
            format!(
                "{declared}, field {F_CURVE} (curve number {})",
                channel.number
            ),
            format!("channel file {} not found", file.display()),
            "keep every channel file beside the .EV5 header, or map a channel that exists",
        )
        .into());
    }
    let text = inputs.read_text(&file)?;
    parse_channel(&file, &text)
}

/// The source channels of a test given as EV5 channel files without their header (format
/// `ev5_channels`): one for each channel number `spec` maps, in the unit its map states, named
/// by its file `<stem>.NNN`.
pub fn headerless_channels(spec: &RecordingSpec) -> Vec<SourceChannel> {
    let mut channels: Vec<SourceChannel> = Vec::new();
    for (name, map) in &spec.channels {
        for &number in &map.numbers {
            if channels.iter().any(|c| c.number == number) {
                continue;
            }
            let file = channel_file(&spec.file, number);
            channels.push(SourceChannel {
                number,
                description: String::new(),
                code: file
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                unit: map.unit.clone().unwrap_or_default(),
                unit_at: (
                    spec.case_file.clone(),
                    format!("recording.channels.{name}.unit"),
                ),
                valid_samples: None,
            });
        }
    }
    channels
}

/// Reads the channel file `<stem>.NNN` of `channel` beside the test stem `stem` (format
/// `ev5_channels`).
///
/// # Errors
///
/// An input error when the file is missing, or as [`parse_channel`].
pub fn read_headerless_channel(
    inputs: &Inputs,
    stem: &Path,
    channel: &SourceChannel,
) -> Result<SampledChannel> {
    let file = channel_file(stem, channel.number);
    let text = inputs.read_text(&file)?;
    parse_channel(&file, &text)
}

/// Parses a channel file's `time<TAB>value` lines; `file` is used in messages.
///
/// # Errors
///
/// An input error naming the line of a malformed sample or an irregular time base.
pub fn parse_channel(file: &Path, text: &str) -> Result<SampledChannel> {
    let mut times = Vec::with_capacity(4096);
    let mut values = Vec::with_capacity(4096);
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            continue;
        }
        let mut parts = trimmed.split(['\t', ' ', ',']).filter(|s| !s.is_empty());
        let mut cell = |field: usize, name: &str| -> Result<f64> {
            let text = parts.next().ok_or_else(|| {
                InputError::at(
                    file,
                    format!("line {line}, field {field} ({name})"),
                    "missing value",
                    "each line is time<TAB>value",
                )
            })?;
            parse_finite(
                file,
                text,
                || format!("line {line}, field {field} ({name})"),
                "remove or repair the sample; fender does not fill gaps",
            )
        };
        times.push(cell(1, "time")?);
        values.push(cell(2, "value")?);
    }
    let (start_s, dt_s) = uniform_time_base(
        file,
        &times,
        STEP_TOLERANCE,
        |i| format!("line {}, field 1 (time)", i + 1),
        "resample the channel to a uniform rate",
    )?;
    Ok(SampledChannel {
        start_s,
        dt_s,
        values,
        file: file.to_path_buf(),
    })
}

/// Relative tolerance on a time step before sampling counts as non-uniform (beyond the
/// resolution the time column was printed at).
const STEP_TOLERANCE: f64 = 0.01;
