//! `Role`: which of the two vehicles of a case.

use serde::Serialize;

/// Which of the two vehicles: the bullet (the striking vehicle) or the target (the struck one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// The striking vehicle.
    Bullet,
    /// The struck vehicle.
    Target,
}

impl Role {
    /// The interchange name, `"bullet"` or `"target"`.
    pub fn name(self) -> &'static str {
        match self {
            Role::Bullet => "bullet",
            Role::Target => "target",
        }
    }
}
