//! The planar-joint test models and helpers shared by tests/joint_planar.rs
//! and tests/joint_planar_reference.rs.
#![allow(dead_code)] // not every test binary uses every helper

use kane::model::joint::plane_axes;
use kane::{
    Body, BodyId, ForwardDynamics, Joint, Model, ModelBuilder, Parent, UniformGravity, Workspace,
};
use nalgebra::{
    DMatrix, Isometry3, Matrix2, Matrix3, Translation3, UnitQuaternion, Vector2, Vector3,
};

pub const G: [f64; 3] = [0.3, -9.81, 1.2];

pub fn body(name: &str, mass: f64, com: [f64; 3], i: [[f64; 3]; 3]) -> Body {
    Body::new(
        name,
        mass,
        Vector3::from(com),
        Matrix3::from_fn(|r, c| i[r][c]),
    )
    .unwrap()
}

pub fn placement(axis: [f64; 3], angle: f64, t: [f64; 3]) -> Isometry3<f64> {
    let axis = nalgebra::Unit::new_normalize(Vector3::from(axis));
    Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_axis_angle(&axis, angle),
    )
}

pub fn gravity(b: &mut ModelBuilder, g: Vector3<f64>) {
    b.add_force(UniformGravity { acceleration: g });
}

/// du/dt by each forward-dynamics method; asserts that they agree.
pub fn udot_both(model: &Model, q: &[f64], u: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for method in [
        ForwardDynamics::MassMatrix,
        ForwardDynamics::ArticulatedBody,
    ] {
        let m = model.clone().with_forward_dynamics(method);
        let mut ws = Workspace::new(&m);
        let mut a = vec![0.0; m.nu()];
        m.udot(&mut ws, 0.0, q, u, &mut a).unwrap();
        out.push(a);
    }
    let scale = out[0].iter().fold(1.0f64, |s, x| s.max(x.abs()));
    let diff = out[0]
        .iter()
        .zip(&out[1])
        .fold(0.0f64, |d, (a, b)| d.max((a - b).abs()));
    assert!(diff <= 1e-12 * scale, "mass-matrix path vs ABA: {diff:e}");
    out.swap_remove(0)
}

pub fn mass_matrix(model: &Model, q: &[f64]) -> DMatrix<f64> {
    let mut ws = Workspace::new(model);
    model.mass_matrix(&mut ws, 0.0, q).unwrap().clone()
}

pub fn assert_spd(m: &DMatrix<f64>) {
    let scale = m.amax();
    assert!(
        (m - m.transpose()).amax() <= 1e-15 * scale,
        "M not symmetric"
    );
    let ev = m.clone().symmetric_eigenvalues();
    assert!(ev.min() > 1e-6 * scale, "M not positive definite: {ev}");
}

