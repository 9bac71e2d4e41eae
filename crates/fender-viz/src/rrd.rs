//! rerun `.rrd` logging of runs. The entity tree:
//!
//! - `world/`: ground, each body (a `Transform3D` per frame) with its boxes as children, and
//!   `world/contact/{point,force,deformation}` while the bumpers touch.
//! - `plots/<quantity>/<series>`: the model's channels on `sim_time` (series styled once, static).
//! - `fd/`: the QS curve(s), the path the run took through the F-D plane, and the current state.
//! - `recording/<quantity>/<series>`: a measured recording over the same panels; after a
//!   diagnosis `recording/diagnosis` holds the explanation and the mismatch window.
//!
//! Several runs go into one file (one stream, one recording per run, one manifest each), with
//! the viewer layout of [`super::rrd_layout`] after them.

use super::render_error::RenderError;
use super::rrd_layout::layout;
use super::rrd_stream::{encode_recordings, EncodeResult, RecordingStream};
use super::run_view::{DiagnosisNote, RunView};
use super::series::{self, Quantity, Rgb, Series};
use fender_core::law::PiecewiseLinear;
use fender_core::{names, Trace};
use fender_core::{BodyTrack, Replay};
use re_log_types::EntityPath;
use re_sdk_types::archetypes::{
    Arrows3D, Boxes3D, LineStrips2D, Points2D, Points3D, RecordingInfo, Scalars, SeriesLines,
    TextDocument, TextLog, Transform3D, ViewCoordinates,
};
use re_sdk_types::components::{Color, FillMode, MediaType};

/// Length of the force arrow per newton, m (1 m for 50 kN).
pub const ARROW_M_PER_N: f64 = 1.0 / 50_000.0;

/// Encodes runs as one `.rrd` stream with a recording per run (one run, or e.g. a sweep's).
/// Recording ids are the run names; a repeated name gets a `-2`, `-3`, ... suffix so every run
/// stays its own recording.
///
/// The same run always encodes to the same bytes:
///
/// ```
/// use fender_core::law::{BumperLaw, PiecewiseLinear, ReboundRule};
/// use fender_core::model::{replay_1d, simulate, Collision, SimOptions};
/// use fender_viz::{encode_runs, RunView};
///
/// let curve = PiecewiseLinear::new(&[(0.0, 0.0), (0.05, 40e3), (0.15, 90e3)]).unwrap();
/// let law = BumperLaw::new(curve, None, ReboundRule::RestitutionLine { restitution: 0.5 })?;
/// let collision = Collision {
///     bullet_mass_kg: 1500.0,
///     target_mass_kg: Some(1200.0),
///     impact_speed_mps: 2.0,
/// };
/// let sim = simulate(&collision, &law, &SimOptions::default())?;
/// let replay = replay_1d(&sim, &collision);
/// let view = RunView::new("example", &sim.trace)
///     .with_replay(&replay)
///     .with_law(&law);
/// let bytes = encode_runs(std::slice::from_ref(&view))?;
/// assert!(bytes.starts_with(b"RRF2"));
/// assert!(encode_runs(&[view])? == bytes);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
///
/// A run whose replay is inconsistent (per-frame lists of different lengths) or that rerun
/// cannot encode.
pub fn encode_runs(runs: &[RunView]) -> Result<Vec<u8>, RenderError> {
    encode_all(runs).map_err(|message| RenderError::failed("encoding the rerun recording", message))
}

fn encode_all(runs: &[RunView]) -> EncodeResult<Vec<u8>> {
    let mut recordings = Vec::with_capacity(runs.len());
    for (k, run) in runs.iter().enumerate() {
        let earlier = runs[..k].iter().filter(|r| r.name == run.name).count();
        let id = match earlier {
            0 => run.name.to_string(),
            n => format!("{}-{}", run.name, n + 1),
        };
        recordings.push(log_run(&id, run).map_err(|e| format!("run {}: {e}", run.name))?);
    }
    recordings.push(layout(runs.iter().any(|r| r.diagnosis.is_some()))?);
    encode_recordings(recordings)
}

