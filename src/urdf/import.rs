//! From the parsed URDF to the staged bodies and joints of a [`UrdfRobot`].

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::description::{Description, JointType, Link};
use super::{collisions::link_collisions, parse::*, visuals::*, *};
use crate::error::Error;
use crate::model::BuildError;
use crate::model::{Body, BodyId, Joint, Parent, parallel_axis};

/// A link's mass properties: mass (kg), centre of mass (m) and inertia
/// tensor about it (kg m²), link-frame components; `None` when the link
/// has neither mass nor inertia. A zero mass with a rotational inertia is
/// kept (a rotor or a CAD export that rounded the mass away; Pinocchio
/// keeps it too). The tensor is not checked here: only the composite of a
/// welded group is a body (see [`composite_bodies`]).
pub(super) struct MassProperties {
    mass: f64,
    center_of_mass: Vector3<f64>,
    inertia: Matrix3<f64>,
}

pub(super) fn link_mass(link: &Link) -> Result<Option<MassProperties>, Error> {
    let Some(inertial) = &link.inertial else {
        return Ok(None);
    };
    let m = inertial.mass;
    let [ixx, ixy, ixz, iyy, iyz, izz] = inertial.inertia;
    if m < 0.0 {
        return Err(Error::Build(BuildError::InvalidMass {
            body: link.name.clone(),
            mass: m,
        }));
    }
    if m == 0.0 && inertial.inertia.iter().all(|&v| v == 0.0) {
        return Ok(None);
    }
    let frame = pose(&inertial.origin);
    let tensor = Matrix3::new(
        ixx, ixy, ixz, //
        ixy, iyy, iyz, //
        ixz, iyz, izz,
    );
    let r = frame.rotation.to_rotation_matrix();
    Ok(Some(MassProperties {
        mass: m,
        center_of_mass: frame.translation.vector,
        inertia: r.matrix() * tensor * r.matrix().transpose(),
    }))
}

/// The composite body of every welded group, indexed by its host link
/// (`None` for non-hosts): the masses summed, the centre of mass averaged,
/// and the inertia about the composite centre by the parallel-axis theorem,
/// all in the host frame. A group without mass is a
/// [`Body::massless`] carrying the rotational inertia of its links (none for
/// a bare frame). Only the composite is validated by [`Body::new`] (named
/// after the host link): it is the only thing that enters the equations of
/// motion, and published robots weld links whose own tensors are not
/// physical (ANYmal C's camera and hatch links break the triangle
/// inequality) into bodies that are.
pub(super) fn composite_bodies(
    robot: &Description,
    order: &[usize],
    host: &[usize],
    pose_in_host: &[Isometry3<f64>],
    rule: InertiaRule,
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
    let center = |h: usize| {
        if mass[h] > 0.0 {
            moment[h] / mass[h]
        } else {
            Vector3::zeros()
        }
    };
    let mut inertia = vec![Matrix3::zeros(); n];
    for &l in order {
        if let Some(p) = &parts[l] {
            let h = host[l];
            inertia[h] += parallel_axis(&p.inertia, p.mass, &(p.center_of_mass - center(h)));
        }
    }
    let mut bodies = Vec::with_capacity(n);
    for h in 0..n {
        bodies.push(if host[h] == h {
            // Symmetrize: the rotated tensors are symmetric to round-off only.
            let i = (inertia[h] + inertia[h].transpose()) * 0.5;
            let name = robot.links[h].name.clone();
            Some(if mass[h] > 0.0 {
                match Body::new(name.clone(), mass[h], center(h), i) {
                    Err(BuildError::InvalidInertia {
                        defect: crate::InertiaDefect::TriangleInequality,
                        ..
                    }) if rule == InertiaRule::PositiveSemiDefinite => {
                        Body::new_without_triangle_check(name, mass[h], center(h), i)?
                    }
                    other => other?,
                }
            } else {
                Body::massless(name, i)?
            })
        } else {
            None
        });
    }
    Ok(bodies)
}

