//! The exact event-driven solution of the 1-D model with braking and rolling resistance.
//!
//! On a piece of motion the bumper force is one line of the law, F = a + b·χ, and each vehicle
//! either slides (its resistance adds a constant acceleration −sign(v)·k·g) or is held at rest by
//! static friction (a rigid barrier is always held). The relative motion then obeys
//! μ_eff·χ̈ = −(F + c) with a constant c, so it keeps the closed forms of [`SegmentMotion`]: a
//! constant force only shifts the piece's equilibrium. A piece ends at the first event: a kink
//! of the law, a turning point of χ, a held vehicle breaking away (F reaching k·m·g), a sliding
//! vehicle stopping (a root of its closed-form velocity, bracketed and bisected to machine
//! precision), or the bullet's brake onset. Without resistance the pieces are exactly those of
//! the paper's model.

use super::resistance::{decel_limit, Resistance};
use super::segment_motion::SegmentMotion;
use crate::error::{Error, Result};
use crate::law::{BumperLaw, PiecewiseLinear};

/// Which branch of the law a piece of motion is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Deformation increasing along the compression curve.
    Compression,
    /// On the rebound branch below the largest deformation (unloading, or reloading).
    Rebound,
    /// The bumpers are apart (no force).
    Separated,
}

/// How one vehicle moves on a piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Free to move; its braking and rolling resistance add this constant acceleration, m/s².
    Sliding {
        /// −sign(v)·k·g (0 when no resistance acts).
        resistance_mps2: f64,
    },
    /// At rest, held by static friction (or a rigid barrier).
    Held,
}

impl Mode {
    fn resistance(self) -> f64 {
        match self {
            Mode::Sliding { resistance_mps2 } => resistance_mps2,
            Mode::Held => 0.0,
        }
    }
}

/// Positions and velocities of both bumper faces (x along the bullet's travel; zero at contact).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// Bullet face position, m.
    pub x_bullet_m: f64,
    /// Bullet velocity, m/s.
    pub v_bullet_mps: f64,
    /// Target face position, m.
    pub x_target_m: f64,
    /// Target velocity, m/s.
    pub v_target_mps: f64,
}

/// One piece of exactly solved motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// The closed-form relative motion χ(t); its intercept holds the resistance term c.
    pub motion: SegmentMotion,
    /// End time, s (infinite for a final rest).
    pub t1_s: f64,
    /// Branch of the law.
    pub phase: Phase,
    /// The law's line on this piece, F = a + b·χ: (a in N, b in N/m); zero when separated.
    pub law_line: (f64, f64),
    /// The bullet's mode.
    pub bullet: Mode,
    /// The target's mode.
    pub target: Mode,
    /// Both faces at the start.
    pub start: Kinematics,
    /// Both faces at the end (the start for a final rest).
    pub end: Kinematics,
    /// Deformation at the end, m.
    pub chi1_m: f64,
    /// Share of the relative motion taken by the bullet (1 when the target is held).
    bullet_share: f64,
    /// Acceleration of the mass-weighted reference position, m/s².
    reference_accel_mps2: f64,
}

impl Piece {
    /// Bumper force at deformation `chi`, N (never negative).
    pub fn force(&self, chi: f64) -> f64 {
        (self.law_line.0 + self.law_line.1 * chi).max(0.0)
    }

    /// Deformation and both faces' motion at time `t_s` within the piece.
    pub fn state_at(&self, t_s: f64) -> (f64, Kinematics) {
        let (chi, rate) = self.motion.state_at(t_s);
        (chi, self.kinematics(t_s, chi, rate))
    }

