//! `Trace`: uniformly sampled, named channels with units. Model runs and recordings both produce
//! one, so comparing, filtering, plotting and logging are written once.

use serde::{Deserialize, Serialize};

/// Interchange channel names (docs/formats.md) and the extra ones model traces carry.
pub mod names {
    /// x-acceleration of the bullet vehicle, m/s² (negative in a rear impact).
    pub const BULLET_ACCEL: &str = "bullet_accel_mps2";
    /// x-acceleration of the target vehicle, m/s² (positive in a rear impact).
    pub const TARGET_ACCEL: &str = "target_accel_mps2";
    /// Sum of the bullet's load cells, F_LC of Eq. 1, N.
    pub const LOADCELL_FORCE: &str = "loadcell_force_n";
    /// Bumper-system deformation χ, m.
    pub const DEFORMATION: &str = "deformation_m";
    /// Impact force IF at the contact, N.
    pub const CONTACT_FORCE: &str = "contact_force_n";
    /// Bullet x-velocity, m/s.
    pub const BULLET_VELOCITY: &str = "bullet_velocity_mps";
    /// Target x-velocity, m/s.
    pub const TARGET_VELOCITY: &str = "target_velocity_mps";
    /// Bullet x-position of its bumper face, m.
    pub const BULLET_POSITION: &str = "bullet_position_m";
    /// Target x-position of its bumper face, m.
    pub const TARGET_POSITION: &str = "target_position_m";
}

/// One named signal with its unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Channel {
    /// Channel name, e.g. `target_accel_mps2`.
    pub name: String,
    /// SI unit symbol, e.g. `m/s^2`.
    pub unit: String,
    /// One value per sample.
    pub values: Vec<f64>,
}

/// Uniformly sampled channels on a common time base. Time zero is first contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Time of the first sample, s (negative when pre-impact samples are present).
    pub start_s: f64,
    /// Sampling interval, s.
    pub dt_s: f64,
    /// The channels; all have the same length.
    pub channels: Vec<Channel>,
}

impl Trace {
    /// An empty trace with the given time base.
    pub fn new(start_s: f64, dt_s: f64) -> Self {
        Trace {
            start_s,
            dt_s,
            channels: Vec::new(),
        }
    }

    /// Number of samples (0 when there are no channels).
    pub fn len(&self) -> usize {
        self.channels.first().map_or(0, |c| c.values.len())
    }

    /// True when the trace holds no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Time of sample `i`, s.
    pub fn time(&self, i: usize) -> f64 {
        self.start_s + i as f64 * self.dt_s
    }

    /// All sample times, s.
    pub fn times(&self) -> Vec<f64> {
        (0..self.len()).map(|i| self.time(i)).collect()
    }

    /// Sampling rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        1.0 / self.dt_s
    }

    /// Index of the first sample at or after time `t` (clamped to the trace).
    pub fn index_at(&self, t: f64) -> usize {
        let i = ((t - self.start_s) / self.dt_s).ceil().max(0.0) as usize;
        i.min(self.len().saturating_sub(1))
    }

    /// The channel called `name`, if present.
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// The values of channel `name`, if present.
    pub fn values(&self, name: &str) -> Option<&[f64]> {
        self.channel(name).map(|c| c.values.as_slice())
    }

    /// Mutable values of channel `name`, if present.
    pub fn values_mut(&mut self, name: &str) -> Option<&mut Vec<f64>> {
        self.channels
            .iter_mut()
            .find(|c| c.name == name)
            .map(|c| &mut c.values)
    }

    /// Adds (or replaces) a channel. Panics if its length differs from the trace's.
    pub fn set_channel(&mut self, name: &str, unit: &str, values: Vec<f64>) {
        assert!(
            self.channels.is_empty() || values.len() == self.len(),
            "channel {name} has {} samples, trace has {}",
            values.len(),
            self.len()
        );
        match self.channels.iter_mut().find(|c| c.name == name) {
            Some(existing) => {
                existing.unit = unit.to_string();
                existing.values = values;
            }
            None => self.channels.push(Channel {
                name: name.to_string(),
                unit: unit.to_string(),
                values,
            }),
        }
    }

    /// Linear interpolation of channel `name` at time `t` (held at the ends).
    pub fn sample(&self, name: &str, t: f64) -> Option<f64> {
        let values = self.values(name)?;
        if values.is_empty() {
            return None;
        }
        let x = (t - self.start_s) / self.dt_s;
        if x <= 0.0 {
            return Some(values[0]);
        }
        let i = x.floor() as usize;
        if i + 1 >= values.len() {
            return Some(values[values.len() - 1]);
        }
        let w = x - i as f64;
        Some(values[i] * (1.0 - w) + values[i + 1] * w)
    }
}
