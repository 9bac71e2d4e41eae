//! `fender diagnose CASE`: compare the paper's model with the case's recording, name the physics
//! it left out, fit it and report the improvement.

use crate::output::Outputs;
use fender_core::recording::Recording;
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Result;
use fender_core::Trace;
use fender_diagnose::{circularity, diagnose, Circularity, Diagnosis};
use fender_viz::{render_diagnosis_report, DiagnosisNote, MismatchWindow, RunView};
use std::path::PathBuf;

/// Arguments of `diagnose`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The case file (TOML) with a `[recording]`; several case files, or folders of them
    /// (every `*.toml` inside), diagnose each case in parallel and print a summary table.
    #[arg(value_name = "CASE", required = true, num_args = 1..)]
    pub cases: Vec<PathBuf>,
    /// Write the diagnosis JSON here (with several cases: a folder, one `<case stem>.json`
    /// per case).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write a rerun file: the paper's model and the augmented model, each over the recording,
    /// with the mismatch window and the explanation (with several cases: a folder).
    #[arg(long, value_name = "OUT.rrd")]
    pub rrd: Option<PathBuf>,
    /// Write a PNG report: recording, paper's model and augmented model, window shaded (with
    /// several cases: a folder).
    #[arg(long, value_name = "OUT.png")]
    pub report: Option<PathBuf>,
    /// With several cases: write the summary table here as CSV, one row per case
    /// (`case,effect,vehicle,rms_before,rms_after,held_out_rms_before,held_out_rms_after,error`).
    #[arg(long, value_name = "OUT.csv")]
    pub summary: Option<PathBuf>,
}

/// Where the outputs of one diagnosed case go.
#[derive(Debug, Clone, Default)]
pub struct CaseOutputs {
    /// The diagnosis JSON.
    pub json: Option<PathBuf>,
    /// The rerun file.
    pub rrd: Option<PathBuf>,
    /// The PNG report.
    pub report: Option<PathBuf>,
}

impl CaseOutputs {
    /// The requested paths.
    pub fn paths(&self) -> impl Iterator<Item = &std::path::Path> {
        [&self.json, &self.rrd, &self.report]
            .into_iter()
            .filter_map(Option::as_deref)
    }
}

/// The text printed on stdout.
pub fn text(done: &Diagnosed) -> String {
    let (case, d) = (&done.case, &done.diagnosis);
    let mut s = format!(
        "Diagnosis of {}\n  effect:   {}{}\n  window:   {:.1} to {:.1} ms\n  residual: {:.4} -> {:.4} (noise floor {:.4}, {})\n",
        case.name,
        d.effect,
        d.vehicle.as_deref().map_or(String::new(), |v| format!(" ({v})")),
        d.window_s[0] * 1e3,
        d.window_s[1] * 1e3,
        d.fit.rms_before,
        d.fit.rms_after,
        d.noise_floor,
        d.noise_source
    );
    s.push_str(&format!(
        "  held out: {:.4} -> {:.4} ({})\n",
        d.fit.held_out.rms_before, d.fit.held_out.rms_after, d.fit.held_out.method
    ));
    if d.effects.len() > 1 {
        let names: Vec<String> = d
            .effects
            .iter()
            .map(|e| match &e.vehicle {
                Some(v) => format!("{} ({v})", e.effect),
                None => e.effect.clone(),
            })
            .collect();
        s.push_str(&format!("  effects:  {}\n", names.join(" + ")));
    }
    if !d.adequacy.confirmed_by.is_empty() {
        let by: Vec<&str> = d
            .adequacy
            .confirmed_by
            .iter()
            .map(|p| p.channel.as_str())
            .collect();
        s.push_str(&format!(
            "  adequacy: confirmed directly by {} (no fit used them); above the noise still: {}\n",
            by.join(", "),
            d.adequacy.channels_left.join(", ")
        ));
    }
    for (k, v) in &d.parameters {
        match d.parameter_sd.get(k) {
            Some(sd) => s.push_str(&format!("  {k:<28} {v:.4} ± {sd:.4}\n")),
            None => s.push_str(&format!("  {k:<28} {v:.4}\n")),
        }
    }
    for p in &d.prediction_test {
        s.push_str(&format!(
            "  predicts {:<34} paper {:.4}  diagnosed {:.4}{}\n",
            p.channel,
            p.rms_paper_model,
            p.rms_diagnosed_model,
            match p.diagnosed_predicts_better {
                Some(true) => "  (better)",
                Some(false) => "  (not better)",
                None => "  (off-axis: neither model predicts it)",
            }
        ));
    }
    s.push_str(&format!("\n{}\n", d.explanation));
    if let Some(c) = &done.circularity {
        s.push_str(&format!("\nCircularity: {}\n", c.note));
    }
    s.push_str("\nCandidates (best first):\n");
    for c in &d.candidates {
        s.push_str(&format!(
            "  {:<16} {:<7} rms {:.4}  BIC {:.1}\n",
            c.effect,
            c.vehicle.as_deref().unwrap_or("-"),
            c.rms_after,
            c.bic
        ));
    }
    s
}