    fn kinematics(&self, t_s: f64, chi: f64, rate: f64) -> Kinematics {
        let tau = t_s - self.motion.t0_s;
        let share = self.bullet_share;
        let (chi0, rate0) = (self.motion.chi0_m, self.motion.v0_mps);
        let x_ref = self.start.x_bullet_m - share * chi0;
        let v_ref = self.start.v_bullet_mps - share * rate0;
        let a = self.reference_accel_mps2;
        let x_b = x_ref + v_ref * tau + 0.5 * a * tau * tau + share * chi;
        let v_b = v_ref + a * tau + share * rate;
        Kinematics {
            x_bullet_m: x_b,
            v_bullet_mps: if self.bullet == Mode::Held { 0.0 } else { v_b },
            x_target_m: x_b - chi,
            v_target_mps: if self.target == Mode::Held {
                0.0
            } else {
                v_b - rate
            },
        }
    }

    /// The velocity of `vehicle` (0 bullet, 1 target) at time `t_s` within the piece, from its
    /// velocity at the start and the change of the closing rate: a heavy target that has just
    /// broken away moves far slower than the closing rate, and formed as the bullet's velocity
    /// less that rate (as [`Piece::state_at`] does) its velocity would be lost in the rate's
    /// rounding, so that the solver would find it stopping again at once, piece after piece.
    fn velocity_at(&self, vehicle: usize, t_s: f64) -> f64 {
        let (_, rate) = self.motion.state_at(t_s);
        let tau = t_s - self.motion.t0_s;
        let rate_change = self.motion.v0_mps - rate;
        let drift = self.reference_accel_mps2 * tau;
        if vehicle == 0 {
            self.start.v_bullet_mps - self.bullet_share * rate_change + drift
        } else {
            self.start.v_target_mps + (1.0 - self.bullet_share) * rate_change + drift
        }
    }

    /// Accelerations (bullet, target) at deformation `chi`, m/s², given the masses.
    pub fn accelerations(
        &self,
        chi: f64,
        bullet_mass_kg: f64,
        target_mass_kg: Option<f64>,
    ) -> (f64, f64) {
        let f = self.force(chi);
        let bullet = match self.bullet {
            Mode::Held => 0.0,
            Mode::Sliding { resistance_mps2 } => -f / bullet_mass_kg + resistance_mps2,
        };
        let target = match (self.target, target_mass_kg) {
            (Mode::Sliding { resistance_mps2 }, Some(m)) => f / m + resistance_mps2,
            _ => 0.0,
        };
        (bullet, target)
    }

    /// Work done on the law over the piece, J (positive while loading).
    pub fn law_work(&self) -> f64 {
        let (a, b) = self.law_line;
        let chi0 = self.motion.chi0_m;
        let d = self.chi1_m - chi0;
        d * (a + b * chi0 + 0.5 * b * d)
    }

    /// Energy dissipated by braking and rolling resistance over the piece, J.
    pub fn tyre_work(&self, bullet_mass_kg: f64, target_mass_kg: Option<f64>) -> f64 {
        let bullet = -bullet_mass_kg
            * self.bullet.resistance()
            * (self.end.x_bullet_m - self.start.x_bullet_m);
        let target = target_mass_kg.map_or(0.0, |m| {
            -m * self.target.resistance() * (self.end.x_target_m - self.start.x_target_m)
        });
        bullet + target
    }
}

/// The solved run: its pieces and where the first contact ends.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Every piece, from first contact to the end of the trace horizon (or a final rest).
    pub pieces: Vec<Piece>,
    /// The number of pieces of the first contact.
    pub contact_pieces: usize,
    /// Time at which the first contact ends, s: separation, or the moment both came to rest.
    pub contact_end_s: f64,
    /// True when the vehicles came to rest with the bumpers still touching.
    pub rest_in_contact: bool,
    /// Time of a second contact after separation, s, if the bullet catches the target again.
    pub second_contact_s: Option<f64>,
    /// When the motion after the first contact took more than [`MAX_PIECES_AFTER_CONTACT`]
    /// pieces, the time it was followed to, s (the pieces end there).
    pub followed_to_s: Option<f64>,
}

