//! `fender sweep CASE --vertical-offset A..B:STEP [--lateral-offset A..B:STEP]`: the 3-D model
//! at a grid of bumper offsets, in parallel, written as CSV, JSON and a PNG plot.

use super::budget::Estimate;
use super::simulate::SuspensionArg;
use super::visual_args::write_rrd;
use crate::output::Outputs;
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Result;
use fender_viz::RunView;
use fender_viz::{render_sweep_png, SweepAxis};
use fender_world::{describe_rule, require_axis, run_sweep, sweep_csv, OffsetRange, SweepReport};
use fender_world::{simulate_3d, Crash3d, Offsets, OrientationRule};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

/// Arguments of `sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The case file (TOML).
    pub case: PathBuf,
    /// Vertical offsets of the bullet's bumper, A..B:STEP in metres (e.g. -0.05..0.05:0.005).
    #[arg(long, allow_hyphen_values = true, value_parser = OffsetRange::parse)]
    pub vertical_offset: Option<OffsetRange>,
    /// Lateral offsets of the bullet (+ to its left), A..B:STEP in metres.
    #[arg(long, allow_hyphen_values = true, value_parser = OffsetRange::parse)]
    pub lateral_offset: Option<OffsetRange>,
    /// Wheel attachment of the 3-D model.
    #[arg(long, value_enum, default_value_t = SuspensionArg::Sprung)]
    pub suspension: SuspensionArg,
    /// Output prefix: writes PREFIX.csv, PREFIX.json and PREFIX.png (default: the case's name,
    /// with any character that could form a path replaced by `_`, then `_sweep`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run even when the sweep is estimated at more than an hour (the estimate is the points
    /// times the measured time of one run of the case).
    #[arg(long)]
    pub force: bool,
    /// Also write a rerun file with one recording per sweep point.
    #[arg(long, value_name = "OUT.rrd")]
    pub rrd: Option<PathBuf>,
}

/// Runs `sweep`.
pub fn run(args: Args, inputs: &Inputs, outputs: &mut Outputs) -> Result<()> {
    let case = Case::load(inputs, &args.case)?;
    let prefix = match args.out {
        Some(prefix) => {
            crate::output::require_file_name(&prefix, "--out")?;
            prefix
        }
        None => PathBuf::from(format!("{}_sweep", file_name_part(&case.name))),
    };
    require_axis(
        &args.case,
        args.vertical_offset.is_some(),
        args.lateral_offset.is_some(),
    )?;
    let law = case.law_with(
        inputs,
        super::simulate::recording_restitution(inputs, &case)?,
    )?;
    let rule = OrientationRule::for_case(inputs, &case)?;
    let crash = Crash3d::from_case(inputs, &case)?;
    let vertical = args
        .vertical_offset
        .map_or(vec![case.bullet.vertical_offset_m], |r| r.values());
    let lateral = args
        .lateral_offset
        .map_or(vec![case.bullet.lateral_offset_m], |r| r.values());
    let axis = if args.vertical_offset.is_some() {
        SweepAxis::Vertical
    } else {
        SweepAxis::Lateral
    };
    let total = (vertical.len() * lateral.len()) as u64;
    check_grid_size(&args.case, total, args.rrd.is_some())?;
    let with_extension = |ext: &str| {
        let mut p = prefix.clone().into_os_string();
        p.push(ext);
        PathBuf::from(p)
    };
    let (csv_path, json_path, png_path) = (
        with_extension(".csv"),
        with_extension(".json"),
        with_extension(".png"),
    );
    outputs.check(
        [&csv_path, &json_path, &png_path]
            .into_iter()
            .chain(&args.rrd)
            .map(PathBuf::as_path),
    )?;
    let options = args.suspension.options(2e-4);
    let estimate = Estimate::measure(total, || {
        let offsets = Offsets {
            vertical_m: vertical[0],
            lateral_m: lateral[0],
        };
        // Only the time of the run matters here; the sweep reports every point's result.
        let _ = simulate_3d(&crash.with_offsets(offsets), &law, &rule, &options);
    });
    estimate.check(
        &args.case,
        "--vertical-offset × --lateral-offset",
        args.force,
    )?;
    estimate.announce_without_bar(&format!("sweep {}", case.name));
    super::warn_envelope(&case);
    for note in &crash.notes {
        eprintln!("note: {note}");
    }
    let description = describe_rule(&rule);
    eprintln!("{description}");
    let bar = ProgressBar::new(total).with_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} runs, {elapsed} elapsed, eta {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.set_prefix(format!("sweep {} ({})", case.name, estimate.describe()));
    let keep_runs = args.rrd.is_some();
    let rows = run_sweep(
        &crash,
        &law,
        &rule,
        &options,
        &vertical,
        &lateral,
        keep_runs,
        &|| bar.inc(1),
    );
    bar.finish();
    if let Some(first) = rows.iter().find_map(|r| r.error.as_deref()) {
        if rows.iter().all(|r| r.error.is_some()) {
            return Err(fender_core::Error::Solver(format!(
                "{}: none of the {} sweep points could be simulated (first: {first}); nothing written",
                args.case.display(),
                rows.len()
            )));
        }
    }
    let suspension = match args.suspension {
        SuspensionArg::Sprung => "sprung",
        SuspensionArg::Locked => "locked",
    };
    let report = SweepReport {
        case: &case.name,
        model: "3d",
        suspension,
        orientation_rule: description,
        rows: &rows,
    };
    let json = serde_json::to_string_pretty(&report).expect("sweep serialises");
    outputs.write(&csv_path, sweep_csv(&rows).as_bytes())?;
    super::write_json(outputs, &json_path, &json)?;
    let title = format!(
        "{}: 3-D orientation sweep ({suspension} suspension)",
        case.name
    );
    let png = render_sweep_png(&title, &rows, axis).map_err(|e| e.for_output(&png_path))?;
    outputs.write(&png_path, &png)?;
    if let Some(path) = &args.rrd {
        write_sweep_rrd(outputs, path, &case.name, &law, &rows)?;
        crate::console::print(format_args!("wrote {}\n", path.display()));
    }
    let failed = rows.iter().filter(|r| r.error.is_some()).count();
    crate::console::print(format_args!(
        "{} runs ({} could not be simulated); wrote {}, {}, {}\n",
        rows.len(),
        failed,
        csv_path.display(),
        json_path.display(),
        png_path.display()
    ));
    Ok(())
}

