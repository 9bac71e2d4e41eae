//! The standard URDF elements of a vehicle description (robot, links with their inertial and
//! collision parts, joints), read in one pass of quick-xml into a small element tree and taken
//! from there. Visuals, axes, limits and materials are not read: the 3-D model does not use them.
//! Every error names the file, the line and the element.

use super::urdf_extension::LineCounter;
use fender_core::{InputError, Result};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::path::Path;

/// A URDF robot: its name, links and joints, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// The `name` attribute of `<robot>`.
    pub name: String,
    /// The `<link>` elements.
    pub links: Vec<Link>,
    /// The `<joint>` elements.
    pub joints: Vec<Joint>,
}

/// A `<link>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Its `name`.
    pub name: String,
    /// Its `<inertial>` (zero mass and inertia at the link origin when absent).
    pub inertial: Inertial,
    /// Its `<collision>` elements.
    pub collision: Vec<Collision>,
}

/// A link's `<inertial>`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inertial {
    /// Where the centre of mass lies in the link frame.
    pub origin: Origin,
    /// `<mass value>`, kg.
    pub mass_kg: f64,
    /// `<inertia>`, kg·m².
    pub inertia: Inertia,
}

/// The `<inertia>` tensor's six entries, kg·m².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inertia {
    /// `ixx`.
    pub ixx: f64,
    /// `ixy`.
    pub ixy: f64,
    /// `ixz`.
    pub ixz: f64,
    /// `iyy`.
    pub iyy: f64,
    /// `iyz`.
    pub iyz: f64,
    /// `izz`.
    pub izz: f64,
}

/// An `<origin>`: position and roll-pitch-yaw (zero when absent).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Origin {
    /// `xyz`, m.
    pub xyz: [f64; 3],
    /// `rpy`, rad.
    pub rpy: [f64; 3],
}

/// A `<collision>` element.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// Its `name`, if it has one.
    pub name: Option<String>,
    /// Its `<origin>`.
    pub origin: Origin,
    /// Its `<geometry>`.
    pub geometry: Geometry,
}

/// The shape in a `<geometry>`.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// `<box size>`, m.
    Box {
        /// The three edge lengths.
        size: [f64; 3],
    },
    /// `<cylinder radius length>`, m.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along its axis.
        length: f64,
    },
    /// `<sphere radius>`, m.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// `<mesh filename scale>`.
    Mesh {
        /// The mesh file, as written.
        filename: String,
        /// Its `scale`, if given.
        scale: Option<[f64; 3]>,
    },
    /// Any other shape (a `<capsule>`, say), by its element name.
    Other(String),
}

/// A `<joint>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Its `name`.
    pub name: String,
    /// `<parent link>`.
    pub parent: String,
    /// `<child link>`.
    pub child: String,
    /// Its `<origin>`.
    pub origin: Origin,
}

/// One element of the tree: its name, attributes, line and children.
struct Element {
    name: String,
    attributes: Vec<(String, String)>,
    line: usize,
    children: Vec<Element>,
}

/// Reads the robot in the URDF text `text` of file `path`.
///
/// # Errors
///
/// An input error for malformed XML, a root that is not `<robot>`, or a link, joint or shape
/// without a required attribute or element or with a number that does not parse.
pub fn read_robot(path: &Path, text: &str) -> Result<Robot> {
    let root = element_tree(path, text)?;
    if root.name != "robot" {
        return Err(bad(
            path,
            &root,
            format!("the root element is <{}>, not <robot>", root.name),
            "a vehicle description is a URDF <robot>",
        ));
    }
    let mut robot = Robot {
        name: root.required(path, "name")?.to_string(),
        links: Vec::new(),
        joints: Vec::new(),
    };
    for child in &root.children {
        match child.name.as_str() {
            "link" => robot.links.push(link(path, child)?),
            "joint" => robot.joints.push(joint(path, child)?),
            _ => {}
        }
    }
    Ok(robot)
}

/// The element tree of `text`, built without recursion (the extension reader has refused deep
/// nesting already).
fn element_tree(path: &Path, text: &str) -> Result<Element> {
    let mut reader = Reader::from_str(text);
    let mut lines = LineCounter::default();
    let mut open: Vec<Element> = Vec::new();
    loop {
        let line = lines.line_at(text, reader.buffer_position() as usize);
        let event = reader.read_event().map_err(|e| {
            fender_core::Error::from(InputError::at(
                path,
                format!("line {line}"),
                format!("malformed XML: {e}"),
                "fix the XML syntax",
            ))
        })?;
        let (start, empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                let done = open.pop().expect("quick-xml matches end tags");
                match open.last_mut() {
                    Some(parent) => parent.children.push(done),
                    None => return Ok(done),
                }
                continue;
            }
            Event::Eof => {
                return Err(InputError::at(
                    path,
                    format!("line {line}"),
                    "the file ends before its root element is closed, or holds no element",
                    "give one <robot> element holding the links and joints",
                )
                .into())
            }
            _ => continue,
        };
        let element = Element::new(path, line, start)?;
        match (empty, open.last_mut()) {
            (false, _) => open.push(element),
            (true, Some(parent)) => parent.children.push(element),
            (true, None) => return Ok(element),
        }
    }
}

