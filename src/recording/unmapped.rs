//! The structure accelerometers a multi-channel test file holds and the case's channel mapping
//! leaves out: read in SI units, filtered to the recording's class like the mapped channels, on
//! the case's time (zero at first contact), with the span their header declares valid. The
//! diagnosis predicts them (an engine or a redundant body sensor) and reads the lateral ones to
//! tell whether the crash was collinear.

use super::{ev5, to_si, Cfc, RecordingFormat, RecordingSpec};
use crate::error::Result;

/// The axis an accelerometer measures, in the vehicle's or the test's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorAxis {
    /// x: the direction of travel.
    Longitudinal,
    /// y.
    Lateral,
    /// z.
    Vertical,
}

/// One structure accelerometer that no mapped channel uses.
#[derive(Debug, Clone)]
pub struct UnmappedAccelerometer {
    /// `number: description`, e.g. `95: TOP OF ENGINE X`.
    pub label: String,
    /// The vehicle number in the file (1 is the bullet, 2 the target).
    pub vehicle: u32,
    /// The header's location code (`ENGN`, `FLLR`, ...).
    pub location: String,
    /// The axis it measures.
    pub axis: SensorAxis,
    /// Time of the first sample, s, with time zero at first contact.
    pub start_s: f64,
    /// Sampling interval, s.
    pub dt_s: f64,
    /// The samples, m/s², filtered to the recording's class when the case states one.
    pub values: Vec<f64>,
    /// The span its header declares valid, s (the whole record when it declares none).
    pub valid_s: [f64; 2],
}

/// The unmapped accelerometers of a recording, and those that could not be used, with why.
#[derive(Debug, Clone, Default)]
pub struct Unmapped {
    /// The channels read.
    pub channels: Vec<UnmappedAccelerometer>,
    /// One line per declared accelerometer that was left out: `label: reason`.
    pub skipped: Vec<String>,
}

/// The unmapped structure accelerometers of the recording `spec` points at. EV5 recordings list
/// them in their header (sensor type `AC`, occupant `NA`); the other formats give none. A
/// declared channel whose file is absent, unreadable or in an unknown unit is left out and
/// listed in [`Unmapped::skipped`]; an unreadable header is an error.
pub fn unmapped_accelerometers(spec: &RecordingSpec) -> Result<Unmapped> {
    let mut out = Unmapped::default();
    if spec.format != RecordingFormat::Ev5 {
        return Ok(out);
    }
    let header = ev5::read_header(&spec.file)?;
    let class = spec.filter_cfc.and_then(Cfc::from_class);
    let mapped: Vec<u32> = spec
        .channels
        .values()
        .flat_map(|m| m.numbers.iter().copied())
        .collect();
    let mapped_by_description = |description: &str| {
        spec.channels.values().any(|m| {
            m.description
                .as_deref()
                .is_some_and(|p| super::source::matches_pattern(p, description))
        })
    };
    for c in &header.channels {
        let structure_accelerometer = c.sensor_type == "AC" && c.occupant == "NA";
        if !structure_accelerometer
            || mapped.contains(&c.source.number)
            || mapped_by_description(&c.source.description)
        {
            continue;
        }
        let label = format!("{}: {}", c.source.number, c.source.description);
        let axis = match c.axis.chars().next() {
            Some('X') => SensorAxis::Longitudinal,
            Some('Y') => SensorAxis::Lateral,
            Some('Z') => SensorAxis::Vertical,
            _ => {
                out.skipped
                    .push(format!("{label}: axis `{}` is not x, y or z", c.axis));
                continue;
            }
        };
        let Some(unit) = to_si(&c.source.unit).filter(|u| u.si_unit == "m/s^2") else {
            out.skipped.push(format!(
                "{label}: unit `{}` is not an acceleration fender knows",
                c.source.unit
            ));
            continue;
        };
        let file = ev5::channel_file(&header.path, c.source.number);
        if !file.exists() {
            out.skipped
                .push(format!("{label}: file {} not found", file.display()));
            continue;
        }
        let data = match ev5::read_channel(&header, &c.source) {
            Ok(data) => data,
            Err(e) => {
                out.skipped.push(format!("{label}: {e}"));
                continue;
            }
        };
        let mut values: Vec<f64> = data.values.iter().map(|v| v * unit.factor).collect();
        if let Some(class) = class.filter(|k| k.supports(data.dt_s)) {
            values = super::cfc_filter(&values, data.dt_s, class);
        }
        let start_s = data.start_s - spec.contact_time_s;
        let end_s = start_s + (values.len().max(1) - 1) as f64 * data.dt_s;
        let valid_s = c
            .valid_window_s(data.dt_s)
            .map(|[a, b]| [a - spec.contact_time_s, b - spec.contact_time_s])
            .map(|[a, b]| [a.max(start_s), b.min(end_s)])
            .unwrap_or([start_s, end_s]);
        out.channels.push(UnmappedAccelerometer {
            label,
            vehicle: c.vehicle,
            location: c.location.clone(),
            axis,
            start_s,
            dt_s: data.dt_s,
            values,
            valid_s,
        });
    }
    Ok(out)
}
