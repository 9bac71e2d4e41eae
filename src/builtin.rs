//! Files shipped inside the binary, so that an installed `fender` runs anywhere: the default
//! case (the paper's crash test A2), its curve, and the vehicle descriptions the 3-D model picks
//! when a case names none. They live under the virtual folder [`ROOT`]; [`crate::error::read_text`]
//! serves a path there from this table.

use std::path::{Component, Path, PathBuf};

/// The virtual folder of the shipped files (shown in messages as the files' location).
pub const ROOT: &str = "<built-in>";

/// Each shipped file: its path below [`ROOT`] and its text.
const FILES: &[(&str, &str)] = &[
    (
        "models/cases/A2.toml",
        include_str!("../models/cases/A2.toml"),
    ),
    (
        "models/systems/A_qs.csv",
        include_str!("../models/systems/A_qs.csv"),
    ),
    (
        "models/vehicles/buck_express_2003.urdf",
        include_str!("../models/vehicles/buck_express_2003.urdf"),
    ),
    (
        "models/vehicles/buck_escape_2007.urdf",
        include_str!("../models/vehicles/buck_escape_2007.urdf"),
    ),
    (
        "models/vehicles/buck_sedona_2005.urdf",
        include_str!("../models/vehicles/buck_sedona_2005.urdf"),
    ),
    (
        "models/vehicles/tercel_1994.urdf",
        include_str!("../models/vehicles/tercel_1994.urdf"),
    ),
    (
        "models/vehicles/civic_2002.urdf",
        include_str!("../models/vehicles/civic_2002.urdf"),
    ),
    (
        "models/vehicles/civic_2008.urdf",
        include_str!("../models/vehicles/civic_2008.urdf"),
    ),
];

/// The path of a shipped file, e.g. `builtin::path("models/cases/A2.toml")`.
pub fn path(relative: &str) -> PathBuf {
    Path::new(ROOT).join(relative)
}

/// The text of `path` when it names a shipped file (after resolving `.` and `..` lexically, as
/// a case's relative curve path needs), else `None`.
pub fn text(path: &Path) -> Option<&'static str> {
    let relative = path.strip_prefix(ROOT).ok()?;
    let mut parts: Vec<&str> = Vec::new();
    for component in relative.components() {
        match component {
            Component::Normal(part) => parts.push(part.to_str()?),
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::CurDir => {}
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    let wanted = parts.join("/");
    FILES
        .iter()
        .find(|(name, _)| *name == wanted)
        .map(|(_, text)| *text)
}
