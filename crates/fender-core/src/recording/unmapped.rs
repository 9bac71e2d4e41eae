//! The structure sensors (accelerometers and angular-rate sensors) a multi-channel test file
//! (EV5, ISO-MME) holds and the case's channel mapping leaves out: read in SI units, filtered to
//! the recording's class like the mapped channels, on the case's time (zero at first contact),
//! with the span their header declares valid. The diagnosis predicts the accelerometers (an
//! engine or a redundant body sensor) and reads the lateral ones and the yaw rates to tell
//! whether the crash was collinear.

use super::source::{matches_pattern, SourceChannel};
use super::{ev5, mme, to_si, Cfc, RecordingFormat, RecordingSpec};
use crate::error::Result;
use crate::inputs::Inputs;
use std::path::PathBuf;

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

/// What a structure sensor measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorQuantity {
    /// An acceleration, m/s² (EV5 sensor type `AC`, ISO dimension `AC`).
    Acceleration,
    /// An angular rate, rad/s (EV5 sensor type `AV`, ISO dimension `AV`).
    AngularRate,
}

impl SensorQuantity {
    /// The quantity an EV5 sensor type or an ISO 13499 physical dimension (`AC`, `AV`) names.
    fn of_code(code: &str) -> Option<Self> {
        match code {
            "AC" => Some(SensorQuantity::Acceleration),
            "AV" => Some(SensorQuantity::AngularRate),
            _ => None,
        }
    }

    /// The SI unit its samples are read in.
    fn si_unit(self) -> &'static str {
        match self {
            SensorQuantity::Acceleration => "m/s^2",
            SensorQuantity::AngularRate => "rad/s",
        }
    }
}

/// One structure sensor that no mapped channel uses.
#[derive(Debug, Clone)]
pub struct UnmappedSensor {
    /// `number: description`, e.g. `95: TOP OF ENGINE X`.
    pub label: String,
    /// The vehicle number in the file (1 is the bullet, 2 the target).
    pub vehicle: u32,
    /// The header's location code (`ENGN`, `FLLR`, ...).
    pub location: String,
    /// What it measures.
    pub quantity: SensorQuantity,
    /// The axis it measures along (an acceleration) or about (an angular rate).
    pub axis: SensorAxis,
    /// The overall length of its vehicle, m, when the header states it (EV5 VEHICLE field 14).
    pub vehicle_length_m: Option<f64>,
    /// Time of the first sample, s, with time zero at first contact.
    pub start_s: f64,
    /// Sampling interval, s.
    pub dt_s: f64,
    /// The samples in SI units (m/s², rad/s), filtered to the recording's class when the case
    /// states one.
    pub values: Vec<f64>,
    /// The span its header declares valid, s (the whole record when it declares none).
    pub valid_s: [f64; 2],
}

/// The unmapped structure sensors of a recording, and those that could not be used, with why.
#[derive(Debug, Clone, Default)]
pub struct Unmapped {
    /// The channels read.
    pub channels: Vec<UnmappedSensor>,
    /// One line per declared sensor that was left out: `label: reason`.
    pub skipped: Vec<String>,
}

/// A structure sensor as a test file's header declares it.
struct Declared {
    source: SourceChannel,
    vehicle: u32,
    location: String,
    quantity: SensorQuantity,
    axis: char,
    vehicle_length_m: Option<f64>,
    file: PathBuf,
}

/// The structure sensors an EV5 header declares (sensor type `AC` or `AV`, occupant `NA`).
fn declared_ev5(header: &ev5::Ev5Header) -> Vec<Declared> {
    header
        .channels
        .iter()
        .filter(|c| c.occupant == "NA")
        .filter_map(|c| Some((c, SensorQuantity::of_code(&c.sensor_type)?)))
        .map(|(c, quantity)| Declared {
            source: c.source.clone(),
            vehicle: c.vehicle,
            location: c.location.clone(),
            quantity,
            axis: c.axis.chars().next().unwrap_or('?'),
            vehicle_length_m: header
                .vehicles
                .iter()
                .find(|v| v.number == c.vehicle)
                .and_then(|v| v.length_m),
            file: ev5::channel_file(&header.path, c.source.number),
        })
        .collect()
}

/// The vehicle, location, quantity and axis an ISO 13499 channel code gives for a structure
/// sensor: test object `1` or `2`, position `0` (the structure, not an occupant), physical
/// dimension `AC` or `AV` at characters 13–14 and the direction at 15. The location is the main
/// location (characters 3–6) followed by the three fine locations (7–12), the side codes `LE`
/// and `RI` of the first written `L` and `R`, so that a left and a right sensor of one place
/// differ in one letter as EV5's location codes do (`SILLLE0000` reads `SILLL0000`). `None` for
/// any other channel.
pub fn iso_structure_sensor(code: &str) -> Option<(u32, String, SensorQuantity, char)> {
    let c: Vec<char> = code.trim().to_uppercase().chars().collect();
    if c.len() < 15 || c[1] != '0' {
        return None;
    }
    let quantity = SensorQuantity::of_code(&c[12..14].iter().collect::<String>())?;
    let vehicle = c[0].to_digit(10).filter(|v| (1..=2).contains(v))?;
    let fine: String = c[6..8].iter().collect();
    let side = match fine.as_str() {
        "LE" => "L",
        "RI" => "R",
        other => other,
    };
    let location = format!(
        "{}{side}{}",
        c[2..6].iter().collect::<String>(),
        c[8..12].iter().collect::<String>()
    );
    Some((vehicle, location, quantity, c[14]))
}