/// Classical RK4 on y = (q, u) with `steps` steps to `t_end`.
pub fn rk4(model: &Model, y0: &[f64], t_end: f64, steps: usize) -> Vec<f64> {
    let (nq, nu) = (model.nq(), model.nu());
    let mut ws = Workspace::new(model);
    let mut f = |y: &[f64]| {
        let (mut qd, mut ud) = (vec![0.0; nq], vec![0.0; nu]);
        model
            .state_derivative(&mut ws, 0.0, &y[..nq], &y[nq..], &mut qd, &mut ud)
            .unwrap();
        qd.extend(ud);
        qd
    };
    let h = t_end / steps as f64;
    let mut y = y0.to_vec();
    let add = |y: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        y.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    for _ in 0..steps {
        let k1 = f(&y);
        let k2 = f(&add(&y, &k1, h / 2.0));
        let k3 = f(&add(&y, &k2, h / 2.0));
        let k4 = f(&add(&y, &k3, h));
        for i in 0..y.len() {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    y
}

pub fn rot2(t: f64) -> Matrix2<f64> {
    let (s, c) = t.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// J = rot2(π/2): J v turns v by a quarter turn.
pub fn quarter(v: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// A free planar body to the ground, with the normal `n` and a rotated
/// parent placement: (model, world in-plane axes E1 E2, com offset along the
/// child-side in-plane axes).
pub fn free_planar_body(
    n: Vector3<f64>,
    g: Vector3<f64>,
) -> (Model, [Vector3<f64>; 2], Vector2<f64>) {
    let p = placement([0.3, -0.2, 1.0], 0.4, [0.2, -0.1, 0.3]);
    let com = [0.13, -0.07, 0.05];
    let puck = body(
        "puck",
        2.0,
        com,
        [
            [0.05, 0.004, -0.002],
            [0.004, 0.07, 0.003],
            [-0.002, 0.003, 0.09],
        ],
    );
    let mut b = ModelBuilder::new();
    b.add_body(
        puck,
        Parent::Ground,
        Joint::planar("table", n).with_parent_placement(p),
    )
    .unwrap();
    gravity(&mut b, g);
    let model = b.build().unwrap();
    let [e1, e2] = plane_axes(&n.normalize());
    let c = Vector3::from(com);
    (
        model,
        [p.rotation * e1, p.rotation * e2],
        Vector2::new(c.dot(&e1), c.dot(&e2)),
    )
}

/// A planar body (normal `n`) carrying a tilted pendulum: (model, puck, arm).
pub fn puck_with_pendulum(n: Vector3<f64>, g: Option<Vector3<f64>>) -> (Model, BodyId, BodyId) {
    let mut b = ModelBuilder::new();
    let puck = b
        .add_body(
            body(
                "puck",
                2.0,
                [0.1, -0.05, 0.02],
                [
                    [0.05, 0.004, -0.002],
                    [0.004, 0.07, 0.003],
                    [-0.002, 0.003, 0.09],
                ],
            ),
            Parent::Ground,
            Joint::planar("table", n).with_parent_placement(placement(
                [1.0, 0.2, 0.0],
                0.3,
                [0.0, 0.0, 0.5],
            )),
        )
        .unwrap();
    let arm = b
        .add_body(
            body(
                "arm",
                0.7,
                [0.15, 0.0, 0.01],
                [[0.002, 0.0, 0.0003], [0.0, 0.02, 0.0], [0.0003, 0.0, 0.021]],
            ),
            puck,
            Joint::revolute("hinge", Vector3::new(0.2, 1.0, 0.3))
                .with_parent_placement(Isometry3::translation(0.3, 0.1, 0.05)),
        )
        .unwrap();
    if let Some(g) = g {
        gravity(&mut b, g);
    }
    (b.build().unwrap(), puck, arm)
}

/// Pinocchio's two models (see scripts/pinocchio/planar_reference.py).
pub fn pinocchio_model(name: &str) -> Model {
    let puck = body(
        "puck",
        2.0,
        [0.1, -0.05, 0.02],
        [
            [0.05, 0.004, -0.002],
            [0.004, 0.07, 0.003],
            [-0.002, 0.003, 0.09],
        ],
    );
    let arm = body(
        "arm",
        0.7,
        [0.15, 0.0, 0.01],
        [[0.002, 0.0, 0.0003], [0.0, 0.02, 0.0], [0.0003, 0.0, 0.021]],
    );
    let link = body(
        "link",
        1.5,
        [0.2, 0.0, 0.0],
        [[0.01, 0.0, 0.0], [0.0, 0.03, 0.001], [0.0, 0.001, 0.03]],
    );
    let slider = body(
        "slider",
        0.8,
        [0.05, 0.03, -0.02],
        [
            [0.006, 0.001, 0.0],
            [0.001, 0.008, -0.0005],
            [0.0, -0.0005, 0.01],
        ],
    );
    let mut b = ModelBuilder::new();
    if name == "planar_root" {
        let p = b
            .add_body(
                puck,
                Parent::Ground,
                Joint::planar("table", Vector3::z()).with_parent_placement(placement(
                    [0.3, -0.2, 1.0],
                    0.4,
                    [0.2, -0.1, 0.3],
                )),
            )
            .unwrap();
        b.add_body(
            arm,
            p,
            Joint::revolute("hinge", Vector3::new(0.2, 1.0, 0.3))
                .with_parent_placement(Isometry3::translation(0.3, 0.1, 0.05)),
        )
        .unwrap();
    } else {
        let l = b
            .add_body(
                link,
                Parent::Ground,
                Joint::revolute("shoulder", Vector3::y()),
            )
            .unwrap();
        b.add_body(
            slider,
            l,
            Joint::planar("table", Vector3::z()).with_parent_placement(placement(
                [1.0, 0.5, 0.0],
                0.7,
                [0.4, 0.0, 0.1],
            )),
        )
        .unwrap();
    }
    gravity(&mut b, Vector3::from(G));
    b.build().unwrap()
}
