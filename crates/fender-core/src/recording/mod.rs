//! Recordings: readers into [`crate::trace::Trace`] (interchange CSV, NHTSA EV5, ISO-MME), the
//! J211 CFC filter, the paper's quantities derived from them, and the consistency checks.

pub(crate) mod cfc;
pub(crate) mod checks;
pub(crate) mod crash_span;
pub(crate) mod csv_reader;
pub(crate) mod derive_curve;
pub mod ev5;
pub mod mme;
mod provenance;
pub(crate) mod quantities;
mod source;
mod spec;
mod time_base;
mod unit_conversion;
mod unmapped;

use crate::error::{InputError, Result};
use crate::inputs::Inputs;
use crate::trace::Trace;
pub use cfc::{cfc_filter, cfc_filter_many, j211_corridor_db, Cfc};
pub use checks::{run_checks, Check, Status};
pub use crash_span::{crash_span, CrashSpan, MIN_IMPULSE_FRACTION};
pub use csv_reader::{parse_recording_csv, read_recording_csv, recording_csv_text, trace_csv_text};
pub use derive_curve::{derive_curve, DerivedCurve};
pub use provenance::{recording_sha256, CurveProvenance, PROVENANCE_PREFIX};
pub use quantities::TestInputs;
pub use quantities::{
    energy_available_for_crush, impact_force_from_load_cells, integrate, DeformationSource,
    PaperQuantities,
};
pub use source::{SampledChannel, SourceChannel, SourceStats};
pub use spec::{ChannelMap, Combine, RecordingFormat, RecordingSpec};
pub(crate) use time_base::uniform_time_base;
pub use unit_conversion::{to_si, SiConversion};
pub use unmapped::{unmapped_sensors, SensorAxis, SensorQuantity, Unmapped, UnmappedSensor};

use rayon::prelude::*;
use std::path::Path;

/// Test facts a recording's header states (EV5), for comparison with the case.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TestFacts {
    /// Test mass of the bullet vehicle, kg.
    pub test_mass_kg: Option<f64>,
    /// Impact speed of the bullet vehicle, m/s.
    pub impact_speed_mps: Option<f64>,
}

/// A recording read for a case: the trace plus where it came from.
#[derive(Debug, Clone)]
pub struct Recording {
    /// Interchange channels in SI units, time zero at first contact.
    pub trace: Trace,
    /// The file format.
    pub format: RecordingFormat,
    /// The CFC the reader applied, if any.
    pub filter: Option<Cfc>,
    /// For each interchange channel, the source channels it was made from (`number: description`).
    pub sources: Vec<(String, Vec<String>)>,
    /// Data-quality figures of each source channel before filtering.
    pub source_stats: Vec<SourceStats>,
    /// Facts from the file's header.
    pub facts: TestFacts,
    /// The channels whose sensors are declared valid over part of the record only.
    pub validity: Vec<ChannelValidity>,
}

/// An interchange channel made of sensors whose header declares them valid over part of the
/// record only (EV5 fields 15–16): a sensor that failed, or was cut off, in the test. Outside
/// the span its samples hold the nearest valid value and are not compared.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelValidity {
    /// The interchange channel, e.g. `target_accel_mps2`.
    pub channel: String,
    /// The span every one of its sensors is valid over, s, on the recording's clock.
    pub valid_s: [f64; 2],
}

/// Reads the recording a case points at, in interchange channel names and SI units.
///
/// # Errors
///
/// As [`load_recording`].
pub fn load(inputs: &Inputs, spec: &RecordingSpec) -> Result<Trace> {
    load_recording(inputs, spec).map(|r| r.trace)
}

