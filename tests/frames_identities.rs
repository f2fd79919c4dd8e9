//! Frames, Jacobians and centroidal quantities against the crate's
//! independent formulations, on random trees (`properties/spec.rs`: a free
//! root and up to seven links, revolute, prismatic, spherical and fixed
//! joints, 1-DOF joints free or prescribed):
//!
//! - velocities: `J u + v_prescribed` equals the body point velocity and
//!   angular velocity of the kinematics view; `Local` is `Rᵀ World`;
//!   `A_G u + h_t` equals the diagnostics' linear momentum and angular
//!   momentum about the centre of mass; `J_G u + v_G,t` the diagnostics'
//!   centre of mass velocity;
//! - accelerations: `J du/dt + b` equals the point acceleration of the
//!   accelerations stage at the solved du/dt, `A_G du/dt + b_G` the
//!   diagnostics' momentum rates, `J_G du/dt + b` the centre of mass
//!   acceleration;
//! - the bias terms equal Richardson-extrapolated central differences of
//!   `J u + v_prescribed` (and of `h_G`, `v_G`) along the motion at du/dt = 0
//!   (`q ⊕ h u`, `t + h`), which never reads the bias code;
//! - the prescribed parts equal the velocity and bias at u = 0;
//! - a frame placed on a body at the pose of a body welded to it (what the
//!   URDF importer does with fixed-jointed links) has that body's pose,
//!   Jacobian and bias.
//!
//! Tolerances are relative to the scale of the compared quantity (the
//! largest entry of the reference, at least 1) and are stated at each
//! check; the identities hold to round-off (1e-12), the differences to their
//! truncation and round-off error (h = 1e-3, extrapolated from h and h/2:
//! up to 1.2e-11 relative, below 1e-9 over 400 cases with
//! `PROPTEST_CASES=400`; bound 1e-8).

#[allow(dead_code)]
#[path = "properties/spec.rs"]
mod spec;

use kane::kinematics::{Components, FrameRef};
use kane::{BodyId, JointKind, Model, ModelBuilder, Parent, Workspace};
use nalgebra::{DMatrix, Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use proptest::prelude::*;

const ROUND_OFF: f64 = 1e-12;
const DIFFERENCE: f64 = 1e-8;

/// The spec's model with, on every body, a frame `f<k>` at a fixed
/// off-centre placement, and on the body a fixed-jointed body hangs from, a
/// frame `w<k>` at that welded body's pose.
/// A model, its state (q, u) and its welded pairs (body, the body it is
/// welded to).
type WithFrames = (Model, Vec<f64>, Vec<f64>, Vec<(usize, usize)>);

fn build(s: &spec::SystemSpec) -> WithFrames {
    let parts = spec::parts(s);
    let mut b = ModelBuilder::new();
    let mut ids: Vec<BodyId> = Vec::new();
    let (mut q, mut u) = (Vec::new(), Vec::new());
    let mut welded = Vec::new();
    let mut placements = Vec::new();
    for (k, p) in parts.into_iter().enumerate() {
        let parent = p.parent.map_or(Parent::Ground, |i| Parent::Body(ids[i]));
        placements.push(p.joint.parent_placement() * p.joint.child_placement());
        let fixed = matches!(p.joint.kind(), JointKind::Fixed);
        let id = b.add_body(p.body, parent, p.joint).unwrap();
        ids.push(id);
        q.extend(p.q);
        u.extend(p.u);
        let off = Isometry3::from_parts(
            Translation3::new(0.3, -0.2 + 0.1 * k as f64, 0.15),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.4, -0.7, 0.2 * k as f64)),
        );
        b.add_frame(format!("f{k}"), id, off).unwrap();
        if fixed {
            // Only links have fixed joints (the root is free).
            let par = s.parent_of(k);
            b.add_frame(format!("w{k}"), ids[par], placements[k])
                .unwrap();
            welded.push((k, par));
        }
    }
    (b.build().unwrap(), q, u, welded)
}

fn scale(v: &[f64]) -> f64 {
    v.iter().fold(1.0_f64, |m, x| m.max(x.abs()))
}