/// Logs one run's entities into a new recording with id `recording_id`.
fn log_run(recording_id: &str, run: &RunView) -> EncodeResult<RecordingStream> {
    let mut rec = RecordingStream::new(recording_id);
    rec.log_static(
        &EntityPath::properties().to_string(),
        &RecordingInfo::update_fields().with_name(run.name),
    )?;
    if let Some(replay) = run.replay {
        log_world(&mut rec, replay)?;
    }
    log_series(&mut rec, "plots", run.trace, "")?;
    log_fd_plane(&mut rec, run)?;
    if let Some(recording) = run.recording {
        log_series(&mut rec, "recording", recording, " (recorded)")?;
    }
    if let Some(note) = run.diagnosis {
        log_diagnosis(&mut rec, note)?;
    }
    Ok(rec)
}

fn color(rgb: Rgb) -> Color {
    Color::from_rgb(rgb[0], rgb[1], rgb[2])
}

fn f32x3(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

/// Each plotted channel of `trace` as `root/<quantity>/<series>`.
fn log_series(
    rec: &mut RecordingStream,
    root: &str,
    trace: &Trace,
    suffix: &str,
) -> EncodeResult<()> {
    let times = trace.times();
    for quantity in Quantity::ALL {
        for s in series::series_of(quantity) {
            let Some(values) = trace.values(s.channel) else {
                continue;
            };
            log_scalar_series(rec, root, s, suffix, &times, values)?;
        }
    }
    Ok(())
}

fn log_scalar_series(
    rec: &mut RecordingStream,
    root: &str,
    s: &Series,
    suffix: &str,
    times: &[f64],
    values: &[f64],
) -> EncodeResult<()> {
    let entity = format!("{root}/{}/{}", s.quantity.entity(), s.name);
    let recorded = !suffix.is_empty();
    let rgb = if recorded {
        series::RECORDING_COLOR
    } else {
        s.color
    };
    rec.log_static(
        &entity,
        &SeriesLines::new()
            .with_names([format!("{} [{}]{suffix}", s.name, s.quantity.unit())])
            .with_colors([color(rgb)])
            .with_widths([if recorded { 1.0 } else { 2.0 }]),
    )?;
    let scalars = Scalars::new(values.iter().map(|v| s.display(*v)));
    rec.log_columns(
        &entity,
        times,
        scalars
            .columns_of_unit_batches()
            .map_err(|e| e.to_string())?,
    )
}

/// Checks that every per-frame list of `replay` has one entry per frame time.
fn check_frames(replay: &Replay) -> EncodeResult<()> {
    let frames = replay.times_s.len();
    let mismatch = |what: &str, n: usize| {
        format!("the replay has {frames} frame times but {n} {what}; every per-frame list needs one entry per frame")
    };
    if replay.contacts.len() != frames {
        return Err(mismatch("contact entries", replay.contacts.len()));
    }
    match replay.bodies.iter().find(|b| b.poses.len() != frames) {
        Some(body) => Err(mismatch(
            &format!("poses of {}", body.name),
            body.poses.len(),
        )),
        None => Ok(()),
    }
}

/// Ground, bodies with their boxes, and the contact.
fn log_world(rec: &mut RecordingStream, replay: &Replay) -> EncodeResult<()> {
    check_frames(replay)?;
    rec.log_static("world", &ViewCoordinates::RIGHT_HAND_Z_UP())?;
    log_ground(rec, replay)?;
    for body in &replay.bodies {
        log_body(rec, &replay.times_s, body)?;
    }
    log_contact(rec, replay)
}

fn log_ground(rec: &mut RecordingStream, replay: &Replay) -> EncodeResult<()> {
    let xs = replay
        .bodies
        .iter()
        .flat_map(|b| b.poses.iter().map(|p| p.translation_m[0]));
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) };
    let margin = 8.0;
    let center = [0.5 * (lo + hi), 0.0, -0.01];
    let half = [0.5 * (hi - lo) + margin, 3.0, 0.01];
    rec.log_static(
        "world/ground",
        &Boxes3D::from_centers_and_half_sizes([f32x3(center)], [f32x3(half)])
            .with_colors([color(series::GROUND_COLOR)])
            .with_fill_mode(FillMode::Solid),
    )
}

