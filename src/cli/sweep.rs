//! `fender sweep CASE --vertical-offset A..B:STEP [--lateral-offset A..B:STEP]`: the 3-D model
//! at a grid of bumper offsets, in parallel, written as CSV, JSON and a PNG plot; with
//! `--shard K/N`, only shard K of the grid's points, written as a partial result, which
//! `fender merge` turns into the same files.

use super::budget::Estimate;
use super::partial::{self, partial_json, Parts, Runs, Shard};
use super::simulate::SuspensionArg;
use super::visual_args::write_rrd;
use crate::output::Outputs;
use fender_core::law::BumperLaw;
use fender_core::Case;
use fender_core::Inputs;
use fender_core::Result;
use fender_viz::RunView;
use fender_viz::{render_sweep_png, SweepAxis};
use fender_world::{describe_rule, require_axis, run_sweep, sweep_csv, sweep_grid};
use fender_world::{simulate_3d, Capture, Crash3d, Offsets, OrientationRule, SweepRow};
use fender_world::{OffsetRange, SweepReport};
use indicatif::{ProgressBar, ProgressStyle};
use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// Arguments of `sweep`.
#[derive(Debug, Clone, clap::Args)]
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
    /// Run only shard K of N of the grid's points (1 ≤ K ≤ N) and write them to PREFIX.json as
    /// a partial result (default prefix: the case's name, then `_sweep_shard-K-of-N`); `fender
    /// merge` combines the N parts into the sweep's JSON, CSV and PNG, byte for byte.
    #[arg(long, value_name = "K/N", value_parser = Shard::parse, conflicts_with = "rrd")]
    pub shard: Option<Shard>,
}

/// The files a sweep's report goes to (each one optional for a merge).
#[derive(Debug, Clone, Default)]
pub struct Files {
    /// The table of points.
    pub csv: Option<PathBuf>,
    /// The JSON of the sweep.
    pub json: Option<PathBuf>,
    /// The plot.
    pub png: Option<PathBuf>,
    /// One recording per point (only a sweep that runs its points can write it).
    pub rrd: Option<PathBuf>,
}

impl Files {
    fn all(&self) -> impl Iterator<Item = &Path> {
        [&self.csv, &self.json, &self.png, &self.rrd]
            .into_iter()
            .filter_map(Option::as_deref)
    }
}

/// Runs `sweep`: the whole grid, or with `--shard` one shard of it; `argv` is the command line
/// (stored in a partial result).
pub fn run(args: Args, argv: &[OsString], inputs: &Inputs, outputs: &mut Outputs) -> Result<()> {
    let study = Study::open(&args, inputs)?;
    let prefix = match (&args.out, args.shard) {
        (Some(prefix), _) => {
            crate::output::require_file_name(prefix, "--out")?;
            prefix.clone()
        }
        (None, None) => PathBuf::from(format!("{}_sweep", file_name_part(&study.case.name))),
        (None, Some(s)) => PathBuf::from(format!(
            "{}_sweep_shard-{}-of-{}",
            file_name_part(&study.case.name),
            s.index,
            s.count
        )),
    };
    let with_extension = |ext: &str| {
        let mut p = prefix.clone().into_os_string();
        p.push(ext);
        Some(PathBuf::from(p))
    };
    let files = match args.shard {
        Some(_) => Files {
            json: with_extension(".json"),
            ..Files::default()
        },
        None => Files {
            csv: with_extension(".csv"),
            json: with_extension(".json"),
            png: with_extension(".png"),
            rrd: args.rrd.clone(),
        },
    };
    outputs.check(files.all())?;
    let identity = match args.shard {
        Some(_) => Some(study.identify(&args, inputs)?),
        None => None,
    };
    let grid = match args.shard {
        Some(shard) => &study.grid[shard.runs(study.grid.len())],
        None => &study.grid[..],
    };
    let estimate = Estimate::measure(grid.len() as u64, || {
        let (vertical_m, lateral_m) = study.grid[0];
        // Only the time of the run matters here; the sweep reports every point's result.
        let _ = simulate_3d(
            &study.crash.with_offsets(Offsets {
                vertical_m,
                lateral_m,
            }),
            &study.law,
            &study.rule,
            // Timed as the sweep's points run: with their trace and replay only for `--rrd`.
            &fender_world::Options3d {
                capture: if args.rrd.is_some() {
                    Capture::Full
                } else {
                    Capture::SummaryOnly
                },
                ..study.options
            },
        );
    });
    estimate.check(
        &args.case,
        "--vertical-offset × --lateral-offset",
        args.force,
    )?;
    estimate.announce_without_bar(&format!("sweep {}", study.case.name));
    super::warn_envelope(&study.case);
    for note in &study.crash.notes {
        eprintln!("note: {note}");
    }
    eprintln!("{}", describe_rule(&study.rule));
    let rows = study.run(grid, files.rrd.is_some(), &estimate);
    match (args.shard, identity) {
        (Some(shard), Some(identity)) => {
            let json = files.json.as_deref().expect("a shard writes its JSON");
            write_shard(&identity, argv, shard, &study, &rows, json, outputs)
        }
        _ => report(&args, &study, &rows, &files, outputs),
    }
}