pub(super) fn import(robot: Description, options: &UrdfOptions) -> Result<UrdfRobot, Error> {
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
            JointType::Revolute => UrdfJointType::Revolute,
            JointType::Continuous => UrdfJointType::Continuous,
            JointType::Prismatic => UrdfJointType::Prismatic,
            JointType::Fixed => UrdfJointType::Fixed,
            JointType::Floating => UrdfJointType::Floating,
            JointType::Planar => UrdfJointType::Planar,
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
                mimicked: mimic.clone(),
            }
            .into());
        }
        let [damping, friction] = j.dynamics;
        let moving = joint_type != UrdfJointType::Fixed;
        let refused = match options.joint_dynamics {
            JointDynamics::Reject => damping != 0.0 || friction != 0.0,
            JointDynamics::Ignore => false,
            // The viscous damping force acts on one rate: a planar joint's
            // three speeds would need a rule of their own, so it is refused.
            JointDynamics::ViscousDamping => {
                friction != 0.0 || (damping != 0.0 && joint_type == UrdfJointType::Planar)
            }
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
        let parent = find(&j.parent)?;
        let child = find(&j.child)?;
        if let Some(first) = parent_joint[child] {
            return Err(UrdfError::MultipleParents {
                link: j.child.clone(),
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
            parent_link: j.parent.clone(),
            child_link: j.child.clone(),
            body: None,
            lower: j.limit[0],
            upper: j.limit[1],
            effort: j.limit[2],
            velocity: j.limit[3],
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
            let c = link_index[j.child.as_str()];
            let origin = pose(&j.origin);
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

    let mut composite = composite_bodies(&robot, &order, &host, &pose_in_host, options.inertia)?;

    // Pass 2: stage the bodies in depth-first order.
    let mut staged: Vec<Staged> = Vec::new();
    staged.try_reserve(n).map_err(|_| {
        Error::Ode(crate::ode::OdeError::DimensionTooLarge {
            what: "the URDF robot's bodies",
            dim: n,
        })
    })?;
    let mut body_of_host: Vec<Option<usize>> = vec![None; n];
    let welded_only = host.iter().all(|&h| h == root);
    for &l in &order {
        if host[l] != l {
            continue;
        }
        let (parent, joint, damping) = if l == root {
            match options.base {
                // Nothing moves: the robot is one body welded to the ground,
                // a model with zero degrees of freedom.
                Base::Fixed if welded_only => (None, Joint::fixed(ROOT_JOINT), 0.0),
                Base::Fixed => continue, // the ground
                Base::Floating => (None, Joint::free(ROOT_JOINT), 0.0),
            }
        } else {
            // Every link but the root has a parent joint (one root, checked).
            let Some(ji) = parent_joint[l] else { continue };
            let j = &robot.joints[ji];
            let pl = link_index[j.parent.as_str()];
            let placement = compose(&pose_in_host[pl], &pose(&j.origin));
            let joint = match joints[ji].joint_type {
                UrdfJointType::Floating => Joint::free(j.name.clone()),
                kind => {
                    let axis = Vector3::from(j.axis);
                    // Finite (checked by the reader), so only a too-short
                    // axis is left.
                    if axis.norm() <= f64::MIN_POSITIVE.sqrt() {
                        return Err(Error::Build(BuildError::InvalidAxis {
                            joint: j.name.clone(),
                            axis: j.axis,
                        }));
                    }
                    match kind {
                        UrdfJointType::Prismatic => Joint::prismatic(j.name.clone(), axis),
                        UrdfJointType::Planar => Joint::planar(j.name.clone(), axis),
                        _ => Joint::revolute(j.name.clone(), axis),
                    }
                }
            };
            (
                body_of_host[host[pl]],
                joint.with_parent_placement(placement),
                joints[ji].damping,
            )
        };
        // Every host has its composite (massive or not); the model build
        // refuses a joint whose subtree has no inertia to move.
        let Some(body) = composite[l].take() else {
            continue;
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

    let (visuals, skipped_visuals) = link_visuals(&robot);
    let (collisions, skipped_collisions) = link_collisions(&robot);
    Ok(UrdfRobot {
        collisions,
        skipped_collisions,
        ignored: robot.ignored,
        tag,
        visuals,
        skipped_visuals,
        name: robot.name,
        staged,
        joints,
        joint_index,
        links,
        link_names: robot.links.iter().map(|l| l.name.clone()).collect(),
        viscous_damping: options.joint_dynamics == JointDynamics::ViscousDamping,
        floating: options.base == Base::Floating,
        limit_enforcement: None,
    })
}
