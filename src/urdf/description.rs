//! The URDF elements the importer reads, from the XML tree, with the line
//! of each, and the list of every element it does not read.
//!
//! Read: `<robot name>`, its `<link>`s (`<inertial>` with `<origin>`,
//! `<mass>`, `<inertia>`; `<visual>` with `<origin>`, `<geometry>` and
//! `<material>` `<color>`; `<collision>` with `<origin>` and `<geometry>`),
//! its `<joint>`s (`<origin>`, `<parent>`,
//! `<child>`, `<axis>`, `<limit>`, `<dynamics>`, `<mimic>`) and its
//! `<material>`s (`<color>`). Every other element (`<gazebo>`, `<transmission>`, `<calibration>`, textures, anything
//! unknown) is recorded as an [`IgnoredElement`] with its line, its subtree
//! skipped.

use super::xml::{Document, Element};
use super::{IgnoredElement, UrdfError};

/// A pose: translation `xyz` (m) and fixed-axis `rpy` (rad).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Pose {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

#[derive(Debug, Clone)]
pub(super) struct Inertial {
    pub origin: Pose,
    pub mass: f64,
    /// ixx, ixy, ixz, iyy, iyz, izz.
    pub inertia: [f64; 6],
}

#[derive(Debug, Clone)]
pub(super) enum Geometry {
    Box([f64; 3]),
    Cylinder { radius: f64, length: f64 },
    Sphere { radius: f64 },
    Mesh { filename: String },
    Capsule,
}

#[derive(Debug, Clone)]
pub(super) struct MaterialRef {
    pub name: String,
    pub color: Option<[f64; 4]>,
}

#[derive(Debug, Clone)]
pub(super) struct Visual {
    pub origin: Pose,
    pub geometry: Geometry,
    pub material: Option<MaterialRef>,
}

/// A `<collision>` element: a shape at a pose in the link frame.
#[derive(Debug, Clone)]
pub(super) struct Collision {
    pub origin: Pose,
    pub geometry: Geometry,
}

#[derive(Debug, Clone)]
pub(super) struct Link {
    pub name: String,
    pub inertial: Option<Inertial>,
    pub visuals: Vec<Visual>,
    pub collisions: Vec<Collision>,
}

/// The URDF joint types.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

#[derive(Debug, Clone)]
pub(super) struct Joint {
    pub name: String,
    pub joint_type: JointType,
    pub origin: Pose,
    pub parent: String,
    pub child: String,
    pub axis: [f64; 3],
    /// lower, upper, effort, velocity (zero when absent).
    pub limit: [f64; 4],
    /// damping, friction (zero when absent).
    pub dynamics: [f64; 2],
    /// The mimicked joint.
    pub mimic: Option<String>,
}

#[derive(Debug, Clone)]
pub(super) struct Description {
    pub name: String,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    /// Robot-level materials: name and colour.
    pub materials: Vec<(String, Option<[f64; 4]>)>,
    pub ignored: Vec<IgnoredElement>,
}

/// Where an element sits, for messages: `link `base_link``, `joint `hip``.
#[derive(Clone, Copy)]
struct Owner<'a> {
    kind: &'static str,
    name: &'a str,
}

struct Reader<'d> {
    doc: &'d Document,
    ignored: Vec<IgnoredElement>,
}

fn invalid(e: &Element, owner: Option<Owner<'_>>, message: String) -> UrdfError {
    UrdfError::Invalid {
        line: e.line,
        context: match owner {
            Some(o) => format!("{} `{}`, <{}>", o.kind, o.name, e.name),
            None => format!("<{}>", e.name),
        },
        message,
    }
}

