//! The `<fender:bumper>` and `<fender:suspension>` URDF extension elements, read by a pass over
//! the file with quick-xml of their own (the standard reader, [`super::urdf_robot`], keeps only
//! the URDF elements it knows).
//!
//! ```xml
//! <link name="rear_bumper">
//!   <collision> ... <box size="0.2 1.3 0.12"/> ... </collision>
//!   <fender:bumper face="rear" reference_height_m="0.48" width_m="1.30"/>
//! </link>
//! <joint name="wheel_fl_suspension" type="prismatic"> ...
//!   <fender:suspension stiffness_npm="15000" damping_nspm="1100"/>
//! </joint>
//! ```
//! The pass also records which links have an `<inertial>` element, because the standard reader
//! gives a link without one zero mass.

use super::urdf_geometry::{check, Range, FACE_FRICTION, SUSPENSION_DAMPING, SUSPENSION_STIFFNESS};
use super::vehicle::BumperFace;
use fender_core::{InputError, Result};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The data of one `<fender:bumper>` element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BumperExtension {
    /// Which end of the vehicle.
    pub face: BumperFace,
    /// Height of the bumper's reference line above the ground, m.
    pub reference_height_m: f64,
    /// Width of the bumper face, m.
    pub width_m: f64,
    /// Coulomb friction coefficient of the face against the other bumper (optional).
    pub face_friction: Option<f64>,
}

/// The data of one `<fender:suspension>` element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuspensionExtension {
    /// Spring stiffness, N/m.
    pub stiffness_npm: f64,
    /// Damping coefficient, N·s/m.
    pub damping_nspm: f64,
}

/// Everything the extension pass found, by link or joint name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Extensions {
    /// `<fender:bumper>` elements by link name.
    pub bumpers: BTreeMap<String, BumperExtension>,
    /// `<fender:suspension>` elements by joint name.
    pub suspensions: BTreeMap<String, SuspensionExtension>,
    /// Links that have an `<inertial>` child.
    pub links_with_inertial: BTreeSet<String>,
}

/// The deepest nesting of XML elements a vehicle description may have. A vehicle URDF needs
/// five levels (`robot`/`link`/`collision`/`geometry`/`box`); deeper text is refused before the
/// URDF parser, whose recursion a deep enough file would otherwise overflow.
pub const MAX_ELEMENT_DEPTH: usize = 64;

