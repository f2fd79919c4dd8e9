//! The Whipple bicycle of the benchmark by Meijaard, Papadopoulos, Ruina and
//! Schwab (Proc. R. Soc. A 463, 2007, 1955–1982), built with the public API:
//! four rigid bodies, three hinges, two knife-edge wheels rolling without
//! slip on flat level ground.
//!
//! # Frames and state
//!
//! E is the paper's frame: x forward, y to the right, z **down**, origin at
//! the rear contact point of the reference configuration; gravity is
//! `(0, 0, +g)` and the ground is the plane z = 0 with upward normal −z.
//!
//! | body | joint | speeds |
//! |---|---|---|
//! | rear frame B (with rider) | free, to the ground; body origin at the rear wheel centre, axes the paper's at upright | `u[0..3]` velocity of the rear wheel centre (E), `u[3..6]` angular velocity (B components: roll, pitch, yaw rates at upright) |
//! | rear wheel R | revolute about B's y axis at the rear wheel centre | `u[6]` |
//! | front frame H (fork, handlebar) | revolute about the steer axis, tilted back by λ, through the ground point x = w + c | `u[7]`: steer rate (positive: front turns right) |
//! | front wheel F | revolute about H's y axis at the front wheel centre | `u[8]` |
//!
//! `q` = (B position, B quaternion, rear wheel angle, steer angle δ, front
//! wheel angle), 10 entries. Constraints: a [`RollingDisk`] per wheel
//! (contact height + no slip), 6 rows of which 2 holonomic; so 3
//! independent speeds (roll rate, steer rate, rear wheel rate) and 7
//! independent coordinates; the rear frame's pitch and height are
//! dependent.
//!
//! At upright straight running with forward speed v, the linearized lean φ
//! (the rotation about the roll axis, tangent direction 3) and steer δ
//! (direction 7) obey the paper's `M q'' + v C1 q' + (g K0 + v² K2) q = f`;
//! [`WhippleBicycle::benchmark_matrices`] reads M, C1, K0 and K2 off the
//! linearization (see /work/shared/WHIPPLE.md and
//! `tests/whipple_bicycle.rs`).
//!
//! ```
//! use kane::models::bicycle::{WhippleBicycle, WhippleParams};
//! let bike = WhippleBicycle::new(&WhippleParams::default())?;
//! let bm = bike.benchmark_matrices()?;
//! // The paper's M11 = 80.81722 and C1_12 = 33.86641391492494.
//! assert!((bm.m[(0, 0)] - 80.81722).abs() < 1e-9);
//! assert!((bm.c1[(0, 1)] - 33.86641391492494).abs() < 1e-9);
//! // Self-stable at 5 m/s: every eigenvalue in the left half-plane.
//! let (a, _) = bike.lean_steer_model(5.0)?;
//! assert!(a.complex_eigenvalues().iter().all(|e| e.re < 0.0));
//! # Ok::<(), kane::Error>(())
//! ```

use nalgebra::{Isometry3, Matrix2, Matrix3, Vector3};

use crate::UniformGravity;
use crate::constraints::{ConstraintSet, ConstraintWorkspace, RollingDisk};
use crate::error::Error;
use crate::linearize::{LinearModel, Linearizer};
use crate::model::EvalError;
use crate::model::{Body, Joint, Model, ModelBuilder, Parent};

/// The benchmark parameters (the paper's Table 1), SI units, paper axes.
#[derive(Debug, Clone, PartialEq)]
pub struct WhippleParams {
    /// Wheel base w, m.
    pub wheel_base: f64,
    /// Trail c, m.
    pub trail: f64,
    /// Steer axis tilt λ from the vertical, rad.
    pub steer_axis_tilt: f64,
    /// Gravity g, m/s².
    pub gravity: f64,
    /// Rear wheel radius, m.
    pub rear_radius: f64,
    /// Rear wheel mass, kg.
    pub rear_mass: f64,
    /// Rear wheel (I_xx = I_zz, I_yy), kg m².
    pub rear_inertia: (f64, f64),
    /// Rear frame centre of mass (x, z), m.
    pub rear_frame_com: (f64, f64),
    /// Rear frame mass, kg.
    pub rear_frame_mass: f64,
    /// Rear frame inertia about its centre of mass (I_xx, I_yy, I_zz, I_xz), kg m².
    pub rear_frame_inertia: (f64, f64, f64, f64),
    /// Front frame centre of mass (x, z), m.
    pub front_frame_com: (f64, f64),
    /// Front frame mass, kg.
    pub front_frame_mass: f64,
    /// Front frame inertia about its centre of mass (I_xx, I_yy, I_zz, I_xz), kg m².
    pub front_frame_inertia: (f64, f64, f64, f64),
    /// Front wheel radius, m.
    pub front_radius: f64,
    /// Front wheel mass, kg.
    pub front_mass: f64,
    /// Front wheel (I_xx = I_zz, I_yy), kg m².
    pub front_inertia: (f64, f64),
}