/// Reads the recording with its provenance.
///
/// # Errors
///
/// An input error when a file of the recording is missing or malformed, a mapped channel does
/// not exist or has an unknown unit, the channels share no time base, every channel is
/// constant, or the filter class is unknown or too high for the sampling rate.
pub fn load_recording(inputs: &Inputs, spec: &RecordingSpec) -> Result<Recording> {
    let case_file = spec.case_file.as_path();
    let mut warnings = Vec::new();
    let mut recording = match spec.format {
        RecordingFormat::Csv => {
            let trace = csv_reader::read_recording_csv(inputs, &spec.file)?;
            let source_stats = trace
                .channels
                .iter()
                .map(|c| SourceStats::of(c.name.clone(), &c.values))
                .collect();
            let sources = trace
                .channels
                .iter()
                .map(|c| (c.name.clone(), vec![c.name.clone()]))
                .collect();
            Recording {
                trace,
                format: spec.format,
                filter: None,
                sources,
                source_stats,
                facts: TestFacts::default(),
                validity: Vec::new(),
            }
        }
        RecordingFormat::Ev5 => {
            let header = ev5::read_header(inputs, &spec.file)?;
            let channels: Vec<SourceChannel> =
                header.channels.iter().map(|c| c.source.clone()).collect();
            let mut recording = assemble(spec, case_file, &channels, &mut warnings, |i| {
                ev5::read_channel(inputs, &header, &channels[i])
            })?;
            let bullet = header.vehicles.iter().find(|v| v.number == 1);
            recording.facts = TestFacts {
                test_mass_kg: bullet.map(|v| v.test_mass_kg),
                impact_speed_mps: bullet
                    .map(|v| v.speed_mps)
                    .or(Some(header.closing_speed_mps)),
            };
            recording
        }
        RecordingFormat::Ev5Channels => {
            let channels = ev5::headerless_channels(spec);
            assemble(spec, case_file, &channels, &mut warnings, |i| {
                ev5::read_headerless_channel(inputs, &spec.file, &channels[i])
            })?
        }
        RecordingFormat::Mme => {
            let test = mme::read_test(inputs, &spec.file)?;
            assemble(spec, case_file, &test.channels, &mut warnings, |i| {
                mme::read_channel(inputs, &test.files[i])
            })?
        }
    };
    source::check_time_base(&spec.file, recording.trace.start_s, recording.trace.dt_s)?;
    warnings.extend(source::drop_constant_channels(
        &mut recording.trace,
        &spec.file,
    )?);
    recording.trace.start_s -= spec.contact_time_s;
    for v in &mut recording.validity {
        v.valid_s = v.valid_s.map(|t| t - spec.contact_time_s);
    }
    if let Some(class) = spec.filter_cfc {
        let cfc = Cfc::from_class(class).ok_or_else(|| {
            InputError::at(
                case_file,
                "recording.filter_cfc",
                format!("unknown class {class}"),
                "use 60, 180, 600 or 1000",
            )
        })?;
        filter_trace(&mut recording.trace, cfc, &spec.file)?;
        recording.filter = Some(cfc);
    }
    print_warnings(&warnings);
    Ok(recording)
}

/// The most reader warnings printed one by one; the rest are counted in one line.
const MAX_PRINTED_WARNINGS: usize = 10;

/// Prints the warnings of a recording that loaded (a refused recording prints only its error):
/// the first [`MAX_PRINTED_WARNINGS`], then how many more there were.
fn print_warnings(warnings: &[String]) {
    for warning in warnings.iter().take(MAX_PRINTED_WARNINGS) {
        eprintln!("warning: {warning}");
    }
    if warnings.len() > MAX_PRINTED_WARNINGS {
        eprintln!(
            "warning: {} more warnings of the recording reader not shown ({} in all)",
            warnings.len() - MAX_PRINTED_WARNINGS,
            warnings.len()
        );
    }
}

/// Filters every channel of `trace` to `cfc`; `file` names the recording in the error when the
/// sampling is too coarse for the class.
///
/// # Errors
///
/// An input error naming `file` when the trace is sampled too slowly for `cfc`.
pub fn filter_trace(trace: &mut Trace, cfc: Cfc, file: &Path) -> Result<()> {
    if !cfc.supports(trace.dt_s) {
        return Err(InputError::new(
            file,
            format!(
                "sampled at {:.0} Hz, too slow for CFC {}",
                trace.sample_rate_hz(),
                cfc.class()
            ),
            "choose a lower filter class",
        )
        .into());
    }
    let dt = trace.dt_s;
    trace
        .channels
        .par_iter_mut()
        .for_each(|c| c.values = cfc_filter(&c.values, dt, cfc));
    Ok(())
}