/// The most pieces the first contact may take (about a second of CPU): a contact that needs more
/// has its vehicles stick and slip against each other without end, and is refused.
const MAX_CONTACT_PIECES: usize = 100_000;
/// The most pieces the motion after the first contact is followed for. A bullet braked less than
/// the target strikes it again and again, each time more softly, and the strikes come ever
/// closer together (they converge in time, as a ball's bounces do): the exact solution has no
/// end, and is followed only this far.
pub const MAX_PIECES_AFTER_CONTACT: usize = 10_000;
/// The longest first contact the solver follows, s.
const MAX_CONTACT_S: f64 = 10.0;
/// Sub-intervals searched for a sign change of a sliding vehicle's velocity on a piece.
const ROOT_SAMPLES: usize = 64;

/// Why a piece ended.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    /// χ reached a kink of the law, or a breakaway deformation (`Some(vehicle)`: 0 bullet, 1 target).
    Reached { breakaway: Option<usize> },
    /// The relative rate fell to zero.
    Turn,
    /// A sliding vehicle stopped (0 bullet, 1 target).
    Stopped(usize),
    /// A time limit: the brake onset or the horizon.
    Time,
}

/// The law's line at χ for motion in direction `d` (+1, −1, or 0 at rest).
struct Line {
    a: f64,
    b: f64,
    lo: f64,
    hi: f64,
    phase: Phase,
}

fn line_at(
    chi: f64,
    d: f64,
    chi_max: f64,
    law: &BumperLaw,
    branch: Option<&PiecewiseLinear>,
) -> Line {
    let branch = match branch {
        Some(branch) if (chi < chi_max && chi < branch.last_deformation()) || d <= 0.0 => branch,
        _ => return compression_line(chi, law.compression()),
    };
    let points = branch.breakpoints();
    let permanent = points[0];
    if chi < permanent || (chi <= permanent && d <= 0.0) {
        return Line {
            a: 0.0,
            b: 0.0,
            lo: f64::NEG_INFINITY,
            hi: permanent,
            phase: Phase::Separated,
        };
    }
    // The segment holding χ on the side the motion goes to.
    let n = points.len();
    let mut i = branch.segment_index(chi);
    if d < 0.0 && i > 0 && chi <= points[i] {
        i -= 1;
    }
    let (a, b) = branch.segment_line(i);
    Line {
        a,
        b,
        lo: points[i],
        hi: points[(i + 1).min(n - 1)],
        phase: Phase::Rebound,
    }
}

/// The compression curve's line at χ when loading past the largest deformation so far (the last
/// segment extended beyond the measurement).
fn compression_line(chi: f64, curve: &PiecewiseLinear) -> Line {
    if chi >= curve.last_deformation() {
        let slope = curve.extension_slope();
        let (d_end, f_end) = (curve.last_deformation(), curve.last_force());
        return Line {
            a: f_end - slope * d_end,
            b: slope,
            lo: chi,
            hi: f64::INFINITY,
            phase: Phase::Compression,
        };
    }
    let i = curve.segment_index(chi);
    let (a, b) = curve.segment_line(i);
    Line {
        a,
        b,
        lo: chi,
        hi: curve.breakpoints()[i + 1],
        phase: Phase::Compression,
    }
}

/// The bumper force at χ given the largest deformation so far (the law is continuous in χ).
fn law_force(chi: f64, law: &BumperLaw, branch: Option<&PiecewiseLinear>) -> f64 {
    match branch {
        Some(branch) if chi < branch.last_deformation() => {
            if chi <= branch.first_deformation() {
                0.0
            } else {
                branch.force(chi).max(0.0)
            }
        }
        _ => law.compression().force(chi).max(0.0),
    }
}

/// Masses and the impact speed of the run to solve.
#[derive(Debug, Clone, Copy)]
pub struct Bodies {
    /// Bullet mass, kg.
    pub bullet_mass_kg: f64,
    /// Target mass, kg; `None` for a rigid barrier.
    pub target_mass_kg: Option<f64>,
    /// Closing speed at first contact, m/s.
    pub impact_speed_mps: f64,
}

