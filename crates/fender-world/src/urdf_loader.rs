//! Loads a [`Vehicle`] from a URDF file: the standard parts ([`super::urdf_robot`]), the
//! `<fender:bumper>`/`<fender:suspension>` extension with a second pass
//! ([`super::urdf_extension`]). See models/vehicles/README.md for the conventions.

use super::urdf_extension::{read_extensions, BumperExtension, Extensions, SuspensionExtension};
use super::urdf_geometry::{
    bounding_box, bumper_parts, check, Range, BOX_SIZE, CHASSIS_INERTIA, CHASSIS_MASS, POSITION,
    WHEEL_INERTIA, WHEEL_MASS, WHEEL_RADIUS,
};
use super::urdf_robot::{read_robot, Geometry, Inertia, Joint, Link, Robot};
use super::vehicle::{Bumper, BumperFace, Vehicle, VehicleBox, Wheel};
use super::vehicle_catalog::read_text;
use fender_core::Inputs;
use fender_core::{InputError, Result};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// Reads and checks a vehicle description.
///
/// # Errors
///
/// An input error when the file is missing, or as [`parse_vehicle`].
pub fn load_vehicle(inputs: &Inputs, path: &Path) -> Result<Vehicle> {
    let text = read_text(inputs, path)?;
    parse_vehicle(inputs, path, &text)
}

/// Parses vehicle URDF text; `path` is used in messages and to find its meshes, read through
/// `inputs`.
///
/// Stages: the robot, its one root link (the chassis) and body box, each joint's
/// child as a bumper or a wheel, the two faces and the wheels present, then the chassis mass,
/// inertia and centre of mass.
///
/// # Errors
///
/// An input error naming the link, joint or element that is missing, malformed or outside its
/// range (see models/vehicles/README.md), or a mesh that cannot be read.
pub fn parse_vehicle(inputs: &Inputs, path: &Path, text: &str) -> Result<Vehicle> {
    let ext = read_extensions(path, text)?;
    let robot = read_robot(path, text)?;
    let chassis = chassis_link(path, &robot)?;
    let links: HashMap<&str, &Link> = robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    require_inertial(path, &ext, &chassis.name)?;
    let body = first_box(path, chassis, [0.0; 3])?.ok_or_else(|| {
        bad(
            path,
            format!("link `{}`, element <collision>", chassis.name),
            "the chassis has no <box> collision geometry".into(),
            "give the body's collision box",
        )
    })?;
    let mut front = None;
    let mut rear = None;
    let mut wheels = Vec::new();
    for joint in &robot.joints {
        let (child, offset) = joint_child(path, &links, chassis, joint)?;
        if let Some(b) = ext.bumpers.get(&child.name) {
            let bumper = read_bumper(inputs, path, child, offset, b, &body)?;
            let slot = match b.face {
                BumperFace::Front => &mut front,
                BumperFace::Rear => &mut rear,
            };
            if slot.replace(bumper).is_some() {
                return Err(bad(
                    path,
                    format!("link `{}`, element <fender:bumper>", child.name),
                    "a second bumper on the same face".into(),
                    "mark one front and one rear bumper",
                ));
            }
        } else if let Some(s) = ext.suspensions.get(&joint.name) {
            require_inertial(path, &ext, &child.name)?;
            wheels.push(read_wheel(path, child, offset, s)?);
        }
    }
    let missing = |face: &str| {
        bad(
            path,
            "element <fender:bumper>".into(),
            format!("missing bumper link: no link carries <fender:bumper face=\"{face}\">"),
            "add a bumper link with a box collision and the extension element",
        )
    };
    let front_bumper = front.ok_or_else(|| missing("front"))?;
    let rear_bumper = rear.ok_or_else(|| missing("rear"))?;
    if wheels.is_empty() {
        return Err(bad(
            path,
            "element <fender:suspension>".into(),
            "the vehicle has no wheels".into(),
            "add wheel links on prismatic joints carrying <fender:suspension>",
        ));
    }
    let (mass, com, inertia) = chassis_inertial(path, chassis)?;
    Ok(Vehicle {
        name: robot.name.clone(),
        source: path.to_path_buf(),
        chassis_mass_kg: mass,
        chassis_com_m: com,
        chassis_inertia_kgm2: inertia,
        body,
        front_bumper,
        rear_bumper,
        wheels,
    })
}