/// Merges the N `parts` of the sweep that the command line `args` (read back from the parts)
/// describes into the `files` asked for, as the whole sweep writes them.
pub fn merge(
    args: Args,
    files: &Files,
    parts: &Parts,
    inputs: &Inputs,
    outputs: &mut Outputs,
) -> Result<()> {
    let study = Study::open(&args, inputs)?;
    parts.check_study(&study.identify(&args, inputs)?, inputs)?;
    outputs.check(files.all())?;
    let rows: Vec<SweepRow> = parts.results()?;
    super::warn_envelope(&study.case);
    report(&args, &study, &rows, files, outputs)
}

/// One sweep: the case, its law and vehicles, and the grid of offsets.
struct Study {
    case: Case,
    law: BumperLaw,
    rule: OrientationRule,
    crash: Crash3d,
    options: fender_world::Options3d,
    /// The points, vertical outer, lateral inner.
    grid: Vec<(f64, f64)>,
}

impl Study {
    /// Reads the case, its law and vehicles, and lays out the grid `args` ask for.
    fn open(args: &Args, inputs: &Inputs) -> Result<Study> {
        let case = Case::load(inputs, &args.case)?;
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
        check_grid_size(
            &args.case,
            (vertical.len() * lateral.len()) as u64,
            args.rrd.is_some(),
        )?;
        let grid = sweep_grid(&vertical, &lateral);
        Ok(Study {
            options: args.suspension.options(2e-4),
            case,
            law,
            rule,
            crash,
            grid,
        })
    }

    /// The study's identity for a partial result.
    fn identify(&self, args: &Args, inputs: &Inputs) -> Result<partial::Study> {
        let options = Args {
            case: PathBuf::new(),
            out: None,
            force: false,
            rrd: None,
            shard: None,
            ..args.clone()
        };
        partial::Study::identify("sweep", &format!("{options:?}"), inputs, &args.case)
    }

    /// Runs the points `grid` in parallel under a progress bar; with `keep_runs` each row keeps
    /// its trace and replay.
    fn run(&self, grid: &[(f64, f64)], keep_runs: bool, estimate: &Estimate) -> Vec<SweepRow> {
        let bar = ProgressBar::new(grid.len() as u64).with_style(
            ProgressStyle::with_template(
                "{prefix} [{bar:40}] {pos}/{len} runs, {elapsed} elapsed, eta {eta}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        bar.set_prefix(format!(
            "sweep {} ({})",
            self.case.name,
            estimate.describe()
        ));
        let rows = run_sweep(
            &self.crash,
            &self.law,
            &self.rule,
            &self.options,
            grid,
            keep_runs,
            &|| bar.inc(1),
        );
        bar.finish();
        rows
    }
}

/// Stages the partial result of shard `shard` of `study` (its `rows`) for `json`.
fn write_shard(
    identity: &partial::Study,
    argv: &[OsString],
    shard: Shard,
    study: &Study,
    rows: &[SweepRow],
    json: &Path,
    outputs: &mut Outputs,
) -> Result<()> {
    let total = study.grid.len();
    let runs = shard.runs(total);
    let held = Runs {
        first: runs.start,
        count: runs.len(),
        total,
    };
    let text = partial_json(json, identity, argv, (shard, held), None, rows)?;
    super::write_json(outputs, json, &text)?;
    let failed = rows.iter().filter(|r| r.error.is_some()).count();
    crate::console::print(format_args!(
        "sweep {} shard {}/{}: points {}..{} of {total} ({failed} could not be simulated); wrote {}\n",
        study.case.name,
        shard.index,
        shard.count,
        runs.start,
        runs.end,
        json.display()
    ));
    Ok(())
}

/// Stages the sweep's `files` from its `rows` and says what was written; refuses a sweep none
/// of whose points could be simulated.
fn report(
    args: &Args,
    study: &Study,
    rows: &[SweepRow],
    files: &Files,
    outputs: &mut Outputs,
) -> Result<()> {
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
    if let Some(path) = &files.csv {
        outputs.write(path, sweep_csv(rows).as_bytes())?;
    }
    if let Some(path) = &files.json {
        let report = SweepReport {
            case: &study.case.name,
            model: "3d",
            suspension,
            orientation_rule: describe_rule(&study.rule),
            rows,
        };
        let json = serde_json::to_string_pretty(&report).expect("sweep serialises");
        super::write_json(outputs, path, &json)?;
    }
    if let Some(path) = &files.png {
        let title = format!(
            "{}: 3-D orientation sweep ({suspension} suspension)",
            study.case.name
        );
        let axis = if args.vertical_offset.is_some() {
            SweepAxis::Vertical
        } else {
            SweepAxis::Lateral
        };
        let png = render_sweep_png(&title, rows, axis).map_err(|e| e.for_output(path))?;
        outputs.write(path, &png)?;
    }
    if let Some(path) = &files.rrd {
        write_sweep_rrd(outputs, path, &study.case.name, &study.law, rows)?;
        crate::console::print(format_args!("wrote {}\n", path.display()));
    }
    let failed = rows.iter().filter(|r| r.error.is_some()).count();
    let written: Vec<String> = [&files.csv, &files.json, &files.png]
        .into_iter()
        .filter_map(|p| p.as_ref().map(|p| p.display().to_string()))
        .collect();
    crate::console::print(format_args!(
        "{} runs ({} could not be simulated); wrote {}\n",
        rows.len(),
        failed,
        written.join(", ")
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