fn body_color(body: &BodyTrack) -> Rgb {
    match body.name.as_str() {
        "bullet" => series::BULLET_COLOR,
        "target" => series::TARGET_COLOR,
        _ => series::BARRIER_COLOR,
    }
}

fn log_body(rec: &mut RecordingStream, times: &[f64], body: &BodyTrack) -> EncodeResult<()> {
    let entity = format!("world/{}", body.name);
    let base = body_color(body);
    for part in &body.boxes {
        // Bumpers are drawn darker than the body, so the contact zone stands out.
        let shade = if part.name.contains("bumper") {
            0.6
        } else {
            1.0
        };
        let rgb = base.map(|c| (c as f64 * shade) as u8);
        rec.log_static(
            &format!("{entity}/{}", part.name),
            &Boxes3D::from_centers_and_half_sizes(
                [f32x3(part.center_m)],
                [f32x3(part.half_extents_m)],
            )
            .with_colors([color(rgb)])
            .with_fill_mode(FillMode::Solid)
            .with_labels([format!("{} {}", body.name, part.name)])
            .with_show_labels(false),
        )?;
    }
    let transforms = Transform3D::update_fields()
        .with_many_translation(body.poses.iter().map(|p| f32x3(p.translation_m)))
        .with_many_quaternion(body.poses.iter().map(|p| {
            let [x, y, z, w] = p.rotation_xyzw;
            re_sdk_types::datatypes::Quaternion::from_xyzw([x as f32, y as f32, z as f32, w as f32])
        }));
    rec.log_columns(
        &entity,
        times,
        transforms
            .columns_of_unit_batches()
            .map_err(|e| e.to_string())?,
    )
}

/// Contact point, force arrow and the crushed zone, one (or no) instance per frame.
fn log_contact(rec: &mut RecordingStream, replay: &Replay) -> EncodeResult<()> {
    let contacts: Vec<_> = replay.contacts.iter().flatten().collect();
    let lengths: Vec<usize> = replay
        .contacts
        .iter()
        .map(|c| usize::from(c.is_some()))
        .collect();
    let times = &replay.times_s;
    let points = contacts.iter().map(|c| f32x3(c.point_m));
    rec.log_static(
        "world/contact/point",
        &Points3D::update_fields()
            .with_colors([color(series::FORCE_COLOR)])
            .with_radii([0.03f32]),
    )?;
    let columns = Points3D::update_fields()
        .with_positions(points.clone())
        .columns(lengths.iter().copied())
        .map_err(|e| e.to_string())?;
    rec.log_columns("world/contact/point", times, columns)?;

    rec.log_static(
        "world/contact/force",
        &Arrows3D::update_fields().with_colors([color(series::FORCE_COLOR)]),
    )?;
    let columns = Arrows3D::update_fields()
        .with_origins(points)
        .with_vectors(
            contacts
                .iter()
                .map(|c| f32x3(c.force_n.map(|f| f * ARROW_M_PER_N))),
        )
        .with_labels(contacts.iter().map(|c| {
            let magnitude = c.force_n.iter().map(|f| f * f).sum::<f64>().sqrt();
            format!("{:.1} kN", magnitude * 1e-3)
        }))
        .columns(lengths.iter().copied())
        .map_err(|e| e.to_string())?;
    rec.log_columns("world/contact/force", times, columns)?;

    rec.log_static(
        "world/contact/deformation",
        &Boxes3D::update_fields()
            .with_colors([color(series::DEFORMATION_COLOR)])
            .with_fill_mode(FillMode::Solid),
    )?;
    let columns = Boxes3D::update_fields()
        .with_centers(contacts.iter().map(|c| f32x3(c.point_m)))
        .with_half_sizes(
            contacts
                .iter()
                .map(|c| crush_zone_half_sizes(c.normal, c.deformation_m)),
        )
        .with_labels(
            contacts
                .iter()
                .map(|c| format!("{:.1} cm", c.deformation_m * 100.0)),
        )
        .columns(lengths.iter().copied())
        .map_err(|e| e.to_string())?;
    rec.log_columns("world/contact/deformation", times, columns)
}