/// An input error at `location` of the vehicle file.
fn bad(path: &Path, location: String, problem: String, fix: &str) -> fender_core::Error {
    InputError::at(path, location, problem, fix).into()
}

/// The one link that is no joint's child: the chassis.
fn chassis_link<'r>(path: &Path, robot: &'r Robot) -> Result<&'r Link> {
    let children: HashSet<&str> = robot.joints.iter().map(|j| j.child.as_str()).collect();
    let roots: Vec<&Link> = robot
        .links
        .iter()
        .filter(|l| !children.contains(l.name.as_str()))
        .collect();
    match roots.as_slice() {
        [one] => Ok(*one),
        _ => Err(bad(
            path,
            "element <robot>".into(),
            format!("expected one root (chassis) link, found {}", roots.len()),
            "join every bumper and wheel link to the chassis link",
        )),
    }
}

/// The child link of a joint on the chassis (looked up in `links`, by name), and the joint's
/// (unrotated) offset, m.
fn joint_child<'r>(
    path: &Path,
    links: &HashMap<&str, &'r Link>,
    chassis: &Link,
    joint: &Joint,
) -> Result<(&'r Link, [f64; 3])> {
    let location = format!("joint `{}`", joint.name);
    if joint.parent != chassis.name {
        return Err(bad(
            path,
            location,
            format!("parent `{}` is not the chassis", joint.parent),
            "attach bumpers and wheels directly to the chassis link",
        ));
    }
    let child = links.get(joint.child.as_str()).copied().ok_or_else(|| {
        bad(
            path,
            location.clone(),
            format!("child link `{}` does not exist", joint.child),
            "add the link or correct the name",
        )
    })?;
    require_no_rotation(path, &location, &joint.origin.rpy)?;
    Ok((child, joint.origin.xyz))
}

/// A bumper link: its parts, their bounding box and the extension's values, checked together.
fn read_bumper(
    inputs: &Inputs,
    path: &Path,
    child: &Link,
    offset: [f64; 3],
    b: &BumperExtension,
    body: &VehicleBox,
) -> Result<Bumper> {
    let parts = bumper_parts(inputs, path, child, offset)?;
    let shape = bounding_box(&parts);
    check_bumper_extension(path, &child.name, &shape, b)?;
    check_bumper_on_body(path, &child.name, &shape, body)?;
    Ok(Bumper {
        face: b.face,
        shape,
        parts,
        face_friction: b.face_friction,
        reference_height_m: b.reference_height_m,
        width_m: b.width_m,
    })
}

/// A wheel link on a suspension joint: tyre radius, mass and inertia, each in range, and a spin
/// inertia a wheel can have.
fn read_wheel(
    path: &Path,
    child: &Link,
    offset: [f64; 3],
    s: &SuspensionExtension,
) -> Result<Wheel> {
    let radius = child
        .collision
        .iter()
        .find_map(|c| match c.geometry {
            Geometry::Cylinder { radius, .. } => Some(radius),
            Geometry::Sphere { radius } => Some(radius),
            _ => None,
        })
        .ok_or_else(|| {
            bad(
                path,
                format!("link `{}`, element <collision>", child.name),
                "a wheel needs <cylinder> or <sphere> collision geometry".into(),
                "give the tyre radius as a cylinder",
            )
        })?;
    let wheel_at = |element: &str| format!("link `{}`, element {element}", child.name);
    let radius = check(
        path,
        &wheel_at("<collision>"),
        "radius",
        radius,
        WHEEL_RADIUS,
    )?;
    let mass = child.inertial.mass_kg;
    let mass = check(
        path,
        &wheel_at("<inertial>/<mass>"),
        "value",
        mass,
        WHEEL_MASS,
    )?;
    let inertia = principal_inertia(
        path,
        &wheel_at("<inertial>/<inertia>"),
        &child.inertial.inertia,
        WHEEL_INERTIA,
    )?;
    if inertia[1] > mass * radius * radius {
        return Err(bad(
            path,
            wheel_at("<inertial>/<inertia>"),
            format!(
                "`iyy` = {} exceeds mass × radius² = {:.3} kg·m², which no wheel can have",
                inertia[1],
                mass * radius * radius
            ),
            "give the spin inertia about the axle (about 0.5–0.8 × m·r² for a road wheel)",
        ));
    }
    Ok(Wheel {
        name: child.name.clone(),
        center_m: offset,
        radius_m: radius,
        mass_kg: mass,
        inertia_kgm2: inertia,
        stiffness_npm: s.stiffness_npm,
        damping_nspm: s.damping_nspm,
    })
}