/// Runs `diagnose`: one case file as the single-case command, several (or a folder) as
/// [`super::diagnose_many`]. Returns how many cases failed (always 0 for one case, whose
/// failure is an error).
pub fn run(args: Args, inputs: &Inputs, outputs: &mut Outputs) -> Result<usize> {
    if let [case] = args.cases.as_slice() {
        if !case.is_dir() {
            if let Some(path) = &args.summary {
                return Err(fender_core::InputError::at(
                    path,
                    "--summary",
                    "a summary table needs several cases",
                    "give several case files or a folder of cases, or leave out --summary",
                )
                .into());
            }
            let to = CaseOutputs {
                json: args.json,
                rrd: args.rrd,
                report: args.report,
            };
            return run_one(case, &to, inputs, outputs).map(|()| 0);
        }
    }
    super::diagnose_many::run(args, inputs, outputs)
}

/// A case diagnosed against its recording.
pub struct Diagnosed {
    /// The case.
    pub case: Case,
    /// Its recording.
    pub recording: Trace,
    /// The diagnosis.
    pub diagnosis: Diagnosis,
    /// Whether the case's curve was derived from the same recording.
    pub circularity: Option<Circularity>,
}

/// The diagnose JSON: the diagnosis, and `circularity` when the case's curve was derived from
/// the same recording (absent otherwise).
#[derive(serde::Serialize)]
struct DiagnosisJson<'a> {
    #[serde(flatten)]
    diagnosis: &'a Diagnosis,
    #[serde(skip_serializing_if = "Option::is_none")]
    circularity: Option<&'a Circularity>,
}

impl Diagnosed {
    /// Diagnoses `case` against `recording`, and names the circularity.
    fn of(inputs: &Inputs, case: Case, recording: Recording) -> Result<Self> {
        let diagnosis = diagnose(inputs, &case, &recording)?;
        let circularity = circularity(inputs, &case, &diagnosis)?;
        Ok(Diagnosed {
            case,
            recording: recording.trace,
            diagnosis,
            circularity,
        })
    }

    /// The JSON text.
    fn json(&self) -> String {
        serde_json::to_string_pretty(&DiagnosisJson {
            diagnosis: &self.diagnosis,
            circularity: self.circularity.as_ref(),
        })
        .expect("diagnosis serialises")
    }
}

/// Loads the case at `path` and its recording.
fn load(inputs: &Inputs, path: &std::path::Path) -> Result<(Case, Recording)> {
    let case = Case::load(inputs, path)?;
    let (recording, _) = super::load_crash_recording(inputs, &case, "to diagnose against")?;
    Ok((case, recording))
}

/// Loads the case at `path` and its recording, and diagnoses it.
///
/// # Errors
///
/// As [`Case::load`], the recording's reader and [`diagnose`].
pub fn diagnose_file(inputs: &Inputs, path: &std::path::Path) -> Result<Diagnosed> {
    let (case, recording) = load(inputs, path)?;
    Diagnosed::of(inputs, case, recording)
}

/// Diagnoses one case: prints the text and stages the outputs `to`.
fn run_one(
    path: &std::path::Path,
    to: &CaseOutputs,
    inputs: &Inputs,
    outputs: &mut Outputs,
) -> Result<()> {
    let (case, recording) = load(inputs, path)?;
    outputs.check(to.paths())?;
    let done = Diagnosed::of(inputs, case, recording)?;
    crate::console::print(format_args!("{}", text(&done)));
    stage(outputs, to, &done)
}

/// Stages the requested outputs `to` of a diagnosed case.
pub fn stage(outputs: &mut Outputs, to: &CaseOutputs, done: &Diagnosed) -> Result<()> {
    if let Some(path) = &to.json {
        super::write_json(outputs, path, &done.json())?;
    }
    if to.rrd.is_some() || to.report.is_some() {
        write_visuals(outputs, to, &done.case, &done.recording, &done.diagnosis)?;
    }
    Ok(())
}

/// Stages the `--rrd` and `--report` outputs of a diagnosis.
fn write_visuals(
    outputs: &mut Outputs,
    args: &CaseOutputs,
    case: &Case,
    recording: &Trace,
    d: &Diagnosis,
) -> Result<()> {
    let (start_s, dt_s) = d.time_base_s;
    let baseline = d.baseline.to_trace(start_s, dt_s);
    let augmented = d.augmented.to_trace(start_s, dt_s);
    let window = MismatchWindow {
        t0_s: d.window_s[0],
        t1_s: d.window_s[1],
    };
    if let Some(path) = &args.report {
        let png = render_diagnosis_report(recording, &baseline, &augmented, &window)
            .map_err(|e| e.for_output(path))?;
        outputs.write(path, &png)?;
    }
    if let Some(path) = &args.rrd {
        let note = DiagnosisNote {
            window,
            explanation: d.explanation.clone(),
        };
        let baseline_name = format!("{} paper model", case.name);
        let augmented_name = format!("{} with {}", case.name, d.effect);
        let runs = [
            RunView::new(&baseline_name, &baseline)
                .with_recording(recording)
                .with_diagnosis(&note),
            RunView::new(&augmented_name, &augmented)
                .with_recording(recording)
                .with_diagnosis(&note),
        ];
        super::visual_args::write_rrd(outputs, path, &runs)?;
    }
    Ok(())
}