/// `name` made safe as part of a file name in the current folder: every character other than a
/// letter, a digit or one of ` _-+.,=()` becomes `_`, and so does a leading `.`, so a case's
/// name never forms a path elsewhere (`../../x` gives `_._.._x`), nor a hidden file.
fn file_name_part(name: &str) -> String {
    let safe: String = name
        .chars()
        .enumerate()
        .map(|(i, c)| {
            let allowed = c.is_alphanumeric() || " _-+.,=()".contains(c);
            if allowed && !(i == 0 && c == '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.is_empty() {
        "case".to_string()
    } else {
        safe
    }
}

/// The most points of one sweep (time: about 0.1 s of CPU each).
const MAX_SWEEP_POINTS: u64 = 10_000;
/// The most points of a sweep with `--rrd`, which keeps every run in memory (about 1 MB each).
const MAX_SWEEP_POINTS_WITH_RRD: u64 = 500;

/// Refuses a grid whose time or memory would be unbounded, before anything runs.
fn check_grid_size(case: &std::path::Path, points: u64, with_rrd: bool) -> Result<()> {
    let (limit, why) = if with_rrd {
        (
            MAX_SWEEP_POINTS_WITH_RRD,
            "with --rrd every run is kept in memory",
        )
    } else {
        (MAX_SWEEP_POINTS, "each point is a 3-D simulation")
    };
    if points > limit {
        return Err(fender_core::InputError::at(
            case,
            "--vertical-offset × --lateral-offset",
            format!("the sweep grid has {points} points, more than {limit} ({why})"),
            "use larger steps or a narrower range",
        )
        .into());
    }
    Ok(())
}

/// Stages one rerun recording per successful sweep point, named by its offsets.
fn write_sweep_rrd(
    outputs: &mut Outputs,
    path: &std::path::Path,
    case_name: &str,
    law: &fender_core::law::BumperLaw,
    rows: &[fender_world::SweepRow],
) -> Result<()> {
    let names: Vec<String> = rows
        .iter()
        .map(|r| {
            format!(
                "{case_name} vertical {:+.3} m lateral {:+.3} m",
                r.vertical_offset_m, r.lateral_offset_m
            )
        })
        .collect();
    let views: Vec<RunView> = rows
        .iter()
        .zip(&names)
        .filter_map(|(row, name)| {
            row.run
                .as_ref()
                .map(|(trace, replay)| RunView::new(name, trace).with_replay(replay).with_law(law))
        })
        .collect();
    write_rrd(outputs, path, &views)
}