impl Default for WhippleParams {
    /// The benchmark bicycle (Meijaard et al. 2007, Table 1).
    fn default() -> WhippleParams {
        WhippleParams {
            wheel_base: 1.02,
            trail: 0.08,
            steer_axis_tilt: std::f64::consts::PI / 10.0,
            gravity: 9.81,
            rear_radius: 0.3,
            rear_mass: 2.0,
            rear_inertia: (0.0603, 0.12),
            rear_frame_com: (0.3, -0.9),
            rear_frame_mass: 85.0,
            rear_frame_inertia: (9.2, 11.0, 2.8, 2.4),
            front_frame_com: (0.9, -0.7),
            front_frame_mass: 4.0,
            front_frame_inertia: (0.05892, 0.06, 0.00708, -0.00756),
            front_radius: 0.35,
            front_mass: 3.0,
            front_inertia: (0.1405, 0.28),
        }
    }
}

/// The benchmark's coefficient matrices of `M q'' + v C1 q' + (g K0 + v² K2) q = f`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchmarkMatrices {
    /// Mass matrix, kg m².
    pub m: Matrix2<f64>,
    /// Velocity-damping-like matrix (times v), kg m.
    pub c1: Matrix2<f64>,
    /// Gravity stiffness (times g), kg m.
    pub k0: Matrix2<f64>,
    /// Velocity stiffness (times v²), kg.
    pub k2: Matrix2<f64>,
}

/// The built Whipple bicycle: model, constraints and state helpers.
#[derive(Debug)]
pub struct WhippleBicycle {
    model: Model,
    constraints: ConstraintSet,
    params: WhippleParams,
}

/// Speed (and tangent-direction) indices of the bicycle.
impl WhippleBicycle {
    /// Roll rate (B's body x), and the lean direction of the coordinates.
    pub const LEAN: usize = 3;
    /// Pitch of the rear frame (dependent).
    pub const PITCH: usize = 4;
    /// Yaw rate (B's body z).
    pub const YAW: usize = 5;
    /// Height of the rear wheel centre (dependent coordinate direction).
    pub const HEIGHT: usize = 2;
    /// Rear wheel angle rate.
    pub const REAR_WHEEL: usize = 6;
    /// Steer angle rate (positive: the front turns right).
    pub const STEER: usize = 7;
    /// Front wheel angle rate.
    pub const FRONT_WHEEL: usize = 8;
    /// The independent speeds: roll rate, rear wheel rate, steer rate.
    pub const INDEPENDENT_SPEEDS: [usize; 3] = [3, 6, 7];
    /// The independent coordinates: x, y, lean, yaw, rear wheel, steer,
    /// front wheel (tangent directions).
    pub const INDEPENDENT_COORDINATES: [usize; 7] = [0, 1, 3, 5, 6, 7, 8];