/// The numbers of attribute `attribute` of `e`, exactly `N` of them.
fn numbers<const N: usize>(
    e: &Element,
    owner: Owner<'_>,
    attribute: &'static str,
    what: &'static str,
) -> Result<Option<[f64; N]>, UrdfError> {
    let Some(text) = e.attribute(attribute) else {
        return Ok(None);
    };
    let mut out = [0.0; N];
    let mut count = 0;
    for word in text.split_whitespace() {
        let value: f64 = word.parse().map_err(|_| {
            invalid(
                e,
                Some(owner),
                format!("attribute `{attribute}` = \"{text}\": `{word}` is not a number"),
            )
        })?;
        if !value.is_finite() {
            return Err(UrdfError::NonFinite {
                line: e.line,
                element: owner.kind,
                name: owner.name.to_owned(),
                attribute: what,
                value,
            });
        }
        if count < N {
            out[count] = value;
        }
        count += 1;
    }
    if count != N {
        return Err(invalid(
            e,
            Some(owner),
            format!("attribute `{attribute}` = \"{text}\" must have {N} numbers, it has {count}"),
        ));
    }
    Ok(Some(out))
}

fn number(
    e: &Element,
    owner: Owner<'_>,
    attribute: &'static str,
    what: &'static str,
) -> Result<Option<f64>, UrdfError> {
    Ok(numbers::<1>(e, owner, attribute, what)?.map(|[x]| x))
}

fn required<T>(
    value: Option<T>,
    e: &Element,
    owner: Owner<'_>,
    attribute: &str,
) -> Result<T, UrdfError> {
    value.ok_or_else(|| {
        invalid(
            e,
            Some(owner),
            format!("the required attribute `{attribute}` is missing"),
        )
    })
}

fn name_of(e: &Element) -> Result<&str, UrdfError> {
    e.attribute("name")
        .ok_or_else(|| invalid(e, None, "the required attribute `name` is missing".into()))
}

impl<'d> Reader<'d> {
    fn children(&self, e: &'d Element) -> impl Iterator<Item = &'d Element> + use<'d> {
        let doc = self.doc;
        e.children.iter().map(move |&c| &doc.elements[c])
    }

    fn ignore(&mut self, e: &Element, owner: Option<Owner<'_>>, within: &str) {
        let path = match owner {
            Some(o) => format!("{} `{}`{within} <{}>", o.kind, o.name, e.name),
            None => format!("<robot>{within} <{}>", e.name),
        };
        self.ignored.push(IgnoredElement { path, line: e.line });
    }

    fn pose(&mut self, e: &Element, owner: Owner<'_>, prefix: &str) -> Result<Pose, UrdfError> {
        for c in self.children(e) {
            self.ignore(c, Some(owner), prefix);
        }
        Ok(Pose {
            xyz: numbers(e, owner, "xyz", "origin xyz")?.unwrap_or_default(),
            rpy: numbers(e, owner, "rpy", "origin rpy")?.unwrap_or_default(),
        })
    }

    fn inertial(&mut self, e: &'d Element, owner: Owner<'_>) -> Result<Inertial, UrdfError> {
        let (mut origin, mut mass, mut inertia) = (Pose::default(), None, None);
        for c in self.children(e) {
            match c.name.as_str() {
                "origin" => origin = self.pose(c, owner, " <inertial> <origin>")?,
                "mass" => {
                    mass = Some(required(
                        number(c, owner, "value", "mass")?,
                        c,
                        owner,
                        "value",
                    )?)
                }
                "inertia" => {
                    let mut v = [0.0; 6];
                    for (k, a) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
                        .iter()
                        .enumerate()
                    {
                        v[k] = required(number(c, owner, a, "inertia")?, c, owner, a)?;
                    }
                    inertia = Some(v);
                }
                _ => self.ignore(c, Some(owner), " <inertial>"),
            }
        }
        let missing = |what: &str| invalid(e, Some(owner), format!("no <{what}> element"));
        Ok(Inertial {
            origin,
            mass: mass.ok_or_else(|| missing("mass"))?,
            inertia: inertia.ok_or_else(|| missing("inertia"))?,
        })
    }