/// Selects, reads (in parallel) and combines the mapped channels of a multi-file test.
fn assemble(
    spec: &RecordingSpec,
    case_file: &Path,
    channels: &[SourceChannel],
    warnings: &mut Vec<String>,
    read: impl Fn(usize) -> Result<SampledChannel> + Sync,
) -> Result<Recording> {
    let mut selections = Vec::new();
    for (name, map) in &spec.channels {
        let key = format!("recording.channels.{name}");
        selections.push((
            name,
            map,
            key.clone(),
            source::select(case_file, &key, map, channels)?,
        ));
    }
    let mut needed: Vec<usize> = selections
        .iter()
        .flat_map(|s| s.3.iter().copied())
        .collect();
    needed.sort_unstable();
    needed.dedup();
    let mut data: Vec<(usize, SampledChannel)> = needed
        .par_iter()
        .map(|&i| read(i).map(|d| (i, d)))
        .collect::<Result<_>>()?;
    for (_, d) in &data {
        source::check_time_base(&d.file, d.start_s, d.dt_s)?;
    }
    let source_stats = data
        .iter()
        .map(|(i, d)| SourceStats::of(label(&channels[*i]), &d.values))
        .collect();
    let mut source_validity: Vec<(usize, [f64; 2])> = Vec::new();
    for (i, d) in data.iter_mut() {
        let name = label(&channels[*i]);
        if let Some(span) = source::hold_outside_validity(&channels[*i], d, &name)? {
            warnings.push(format!(
                "{}: channel {name} is declared valid from {:.4} to {:.4} s only (EV5 fields 15-16); outside that span it is held at its nearest valid sample, and the diagnosis does not compare it there",
                d.file.display(),
                span[0],
                span[1]
            ));
            source_validity.push((*i, span));
        }
    }
    warnings.extend(source::common_time_base(&mut data, |i| {
        label(&channels[i])
    })?);
    let lookup = |i: usize| &data.iter().find(|(j, _)| *j == i).expect("read above").1;
    let mut trace: Option<Trace> = None;
    let mut sources = Vec::new();
    let mut validity = Vec::new();
    for (name, map, key, chosen) in selections {
        let parts: Vec<(&SourceChannel, &SampledChannel)> =
            chosen.iter().map(|&i| (&channels[i], lookup(i))).collect();
        let (start_s, dt_s, values) = source::combine(&key, name, map, &parts)?;
        // Every source is on one time base ([`source::common_time_base`]), so every channel is.
        let t = trace.get_or_insert_with(|| Trace::new(start_s, dt_s));
        t.set_channel(
            name,
            unit_conversion::interchange_unit(name).unwrap_or(""),
            values,
        );
        let spans = source_validity.iter().filter(|(i, _)| chosen.contains(i));
        if let Some(valid_s) = spans
            .map(|(_, s)| *s)
            .reduce(|a, b| [a[0].max(b[0]), a[1].min(b[1])])
        {
            validity.push(ChannelValidity {
                channel: name.clone(),
                valid_s,
            });
        }
        sources.push((
            name.clone(),
            chosen.iter().map(|&i| label(&channels[i])).collect(),
        ));
    }
    Ok(Recording {
        trace: trace.expect("validation requires at least one mapped channel"),
        format: spec.format,
        filter: None,
        sources,
        source_stats,
        facts: TestFacts::default(),
        validity,
    })
}

/// `number: description` of a source channel.
fn label(c: &SourceChannel) -> String {
    if c.description.is_empty() {
        format!("{}: {}", c.number, c.code)
    } else {
        format!("{}: {}", c.number, c.description)
    }
}