/// Reads the extension elements of the URDF text `text` from file `path`. Runs in time linear in
/// the text, and refuses nesting deeper than [`MAX_ELEMENT_DEPTH`].
pub fn read_extensions(path: &Path, text: &str) -> Result<Extensions> {
    let mut reader = Reader::from_str(text);
    let mut found = Extensions::default();
    let mut lines = LineCounter::default();
    // Open elements: (element name, the link or joint name it belongs to).
    let mut open: Vec<(String, Option<(bool, String)>)> = Vec::new();
    loop {
        let position = reader.buffer_position() as usize;
        let line = lines.line_at(text, position);
        let event = reader.read_event().map_err(|e| {
            InputError::at(
                path,
                format!("line {line}"),
                format!("malformed XML: {e}"),
                "fix the XML syntax",
            )
        })?;
        let (element, is_start) = match &event {
            Event::Start(e) => (e, true),
            Event::Empty(e) => (e, false),
            Event::End(_) => {
                open.pop();
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = String::from_utf8_lossy(element.name().as_ref()).into_owned();
        // The enclosing link (true) or joint (false), and whether it is the direct parent.
        let owner = open.last().and_then(|(_, owner)| owner.clone());
        let parent_is_owner = open
            .last()
            .is_some_and(|(parent, _)| parent == "link" || parent == "joint");
        let mut this_owner = owner.clone();
        match name.as_str() {
            "link" | "joint" if open.len() == 1 => {
                let label = format!("element <{name}>");
                let id = attribute(path, line, element, &label, "name")?;
                this_owner = Some((name == "link", id));
            }
            "inertial" => {
                if let (Some((true, link)), true) = (&owner, parent_is_owner) {
                    found.links_with_inertial.insert(link.clone());
                }
            }
            "fender:bumper" => match (&owner, parent_is_owner) {
                (Some((true, link)), true) => {
                    let ext = bumper(path, line, link, element)?;
                    if found.bumpers.insert(link.clone(), ext).is_some() {
                        return Err(InputError::at(
                            path,
                            format!("line {line}, link `{link}`, element <fender:bumper>"),
                            "a link may carry only one <fender:bumper>",
                            "remove the duplicate",
                        )
                        .into());
                    }
                }
                _ => return Err(misplaced(path, line, &name)),
            },
            "fender:suspension" => match (&owner, parent_is_owner) {
                (Some((false, joint)), true) => {
                    let ext = suspension(path, line, joint, element)?;
                    found.suspensions.insert(joint.clone(), ext);
                }
                _ => return Err(misplaced(path, line, &name)),
            },
            other if other.starts_with("fender:") => return Err(misplaced(path, line, other)),
            _ => {}
        }
        if is_start {
            if open.len() >= MAX_ELEMENT_DEPTH {
                return Err(InputError::at(
                    path,
                    format!("line {line}, element <{name}>"),
                    format!("elements are nested more than {MAX_ELEMENT_DEPTH} deep"),
                    "a vehicle URDF nests five levels (robot, link, collision, geometry, box); remove the extra nesting",
                )
                .into());
            }
            open.push((name, this_owner));
        }
    }
    Ok(found)
}

fn misplaced(path: &Path, line: usize, element: &str) -> fender_core::Error {
    InputError::at(
        path,
        format!("line {line}, element <{element}>"),
        "unknown or misplaced fender extension element",
        "put <fender:bumper> directly inside a bumper <link> and <fender:suspension> directly inside a wheel <joint>",
    )
    .into()
}

/// The line number of byte positions that only move forward, counted incrementally (so a pass
/// over the file stays linear in its length).
#[derive(Debug, Default)]
pub(crate) struct LineCounter {
    /// The byte position counted up to.
    counted_to: usize,
    /// Newlines before `counted_to`.
    newlines: usize,
}

impl LineCounter {
    /// The 1-based line of byte `position` of `text` (not before the last position asked).
    pub(crate) fn line_at(&mut self, text: &str, position: usize) -> usize {
        let end = position.min(text.len()).max(self.counted_to);
        self.newlines += text.as_bytes()[self.counted_to..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.counted_to = end;
        self.newlines + 1
    }
}

/// The value of attribute `key` of `element`, or an error naming the element.
fn attribute(
    path: &Path,
    line: usize,
    element: &BytesStart,
    element_label: &str,
    key: &str,
) -> Result<String> {
    optional_attribute(path, line, element, element_label, key)?.ok_or_else(|| {
        InputError::at(
            path,
            format!("line {line}, {element_label}"),
            format!("missing attribute `{key}`"),
            "add it; see models/vehicles/README.md for the extension's attributes",
        )
        .into()
    })
}

/// The value of attribute `key` of `element`, if present.
fn optional_attribute(
    path: &Path,
    line: usize,
    element: &BytesStart,
    element_label: &str,
    key: &str,
) -> Result<Option<String>> {
    for attr in element.attributes() {
        let attr = attr.map_err(|e| {
            InputError::at(
                path,
                format!("line {line}, {element_label}"),
                format!("malformed attribute: {e}"),
                "fix the XML syntax",
            )
        })?;
        if attr.key.as_ref() == key.as_bytes() {
            let value = attr.unescape_value().map_err(|e| {
                InputError::at(
                    path,
                    format!("line {line}, {element_label}"),
                    format!("attribute `{key}` cannot be read: {e}"),
                    "fix the XML escaping",
                )
            })?;
            return Ok(Some(value.into_owned()));
        }
    }
    Ok(None)
}

/// A positive number from attribute `key`.
fn positive(path: &Path, line: usize, element: &BytesStart, label: &str, key: &str) -> Result<f64> {
    let text = attribute(path, line, element, label, key)?;
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(InputError::at(
            path,
            format!("line {line}, {label}"),
            format!("attribute `{key}` = \"{text}\" is not a positive number"),
            "give a value in SI units (m, N/m, N·s/m)",
        )
        .into()),
    }
}

/// A required attribute that is a number within `range`.
fn ranged(
    path: &Path,
    line: usize,
    element: &BytesStart,
    label: &str,
    key: &str,
    range: Range,
) -> Result<f64> {
    let text = attribute(path, line, element, label, key)?;
    let value = text.trim().parse::<f64>().unwrap_or(f64::NAN);
    check(path, &format!("line {line}, {label}"), key, value, range)
}

fn bumper(path: &Path, line: usize, link: &str, e: &BytesStart) -> Result<BumperExtension> {
    let label = format!("link `{link}`, element <fender:bumper>");
    let face_text = attribute(path, line, e, &label, "face")?;
    let face = match face_text.as_str() {
        "front" => BumperFace::Front,
        "rear" => BumperFace::Rear,
        other => {
            return Err(InputError::at(
                path,
                format!("line {line}, {label}"),
                format!("face = \"{other}\" is not a bumper face"),
                "use face=\"front\" or face=\"rear\"",
            )
            .into())
        }
    };
    let face_friction = match optional_attribute(path, line, e, &label, "face_friction")? {
        None => None,
        Some(text) => {
            let location = format!("line {line}, {label}");
            let value = text.trim().parse::<f64>().unwrap_or(f64::NAN);
            Some(check(
                path,
                &location,
                "face_friction",
                value,
                FACE_FRICTION,
            )?)
        }
    };
    Ok(BumperExtension {
        face,
        reference_height_m: positive(path, line, e, &label, "reference_height_m")?,
        width_m: positive(path, line, e, &label, "width_m")?,
        face_friction,
    })
}

fn suspension(
    path: &Path,
    line: usize,
    joint: &str,
    e: &BytesStart,
) -> Result<SuspensionExtension> {
    let label = format!("joint `{joint}`, element <fender:suspension>");
    Ok(SuspensionExtension {
        stiffness_npm: ranged(path, line, e, &label, "stiffness_npm", SUSPENSION_STIFFNESS)?,
        damping_nspm: ranged(path, line, e, &label, "damping_nspm", SUSPENSION_DAMPING)?,
    })
}