/// Solves the run from first contact. `horizon` gives, from the end of the first contact, the
/// time up to which the motion after it is followed.
///
/// Every piece passes the same stages: the vehicles' modes and the relative frame they give,
/// the law's event ahead (a kink, a breakaway or a turning point), the first of that event, the
/// brake onset, the horizon and a sliding vehicle stopping, and the advance to the piece's end.
pub fn solve(
    bodies: &Bodies,
    law: &BumperLaw,
    resistance: &Resistance,
    horizon: impl Fn(f64) -> f64,
) -> Result<Solution> {
    let (m_b, m_t) = (bodies.bullet_mass_kg, bodies.target_mass_kg);
    let mut run = Run::new(bodies.impact_speed_mps);
    loop {
        let k_b = resistance.bullet_coefficient(run.t);
        let k_t = resistance.target_coefficient();
        let (piece, line, d) = run.begin_piece(bodies, law, [k_b, k_t], &horizon);
        if !piece.motion_is_free() {
            // Both at rest and held: nothing moves again.
            run.rest(piece);
            break;
        }
        let limits = [k_b * m_b, m_t.map_or(f64::INFINITY, |m| k_t * m)];
        let law_end = law_event(&piece, &line, d, limits)?;
        let (t1, event) = first_event(&piece, law_end, resistance, run.t_horizon);
        if run.finish_piece(piece, &line, law, t1, event, law_end.reached)? {
            break;
        }
    }
    Ok(run.into_solution())
}

/// What the solver carries from one piece to the next.
struct Run {
    t: f64,
    chi: f64,
    kin: Kinematics,
    /// The largest deformation so far and the rebound branch below it.
    chi_max: f64,
    branch: Option<PiecewiseLinear>,
    /// Which vehicle's static limit the last piece reached (0 bullet, 1 target).
    broke_away: [bool; 2],
    pieces: Vec<Piece>,
    /// (pieces, time, at rest) when the first contact ended.
    contact_end: Option<(usize, f64, bool)>,
    second_contact_s: Option<f64>,
    t_horizon: f64,
    followed_to_s: Option<f64>,
}

/// The relative motion's frame on a piece, μ_eff·χ̈ = −(F + c).
struct Frame {
    /// μ_eff, kg (infinite when both vehicles are held).
    mu: f64,
    /// Share of the relative motion taken by the bullet.
    share: f64,
    /// Acceleration of the mass-weighted reference position, m/s².
    reference_accel: f64,
    /// The resistance term c, N.
    c: f64,
}

impl Frame {
    fn of(bullet: Mode, target: Mode, m_b: f64, m_t: Option<f64>) -> Frame {
        let (mu, share, reference_accel) = match (bullet, target, m_t) {
            (Mode::Held, Mode::Held, _) => (f64::INFINITY, 1.0, 0.0),
            (Mode::Sliding { .. }, Mode::Held, _) | (Mode::Sliding { .. }, _, None) => {
                (m_b, 1.0, 0.0)
            }
            (Mode::Held, Mode::Sliding { .. }, Some(mt)) => (mt, 0.0, 0.0),
            (Mode::Sliding { .. }, Mode::Sliding { .. }, Some(mt)) => (
                m_b * mt / (m_b + mt),
                mt / (m_b + mt),
                (m_b * bullet.resistance() + mt * target.resistance()) / (m_b + mt),
            ),
            (Mode::Held, Mode::Sliding { .. }, None) => unreachable!("a barrier is held"),
        };
        let c = if mu.is_finite() {
            mu * (target.resistance() - bullet.resistance())
        } else {
            0.0
        };
        Frame {
            mu,
            share,
            reference_accel,
            c,
        }
    }
}