/// As [`close`], relative to `terms` (the size of the terms summed into
/// `want`) when that exceeds the reference's own scale.
fn close_scaled(
    got: &[f64],
    want: &[f64],
    tol: f64,
    terms: f64,
    what: &str,
) -> Result<(), TestCaseError> {
    let s = scale(want).max(terms);
    let d = got
        .iter()
        .zip(want)
        .fold(0.0_f64, |m, (g, w)| m.max((g - w).abs()));
    prop_assert!(d <= tol * s, "{what}: {d:e} > {tol:e} x {s}");
    Ok(())
}

fn close(got: &[f64], want: &[f64], tol: f64, what: &str) -> Result<(), TestCaseError> {
    let s = scale(want);
    let d = got
        .iter()
        .zip(want)
        .fold(0.0_f64, |m, (g, w)| m.max((g - w).abs()));
    prop_assert!(d <= tol * s, "{what}: {d:e} > {tol:e} x {s}");
    Ok(())
}

/// `q ⊕ h u`: the motion at the constant speeds u for a time h (exact for
/// these joint kinds: quaternions turn as `Q exp(h ω / 2)`, ω child-side).
fn advance(model: &Model, q: &[f64], u: &[f64], h: f64) -> Vec<f64> {
    let mut out = q.to_vec();
    for id in model.body_ids() {
        let (qr, ur) = (model.q_range(id).unwrap(), model.u_range(id).unwrap());
        let turn = |out: &mut [f64], w: &[f64]| {
            let qq = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                out[0], out[1], out[2], out[3],
            ));
            let d = UnitQuaternion::from_scaled_axis(Vector3::new(w[0], w[1], w[2]) * h);
            let n = qq * d;
            out.copy_from_slice(&[n.w, n.i, n.j, n.k]);
        };
        match model.joint(id).unwrap().kind() {
            JointKind::Free => {
                for i in 0..3 {
                    out[qr.start + i] += h * u[ur.start + i];
                }
                turn(&mut out[qr.start + 3..qr.end], &u[ur.start + 3..ur.end]);
            }
            JointKind::Spherical => turn(&mut out[qr.clone()], &u[ur.clone()]),
            _ => {
                for (i, r) in qr.zip(ur) {
                    out[i] += h * u[r];
                }
            }
        }
    }
    out
}

/// Richardson-extrapolated central difference of `f(t0 + h, q ⊕ h u)` at 0.
fn rate<const N: usize>(
    model: &Model,
    q: &[f64],
    u: &[f64],
    f: &mut dyn FnMut(f64, &[f64]) -> [f64; N],
) -> [f64; N] {
    let h = 1e-3;
    let mut central = |h: f64| {
        let (a, b) = (
            f(h, &advance(model, q, u, h)),
            f(-h, &advance(model, q, u, -h)),
        );
        std::array::from_fn::<f64, N, _>(|i| (a[i] - b[i]) / (2.0 * h))
    };
    let (d1, d2) = (central(h), central(h / 2.0));
    std::array::from_fn(|i| (4.0 * d2[i] - d1[i]) / 3.0)
}

fn targets(model: &Model) -> Vec<FrameRef> {
    let mut out: Vec<FrameRef> = model
        .frames()
        .iter()
        .map(|f| model.frame_id(f.name()).unwrap().into())
        .collect();
    for id in model.body_ids() {
        out.push(id.into());
        out.push(FrameRef::Point {
            body: id,
            point: Vector3::new(-0.25, 0.4, 0.1),
        });
    }
    out
}

fn options(prescribed: bool) -> spec::Options {
    spec::Options {
        prescribed,
        min_links: 1,
        max_links: 6,
    }
}

const T0: f64 = 0.37;

