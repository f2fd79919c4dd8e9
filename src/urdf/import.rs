//! From the parsed URDF to the staged bodies and joints of a [`UrdfRobot`].

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::{parse::*, visuals::*, *};
use crate::error::Error;
use crate::model::BuildError;
use crate::model::{Body, BodyId, Joint, Parent, parallel_axis};

/// A link's mass properties: mass (kg), centre of mass (m) and inertia
/// tensor about it (kg m²), link-frame components; `None` when massless.
/// The tensor is not checked here: only the composite of a welded group is
/// a body (see [`composite_bodies`]).
pub(super) struct MassProperties {
    mass: f64,
    center_of_mass: Vector3<f64>,
    inertia: Matrix3<f64>,
}

pub(super) fn link_mass(link: &urdf_rs::Link) -> Result<Option<MassProperties>, Error> {
    let inertial = &link.inertial;
    let m = inertial.mass.value;
    let i = &inertial.inertia;
    let entries = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    for (attribute, value) in [("mass", m)]
        .into_iter()
        .chain(entries.iter().map(|&v| ("inertia", v)))
    {
        if !value.is_finite() {
            return Err(UrdfError::NonFinite {
                element: "link",
                name: link.name.clone(),
                attribute,
                value,
            }
            .into());
        }
    }
    if m == 0.0 {
        if entries.iter().any(|&v| v != 0.0) {
            return Err(UrdfError::InertiaWithoutMass {
                link: link.name.clone(),
            }
            .into());
        }
        return Ok(None);
    }
    if m < 0.0 {
        return Err(Error::Build(BuildError::InvalidMass {
            body: link.name.clone(),
            mass: m,
        }));
    }
    let frame = pose("link", &link.name, &inertial.origin)?;
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    let r = frame.rotation.to_rotation_matrix();
    Ok(Some(MassProperties {
        mass: m,
        center_of_mass: frame.translation.vector,
        inertia: r.matrix() * tensor * r.matrix().transpose(),
    }))
}

/// The composite body of every welded group, indexed by its host link
/// (`None` for massless groups and non-hosts): the masses summed, the
/// centre of mass averaged, and the inertia about the composite centre by
/// the parallel-axis theorem, all in the host frame. Only the composite is
/// validated by [`Body::new`] (named after the host link): it is the only
/// thing that enters the equations of motion, and published robots weld
/// links whose own tensors are not physical (ANYmal C's camera and hatch
/// links break the triangle inequality) into bodies that are.
pub(super) fn composite_bodies(
    robot: &urdf_rs::Robot,
    order: &[usize],
    host: &[usize],
    pose_in_host: &[Isometry3<f64>],
) -> Result<Vec<Option<Body>>, Error> {
    let n = robot.links.len();
    let mut parts: Vec<Option<MassProperties>> = Vec::with_capacity(n);
    for link in &robot.links {
        parts.push(link_mass(link)?);
    }
    // In host-frame components.
    for &l in order {
        if let Some(p) = parts[l].as_mut() {
            let x = &pose_in_host[l];
            let r = x.rotation.to_rotation_matrix();
            p.center_of_mass = (x * nalgebra::Point3::from(p.center_of_mass)).coords;
            p.inertia = r.matrix() * p.inertia * r.matrix().transpose();
        }
    }
    let mut mass = vec![0.0; n];
    let mut moment = vec![Vector3::zeros(); n];
    for &l in order {
        if let Some(p) = &parts[l] {
            mass[host[l]] += p.mass;
            moment[host[l]] += p.center_of_mass * p.mass;
        }
    }
    let mut inertia = vec![Matrix3::zeros(); n];
    for &l in order {
        if let Some(p) = &parts[l] {
            let h = host[l];
            let c = moment[h] / mass[h];
            inertia[h] += parallel_axis(&p.inertia, p.mass, &(p.center_of_mass - c));
        }
    }
    let mut bodies = Vec::with_capacity(n);
    for h in 0..n {
        bodies.push(if host[h] == h && mass[h] > 0.0 {
            let c = moment[h] / mass[h];
            // Symmetrize: the rotated tensors are symmetric to round-off only.
            let i = (inertia[h] + inertia[h].transpose()) * 0.5;
            Some(Body::new(robot.links[h].name.clone(), mass[h], c, i)?)
        } else {
            None
        });
    }
    Ok(bodies)
}

