//! Kane's equations, the mass matrix, F_r and F*_r on a mixed tree.

use super::*;

// ----- Kane's equations: mass matrix, F_r, F*_r ------------------------------------------------------

/// A mixed tree with gravity and a load: free base, free revolute and
/// prismatic joints, a spherical joint and a prescribed revolute.
fn mixed_tree() -> (
    Model,
    BodyId,
    Vector3<f64>,
    Vector3<f64>,
    Vector3<f64>,
    Vector3<f64>,
) {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 3.0, Vector3::new(0.5, 0.4, 0.3)).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let link = b
        .add_body(
            Body::slender_rod("link", 0.8, 0.7, Vector3::x())
                .unwrap()
                .with_center_of_mass(Vector3::new(0.35, 0.0, 0.0))
                .unwrap(),
            base,
            Joint::revolute("hinge", Vector3::new(0.0, 0.3, 1.0))
                .with_parent_placement(Isometry3::translation(0.25, 0.0, 0.1)),
        )
        .unwrap();
    let slider = b
        .add_body(
            Body::sphere("slider", 0.4, 0.05).unwrap(),
            link,
            Joint::prismatic("rail", Vector3::x()).with_parent_placement(Isometry3::new(
                Vector3::new(0.2, 0.0, 0.0),
                Vector3::new(0.0, 0.0, 0.3),
            )),
        )
        .unwrap();
    b.add_body(
        Body::solid_cylinder("wheel", 0.6, 0.1, 0.04, Vector3::z()).unwrap(),
        slider,
        Joint::revolute("spin", Vector3::z()).prescribed(Sinusoid::new(1.0, 3.0)),
    )
    .unwrap();
    let ball = b
        .add_body(
            Body::cuboid("ball", 1.2, Vector3::new(0.1, 0.2, 0.3))
                .unwrap()
                .with_center_of_mass(Vector3::new(0.0, 0.0, -0.15))
                .unwrap(),
            base,
            Joint::spherical("neck")
                .with_parent_placement(Isometry3::translation(-0.25, 0.0, 0.15)),
        )
        .unwrap();
    let g = Vector3::new(0.0, 0.0, -9.81);
    let (point, force, torque) = (
        Vector3::new(0.05, 0.1, -0.2),
        Vector3::new(2.0, -1.0, 0.5),
        Vector3::new(0.1, 0.3, -0.2),
    );
    b.add_force(UniformGravity { acceleration: g });
    b.add_force(BodyLoad::constant(ball, point, force, torque));
    (b.build().unwrap(), ball, g, point, force, torque)
}