fn check_velocities(s: &spec::SystemSpec) -> Result<(), TestCaseError> {
    let (model, q, u, _) = build(s);
    let nu = model.nu();
    let mut ws = Workspace::new(&model);
    let kin = model.kinematics(&mut ws, T0, &q, &u).unwrap();
    let mut j = DMatrix::zeros(6, nu);
    let mut jl = DMatrix::zeros(6, nu);
    let uv = nalgebra::DVector::from_column_slice(&u);
    for target in targets(&model) {
        kin.frame_jacobian(target, Components::World, &mut j)
            .unwrap();
        let v = &j * &uv
            + kin
                .frame_prescribed_velocity(target, Components::World)
                .unwrap();
        // The kinematics view's own velocity of the frame origin.
        let pose = kin.frame_pose(target).unwrap();
        let (body, point) = match target {
            FrameRef::Frame(f) => match model.frame(f).unwrap().parent() {
                Parent::Body(b) => (b, model.frame(f).unwrap().placement().translation.vector),
                Parent::Ground => unreachable!(),
            },
            FrameRef::Body(b) => (b, Vector3::zeros()),
            FrameRef::Point { body, point } => (body, point),
        };
        let lin = kin.point_velocity(body, &point).unwrap();
        let ang = kin.angular_velocity(body).unwrap();
        let want = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        close(
            v.as_slice(),
            want.as_slice(),
            ROUND_OFF,
            "J u + v_t vs point velocity",
        )?;
        close(
            kin.frame_velocity(target, Components::World)
                .unwrap()
                .as_slice(),
            want.as_slice(),
            ROUND_OFF,
            "frame_velocity",
        )?;
        // Local components: the world ones rotated into the frame.
        kin.frame_jacobian(target, Components::Local, &mut jl)
            .unwrap();
        let r = pose.rotation.to_rotation_matrix();
        let mut rotated = j.clone();
        for c in 0..nu {
            let lin = r.inverse() * Vector3::new(j[(0, c)], j[(1, c)], j[(2, c)]);
            let ang = r.inverse() * Vector3::new(j[(3, c)], j[(4, c)], j[(5, c)]);
            rotated.fixed_view_mut::<3, 1>(0, c).copy_from(&lin);
            rotated.fixed_view_mut::<3, 1>(3, c).copy_from(&ang);
        }
        close(
            jl.as_slice(),
            rotated.as_slice(),
            ROUND_OFF,
            "Local vs World",
        )?;
    }
    // Centroidal momentum and centre of mass against the diagnostics.
    let (p, h, c, vc) = {
        let kin = model.kinematics(&mut ws, T0, &q, &u).unwrap();
        (
            kin.linear_momentum(),
            kin.angular_momentum_about_center_of_mass(),
            kin.system_center_of_mass(),
            kin.system_center_of_mass_velocity(),
        )
    };
    let mut a_g = DMatrix::zeros(6, nu);
    let m = model
        .centroidal_momentum_matrix(&mut ws, T0, &q, &u, &mut a_g)
        .unwrap();
    let h_g = &a_g * &uv + m.prescribed_momentum;
    let want = Vector6::new(p.x, p.y, p.z, h.x, h.y, h.z);
    close(
        h_g.as_slice(),
        want.as_slice(),
        ROUND_OFF,
        "A_G u + h_t vs diagnostics",
    )?;
    close(
        m.momentum.as_slice(),
        want.as_slice(),
        ROUND_OFF,
        "h_G vs diagnostics",
    )?;
    close(
        m.center_of_mass.as_slice(),
        c.as_slice(),
        ROUND_OFF,
        "centre of mass",
    )?;
    let mut j_g = DMatrix::zeros(3, nu);
    let cm = model
        .center_of_mass_jacobian(&mut ws, T0, &q, &u, &mut j_g)
        .unwrap();
    let v_g = &j_g * &uv + cm.prescribed_velocity;
    close(
        v_g.as_slice(),
        vc.as_slice(),
        ROUND_OFF,
        "J_G u + v_G,t vs diagnostics",
    )?;
    close(cm.velocity.as_slice(), vc.as_slice(), ROUND_OFF, "v_G")?;
    // The linear rows of A_G are m J_G.
    for c in 0..nu {
        for i in 0..3 {
            prop_assert!(
                (a_g[(i, c)] - m.mass * j_g[(i, c)]).abs()
                    <= ROUND_OFF * m.mass * scale(j_g.as_slice())
            );
        }
    }
    Ok(())
}