pub(super) fn joint_type_name(t: &urdf_rs::JointType) -> &'static str {
    match t {
        urdf_rs::JointType::Revolute => "revolute",
        urdf_rs::JointType::Continuous => "continuous",
        urdf_rs::JointType::Prismatic => "prismatic",
        urdf_rs::JointType::Fixed => "fixed",
        urdf_rs::JointType::Floating => "floating",
        urdf_rs::JointType::Planar => "planar",
        urdf_rs::JointType::Spherical => "spherical",
    }
}

pub(super) fn import(robot: &urdf_rs::Robot, options: &UrdfOptions) -> Result<UrdfRobot, Error> {
    let tag = crate::model::new_builder_tag();
    let n = robot.links.len();
    if n == 0 {
        return Err(UrdfError::NoLinks.into());
    }
    let mut link_index: HashMap<&str, usize> = HashMap::with_capacity(n);
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), i).is_some() {
            return Err(UrdfError::DuplicateLink {
                link: l.name.clone(),
            }
            .into());
        }
    }

    // Joints: types, names, links, and the parent joint of every link.
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut joint_index = HashMap::with_capacity(robot.joints.len());
    let mut parent_joint: Vec<Option<usize>> = vec![None; n];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (ji, j) in robot.joints.iter().enumerate() {
        let joint_type = match j.joint_type {
            urdf_rs::JointType::Revolute => UrdfJointType::Revolute,
            urdf_rs::JointType::Continuous => UrdfJointType::Continuous,
            urdf_rs::JointType::Prismatic => UrdfJointType::Prismatic,
            urdf_rs::JointType::Fixed => UrdfJointType::Fixed,
            ref other => {
                return Err(UrdfError::UnsupportedJointType {
                    joint: j.name.clone(),
                    joint_type: joint_type_name(other),
                }
                .into());
            }
        };
        if joint_index.insert(j.name.clone(), ji).is_some()
            || (options.base == Base::Floating && j.name == ROOT_JOINT)
        {
            return Err(UrdfError::DuplicateJoint {
                joint: j.name.clone(),
            }
            .into());
        }
        if let Some(mimic) = &j.mimic
            && options.mimic == MimicJoints::Reject
        {
            return Err(UrdfError::Mimic {
                joint: j.name.clone(),
                mimicked: mimic.joint.clone(),
            }
            .into());
        }
        let (damping, friction) = j
            .dynamics
            .as_ref()
            .map_or((0.0, 0.0), |d| (d.damping, d.friction));
        for (attribute, value) in [
            ("dynamics damping", damping),
            ("dynamics friction", friction),
        ] {
            if !value.is_finite() {
                return Err(UrdfError::NonFinite {
                    element: "joint",
                    name: j.name.clone(),
                    attribute,
                    value,
                }
                .into());
            }
        }
        let moving = joint_type != UrdfJointType::Fixed;
        let refused = match options.joint_dynamics {
            JointDynamics::Reject => damping != 0.0 || friction != 0.0,
            JointDynamics::Ignore => false,
            JointDynamics::ViscousDamping => friction != 0.0,
        };
        if refused && moving {
            return Err(UrdfError::JointDynamics {
                joint: j.name.clone(),
                damping,
                friction,
            }
            .into());
        }
        let find = |link: &str| {
            link_index
                .get(link)
                .copied()
                .ok_or_else(|| UrdfError::UnknownLink {
                    joint: j.name.clone(),
                    link: link.to_owned(),
                })
        };
        let parent = find(&j.parent.link)?;
        let child = find(&j.child.link)?;
        if let Some(first) = parent_joint[child] {
            return Err(UrdfError::MultipleParents {
                link: j.child.link.clone(),
                first: robot.joints[first].name.clone(),
                second: j.name.clone(),
            }
            .into());
        }
        parent_joint[child] = Some(ji);
        children[parent].push(ji);
        joints.push(UrdfJoint {
            name: j.name.clone(),
            joint_type,
            parent_link: j.parent.link.clone(),
            child_link: j.child.link.clone(),
            body: None,
            lower: j.limit.lower,
            upper: j.limit.upper,
            effort: j.limit.effort,
            velocity: j.limit.velocity,
            damping,
            friction,
        });
    }

    let roots: Vec<usize> = (0..n).filter(|&i| parent_joint[i].is_none()).collect();
    if roots.len() != 1 {
        return Err(UrdfError::RootCount {
            count: roots.len(),
            links: roots
                .iter()
                .take(3)
                .map(|&i| robot.links[i].name.clone())
                .collect(),
        }
        .into());
    }
    let root = roots[0];

    // Pass 1, depth first from the root (explicit stack: no recursion limit
    // on long chains): the host group of every link (the first link of its
    // welded group) and the link's pose in the host's frame.
    let mut order = Vec::with_capacity(n);
    let mut host = vec![usize::MAX; n];
    let mut pose_in_host = vec![Isometry3::identity(); n];
    let mut stack = vec![root];
    host[root] = root;
    while let Some(l) = stack.pop() {
        order.push(l);
        // Reverse so that children come out in file order.
        for &ji in children[l].iter().rev() {
            let j = &robot.joints[ji];
            let c = link_index[j.child.link.as_str()];
            let origin = pose("joint", &j.name, &j.origin)?;
            if joints[ji].joint_type == UrdfJointType::Fixed {
                host[c] = host[l];
                pose_in_host[c] = compose(&pose_in_host[l], &origin);
            } else {
                host[c] = c;
            }
            stack.push(c);
        }
    }
    if let Some(l) = (0..n).find(|&l| host[l] == usize::MAX) {
        return Err(UrdfError::ClosedLoop {
            link: robot.links[l].name.clone(),
        }
        .into());
    }

    let mut composite = composite_bodies(robot, &order, &host, &pose_in_host)?;

    // Pass 2: stage the bodies in depth-first order.
    let mut staged: Vec<Staged> = Vec::new();
    staged.try_reserve(n).map_err(|_| {
        Error::Ode(crate::ode::OdeError::DimensionTooLarge {
            what: "the URDF robot's bodies",
            dim: n,
        })
    })?;
    let mut body_of_host: Vec<Option<usize>> = vec![None; n];
    for &l in &order {
        if host[l] != l {
            continue;
        }
        let name = &robot.links[l].name;
        let (parent, joint, damping) = if l == root {
            match options.base {
                Base::Fixed => continue, // the ground
                Base::Floating => (None, Joint::free(ROOT_JOINT), 0.0),
            }
        } else {
            // Every link but the root has a parent joint (one root, checked).
            let Some(ji) = parent_joint[l] else { continue };
            let j = &robot.joints[ji];
            let pl = link_index[j.parent.link.as_str()];
            let placement = compose(&pose_in_host[pl], &pose("joint", &j.name, &j.origin)?);
            let axis = finite3("joint", &j.name, "axis xyz", &j.axis.xyz)?;
            // Finite (checked above), so only a too-short axis is left.
            if axis.norm() <= f64::MIN_POSITIVE.sqrt() {
                return Err(Error::Build(BuildError::InvalidAxis {
                    joint: j.name.clone(),
                    axis: j.axis.xyz.0,
                }));
            }
            let joint = match joints[ji].joint_type {
                UrdfJointType::Prismatic => Joint::prismatic(j.name.clone(), axis),
                _ => Joint::revolute(j.name.clone(), axis),
            };
            (
                body_of_host[host[pl]],
                joint.with_parent_placement(placement),
                joints[ji].damping,
            )
        };
        let Some(body) = composite[l].take() else {
            return Err(UrdfError::MasslessLink {
                link: name.clone(),
                joint: joint.name().to_owned(),
            }
            .into());
        };
        body_of_host[l] = Some(staged.len());
        if let Some(ji) = parent_joint[l] {
            joints[ji].body = Some(BodyId {
                index: staged.len(),
                model: tag,
            });
        }
        staged.push(Staged {
            body,
            parent,
            joint,
            damping,
        });
    }

    let links = (0..n)
        .map(|l| {
            let parent = match body_of_host[host[l]] {
                Some(k) => Parent::Body(BodyId {
                    index: k,
                    model: tag,
                }),
                None => Parent::Ground,
            };
            (
                robot.links[l].name.clone(),
                LinkFrame {
                    parent,
                    pose: pose_in_host[l],
                },
            )
        })
        .collect();

    let (visuals, skipped_visuals) = link_visuals(robot)?;
    Ok(UrdfRobot {
        tag,
        visuals,
        skipped_visuals,
        name: robot.name.clone(),
        staged,
        joints,
        joint_index,
        links,
        viscous_damping: options.joint_dynamics == JointDynamics::ViscousDamping,
        floating: options.base == Base::Floating,
    })
}