#[test]
fn kane_equations_hold_and_mass_matrix_is_spd() {
    let (model, ball, g, point, force, torque) = mixed_tree();
    let nu = model.nu();
    assert_eq!(nu, 6 + 1 + 1 + 3);
    let mut ws = Workspace::new(&model);
    let mut rng = Rng(61);
    let mut worst = [0.0f64; 6];
    for _ in 0..100 {
        let (q, u) = random_state(&model, &mut rng, 2.0);
        let t = rng.range(0.0, 10.0);
        let d = model.dynamics(&mut ws, t, &q, &u).unwrap();
        let kin = d.kinematics();
        let mm = d.mass_matrix().clone();
        let scale = mm.amax();
        // Symmetric (exactly: the code writes both triangles from one value,
        // but any symmetric assembly passes a round-off bound) and positive
        // definite (Cholesky succeeds, smallest eigenvalue positive).
        assert!((&mm - mm.transpose()).amax() <= 1e-15 * scale);
        assert!(
            mm.clone().cholesky().is_some(),
            "mass matrix not positive definite"
        );
        let ev = mm.clone().symmetric_eigen().eigenvalues;
        assert!(ev.min() > 0.0, "eigenvalues {ev:?}");
        // M_rs = Σ_k m_k v_r^k · v_s^k + ω_r^k · I_k ω_s^k, from the partials.
        let mut m_kane = DMatrix::zeros(nu, nu);
        let mut f_kane = vec![0.0; nu];
        let mut fstar_kane = vec![0.0; nu];
        for id in model.body_ids() {
            let body = model.body(id).unwrap();
            let rot = *kin.rotation(id).unwrap().matrix();
            let i_w = rot * body.inertia() * rot.transpose();
            let w = kin.angular_velocity(id).unwrap();
            let a = d.acceleration(id).unwrap();
            let alpha = d.angular_acceleration(id).unwrap();
            let inertia_torque = i_w * alpha + w.cross(&(i_w * w));
            for r in 0..nu {
                let (vr, wr) = (
                    kin.partial_velocity(id, r).unwrap(),
                    kin.partial_angular_velocity(id, r).unwrap(),
                );
                for s in 0..nu {
                    let (vs, ws_) = (
                        kin.partial_velocity(id, s).unwrap(),
                        kin.partial_angular_velocity(id, s).unwrap(),
                    );
                    m_kane[(r, s)] += body.mass() * vr.dot(&vs) + wr.dot(&(i_w * ws_));
                }
                // F_r: gravity at the mass centre, the load at its point.
                f_kane[r] += vr.dot(&(g * body.mass()));
                if id == ball {
                    f_kane[r] += kin
                        .partial_velocity_of_point(id, &point, r)
                        .unwrap()
                        .dot(&force)
                        + wr.dot(&torque);
                }
                // F*_r = −Σ (v_r · m a + ω_r · (I α + ω × I ω)).
                fstar_kane[r] -= vr.dot(&(a * body.mass())) + wr.dot(&inertia_torque);
            }
        }
        let dm = (&mm - &m_kane).amax() / scale;
        let df = max_abs_diff(d.generalized_active_forces(), &f_kane);
        let udot = d.udot().to_vec();
        let mut fstar = vec![0.0; nu];
        d.generalized_inertia_forces(&udot, &mut fstar).unwrap();
        let dfs = max_abs_diff(&fstar, &fstar_kane);
        // F + F* = 0 at the solved du/dt.
        let sum: Vec<f64> = fstar
            .iter()
            .zip(d.generalized_active_forces())
            .map(|(a, b)| a + b)
            .collect();
        let residual = sum.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        // Affine in du/dt: F*(x) − F*(0) = −M x, and F*(αx + (1−α)y) =
        // αF*(x) + (1−α)F*(y).
        let x: Vec<f64> = (0..nu).map(|_| rng.range(-5.0, 5.0)).collect();
        let y: Vec<f64> = (0..nu).map(|_| rng.range(-5.0, 5.0)).collect();
        let (mut fx, mut fy, mut f0, mut fxy) =
            (vec![0.0; nu], vec![0.0; nu], vec![0.0; nu], vec![0.0; nu]);
        d.generalized_inertia_forces(&x, &mut fx).unwrap();
        d.generalized_inertia_forces(&y, &mut fy).unwrap();
        d.generalized_inertia_forces(&vec![0.0; nu], &mut f0)
            .unwrap();
        let al = 0.3;
        let xy: Vec<f64> = x
            .iter()
            .zip(&y)
            .map(|(a, b)| al * a + (1.0 - al) * b)
            .collect();
        d.generalized_inertia_forces(&xy, &mut fxy).unwrap();
        let mx = &mm * DMatrix::from_column_slice(nu, 1, &x);
        let lin = (0..nu)
            .map(|r| (fx[r] - f0[r] + mx[r]).abs())
            .fold(0.0, f64::max);
        let aff = (0..nu)
            .map(|r| (fxy[r] - al * fx[r] - (1.0 - al) * fy[r]).abs())
            .fold(0.0, f64::max);
        for (wst, v) in worst.iter_mut().zip([dm, df, dfs, residual, lin, aff]) {
            *wst = wst.max(v);
        }
        // M entries O(10) kg m², sums of O(nb) products: 1e-14 relative.
        assert!(dm < 1e-13, "M vs Σ partials: relative {dm:e}");
        // F_r: O(100) N from gravity on O(1) lever arms: 1e-12 absolute.
        assert!(df < 1e-12, "F_r vs Σ partials: {df:e}");
        // F*_r: accelerations up to ~1e3 (light wheel, fast spin) times
        // masses ~1: 1e-10 absolute covers their round-off.
        assert!(dfs < 1e-10, "F*_r vs Σ partials · accelerations: {dfs:e}");
        assert!(residual < 1e-10, "F + F* = {sum:?}");
        assert!(
            lin < 1e-11 && aff < 1e-11,
            "F* not affine: {lin:e}, {aff:e}"
        );
    }
    println!(
        "Kane: |M - Σ partials|/|M| {:e}; |F - Σ| {:e}; |F* - Σ| {:e}; |F + F*| {:e}; linearity {:e}; affinity {:e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
    );
}
