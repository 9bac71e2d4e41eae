//! The numbers and shapes a vehicle URDF gives: bumper parts (`<box>` and `<mesh>` read as a
//! convex hull), their bounding box, and the range checks every URDF number goes through
//! (finite, within a documented physical range, the error naming the file, link and key).

use super::urdf_robot::{Geometry, Link};
use super::vehicle::{BumperPart, PartShape, VehicleBox};
use super::vehicle_catalog::read_text;
use fender_core::limits;
use fender_core::Inputs;
use fender_core::{InputError, Result};
use rapier3d_f64::glamx::EulerRot;
use rapier3d_f64::math::{Rotation, Vector};
use rapier3d_f64::parry::shape::Shape;
use std::path::Path;

/// A documented physical range of one URDF number.
#[derive(Debug, Clone, Copy)]
pub struct Range {
    /// What the number is, for the message (e.g. "wheel mass").
    pub what: &'static str,
    /// Smallest accepted value.
    pub low: f64,
    /// Largest accepted value.
    pub high: f64,
    /// The unit, for the message.
    pub unit: &'static str,
}

impl Range {
    /// The range of fender-core's table ([`fender_core::limits`]) that both readers share.
    const fn from_limits(what: &'static str, range: limits::Range) -> Range {
        Range::new(what, range.min, range.max, range.unit)
    }

    const fn new(what: &'static str, low: f64, high: f64, unit: &'static str) -> Range {
        Range {
            what,
            low,
            high,
            unit,
        }
    }
}

/// Chassis (sprung) mass, kg.
pub const CHASSIS_MASS: Range = Range::new("chassis mass", 50.0, 60_000.0, "kg");
/// Chassis principal moment of inertia, kg·m².
pub const CHASSIS_INERTIA: Range = Range::new("chassis moment of inertia", 1.0, 1e6, "kg·m²");
/// Wheel mass, kg.
pub const WHEEL_MASS: Range = Range::new("wheel mass", 1.0, 500.0, "kg");
/// Tyre radius, m.
pub const WHEEL_RADIUS: Range = Range::new("tyre radius", 0.1, 1.5, "m");
/// Wheel principal moment of inertia, kg·m².
pub const WHEEL_INERTIA: Range = Range::new("wheel moment of inertia", 0.01, 500.0, "kg·m²");
/// One side of a collision box, m.
pub const BOX_SIZE: Range = Range::new("box size", 0.001, 30.0, "m");
/// A position in the vehicle frame, m.
pub const POSITION: Range = Range::new("position", -30.0, 30.0, "m");
/// A part's roll, pitch or yaw, rad.
pub const ANGLE: Range = Range::new("angle", -std::f64::consts::PI, std::f64::consts::PI, "rad");
/// Face friction coefficient of a bumper: the case's range ([`limits::FACE_FRICTION`]).
pub const FACE_FRICTION: Range =
    Range::from_limits("face friction coefficient", limits::FACE_FRICTION);
/// A wheel's suspension spring rate ([`limits::SUSPENSION_STIFFNESS_NPM`]).
pub const SUSPENSION_STIFFNESS: Range =
    Range::from_limits("suspension stiffness", limits::SUSPENSION_STIFFNESS_NPM);
/// A wheel's suspension damping ([`limits::SUSPENSION_DAMPING_NSPM`]).
pub const SUSPENSION_DAMPING: Range =
    Range::from_limits("suspension damping", limits::SUSPENSION_DAMPING_NSPM);

/// Checks `value` against `range`; the error names `location` (link and element) and `key`.
pub fn check(path: &Path, location: &str, key: &str, value: f64, range: Range) -> Result<f64> {
    if value.is_finite() && value >= range.low && value <= range.high {
        return Ok(value);
    }
    Err(InputError::at(
        path,
        location,
        format!(
            "`{key}` = {value} is not a {} in {}..{} {}",
            range.what, range.low, range.high, range.unit
        ),
        "give a finite value in SI units within that range (see models/vehicles/README.md)",
    )
    .into())
}

/// The vertices of a part in the vehicle frame.
pub fn part_points(part: &BumperPart) -> Vec<[f64; 3]> {
    let rotation = part_rotation(part.rpy_rad);
    let origin = Vector::from(part.origin_m);
    local_points(&part.shape)
        .into_iter()
        .map(|p| (origin + rotation * Vector::from(p)).to_array())
        .collect()
}

/// The rotation of URDF roll, pitch, yaw (fixed axes x, then y, then z).
pub fn part_rotation(rpy: [f64; 3]) -> Rotation {
    Rotation::from_euler(EulerRot::ZYX, rpy[2], rpy[1], rpy[0])
}

/// The corners of a box or the points of a hull, part frame.
pub fn local_points(shape: &PartShape) -> Vec<[f64; 3]> {
    match shape {
        PartShape::Box { half_extents_m: h } => (0..8)
            .map(|i| {
                let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                [s(1) * h[0], s(2) * h[1], s(4) * h[2]]
            })
            .collect(),
        PartShape::Hull { points_m } => points_m.clone(),
    }
}

/// The axis-aligned box around all `parts`, vehicle frame.
pub fn bounding_box(parts: &[BumperPart]) -> VehicleBox {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in parts.iter().flat_map(part_points) {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    VehicleBox {
        center_m: [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i])),
        half_extents_m: [0, 1, 2].map(|i| 0.5 * (hi[i] - lo[i])),
    }
}