/// Half sizes of the box drawn for the crushed zone: the deformation along the contact normal,
/// a bumper-sized face across it (axis-aligned, so exact for normals along an axis).
fn crush_zone_half_sizes(normal: [f64; 3], deformation_m: f64) -> [f32; 3] {
    const ACROSS_HALF_M: [f64; 3] = [0.6, 0.6, 0.08];
    let along = 0.5 * deformation_m.max(0.0);
    let mut half = [0.0f32; 3];
    for k in 0..3 {
        let n = normal[k].abs().min(1.0);
        half[k] = (n * along + (1.0 - n) * ACROSS_HALF_M[k]) as f32;
    }
    half
}

/// `fd/`: the QS curves, the simulated path and the moving state. The 2-D view's y axis points
/// down, so force is logged as −kN (force up on screen); x is deformation in cm.
fn log_fd_plane(rec: &mut RecordingStream, run: &RunView) -> EncodeResult<()> {
    let to_screen = |d_m: f64, f_n: f64| [(d_m * 100.0) as f32, (-f_n * 1e-3) as f32];
    if let Some(law) = run.law {
        log_curve(
            rec,
            "fd/qs_compression",
            law.compression(),
            "QS compression",
            to_screen,
        )?;
        if let Some(rebound) = law.qs_rebound() {
            log_curve(rec, "fd/qs_rebound", rebound, "QS rebound", to_screen)?;
        }
    }
    let trace = run.trace;
    let (Some(d), Some(f)) = (
        trace.values(names::DEFORMATION),
        trace.values(names::CONTACT_FORCE),
    ) else {
        return Ok(());
    };
    let in_contact = contact_span(f);
    let path: Vec<[f32; 2]> = (0..in_contact).map(|i| to_screen(d[i], f[i])).collect();
    rec.log_static(
        "fd/path",
        &LineStrips2D::new([path.clone()])
            .with_colors([color(series::FORCE_COLOR)])
            .with_labels(["simulated path"]),
    )?;
    rec.log_static(
        "fd/state",
        &Points2D::update_fields()
            .with_colors([color(series::FORCE_COLOR)])
            .with_radii([0.3f32]),
    )?;
    let times = trace.times();
    let columns = Points2D::update_fields()
        .with_positions(path)
        .columns_of_unit_batches()
        .map_err(|e| e.to_string())?;
    rec.log_columns("fd/state", &times[..in_contact], columns)
}

/// Number of leading samples up to and including the last one with a positive force, plus one
/// (the return to zero).
fn contact_span(force: &[f64]) -> usize {
    force
        .iter()
        .rposition(|f| *f > 0.0)
        .map_or(0, |last| (last + 2).min(force.len()))
}

fn log_curve(
    rec: &mut RecordingStream,
    entity: &str,
    curve: &PiecewiseLinear,
    label: &str,
    to_screen: impl Fn(f64, f64) -> [f32; 2],
) -> EncodeResult<()> {
    let points: Vec<[f32; 2]> = curve.points().map(|(d, f)| to_screen(d, f)).collect();
    rec.log_static(
        entity,
        &LineStrips2D::new([points])
            .with_colors([color(series::QS_CURVE_COLOR)])
            .with_labels([label]),
    )
}

/// `recording/diagnosis`: the explanation (static) and the window's edges as log events.
fn log_diagnosis(rec: &mut RecordingStream, note: &DiagnosisNote) -> EncodeResult<()> {
    let w = note.window;
    let text = format!(
        "## Diagnosis\n\nMismatch window: {:.1} ms to {:.1} ms.\n\n{}\n",
        w.t0_s * 1e3,
        w.t1_s * 1e3,
        note.explanation
    );
    rec.log_static(
        "recording/diagnosis",
        &TextDocument::new(text).with_media_type(MediaType::markdown()),
    )?;
    let columns = TextLog::update_fields()
        .with_many_text(["mismatch window begins", "mismatch window ends"])
        .with_many_color([color(series::WINDOW_COLOR); 2])
        .columns_of_unit_batches()
        .map_err(|e| e.to_string())?;
    rec.log_columns("recording/diagnosis/window", &[w.t0_s, w.t1_s], columns)
}