/// The chassis mass, kg, centre of mass, m, and principal inertia, kg·m², each in range.
fn chassis_inertial(path: &Path, chassis: &Link) -> Result<(f64, [f64; 3], [f64; 3])> {
    let inertial = &chassis.inertial;
    let chassis_at = |element: &str| format!("link `{}`, element {element}", chassis.name);
    let mass = check(
        path,
        &chassis_at("<inertial>/<mass>"),
        "value",
        inertial.mass_kg,
        CHASSIS_MASS,
    )?;
    let inertia = principal_inertia(
        path,
        &chassis_at("<inertial>/<inertia>"),
        &inertial.inertia,
        CHASSIS_INERTIA,
    )?;
    let mut com = inertial.origin.xyz;
    for (value, key) in com.iter_mut().zip(["x", "y", "z"]) {
        *value = check(
            path,
            &chassis_at("<inertial>/<origin>"),
            key,
            *value,
            POSITION,
        )?;
    }
    Ok((mass, com, inertia))
}

/// The principal moments `ixx`, `iyy`, `izz`, each checked against `range`.
fn principal_inertia(path: &Path, location: &str, i: &Inertia, range: Range) -> Result<[f64; 3]> {
    let mut inertia = [i.ixx, i.iyy, i.izz];
    for (value, key) in inertia.iter_mut().zip(["ixx", "iyy", "izz"]) {
        *value = check(path, location, key, *value, range)?;
    }
    let off_diagonal = [i.ixy, i.ixz, i.iyz];
    if let Some(problem) = impossible_inertia(inertia, off_diagonal) {
        return Err(InputError::at(
            path,
            location,
            problem,
            "give the body's inertia about its centre of mass (each principal moment is at most \
             the sum of the other two, and the tensor is positive definite)",
        )
        .into());
    }
    Ok(inertia)
}

/// Why the inertia tensor with `diagonal` (`ixx`, `iyy`, `izz`) and `off_diagonal` (`ixy`,
/// `ixz`, `iyz`) belongs to no body, if it does not: a moment about one axis exceeds the sum of
/// the other two (I_xx + I_yy − I_zz = 2∫z² dm ≥ 0, for any axes), or the tensor is not positive
/// definite (a leading minor is not positive, Sylvester's criterion).
fn impossible_inertia(diagonal: [f64; 3], off_diagonal: [f64; 3]) -> Option<String> {
    let [xx, yy, zz] = diagonal;
    let names = ["ixx", "iyy", "izz"];
    for k in 0..3 {
        let others = diagonal[(k + 1) % 3] + diagonal[(k + 2) % 3];
        if diagonal[k] > others * (1.0 + 1e-9) {
            return Some(format!(
                "`{}` = {} exceeds `{}` + `{}` = {}: no body has such an inertia",
                names[k],
                diagonal[k],
                names[(k + 1) % 3],
                names[(k + 2) % 3],
                others
            ));
        }
    }
    let [xy, xz, yz] = off_diagonal;
    if !off_diagonal.iter().all(|v| v.is_finite()) {
        return Some("an off-diagonal product of inertia is not a finite number".into());
    }
    let minor_2 = xx * yy - xy * xy;
    let det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
    if !(minor_2 > 0.0 && det > 0.0) {
        return Some(format!(
            "the inertia tensor (ixx {xx}, iyy {yy}, izz {zz}, ixy {xy}, ixz {xz}, iyz {yz}) is \
             not positive definite: no body has such an inertia"
        ));
    }
    None
}

