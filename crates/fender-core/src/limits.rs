//! The physical range of every number fender reads (case, command line, curve, recording, URDF).
//! A value outside its range is refused with the key, the range and the unit; docs/hardening.md
//! tabulates them with the physical reason of each bound. A range says what is physically
//! impossible or cannot be computed; what lies outside the paper's validated envelope but is
//! possible runs with a warning ([`crate::envelope`]).

/// A closed interval of acceptable values of one quantity, with its unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Smallest acceptable value.
    pub min: f64,
    /// Largest acceptable value.
    pub max: f64,
    /// The unit, as written in messages.
    pub unit: &'static str,
}

impl Range {
    /// `Ok` when `value` is finite and within the range, else the problem in words
    /// ("must be in [1, 100000] kg, got 1e308").
    ///
    /// # Errors
    ///
    /// The problem in words when `value` is not finite or lies outside the range.
    pub fn check(&self, value: f64) -> Result<f64, String> {
        if !value.is_finite() {
            return Err(format!("is not finite ({value}); {}", self.expected()));
        }
        if value <= 0.0 && self.min > 0.0 {
            return Err(format!(
                "must be > 0 ({}), got {}",
                self.expected().trim_start_matches("must be "),
                readable(value)
            ));
        }
        if value < self.min || value > self.max {
            return Err(format!("{}, got {}", self.expected(), readable(value)));
        }
        Ok(value)
    }

    /// "must be in [min, max] unit".
    pub fn expected(&self) -> String {
        format!(
            "must be in [{}, {}] {}",
            readable(self.min),
            readable(self.max),
            self.unit
        )
        .trim_end()
        .to_string()
    }
}

/// `v` as a person reads it: plain for ordinary magnitudes, else in exponent form (`1e308`).
fn readable(v: f64) -> String {
    let magnitude = v.abs();
    if v == 0.0 || (1e-3..1e6).contains(&magnitude) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

const fn range(min: f64, max: f64, unit: &'static str) -> Range {
    Range { min, max, unit }
}

/// A vehicle's mass: a motorcycle-and-rider to a loaded heavy truck.
pub const MASS_KG: Range = range(1.0, 1e5, "kg");
/// Closing speed at first contact: up to 100 m/s (360 km/h), beyond any closing speed of road
/// vehicles in a crash test or a road crash; below 1 mm/s nothing is measurable. Speeds above
/// the paper's low-speed tests run with a warning ([`crate::envelope`]).
pub const IMPACT_SPEED_MPS: Range = range(1e-3, 100.0, "m/s");
/// Mass between the load cells and the bumper face (M_BP of Eq. 1).
pub const PLATE_MASS_KG: Range = range(0.0, 1e4, "kg");
/// 3-D bumper offsets from the matched orientation.
pub const OFFSET_M: Range = range(-1.0, 1.0, "m");
/// Straight-line segments fitted to a compression branch.
pub const SEGMENTS: Range = range(1.0, 1000.0, "segments");
/// Bumper deformation in a curve or a recording: at most 10 m, more than the crushable length of
/// two vehicles together (crush beyond bumper depths runs with a warning, [`crate::envelope`]).
/// Below zero it is a signed sensor's growing distance after separation (metres per second of
/// record), so only a gross error is refused; a curve drops its rows below zero anyway.
pub const DEFORMATION_M: Range = range(-1e3, 10.0, "m");
/// Bumper or load-cell force in a curve or a recording.
pub const FORCE_N: Range = range(-1e7, 1e7, "N");
/// Accelerometer reading in a recording (about ±10 000 g).
pub const ACCEL_MPS2: Range = range(-1e5, 1e5, "m/s^2");
/// A time on a recording's clock.
pub const TIME_S: Range = range(-1e5, 1e5, "s");
/// A channel's scale factor after conversion to SI.
pub const CHANNEL_SCALE: Range = range(-1e6, 1e6, "");
/// The trace sampling interval `--dt`: at most 10 ms (a pulse lasts about 100 ms), at least
/// 10 µs, which bounds a run to 300 000 samples (3 s of simulated time).
pub const SAMPLE_DT_S: Range = range(1e-5, 1e-2, "s");

/// A recording's sampling interval: 10 MHz to 10 Hz.
pub const RECORDING_DT_S: Range = range(1e-7, 0.1, "s");

/// The range of an interchange recording or curve channel, by its name.
pub fn of_channel(name: &str) -> Range {
    if name.starts_with("time") {
        TIME_S
    } else if name.ends_with("_mps2") {
        ACCEL_MPS2
    } else if name.ends_with("_m") {
        DEFORMATION_M
    } else {
        FORCE_N
    }
}

/// A damage-matched maximum deformation (`reconstruct --max-deformation`): 0.1 mm to the
/// deformation limit of [`DEFORMATION_M`]. How far it may lie beyond the case's curve is the
/// answer check's rule ([`crate::bounds`]).
pub const MAX_DEFORMATION_M: Range = range(1e-4, 10.0, "m");

/// A braking coefficient at the wheels (`brake_mu`): a brake can pass to the road at most what
/// the tyre's friction allows, below 1.2 for road tyres on dry asphalt and about 2 for racing
/// slicks; "in gear" is an equivalent coefficient below it.
pub const BRAKE_MU: Range = range(0.0, 2.0, "");
/// The bullet's braking onset relative to first contact: a car braking at 1 g stops from
/// 100 m/s within about 10 s, so no braking that the crash interrupts began longer before it;
/// the 3-D model steps the approach from the onset at its crash step.
pub const BRAKE_ONSET_S: Range = range(-10.0, 10.0, "s");
/// A rolling-resistance coefficient: 0.01–0.02 for car tyres on asphalt, about 0.3 in loose
/// sand; 0.5 is a flat tyre in soft ground.
pub const ROLLING_RESISTANCE: Range = range(0.0, 0.5, "");
/// Coulomb friction between the bumper faces (case and URDF): painted steel and plastics on
/// steel lie at 0.2–0.4, rubber on rubber near 1; beyond 2 no dry contact of vehicle
/// materials reaches.
pub const FACE_FRICTION: Range = range(0.0, 2.0, "");
/// A wheel's suspension spring (URDF `stiffness_npm`): cars have 15–60 kN/m, heavy trucks up to
/// about 500 kN/m; beyond 10⁶ N/m the spring is stiffer than the tyre under it (a rigid mount:
/// use the locked suspension), and the 0.4 ms crash step resolves springs up to that rate on the
/// lightest wheel (1 kg: period 6 ms).
pub const SUSPENSION_STIFFNESS_NPM: Range = range(1e2, 1e6, "N/m");
/// A wheel's suspension damper (URDF `damping_nspm`): cars have 1–5 kN·s/m; 10⁵ N·s/m is
/// twenty times any road vehicle's damper.
pub const SUSPENSION_DAMPING_NSPM: Range = range(1.0, 1e5, "N·s/m");

/// Parses a number on the command line and checks it against `range`.
fn parse_within(text: &str, range: Range) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number ({})", range.expected()))?;
    range.check(value)
}

