//! URDF import checked against Pinocchio on real robots, the joint name → q/u
//! mapping, and every refused element.
//!
//! The reference du/dt (tests/data/urdf_udot_reference.txt) is computed by
//! scripts/pinocchio/urdf_reference.py: Pinocchio 4.1 parses each URDF with
//! its own parser (urdfdom) and runs ABA, cross-checked in the script by
//! CRBA + Cholesky. The vendored robots are the Franka Emika Panda
//! (Apache-2.0) and ANYbotics ANYmal C (BSD-3-Clause), from the
//! example-robot-data collection (BSD-2-Clause), with their licences beside
//! them; kane_test_tree.urdf is a synthetic tree for what they lack.
#![cfg(feature = "urdf")]

use kane::motion::Sinusoid;
use kane::urdf::{
    self, Base, JointDynamics, LinkFrame, MimicJoints, ROOT_JOINT, UrdfError, UrdfJointType,
    UrdfOptions,
};
use kane::{Error, Model, Parent, UniformGravity, Workspace};
use nalgebra::Vector3;

const REFERENCE: &str = include_str!("../data/urdf_udot_reference.txt");
const TREE: &str = include_str!("../data/urdf/kane_test_tree/kane_test_tree.urdf");
const PANDA: &str = include_str!("../data/urdf/panda/panda.urdf");

/// The reference file's time for every case (the prescribed elbow follows
/// Sinusoid::new(0.7, 1.3) at this time).
const T: f64 = 0.4;

fn panda_options() -> UrdfOptions {
    UrdfOptions::fixed_base()
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore)
}

mod pinocchio;
mod refused;