/// The parts of a bumper link: each `<collision>` with a `<box>` or a `<mesh>` (read as the
/// convex hull of its vertices), shifted by the joint origin `offset`.
pub fn bumper_parts(
    inputs: &Inputs,
    path: &Path,
    link: &Link,
    offset: [f64; 3],
) -> Result<Vec<BumperPart>> {
    let mut parts = Vec::new();
    for (index, c) in link.collision.iter().enumerate() {
        let name = c.name.clone().unwrap_or_else(|| format!("part{index}"));
        let location = format!("link `{}`, <collision name=\"{name}\">", link.name);
        let shape = match &c.geometry {
            Geometry::Box { size } => {
                let mut half = [0.0; 3];
                for (h, (s, axis)) in half.iter_mut().zip(size.iter().zip(["x", "y", "z"])) {
                    *h = 0.5 * check(path, &location, &format!("box size {axis}"), *s, BOX_SIZE)?;
                }
                PartShape::Box {
                    half_extents_m: half,
                }
            }
            Geometry::Mesh { filename, scale } => {
                let scale = scale.unwrap_or([1.0; 3]);
                mesh_hull(inputs, path, &location, filename, scale)?
            }
            _ => {
                return Err(InputError::at(
                    path,
                    location,
                    "a bumper part must be a <box> or a <mesh>",
                    "describe each bumper part as a box or a convex mesh (see models/vehicles/README.md)",
                )
                .into())
            }
        };
        let mut origin = [0.0; 3];
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let key = format!("origin xyz {axis}");
            origin[i] = check(path, &location, &key, c.origin.xyz[i] + offset[i], POSITION)?;
        }
        for (i, axis) in ["roll", "pitch", "yaw"].iter().enumerate() {
            let angle = c.origin.rpy[i];
            check(path, &location, &format!("origin rpy {axis}"), angle, ANGLE)?;
        }
        parts.push(BumperPart {
            name,
            shape,
            origin_m: origin,
            rpy_rad: c.origin.rpy,
        });
    }
    if parts.is_empty() {
        return Err(InputError::at(
            path,
            format!("link `{}`, element <collision>", link.name),
            "a bumper link needs at least one <box> or <mesh> collision part",
            "give the bumper's parts: face bar or beam, cover, brackets",
        )
        .into());
    }
    Ok(parts)
}

/// The smallest convex hull a mesh part may have, m³ (1 cm³): a flat or degenerate mesh has no
/// depth for the bumper law to act through.
const MIN_PART_VOLUME_M3: f64 = 1e-6;

/// Reads a mesh file (Wavefront OBJ `v x y z` lines or ASCII STL `vertex x y z` lines) relative
/// to the URDF's folder and returns its vertices scaled, as a convex hull part.
fn mesh_hull(
    inputs: &Inputs,
    path: &Path,
    location: &str,
    filename: &str,
    scale: [f64; 3],
) -> Result<PartShape> {
    let file = path.parent().unwrap_or(Path::new(".")).join(filename);
    let text = read_text(inputs, &file)?;
    let mut points = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let keyword = words.next();
        if keyword != Some("v") && keyword != Some("vertex") {
            continue;
        }
        let values: Vec<f64> = words.take(3).filter_map(|w| w.parse().ok()).collect();
        match values.as_slice() {
            [x, y, z] if [x, y, z].iter().all(|v| v.is_finite()) => {
                points.push([x * scale[0], y * scale[1], z * scale[2]]);
            }
            _ => {
                return Err(InputError::at(
                    &file,
                    format!("line {}", number + 1),
                    "a vertex needs three finite numbers",
                    "write vertices as `v x y z` (OBJ) or `vertex x y z` (ASCII STL), in metres",
                )
                .into())
            }
        }
    }
    let hull: Vec<Vector> = points.iter().map(|p| Vector::from(*p)).collect();
    let volume_m3 = rapier3d_f64::parry::shape::ConvexPolyhedron::from_convex_hull(&hull)
        .map_or(0.0, |h| h.mass_properties(1.0).mass());
    if !(volume_m3 >= MIN_PART_VOLUME_M3) {
        return Err(InputError::at(
            path,
            location,
            format!(
                "mesh `{filename}` has no solid convex hull ({} vertices, {:.1} cm³)",
                points.len(),
                volume_m3 * 1e6
            ),
            "give a mesh with at least four vertices that are not in one plane, enclosing at least 1 cm³",
        )
        .into());
    }
    Ok(PartShape::Hull { points_m: points })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pitched_box_has_the_bounding_box_of_its_rotated_corners() {
        let part = BumperPart {
            name: "bar".into(),
            shape: PartShape::Box {
                half_extents_m: [0.1, 0.5, 0.1],
            },
            origin_m: [1.0, 0.0, 0.5],
            rpy_rad: [0.0, std::f64::consts::FRAC_PI_4, 0.0],
        };
        let b = bounding_box(&[part]);
        let r = 0.1 * std::f64::consts::SQRT_2;
        assert!((b.half_extents_m[0] - r).abs() < 1e-12);
        assert!((b.half_extents_m[2] - r).abs() < 1e-12);
        assert!((b.center_m[2] - 0.5).abs() < 1e-12);
    }
}