    /// Builds the bicycle from `params`.
    pub fn new(params: &WhippleParams) -> Result<WhippleBicycle, Error> {
        let p = params;
        let (w, c, lam) = (p.wheel_base, p.trail, p.steer_axis_tilt);
        let (rr, rf) = (p.rear_radius, p.front_radius);
        let wheel = |name: &str, m: f64, (ixx, iyy): (f64, f64)| {
            Body::new(
                name,
                m,
                Vector3::zeros(),
                Matrix3::from_diagonal(&Vector3::new(ixx, iyy, ixx)),
            )
        };
        let frame =
            |name: &str, m: f64, com: Vector3<f64>, (ixx, iyy, izz, ixz): (f64, f64, f64, f64)| {
                Body::new(
                    name,
                    m,
                    com,
                    Matrix3::new(ixx, 0.0, ixz, 0.0, iyy, 0.0, ixz, 0.0, izz),
                )
            };
        let mut mb = ModelBuilder::new();
        // B's origin: the rear wheel centre (0, 0, −rR) at the reference.
        let rear_frame = mb.add_body(
            frame(
                "rear_frame",
                p.rear_frame_mass,
                Vector3::new(p.rear_frame_com.0, 0.0, p.rear_frame_com.1 + rr),
                p.rear_frame_inertia,
            )?,
            Parent::Ground,
            Joint::free("rear_frame"),
        )?;
        let rear_wheel = mb.add_body(
            wheel("rear_wheel", p.rear_mass, p.rear_inertia)?,
            rear_frame,
            Joint::revolute("rear_axle", Vector3::y()),
        )?;
        // The steer axis meets the ground at x = w + c and points down and
        // forward, (sin λ, 0, cos λ); H's origin sits at that ground point.
        let steer_point = Vector3::new(w + c, 0.0, 0.0);
        let front_frame = mb.add_body(
            frame(
                "front_frame",
                p.front_frame_mass,
                Vector3::new(p.front_frame_com.0, 0.0, p.front_frame_com.1) - steer_point,
                p.front_frame_inertia,
            )?,
            rear_frame,
            Joint::revolute("steer", Vector3::new(lam.sin(), 0.0, lam.cos()))
                .with_parent_placement(Isometry3::translation(w + c, 0.0, rr)),
        )?;
        let front_center = Vector3::new(w, 0.0, -rf) - steer_point;
        let front_wheel = mb.add_body(
            wheel("front_wheel", p.front_mass, p.front_inertia)?,
            front_frame,
            Joint::revolute("front_axle", Vector3::y()).with_parent_placement(
                Isometry3::translation(front_center.x, front_center.y, front_center.z),
            ),
        )?;
        mb.add_force(UniformGravity {
            acceleration: Vector3::new(0.0, 0.0, p.gravity),
        });
        let model = mb.build()?;
        let up = Vector3::new(0.0, 0.0, -1.0);
        let rear = RollingDisk::new(
            "rear_contact",
            rear_wheel,
            Vector3::zeros(),
            Vector3::y(),
            rr,
        )
        .on_plane(up, 0.0);
        let front = RollingDisk::new(
            "front_contact",
            front_wheel,
            Vector3::zeros(),
            Vector3::y(),
            rf,
        )
        .on_plane(up, 0.0);
        let constraints = ConstraintSet::new(&model, vec![Box::new(rear), Box::new(front)])?;
        Ok(WhippleBicycle {
            model,
            constraints,
            params: params.clone(),
        })
    }

    /// The tree model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The rolling constraints (rear, then front).
    pub fn constraints(&self) -> &ConstraintSet {
        &self.constraints
    }

    /// The parameters it was built from.
    pub fn params(&self) -> &WhippleParams {
        &self.params
    }

    /// The state `y = (q, u)` of upright straight running at forward speed
    /// `v` (m/s, along +x): exact (the constraints hold to round-off).
    pub fn upright_state(&self, v: f64) -> Result<Vec<f64>, Error> {
        self.state(v, 0.0, 0.0, 0.0, 0.0)
    }