fn check_accelerations(s: &spec::SystemSpec) -> Result<(), TestCaseError> {
    let (model, q, u, _) = build(s);
    let nu = model.nu();
    let mut ws = Workspace::new(&model);
    let mut ws2 = Workspace::new(&model);
    let dyn_ = model.dynamics(&mut ws, T0, &q, &u).unwrap();
    let kin = dyn_.kinematics();
    let udot = nalgebra::DVector::from_column_slice(dyn_.udot());
    let mut j = DMatrix::zeros(6, nu);
    for target in targets(&model) {
        kin.frame_jacobian(target, Components::World, &mut j)
            .unwrap();
        let a = &j * &udot
            + kin
                .frame_bias_acceleration(target, Components::World)
                .unwrap();
        let (body, point) = match target {
            FrameRef::Frame(f) => match model.frame(f).unwrap().parent() {
                Parent::Body(b) => (b, model.frame(f).unwrap().placement().translation.vector),
                Parent::Ground => unreachable!(),
            },
            FrameRef::Body(b) => (b, Vector3::zeros()),
            FrameRef::Point { body, point } => (body, point),
        };
        let lin = dyn_.point_acceleration(body, &point).unwrap();
        let ang = dyn_.angular_acceleration(body).unwrap();
        let want = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        close(
            a.as_slice(),
            want.as_slice(),
            ROUND_OFF,
            "J du/dt + b vs accelerations stage",
        )?;
        // The bias against differences of J u + v_t along the motion.
        let mut f = |h: f64, qh: &[f64]| -> [f64; 6] {
            let k = model.kinematics(&mut ws2, T0 + h, qh, &u).unwrap();
            let v = k.frame_velocity(target, Components::World).unwrap();
            std::array::from_fn(|i| v[i])
        };
        let d = rate(&model, &q, &u, &mut f);
        let b = kin
            .frame_bias_acceleration(target, Components::World)
            .unwrap();
        close(b.as_slice(), &d, DIFFERENCE, "bias vs Richardson")?;
    }
    let (dp, dh, ac) = (
        dyn_.linear_momentum_rate(),
        dyn_.angular_momentum_rate_about_center_of_mass(),
        dyn_.system_center_of_mass_acceleration(),
    );
    let mut a_g = DMatrix::zeros(6, nu);
    let m = model
        .centroidal_momentum_matrix(&mut ws2, T0, &q, &u, &mut a_g)
        .unwrap();
    let rate_g = &a_g * &udot + m.momentum_rate_bias;
    let want = Vector6::new(dp.x, dp.y, dp.z, dh.x, dh.y, dh.z);
    // A sum of products: its round-off is relative to the size of the terms
    // (|A_G|·|du/dt| + |b_G|), which can exceed the result's (a momentum
    // rate that nearly cancels: 1.3e-12 of the result was seen, seed
    // a858df2c).
    let terms = a_g.abs() * udot.abs() + m.momentum_rate_bias.abs();
    close_scaled(
        rate_g.as_slice(),
        want.as_slice(),
        ROUND_OFF,
        scale(terms.as_slice()),
        "A_G du/dt + b_G vs momentum rates",
    )?;
    let mut j_g = DMatrix::zeros(3, nu);
    let cm = model
        .center_of_mass_jacobian(&mut ws2, T0, &q, &u, &mut j_g)
        .unwrap();
    let a_c = &j_g * &udot + cm.bias_acceleration;
    close(
        a_c.as_slice(),
        ac.as_slice(),
        ROUND_OFF,
        "J_G du/dt + b vs CoM acceleration",
    )?;
    // The biases against differences of h_G and v_G along the motion.
    let mut a_scratch = DMatrix::zeros(6, nu);
    let mut f = |h: f64, qh: &[f64]| -> [f64; 6] {
        let v = model
            .centroidal_momentum_matrix(&mut ws2, T0 + h, qh, &u, &mut a_scratch)
            .unwrap()
            .momentum;
        std::array::from_fn(|i| v[i])
    };
    let d = rate(&model, &q, &u, &mut f);
    close(
        m.momentum_rate_bias.as_slice(),
        &d,
        DIFFERENCE,
        "b_G vs Richardson",
    )?;
    let mut j_scratch = DMatrix::zeros(3, nu);
    let mut f = |h: f64, qh: &[f64]| -> [f64; 3] {
        let v = model
            .center_of_mass_jacobian(&mut ws2, T0 + h, qh, &u, &mut j_scratch)
            .unwrap()
            .velocity;
        [v.x, v.y, v.z]
    };
    let d = rate(&model, &q, &u, &mut f);
    close(
        cm.bias_acceleration.as_slice(),
        &d,
        DIFFERENCE,
        "CoM bias vs Richardson",
    )?;
    Ok(())
}