    fn material(&mut self, e: &'d Element, owner: Owner<'_>) -> Result<MaterialRef, UrdfError> {
        let mut color = None;
        for c in self.children(e) {
            match c.name.as_str() {
                "color" => color = numbers::<4>(c, owner, "rgba", "color rgba")?,
                // A texture is a visual detail kane does not draw; its
                // filename is optional (the iCub files have none).
                _ => self.ignore(c, Some(owner), " <material>"),
            }
        }
        Ok(MaterialRef {
            name: e.attribute("name").unwrap_or_default().to_owned(),
            color,
        })
    }

    fn geometry(
        &mut self,
        e: &'d Element,
        owner: Owner<'_>,
    ) -> Result<Option<Geometry>, UrdfError> {
        let mut geometry = None;
        for c in self.children(e) {
            let g = match c.name.as_str() {
                "box" => Geometry::Box(required(
                    numbers(c, owner, "size", "box size")?,
                    c,
                    owner,
                    "size",
                )?),
                "cylinder" => Geometry::Cylinder {
                    radius: required(
                        number(c, owner, "radius", "cylinder radius")?,
                        c,
                        owner,
                        "radius",
                    )?,
                    length: required(
                        number(c, owner, "length", "cylinder length")?,
                        c,
                        owner,
                        "length",
                    )?,
                },
                "sphere" => Geometry::Sphere {
                    radius: required(
                        number(c, owner, "radius", "sphere radius")?,
                        c,
                        owner,
                        "radius",
                    )?,
                },
                "mesh" => Geometry::Mesh {
                    filename: c.attribute("filename").unwrap_or_default().to_owned(),
                },
                "capsule" => Geometry::Capsule,
                _ => {
                    self.ignore(c, Some(owner), " <visual> <geometry>");
                    continue;
                }
            };
            if geometry.is_some() {
                return Err(invalid(e, Some(owner), "more than one shape".into()));
            }
            geometry = Some(g);
        }
        Ok(geometry)
    }

    fn visual(&mut self, e: &'d Element, owner: Owner<'_>) -> Result<Option<Visual>, UrdfError> {
        let (mut origin, mut geometry, mut material) = (Pose::default(), None, None);
        for c in self.children(e) {
            match c.name.as_str() {
                "origin" => origin = self.pose(c, owner, " <visual> <origin>")?,
                "geometry" => geometry = self.geometry(c, owner)?,
                "material" => material = Some(self.material(c, owner)?),
                _ => self.ignore(c, Some(owner), " <visual>"),
            }
        }
        Ok(geometry.map(|geometry| Visual {
            origin,
            geometry,
            material,
        }))
    }

    fn collision(
        &mut self,
        e: &'d Element,
        owner: Owner<'_>,
    ) -> Result<Option<Collision>, UrdfError> {
        let (mut origin, mut geometry) = (Pose::default(), None);
        for c in self.children(e) {
            match c.name.as_str() {
                "origin" => origin = self.pose(c, owner, " <collision> <origin>")?,
                "geometry" => geometry = self.geometry(c, owner)?,
                _ => self.ignore(c, Some(owner), " <collision>"),
            }
        }
        Ok(geometry.map(|geometry| Collision { origin, geometry }))
    }

    fn link(&mut self, e: &'d Element) -> Result<Link, UrdfError> {
        let name = name_of(e)?;
        let owner = Owner { kind: "link", name };
        let mut link = Link {
            name: name.to_owned(),
            inertial: None,
            visuals: Vec::new(),
            collisions: Vec::new(),
        };
        for c in self.children(e) {
            match c.name.as_str() {
                "inertial" => {
                    if link.inertial.is_some() {
                        return Err(invalid(c, Some(owner), "a second <inertial>".into()));
                    }
                    link.inertial = Some(self.inertial(c, owner)?);
                }
                "visual" => match self.visual(c, owner)? {
                    Some(v) => link.visuals.push(v),
                    None => self.ignore(c, Some(owner), " (no geometry)"),
                },
                "collision" => match self.collision(c, owner)? {
                    Some(v) => link.collisions.push(v),
                    None => self.ignore(c, Some(owner), " (no geometry)"),
                },
                _ => self.ignore(c, Some(owner), ""),
            }
        }
        Ok(link)
    }