/// Parses `--dt` (a clap value parser): a number within [`SAMPLE_DT_S`].
///
/// # Errors
///
/// The problem in words when `text` is not a number or lies outside [`SAMPLE_DT_S`].
pub fn parse_sample_dt(text: &str) -> Result<f64, String> {
    parse_within(text, SAMPLE_DT_S)
}

/// Parses `--max-deformation` (a clap value parser): a number within [`MAX_DEFORMATION_M`].
///
/// # Errors
///
/// The problem in words when `text` is not a number or lies outside [`MAX_DEFORMATION_M`].
pub fn parse_max_deformation(text: &str) -> Result<f64, String> {
    parse_within(text, MAX_DEFORMATION_M)
}

/// Parses a count on the command line (a clap value parser for `uncertainty --samples`,
/// `--sensitivity-samples` and `--batch`): a whole number, written out or with an exponent
/// (`10000`, `1e4`, `2.5e3`). How many runs a count may ask for is the command's to judge.
///
/// # Errors
///
/// The problem in words when `text` is not a whole number of at least 0 that fits a count.
pub fn parse_count(text: &str) -> Result<usize, String> {
    let t = text.trim();
    if let Ok(n) = t.parse::<usize>() {
        return Ok(n);
    }
    let value: f64 = t
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number (e.g. 10000 or 1e4)"))?;
    if !(value >= 0.0 && value.is_finite() && value.fract() == 0.0) {
        return Err(format!(
            "`{text}` is not a whole number of at least 0 (e.g. 10000 or 1e4)"
        ));
    }
    if value >= usize::MAX as f64 {
        return Err(format!("`{text}` is more than a count can hold"));
    }
    Ok(value as usize)
}