    /// A state with lean φ, steer δ (rad), lean rate and steer rate (rad/s)
    /// and rear wheel rate −v / r_R: the rear frame's pitch and height are
    /// solved from the contact constraints (Newton) and the dependent speeds
    /// from the rolling constraints, so the state satisfies all constraints
    /// to round-off.
    pub fn state(
        &self,
        v: f64,
        lean: f64,
        steer: f64,
        lean_rate: f64,
        steer_rate: f64,
    ) -> Result<Vec<f64>, Error> {
        let (model, set) = (&self.model, &self.constraints);
        let mut q = model.neutral_q();
        q[2] = -self.params.rear_radius;
        let mut du = vec![0.0; model.nu()];
        du[Self::LEAN] = lean;
        du[Self::STEER] = steer;
        crate::constraints::retract_from(model, &mut q, &du);
        let mut ws = ConstraintWorkspace::new(model, set)?;
        set.complete_positions(
            model,
            &mut ws,
            0.0,
            &mut q,
            &[Self::HEIGHT, Self::PITCH],
            1e-14,
        )?;
        let mut u = vec![0.0; model.nu()];
        u[Self::LEAN] = lean_rate;
        u[Self::STEER] = steer_rate;
        u[Self::REAR_WHEEL] = -v / self.params.rear_radius;
        let dependent: Vec<usize> = (0..model.nu())
            .filter(|r| !Self::INDEPENDENT_SPEEDS.contains(r))
            .collect();
        ws.set_dependent_speeds(Some(&dependent))?;
        set.complete_speeds(model, &mut ws, 0.0, &q, &mut u)?;
        q.extend_from_slice(&u);
        Ok(q)
    }

    /// The linearization about upright straight running at speed `v`, in
    /// the independent coordinates and speeds, with the lean torque (on the
    /// roll rate) and the steer torque as inputs.
    pub fn linearize(&self, v: f64) -> Result<LinearModel, Error> {
        let y = self.upright_state(v)?;
        let (q, u) = y.split_at(self.model.nq());
        Linearizer::new(&self.model, &self.constraints)?
            .independent_coordinates(&Self::INDEPENDENT_COORDINATES)
            .independent_speeds(&Self::INDEPENDENT_SPEEDS)
            .inputs(&[Self::LEAN, Self::STEER])
            .linearize(0.0, q, u)
    }

    /// The lean-and-steer block of the linearization at speed `v`:
    /// `(A, B)` with state `(φ, δ, φ', δ')` (4 x 4) and inputs (lean torque,
    /// steer torque) (4 x 2).
    pub fn lean_steer_model(
        &self,
        v: f64,
    ) -> Result<(nalgebra::Matrix4<f64>, nalgebra::Matrix4x2<f64>), Error> {
        let lm = self.linearize(v)?;
        let idx = [
            lm.coordinate_index(Self::LEAN),
            lm.coordinate_index(Self::STEER),
            lm.speed_index(Self::LEAN),
            lm.speed_index(Self::STEER),
        ];
        let idx: Vec<usize> = idx
            .iter()
            .map(|i| i.expect("lean and steer are independent"))
            .collect();
        let a = nalgebra::Matrix4::from_fn(|i, j| lm.a[(idx[i], idx[j])]);
        let b = nalgebra::Matrix4x2::from_fn(|i, j| lm.b[(idx[i], j)]);
        Ok((a, b))
    }

    /// The benchmark matrices read off the linearization (see
    /// /work/shared/WHIPPLE.md): `M = (B's lower block)⁻¹`,
    /// `g K0 = −M A21(v = 0)`, `K2 = −M A21(1) − g K0`, `C1 = −M A22(1)`.
    pub fn benchmark_matrices(&self) -> Result<BenchmarkMatrices, Error> {
        let (a0, b0) = self.lean_steer_model(0.0)?;
        let (a1, _) = self.lean_steer_model(1.0)?;
        let minv = Matrix2::new(b0[(2, 0)], b0[(2, 1)], b0[(3, 0)], b0[(3, 1)]);
        let m = minv.try_inverse().ok_or(EvalError::InvalidParameter {
            context: "WhippleBicycle".into(),
            name: "mass matrix",
            value: minv.determinant(),
            reason: "the lean-steer input matrix is singular",
        })?;
        let a21 = |a: &nalgebra::Matrix4<f64>| a.fixed_view::<2, 2>(2, 0).into_owned();
        let a22 = |a: &nalgebra::Matrix4<f64>| a.fixed_view::<2, 2>(2, 2).into_owned();
        let g = self.params.gravity;
        let gk0 = -m * a21(&a0);
        let k0 = gk0 / g;
        let k2 = -m * a21(&a1) - gk0;
        let c1 = -m * a22(&a1);
        Ok(BenchmarkMatrices { m, c1, k0, k2 })
    }
}
