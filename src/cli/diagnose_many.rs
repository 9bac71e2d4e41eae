//! `fender diagnose CASE… [--summary OUT.csv]`: several cases (or folders of cases) diagnosed
//! in parallel, one summary row per case. A case that fails is a row with its one-line error;
//! the others still run, and the command reports how many failed.

use super::diagnose::{diagnose_file, stage, Args, CaseOutputs, Diagnosed};
use crate::output::Outputs;
use fender_core::{InputError, Inputs, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The columns of the summary CSV (interchange version 3).
pub const SUMMARY_COLUMNS: &str =
    "case,effect,vehicle,rms_before,rms_after,held_out_rms_before,held_out_rms_after,error";

/// Diagnoses every case `args` names, in parallel, prints the summary table and stages the
/// outputs. Returns how many cases failed.
pub fn run(args: Args, inputs: &Inputs, outputs: &mut Outputs) -> Result<usize> {
    let cases = expand(&args.cases)?;
    let to: Vec<CaseOutputs> = cases
        .iter()
        .map(|case| case_outputs(&args, case))
        .collect::<Result<_>>()?;
    refuse_shared_stems(&args, &cases)?;
    outputs.check(
        to.iter()
            .flat_map(CaseOutputs::paths)
            .chain(args.summary.as_deref()),
    )?;
    let bar = ProgressBar::new(cases.len() as u64).with_style(
        ProgressStyle::with_template(
            "diagnose [{bar:40}] {pos}/{len} cases, {elapsed} elapsed, eta {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    let results: Vec<Result<Diagnosed>> = cases
        .par_iter()
        .map(|case| {
            let result = diagnose_file(inputs, case);
            bar.inc(1);
            result
        })
        .collect();
    bar.finish_and_clear();
    let rows: Vec<SummaryRow> = cases
        .iter()
        .zip(&results)
        .map(|(case, result)| SummaryRow::of(case, result))
        .collect();
    crate::console::print(format_args!("{}", summary_table(&rows)));
    for (result, to) in results.iter().zip(&to) {
        if let Ok(done) = result {
            stage(outputs, to, done)?;
        }
    }
    if let Some(path) = &args.summary {
        outputs.write(path, summary_csv(&rows).as_bytes())?;
    }
    Ok(rows.iter().filter(|r| r.error.is_some()).count())
}

/// The case files `paths` name: each file itself, each folder's `*.toml` files in name order.
fn expand(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut cases = Vec::new();
    for path in paths {
        if !path.is_dir() {
            cases.push(path.clone());
            continue;
        }
        let listing = std::fs::read_dir(path)
            .map_err(|e| fender_core::Error::io(path, "listing the folder", e))?;
        let mut inside: Vec<PathBuf> = listing
            .filter_map(|entry| entry.ok().map(|e| e.path()))
            .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
            .collect();
        if inside.is_empty() {
            return Err(InputError::new(
                path,
                "the folder holds no case file (*.toml)",
                "give case files, or a folder that holds them",
            )
            .into());
        }
        inside.sort();
        cases.extend(inside);
    }
    Ok(cases)
}

/// Where the outputs of `case` go: `<stem>.json`, `.rrd` and `.png` in the folders `args` names.
fn case_outputs(args: &Args, case: &Path) -> Result<CaseOutputs> {
    let stem = case.file_stem().unwrap_or(case.as_os_str());
    let within = |folder: &Option<PathBuf>, flag: &str, ext: &str| -> Result<Option<PathBuf>> {
        let Some(folder) = folder else {
            return Ok(None);
        };
        if !folder.is_dir() {
            return Err(InputError::at(
                folder,
                flag,
                "with several cases this names a folder, and there is no such folder",
                "create the folder; each case writes <case stem>.".to_string() + ext + " in it",
            )
            .into());
        }
        Ok(Some(folder.join(stem).with_extension(ext)))
    };
    Ok(CaseOutputs {
        json: within(&args.json, "--json", "json")?,
        rrd: within(&args.rrd, "--rrd", "rrd")?,
        report: within(&args.report, "--report", "png")?,
    })
}

/// Refuses two cases with one file stem when they write into output folders.
fn refuse_shared_stems(args: &Args, cases: &[PathBuf]) -> Result<()> {
    if args.json.is_none() && args.rrd.is_none() && args.report.is_none() {
        return Ok(());
    }
    for (i, a) in cases.iter().enumerate() {
        if let Some(b) = cases[..i].iter().find(|b| b.file_stem() == a.file_stem()) {
            return Err(InputError::new(
                a,
                format!(
                    "has the file stem of {}, so both would write one output file",
                    b.display()
                ),
                "rename one of the case files, or diagnose them in separate runs",
            )
            .into());
        }
    }
    Ok(())
}

/// One row of the summary: a diagnosed case, or a failed one with its error.
struct SummaryRow {
    case: String,
    /// Every effect named, with its vehicle (the first is the JSON's `effect`).
    effects: Vec<(String, Option<String>)>,
    rms: [f64; 2],
    held_out: [f64; 2],
    /// True when the case's curve was derived from the same recording.
    circular: bool,
    error: Option<String>,
}

impl SummaryRow {
    fn of(case: &Path, result: &Result<Diagnosed>) -> Self {
        let case = case.display().to_string();
        match result {
            Ok(done) => {
                let d = &done.diagnosis;
                let mut effects: Vec<(String, Option<String>)> = d
                    .effects
                    .iter()
                    .map(|e| (e.effect.clone(), e.vehicle.clone()))
                    .collect();
                if effects.is_empty() {
                    effects.push((d.effect.clone(), d.vehicle.clone()));
                }
                SummaryRow {
                    case,
                    effects,
                    rms: [d.fit.rms_before, d.fit.rms_after],
                    held_out: [d.fit.held_out.rms_before, d.fit.held_out.rms_after],
                    circular: done.circularity.is_some(),
                    error: None,
                }
            }
            Err(e) => SummaryRow {
                case,
                effects: vec![("error".to_string(), None)],
                rms: [f64::NAN; 2],
                held_out: [f64::NAN; 2],
                circular: false,
                error: Some(e.to_string()),
            },
        }
    }

    /// The named effects as text: `sprung_mass (bullet) + mass_error (bullet)`.
    fn effects_text(&self) -> String {
        let names: Vec<String> = self
            .effects
            .iter()
            .map(|(e, v)| match v {
                Some(v) => format!("{e} ({v})"),
                None => e.clone(),
            })
            .collect();
        names.join(" + ")
    }
}

/// The printed summary: one line per case, its verdict, the residual before and after the fit,
/// the held-out residual and their ratio (held-out after / before: below 1 the fit predicts
/// data it did not use better than the paper's model).
fn summary_table(rows: &[SummaryRow]) -> String {
    let failed = rows.iter().filter(|r| r.error.is_some()).count();
    let case_w = rows
        .iter()
        .map(|r| r.case.chars().count())
        .max()
        .unwrap_or(0)
        .max(4);
    let verdict_w = rows
        .iter()
        .filter(|r| r.error.is_none())
        .map(|r| r.effects_text().chars().count())
        .max()
        .unwrap_or(0)
        .max(7);
    let mut s = format!(
        "Diagnosis of {} cases ({} diagnosed, {failed} failed)\n  {:<case_w$}  {:<verdict_w$}  {:<16}  {:<16}  held-out ratio\n",
        rows.len(),
        rows.len() - failed,
        "case",
        "verdict",
        "residual",
        "held out",
    );
    for r in rows {
        match &r.error {
            Some(e) => s.push_str(&format!("  {:<case_w$}  error: {e}\n", r.case)),
            None => s.push_str(&format!(
                "  {:<case_w$}  {:<verdict_w$}  {:.4} -> {:.4}  {:.4} -> {:.4}  {:.3}{}\n",
                r.case,
                r.effects_text(),
                r.rms[0],
                r.rms[1],
                r.held_out[0],
                r.held_out[1],
                r.held_out[1] / r.held_out[0],
                if r.circular { "  (circular)" } else { "" }
            )),
        }
    }
    if rows.iter().any(|r| r.circular) {
        s.push_str(
            "  (circular): the case's curve was derived from the same recording, so the agreement is partly by construction (its JSON `circularity` says which parts still carry information)\n",
        );
    }
    s
}

/// The summary as CSV text: [`SUMMARY_COLUMNS`], one row per case; the numbers of a failed
/// case are empty.
fn summary_csv(rows: &[SummaryRow]) -> String {
    let mut s = format!("{SUMMARY_COLUMNS}\n");
    for r in rows {
        let (effect, vehicle) = &r.effects[0];
        let number = |v: f64| {
            if v.is_finite() {
                v.to_string()
            } else {
                String::new()
            }
        };
        let cells = [
            csv_cell(&r.case),
            effect.clone(),
            vehicle.clone().unwrap_or_default(),
            number(r.rms[0]),
            number(r.rms[1]),
            number(r.held_out[0]),
            number(r.held_out[1]),
            csv_cell(r.error.as_deref().unwrap_or("")),
        ];
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// `text` as one CSV cell: quoted (inner quotes doubled) when it holds a comma, quote or line
/// break.
fn csv_cell(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::csv_cell;

    #[test]
    fn csv_cells_with_commas_or_quotes_are_quoted() {
        assert_eq!(csv_cell("a.toml"), "a.toml");
        assert_eq!(csv_cell("x, y"), "\"x, y\"");
        assert_eq!(csv_cell("say \"no\""), "\"say \"\"no\"\"\"");
    }
}