impl Element {
    fn new(path: &Path, line: usize, start: &BytesStart) -> Result<Element> {
        let name = String::from_utf8_lossy(start.name().as_ref()).into_owned();
        let mut attributes = Vec::new();
        for attribute in start.attributes() {
            let attribute = attribute.map_err(|e| {
                fender_core::Error::from(InputError::at(
                    path,
                    format!("line {line}, element <{name}>"),
                    format!("malformed attribute: {e}"),
                    "fix the XML syntax",
                ))
            })?;
            let value = attribute.unescape_value().map_err(|e| {
                fender_core::Error::from(InputError::at(
                    path,
                    format!("line {line}, element <{name}>"),
                    format!("malformed attribute value: {e}"),
                    "fix the XML syntax",
                ))
            })?;
            let key = String::from_utf8_lossy(attribute.key.as_ref()).into_owned();
            attributes.push((key, value.into_owned()));
        }
        Ok(Element {
            name,
            attributes,
            line,
            children: Vec::new(),
        })
    }

    fn attribute(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn required(&self, path: &Path, key: &str) -> Result<&str> {
        self.attribute(key).ok_or_else(|| {
            bad(
                path,
                self,
                format!("missing attribute `{key}`"),
                "see the URDF specification and models/vehicles/README.md",
            )
        })
    }

    fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    fn required_child(&self, path: &Path, name: &str) -> Result<&Element> {
        self.child(name).ok_or_else(|| {
            bad(
                path,
                self,
                format!("missing element <{name}>"),
                "see the URDF specification and models/vehicles/README.md",
            )
        })
    }

    /// The `N` space-separated numbers `text` of attribute `key`.
    fn numbers<const N: usize>(&self, path: &Path, key: &str, text: &str) -> Result<[f64; N]> {
        let values: Vec<&str> = text.split_whitespace().collect();
        let mut out = [0.0; N];
        if values.len() != N {
            return Err(bad(
                path,
                self,
                format!(
                    "`{key}` = \"{text}\" holds {} numbers, not {N}",
                    values.len()
                ),
                "give the numbers separated by spaces",
            ));
        }
        for (slot, value) in out.iter_mut().zip(values) {
            *slot = value.parse().map_err(|_| {
                bad(
                    path,
                    self,
                    format!("`{key}` = \"{text}\": `{value}` is not a number"),
                    "write a decimal number",
                )
            })?;
        }
        Ok(out)
    }

    fn number(&self, path: &Path, key: &str) -> Result<f64> {
        let text = self.required(path, key)?;
        Ok(self.numbers::<1>(path, key, text)?[0])
    }

    fn origin(&self, path: &Path) -> Result<Origin> {
        let Some(origin) = self.child("origin") else {
            return Ok(Origin::default());
        };
        let triple = |key: &str| match origin.attribute(key) {
            Some(text) => origin.numbers::<3>(path, key, text),
            None => Ok([0.0; 3]),
        };
        Ok(Origin {
            xyz: triple("xyz")?,
            rpy: triple("rpy")?,
        })
    }
}

/// An input error at `element` of the vehicle file.
fn bad(path: &Path, element: &Element, problem: String, fix: &str) -> fender_core::Error {
    InputError::at(
        path,
        format!("line {}, element <{}>", element.line, element.name),
        problem,
        fix,
    )
    .into()
}

fn link(path: &Path, element: &Element) -> Result<Link> {
    let inertial = match element.child("inertial") {
        Some(i) => {
            let mass = i.required_child(path, "mass")?.number(path, "value")?;
            let tensor = i.required_child(path, "inertia")?;
            let entry = |key: &str| tensor.number(path, key);
            Inertial {
                origin: i.origin(path)?,
                mass_kg: mass,
                inertia: Inertia {
                    ixx: entry("ixx")?,
                    ixy: entry("ixy")?,
                    ixz: entry("ixz")?,
                    iyy: entry("iyy")?,
                    iyz: entry("iyz")?,
                    izz: entry("izz")?,
                },
            }
        }
        None => Inertial::default(),
    };
    let mut collision = Vec::new();
    for c in element.children.iter().filter(|c| c.name == "collision") {
        collision.push(Collision {
            name: c.attribute("name").map(str::to_string),
            origin: c.origin(path)?,
            geometry: geometry(path, c.required_child(path, "geometry")?)?,
        });
    }
    Ok(Link {
        name: element.required(path, "name")?.to_string(),
        inertial,
        collision,
    })
}

fn geometry(path: &Path, element: &Element) -> Result<Geometry> {
    let shape = element.children.first().ok_or_else(|| {
        bad(
            path,
            element,
            "the geometry holds no shape".into(),
            "give a <box>, <cylinder>, <sphere> or <mesh>",
        )
    })?;
    Ok(match shape.name.as_str() {
        "box" => Geometry::Box {
            size: shape.numbers::<3>(path, "size", shape.required(path, "size")?)?,
        },
        "cylinder" => Geometry::Cylinder {
            radius: shape.number(path, "radius")?,
            length: shape.number(path, "length")?,
        },
        "sphere" => Geometry::Sphere {
            radius: shape.number(path, "radius")?,
        },
        "mesh" => Geometry::Mesh {
            filename: shape.required(path, "filename")?.to_string(),
            scale: match shape.attribute("scale") {
                Some(text) => Some(shape.numbers::<3>(path, "scale", text)?),
                None => None,
            },
        },
        other => Geometry::Other(other.to_string()),
    })
}

fn joint(path: &Path, element: &Element) -> Result<Joint> {
    let link_of = |name: &str| -> Result<String> {
        Ok(element
            .required_child(path, name)?
            .required(path, "link")?
            .to_string())
    };
    element.required(path, "type")?;
    Ok(Joint {
        name: element.required(path, "name")?.to_string(),
        parent: link_of("parent")?,
        child: link_of("child")?,
        origin: element.origin(path)?,
    })
}