    fn joint(&mut self, e: &'d Element) -> Result<Joint, UrdfError> {
        let name = name_of(e)?;
        let owner = Owner {
            kind: "joint",
            name,
        };
        let kind = e.attribute("type").ok_or_else(|| {
            invalid(
                e,
                Some(owner),
                "the required attribute `type` is missing".into(),
            )
        })?;
        let joint_type = match kind {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            other => {
                return Err(invalid(
                    e,
                    Some(owner),
                    format!(
                        "unknown joint type `{other}` (URDF has revolute, continuous, prismatic, fixed, floating and planar)"
                    ),
                ));
            }
        };
        let mut joint = Joint {
            name: name.to_owned(),
            joint_type,
            origin: Pose::default(),
            parent: String::new(),
            child: String::new(),
            axis: [1.0, 0.0, 0.0],
            limit: [0.0; 4],
            dynamics: [0.0; 2],
            mimic: None,
        };
        let (mut parent, mut child) = (None, None);
        for c in self.children(e) {
            match c.name.as_str() {
                "origin" => joint.origin = self.pose(c, owner, " <origin>")?,
                "parent" => parent = Some(required(c.attribute("link"), c, owner, "link")?),
                "child" => child = Some(required(c.attribute("link"), c, owner, "link")?),
                "axis" => joint.axis = numbers(c, owner, "xyz", "axis xyz")?.unwrap_or(joint.axis),
                "limit" => {
                    for (k, (a, what)) in [
                        ("lower", "limit lower"),
                        ("upper", "limit upper"),
                        ("effort", "limit effort"),
                        ("velocity", "limit velocity"),
                    ]
                    .into_iter()
                    .enumerate()
                    {
                        joint.limit[k] = number(c, owner, a, what)?.unwrap_or(0.0);
                    }
                }
                "dynamics" => {
                    joint.dynamics = [
                        number(c, owner, "damping", "dynamics damping")?.unwrap_or(0.0),
                        number(c, owner, "friction", "dynamics friction")?.unwrap_or(0.0),
                    ]
                }
                "mimic" => {
                    joint.mimic =
                        Some(required(c.attribute("joint"), c, owner, "joint")?.to_owned())
                }
                _ => self.ignore(c, Some(owner), ""),
            }
        }
        let missing = |what: &str| invalid(e, Some(owner), format!("no <{what} link=...> element"));
        joint.parent = parent.ok_or_else(|| missing("parent"))?.to_owned();
        joint.child = child.ok_or_else(|| missing("child"))?.to_owned();
        Ok(joint)
    }
}

/// Reads the robot from the XML tree.
pub(super) fn read(doc: &Document) -> Result<Description, UrdfError> {
    let root = &doc.elements[0];
    let mut r = Reader {
        doc,
        ignored: Vec::new(),
    };
    let mut d = Description {
        // urdfdom requires a name; an empty one loses nothing of the dynamics.
        name: root.attribute("name").unwrap_or_default().to_owned(),
        links: Vec::new(),
        joints: Vec::new(),
        materials: Vec::new(),
        ignored: Vec::new(),
    };
    for c in r.children(root) {
        match c.name.as_str() {
            "link" => d.links.push(r.link(c)?),
            "joint" => d.joints.push(r.joint(c)?),
            "material" => {
                let name = name_of(c)?;
                let m = r.material(
                    c,
                    Owner {
                        kind: "material",
                        name,
                    },
                )?;
                d.materials.push((m.name, m.color));
            }
            _ => r.ignore(c, None, ""),
        }
    }
    d.ignored = r.ignored;
    Ok(d)
}