/// The largest gap between a bumper's box and the body's box, m: a bumper is mounted on the
/// body (its beam and brackets reach a few centimetres to a few decimetres out).
const MAX_BUMPER_GAP_M: f64 = 0.5;

/// A bumper must sit on its body: its box within [`MAX_BUMPER_GAP_M`] of the body's box along
/// every axis. One placed metres away would carry the crash with no body behind it.
fn check_bumper_on_body(
    path: &Path,
    link: &str,
    shape: &VehicleBox,
    body: &VehicleBox,
) -> Result<()> {
    let gap = (0..3)
        .map(|k| {
            (shape.center_m[k] - body.center_m[k]).abs()
                - (shape.half_extents_m[k] + body.half_extents_m[k])
        })
        .fold(f64::NEG_INFINITY, f64::max);
    if gap > MAX_BUMPER_GAP_M {
        return Err(InputError::at(
            path,
            format!("link `{link}`, element <collision>"),
            format!(
                "the bumper lies {gap:.2} m from the chassis body box, more than \
                 {MAX_BUMPER_GAP_M} m: a bumper is mounted on its body"
            ),
            "place the bumper link's joint origin at the end of the body",
        )
        .into());
    }
    Ok(())
}

/// The extension's reference height must lie on the box's face and its width match the box.
fn check_bumper_extension(
    path: &Path,
    link: &str,
    shape: &VehicleBox,
    ext: &BumperExtension,
) -> Result<()> {
    let (z, hz) = (shape.center_m[2], shape.half_extents_m[2]);
    let box_width = 2.0 * shape.half_extents_m[1];
    let location = format!("link `{link}`, element <fender:bumper>");
    if (ext.reference_height_m - z).abs() > hz + 1e-9 {
        return Err(InputError::at(
            path,
            location,
            format!(
                "reference_height_m {} lies outside the bumper box ({:.3}..{:.3} m)",
                ext.reference_height_m,
                z - hz,
                z + hz
            ),
            "make the collision box and the reference height agree",
        )
        .into());
    }
    if (ext.width_m - box_width).abs() > WIDTH_TOLERANCE_M {
        return Err(InputError::at(
            path,
            location,
            format!(
                "width_m {} differs from the box width {box_width:.3} m",
                ext.width_m
            ),
            "make the collision box and the extension's width agree",
        )
        .into());
    }
    Ok(())
}

/// Allowed disagreement between `width_m` and the bumper box, m.
const WIDTH_TOLERANCE_M: f64 = 0.01;

fn require_inertial(path: &Path, ext: &Extensions, link: &str) -> Result<()> {
    if ext.links_with_inertial.contains(link) {
        Ok(())
    } else {
        Err(InputError::at(
            path,
            format!("link `{link}`, element <inertial>"),
            "missing <inertial>: the link has no mass or inertia",
            "add <inertial> with <mass> and <inertia>",
        )
        .into())
    }
}

fn require_no_rotation(path: &Path, location: &str, rpy: &[f64; 3]) -> Result<()> {
    if rpy.iter().all(|a| a.abs() < 1e-9) {
        Ok(())
    } else {
        Err(InputError::at(
            path,
            format!("{location}, element <origin>"),
            "rotated bumper, body and wheel mounts are not supported",
            "use rpy=\"0 0 0\" and give boxes aligned with the vehicle axes",
        )
        .into())
    }
}

/// The first box collision of `link`, shifted by the joint origin `offset`.
fn first_box(path: &Path, link: &Link, offset: [f64; 3]) -> Result<Option<VehicleBox>> {
    for c in &link.collision {
        if let Geometry::Box { size } = &c.geometry {
            let location = format!("link `{}`, element <collision>", link.name);
            require_no_rotation(path, &location, &c.origin.rpy)?;
            let o = c.origin.xyz;
            let mut half = [0.0; 3];
            for (h, (s, axis)) in half.iter_mut().zip(size.iter().zip(["x", "y", "z"])) {
                *h = 0.5 * check(path, &location, &format!("box size {axis}"), *s, BOX_SIZE)?;
            }
            return Ok(Some(VehicleBox {
                center_m: [o[0] + offset[0], o[1] + offset[1], o[2] + offset[2]],
                half_extents_m: half,
            }));
        }
    }
    Ok(None)
}