/// The structure sensors an ISO-MME channel list declares, from their channel codes.
fn declared_mme(test: &mme::MmeTest) -> Vec<Declared> {
    test.channels
        .iter()
        .zip(&test.files)
        .filter_map(|(source, file)| {
            let (vehicle, location, quantity, axis) = iso_structure_sensor(&source.code)?;
            Some(Declared {
                source: source.clone(),
                vehicle,
                location: if location.starts_with("ENG") {
                    "ENGN".into()
                } else {
                    location
                },
                quantity,
                axis,
                vehicle_length_m: None,
                file: file.clone(),
            })
        })
        .collect()
}

/// The unmapped structure sensors of the recording `spec` points at: those an EV5 header lists
/// (sensor type `AC` or `AV`, occupant `NA`) or an ISO-MME channel list codes
/// (`iso_structure_sensor`); a CSV recording gives none. A declared channel whose file
/// is absent, unreadable or in an unknown unit is left out and listed in [`Unmapped::skipped`];
/// an unreadable header is an error.
///
/// # Errors
///
/// An input error when the recording's header cannot be read; a channel that cannot be read is
/// listed in [`Unmapped::skipped`] instead.
pub fn unmapped_sensors(inputs: &Inputs, spec: &RecordingSpec) -> Result<Unmapped> {
    let mut out = Unmapped::default();
    let declared = match spec.format {
        RecordingFormat::Csv | RecordingFormat::Ev5Channels => return Ok(out),
        RecordingFormat::Ev5 => declared_ev5(&ev5::read_header(inputs, &spec.file)?),
        RecordingFormat::Mme => declared_mme(&mme::read_test(inputs, &spec.file)?),
    };
    let class = spec.filter_cfc.and_then(Cfc::from_class);
    let mapped: Vec<u32> = spec
        .channels
        .values()
        .flat_map(|m| m.numbers.iter().copied())
        .collect();
    let mapped_by_pattern = |c: &SourceChannel| {
        spec.channels.values().any(|m| {
            m.description.as_deref().is_some_and(|p| {
                matches_pattern(p, &c.description)
                    || (!c.code.is_empty() && matches_pattern(p, &c.code))
            })
        })
    };
    for d in declared {
        if mapped.contains(&d.source.number) || mapped_by_pattern(&d.source) {
            continue;
        }
        let label = format!("{}: {}", d.source.number, d.source.description);
        let axis = match d.axis {
            'X' => SensorAxis::Longitudinal,
            'Y' => SensorAxis::Lateral,
            'Z' => SensorAxis::Vertical,
            other => {
                out.skipped
                    .push(format!("{label}: axis `{other}` is not x, y or z"));
                continue;
            }
        };
        let Some(unit) = to_si(&d.source.unit).filter(|u| u.si_unit == d.quantity.si_unit()) else {
            let what = match d.quantity {
                SensorQuantity::Acceleration => "an acceleration",
                SensorQuantity::AngularRate => "an angular rate",
            };
            out.skipped.push(format!(
                "{label}: unit `{}` is not {what} fender knows",
                d.source.unit
            ));
            continue;
        };
        if !d.file.exists() {
            out.skipped
                .push(format!("{label}: file {} not found", d.file.display()));
            continue;
        }
        let read = match spec.format {
            RecordingFormat::Mme => mme::read_channel(inputs, &d.file),
            _ => inputs
                .read_text(&d.file)
                .and_then(|text| ev5::parse_channel(&d.file, &text)),
        };
        let data = match read {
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
        let valid_s = d
            .source
            .valid_samples
            .map(|(a, b)| {
                [
                    (a as f64 * data.dt_s - spec.contact_time_s).max(start_s),
                    (b as f64 * data.dt_s - spec.contact_time_s).min(end_s),
                ]
            })
            .unwrap_or([start_s, end_s]);
        out.channels.push(UnmappedSensor {
            label,
            vehicle: d.vehicle,
            location: d.location,
            quantity: d.quantity,
            axis,
            vehicle_length_m: d.vehicle_length_m,
            start_s,
            dt_s: data.dt_s,
            values,
            valid_s,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::{iso_structure_sensor, SensorQuantity};

    #[test]
    fn iso_codes_of_structure_sensors_are_told_from_the_rest() {
        assert_eq!(
            iso_structure_sensor("10SILLLE0000ACYD"),
            Some((1, "SILLL0000".into(), SensorQuantity::Acceleration, 'Y'))
        );
        // The right sill reads one letter apart from the left.
        assert_eq!(
            iso_structure_sensor("10SILLRI0000ACXD"),
            Some((1, "SILLR0000".into(), SensorQuantity::Acceleration, 'X'))
        );
        assert_eq!(
            iso_structure_sensor("20ENGI000000ACXP"),
            Some((2, "ENGI000000".into(), SensorQuantity::Acceleration, 'X'))
        );
        assert_eq!(
            iso_structure_sensor("10VEHCCG0000AVZP"),
            Some((1, "VEHCCG0000".into(), SensorQuantity::AngularRate, 'Z'))
        );
        // A driver's head, a barrier force, a displacement: not structure sensors.
        assert_eq!(iso_structure_sensor("11HEAD0000H3ACXA"), None);
        assert_eq!(iso_structure_sensor("B0WALL000000FOXP"), None);
        assert_eq!(iso_structure_sensor("10VEHC000000DSXP"), None);
        assert_eq!(iso_structure_sensor("10VEHC"), None);
    }
}