fn check_prescribed_parts(s: &spec::SystemSpec) -> Result<(), TestCaseError> {
    let (model, q, u, _) = build(s);
    let zero = vec![0.0; model.nu()];
    let mut ws = Workspace::new(&model);
    let mut ws0 = Workspace::new(&model);
    let kin = model.kinematics(&mut ws, T0, &q, &u).unwrap();
    let kin0 = model.kinematics(&mut ws0, T0, &q, &zero).unwrap();
    for target in targets(&model) {
        for c in [Components::World, Components::Local] {
            let v_t = kin.frame_prescribed_velocity(target, c).unwrap();
            let a_t = kin.frame_prescribed_acceleration(target, c).unwrap();
            close(
                v_t.as_slice(),
                kin0.frame_velocity(target, c).unwrap().as_slice(),
                ROUND_OFF,
                "v_t vs velocity at u = 0",
            )?;
            close(
                a_t.as_slice(),
                kin0.frame_bias_acceleration(target, c).unwrap().as_slice(),
                ROUND_OFF,
                "a_t vs bias at u = 0",
            )?;
        }
    }
    Ok(())
}

fn check_welded_frames(s: &spec::SystemSpec) -> Result<(), TestCaseError> {
    let (model, q, u, welded) = build(s);
    let nu = model.nu();
    let mut ws = Workspace::new(&model);
    let kin = model.kinematics(&mut ws, T0, &q, &u).unwrap();
    let (mut a, mut b) = (DMatrix::zeros(6, nu), DMatrix::zeros(6, nu));
    for &(k, _) in &welded {
        let body = model.body_ids().nth(k).unwrap();
        let frame = model.frame_id(&format!("w{k}")).unwrap();
        let (pb, pf) = (
            kin.frame_pose(body).unwrap(),
            kin.frame_pose(frame).unwrap(),
        );
        close(
            pf.translation.vector.as_slice(),
            pb.translation.vector.as_slice(),
            ROUND_OFF,
            "welded origin",
        )?;
        prop_assert!(pf.rotation.angle_to(&pb.rotation) <= ROUND_OFF);
        for c in [Components::World, Components::Local] {
            kin.frame_jacobian(body, c, &mut a).unwrap();
            kin.frame_jacobian(frame, c, &mut b).unwrap();
            close(b.as_slice(), a.as_slice(), ROUND_OFF, "welded Jacobian")?;
            close(
                kin.frame_bias_acceleration(frame, c).unwrap().as_slice(),
                kin.frame_bias_acceleration(body, c).unwrap().as_slice(),
                ROUND_OFF,
                "welded bias",
            )?;
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn jacobians_and_momentum_reproduce_the_velocities(s in spec::system(options(true))) {
        check_velocities(&s)?;
    }

    #[test]
    fn biases_reproduce_the_accelerations_and_the_rates_along_the_motion(s in spec::system(options(true))) {
        check_accelerations(&s)?;
    }

    #[test]
    fn prescribed_parts_are_the_motion_at_zero_speeds(s in spec::system(options(true))) {
        check_prescribed_parts(&s)?;
    }

    #[test]
    fn a_frame_at_a_welded_body_pose_is_that_body(s in spec::system_with_fixed_joint(options(true))) {
        check_welded_frames(&s)?;
    }
}