/// Direction of the relative motion (+1, −1 or 0); from rest, the way the net force drives it.
fn direction(rate: f64, f0: f64, c: f64) -> f64 {
    let drive = if rate != 0.0 { rate } else { -(f0 + c) };
    if drive > 0.0 {
        1.0
    } else if drive < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Piece {
    /// False when both vehicles are held (the relative motion has no finite mass).
    fn motion_is_free(&self) -> bool {
        !(self.bullet == Mode::Held && self.target == Mode::Held)
    }
}

impl Run {
    fn new(impact_speed_mps: f64) -> Run {
        Run {
            t: 0.0,
            chi: 0.0,
            kin: Kinematics {
                v_bullet_mps: impact_speed_mps,
                ..Kinematics::default()
            },
            chi_max: 0.0,
            branch: None,
            broke_away: [false; 2],
            pieces: Vec::new(),
            contact_end: None,
            second_contact_s: None,
            t_horizon: MAX_CONTACT_S,
            followed_to_s: None,
        }
    }

    /// The piece starting now, with its end still open: the vehicles' modes, the relative frame,
    /// the direction `d` and the law's line; notes the end of the first contact and a second one.
    fn begin_piece(
        &mut self,
        bodies: &Bodies,
        law: &BumperLaw,
        [k_b, k_t]: [f64; 2],
        horizon: &impl Fn(f64) -> f64,
    ) -> (Piece, Line, f64) {
        let (m_b, m_t) = (bodies.bullet_mass_kg, bodies.target_mass_kg);
        let (t, chi, kin) = (self.t, self.chi, self.kin);
        let rate = kin.v_bullet_mps - kin.v_target_mps;
        let f0 = law_force(chi, law, self.branch.as_ref());
        let bullet = vehicle_mode(kin.v_bullet_mps, -f0, m_b, k_b, self.broke_away[0]);
        let target = match m_t {
            Some(m) => vehicle_mode(kin.v_target_mps, f0, m, k_t, self.broke_away[1]),
            None => Mode::Held,
        };
        let frame = Frame::of(bullet, target, m_b, m_t);
        let d = direction(rate, f0, frame.c);
        let line = line_at(chi, d, self.chi_max, law, self.branch.as_ref());
        if line.phase == Phase::Separated && self.contact_end.is_none() {
            self.contact_end = Some((self.pieces.len(), t, false));
            self.t_horizon = horizon(t);
        }
        if line.phase != Phase::Separated
            && self.contact_end.is_some()
            && self.second_contact_s.is_none()
        {
            self.second_contact_s = Some(t);
        }
        let motion = SegmentMotion {
            t0_s: t,
            chi0_m: chi,
            v0_mps: rate,
            a_n: line.a + frame.c,
            b_npm: line.b,
            mass_kg: if frame.mu.is_finite() { frame.mu } else { 1.0 },
        };
        let piece = Piece {
            motion,
            t1_s: f64::INFINITY,
            phase: line.phase,
            law_line: (line.a, line.b),
            bullet,
            target,
            start: kin,
            end: kin,
            chi1_m: chi,
            bullet_share: frame.share,
            reference_accel_mps2: frame.reference_accel,
        };
        (piece, line, d)
    }

    /// Ends the run on a final rest.
    fn rest(&mut self, piece: Piece) {
        if self.contact_end.is_none() {
            self.contact_end = Some((self.pieces.len(), self.t, true));
        }
        self.pieces.push(piece);
    }

    /// Closes the piece at `t1` and moves the run to its end; true when the run is over.
    fn finish_piece(
        &mut self,
        mut piece: Piece,
        line: &Line,
        law: &BumperLaw,
        t1: f64,
        event: Event,
        reached: Option<(f64, f64)>,
    ) -> Result<bool> {
        let chi = self.chi;
        let (chi1, rate1) = match (event, reached) {
            (Event::Reached { .. } | Event::Turn, Some((chi1, rate1))) => (chi1, rate1),
            _ => {
                let (c1, r1) = piece.motion.state_at(t1);
                (c1.clamp(line.lo.min(chi), line.hi.max(chi)), r1)
            }
        };
        let mut end = piece.kinematics(t1, chi1, rate1);
        if let Event::Stopped(vehicle) = event {
            if vehicle == 0 {
                end.v_bullet_mps = 0.0;
            } else {
                end.v_target_mps = 0.0;
            }
        }
        piece.t1_s = t1;
        piece.end = end;
        piece.chi1_m = chi1;
        self.pieces.push(piece);
        if line.phase == Phase::Compression && chi1 > self.chi_max {
            self.chi_max = chi1;
            self.branch = Some(law.rebound_branch(self.chi_max));
        }
        self.broke_away = [false; 2];
        if let Event::Reached {
            breakaway: Some(vehicle),
        } = event
        {
            self.broke_away[vehicle] = true;
        }
        (self.t, self.chi, self.kin) = (t1, chi1, end);
        if self.t >= self.t_horizon {
            if self.contact_end.is_none() {
                return Err(Error::Solver(format!(
                    "the bumpers neither separated nor came to rest within {MAX_CONTACT_S} s"
                )));
            }
            return Ok(true);
        }
        match self.contact_end {
            None if self.pieces.len() > MAX_CONTACT_PIECES => Err(Error::Solver(format!(
                "the first contact did not end within {MAX_CONTACT_PIECES} pieces of exact motion \
                 ({:.6} s after first contact): the vehicles stick and slip against each other \
                 without end; check the brakes, the rolling resistance and the curve",
                self.t
            ))),
            Some((first, _, _)) if self.pieces.len() - first > MAX_PIECES_AFTER_CONTACT => {
                self.followed_to_s = Some(self.t);
                Ok(true)
            }
            _ => Ok(false),
        }
    }

    fn into_solution(self) -> Solution {
        let (contact_pieces, contact_end_s, rest_in_contact) = self
            .contact_end
            .expect("the run ends after the first contact");
        Solution {
            pieces: self.pieces,
            contact_pieces,
            contact_end_s,
            rest_in_contact,
            second_contact_s: self.second_contact_s,
            followed_to_s: self.followed_to_s,
        }
    }
}

/// The law's end of a piece: when and where its event falls.
#[derive(Debug, Clone, Copy)]
struct LawEnd {
    /// End time, s, and the event (`Event::Time` with an infinite time when there is none).
    t1_s: f64,
    event: Event,
    /// Deformation and relative rate at the event, when the law's event ends the piece.
    reached: Option<(f64, f64)>,
}

/// The law's event on the piece: the nearest kink or breakaway ahead, or the turning point
/// before it. `limits` are the vehicles' static friction forces, N.
fn law_event(piece: &Piece, line: &Line, d: f64, limits: [f64; 2]) -> Result<LawEnd> {
    let none = LawEnd {
        t1_s: f64::INFINITY,
        event: Event::Time,
        reached: None,
    };
    if d == 0.0 {
        return Ok(none);
    }
    let motion = &piece.motion;
    let (t, chi) = (motion.t0_s, motion.chi0_m);
    let mut ahead = if d > 0.0 { line.hi } else { line.lo };
    let mut breakaway = None;
    for (vehicle, mode) in [piece.bullet, piece.target].into_iter().enumerate() {
        let limit = decel_limit(1.0) * limits[vehicle];
        if mode == Mode::Held && line.b * d > 0.0 && limit.is_finite() {
            let chi_k = (limit - line.a) / line.b;
            if d * (chi_k - chi) > 0.0 && d * (ahead - chi_k) > 0.0 {
                ahead = chi_k;
                breakaway = Some(vehicle);
            }
        }
    }
    let rate_sq = if ahead.is_finite() {
        motion.rate_squared_at(ahead)
    } else {
        -1.0
    };
    if rate_sq > 0.0 {
        let rate1 = d * rate_sq.sqrt();
        return Ok(LawEnd {
            t1_s: t + motion.time_to(ahead, rate1),
            event: Event::Reached { breakaway },
            reached: Some((ahead, rate1)),
        });
    }
    if let Some(turn) = motion.turning_point(d) {
        let turn = if ahead.is_finite() {
            if d > 0.0 {
                turn.min(ahead)
            } else {
                turn.max(ahead)
            }
        } else {
            turn
        };
        return Ok(LawEnd {
            t1_s: t + motion.time_to(turn, 0.0),
            event: Event::Turn,
            reached: Some((turn, 0.0)),
        });
    }
    if line.phase == Phase::Compression {
        return Err(Error::Solver(
            "the bumper force is zero beyond the measured curve, so compression never stops; \
             extend the QS curve or lower the impact speed"
                .into(),
        ));
    }
    if ahead.is_finite() {
        return Err(Error::Solver(format!(
            "the 1-D solver lost the turning point at t = {t} s (rate² {rate_sq} at χ = {ahead} m)"
        )));
    }
    Ok(none)
}

/// The first event that ends the piece: the law's, the brake onset, the horizon, or a sliding,
/// resisted vehicle stopping.
fn first_event(
    piece: &Piece,
    law_end: LawEnd,
    resistance: &Resistance,
    t_horizon: f64,
) -> (f64, Event) {
    let t = piece.motion.t0_s;
    let (mut t1, mut event) = (law_end.t1_s, law_end.event);
    if let Some(onset) = resistance.next_change_after(t) {
        if onset < t1 {
            (t1, event) = (onset, Event::Time);
        }
    }
    if t_horizon < t1 {
        (t1, event) = (t_horizon, Event::Time);
    }
    // When the other vehicle is held a sliding one's velocity is ±χ̇, whose zero is the law's
    // turning point.
    let share = piece.bullet_share;
    let both_sliding = share > 0.0 && share < 1.0;
    for (vehicle, mode) in [piece.bullet, piece.target].into_iter().enumerate() {
        if !both_sliding || mode.resistance() == 0.0 {
            continue;
        }
        let sign = -mode.resistance().signum();
        let velocity = |time: f64| sign * piece.velocity_at(vehicle, time);
        if let Some(stop) = first_root(velocity, t, t1) {
            if stop < t1 {
                (t1, event) = (stop, Event::Stopped(vehicle));
            }
        }
    }
    (t1, event)
}

/// The mode of a vehicle moving at `v` with `push` N of bumper force on it, `k` its resistance
/// coefficient; `broke_away` when its static limit was just reached.
fn vehicle_mode(v: f64, push: f64, mass_kg: f64, k: f64, broke_away: bool) -> Mode {
    let limit = decel_limit(k);
    if k == 0.0 {
        Mode::Sliding {
            resistance_mps2: 0.0,
        }
    } else if v != 0.0 {
        Mode::Sliding {
            resistance_mps2: -v.signum() * limit,
        }
    } else if broke_away || push.abs() > limit * mass_kg {
        Mode::Sliding {
            resistance_mps2: -push.signum() * limit,
        }
    } else {
        Mode::Held
    }
}

/// The first time in (t0, t1] at which `f` falls to zero or below, given f > 0 just after t0:
/// located on a grid of [`ROOT_SAMPLES`] steps, then by bisection to machine precision.
fn first_root(f: impl Fn(f64) -> f64, t0: f64, t1: f64) -> Option<f64> {
    let step = (t1 - t0) / ROOT_SAMPLES as f64;
    let mut lo = t0;
    for k in 1..=ROOT_SAMPLES {
        let hi = if k == ROOT_SAMPLES {
            t1
        } else {
            t0 + step * k as f64
        };
        if f(hi) <= 0.0 {
            let mut hi = hi;
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if f(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(hi);
        }
        lo = hi;
    }
    None
}
