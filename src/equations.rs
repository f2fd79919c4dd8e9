//! Kane's equations: generalized active forces, generalized inertia forces,
//! the mass matrix, and the solve for du/dt.
//!
//! For a system of rigid bodies `k` with mass `m_k`, central inertia `I_k`,
//! mass-centre acceleration `a^k` and angular acceleration `α^k`, Kane's
//! equations are `F_r + F*_r = 0` for every generalized speed `u_r`, with
//!
//! ```text
//! F_r  = Σ_k ( v_r^k · R_k + ω_r^k · T_k )                 (active forces)
//! F*_r = −Σ_k ( v_r^k · m_k a^k + ω_r^k · (I_k α^k + ω^k × I_k ω^k) )
//! ```
//!
//! The accelerations are linear in du/dt, `a^k = Σ_s v_s^k du_s/dt + ...`, so
//! `F*_r = −Σ_s M_rs du_s/dt − C_r` and the equations of motion read
//! `M du/dt = F − C`, with the symmetric positive definite mass matrix
//! `M_rs = Σ_k ( m_k v_r^k · v_s^k + ω_r^k · I_k ω_s^k )`.
//!
//! The sums over bodies are organized over the tree: a speed moves exactly
//! the bodies of its joint's subtree, with the same partial twist, so each
//! `F_r`, `C_r` and `M_rs` is one inner product with a subtree total
//! (composite inertia and summed wrenches). The mass matrix costs O(n d) for
//! n bodies at depth d, and the Cholesky solve O(nu³/6).

use nalgebra::DMatrix;

use crate::Model;
use crate::error::Error;
use crate::kinematics::{Kinematics, forward_pass, kinematic_equations};
use crate::model::force::ForceAccumulator;
use crate::model::{BodyId, check_len};
use crate::spatial::{Force, Inertia, Motion};
use crate::workspace::{DynamicsBuffers, KinematicsBuffers, Workspace};

impl Model {
    /// Evaluates the equations of motion at `(t, q, u)` and writes the
    /// generalized accelerations du/dt into `udot` (length [`nu`](Self::nu)).
    /// This is the allocation-free hot path.
    ///
    /// Errors: those of [`Model::kinematics`], a force element's error, and
    /// [`Error::MassMatrixNotPositiveDefinite`] naming the speed.
    pub fn udot(
        &self,
        ws: &mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        udot: &mut [f64],
    ) -> Result<(), Error> {
        check_len("du/dt", self.nu, udot.len())?;
        ws.check(self)?;
        forward_pass(self, &mut ws.kin, t, q, u)?;
        dynamics_pass(self, &ws.kin, &mut ws.dynamics)?;
        udot.copy_from_slice(&ws.dynamics.udot);
        Ok(())
    }

    /// The state derivative `(dq/dt, du/dt)` at `(t, q, u)`: the kinematic
    /// differential equations and Kane's dynamical equations in one call.
    pub fn state_derivative(
        &self,
        ws: &mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        qdot: &mut [f64],
        udot: &mut [f64],
    ) -> Result<(), Error> {
        check_len("dq/dt", self.nq, qdot.len())?;
        self.udot(ws, t, q, u, udot)?;
        kinematic_equations(self, q, u, qdot);
        Ok(())
    }

    /// The mass matrix `M(q, t)` (nu x nu, symmetric positive definite) alone,
    /// without forces or the solve. Prescribed rates do not enter M.
    pub fn mass_matrix<'a>(
        &self,
        ws: &'a mut Workspace,
        t: f64,
        q: &[f64],
    ) -> Result<&'a DMatrix<f64>, Error> {
        ws.check(self)?;
        // Speeds do not enter M: evaluate the kinematics at u = 0 (the du/dt
        // buffer serves as the zero vector).
        ws.dynamics.udot.iter_mut().for_each(|x| *x = 0.0);
        forward_pass(self, &mut ws.kin, t, q, &ws.dynamics.udot)?;
        mass_matrix_pass(self, &ws.kin, &mut ws.dynamics);
        symmetrize(&mut ws.dynamics.mass_matrix);
        Ok(&ws.dynamics.mass_matrix)
    }

    /// Evaluates the equations of motion at `(t, q, u)` and returns a view of
    /// every intermediate result: the kinematics, the mass matrix, the
    /// generalized active and inertia forces, du/dt and the body accelerations.
    pub fn dynamics<'a>(
        &'a self,
        ws: &'a mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
    ) -> Result<Dynamics<'a>, Error> {
        ws.check(self)?;
        forward_pass(self, &mut ws.kin, t, q, u)?;
        dynamics_pass(self, &ws.kin, &mut ws.dynamics)?;
        symmetrize(&mut ws.dynamics.mass_matrix);
        body_accelerations(self, &ws.kin, &mut ws.dynamics);
        Ok(Dynamics {
            kin: Kinematics {
                model: self,
                buf: &ws.kin,
            },
            dynamics: &ws.dynamics,
        })
    }
}

/// Forces, the mass matrix, Cholesky and the solve. Needs the kinematics pass.
pub(crate) fn dynamics_pass(
    model: &Model,
    kin: &KinematicsBuffers,
    d: &mut DynamicsBuffers,
) -> Result<(), Error> {
    // Without force elements the force buffers stay zero from
    // `Workspace::new` on (the backward pass only adds zeros to them).
    let has_forces = !model.forces.is_empty();
    if has_forces {
        d.external.iter_mut().for_each(|w| *w = Force::ZERO);
        d.joint_forces.iter_mut().for_each(|f| *f = 0.0);
        d.prescribed_joint_forces.iter_mut().for_each(|f| *f = 0.0);
        let view = Kinematics { model, buf: kin };
        let mut acc = ForceAccumulator {
            kin: view,
            wrenches: &mut d.external,
            generalized: &mut d.joint_forces,
            on_prescribed: &mut d.prescribed_joint_forces,
        };
        for element in &model.forces {
            element.accumulate(&view, &mut acc)?;
        }
        check_forces_finite(model, kin.t, d)?;
    }
    // Backward pass: composite inertias and subtree force sums; children have
    // larger indices than their parents, so a reverse sweep sees every child
    // before its parent.
    for k in 0..model.bodies.len() {
        let inertia =
            Inertia::from_body(model.bodies[k].mass(), &kin.com[k], &kin.inertia_world[k]);
        let tw = &kin.twist[k];
        d.composite[k] = inertia;
        d.inertial_bias[k] =
            inertia.mul(&kin.bias_acceleration[k]) + tw.cross_force(&inertia.mul(tw));
    }
    let m = &mut d.mass_matrix;
    for k in (0..model.bodies.len()).rev() {
        let j = &model.joints[k];
        let ic = d.composite[k];
        for r in j.u_offset..j.u_offset + j.nu {
            let s_r = &kin.partial_twist[r];
            d.active[r] = d.joint_forces[r] + s_r.dot(&d.external[k]);
            d.bias[r] = s_r.dot(&d.inertial_bias[k]);
            // Column r of M: the subtree's momentum per unit u_r, paired with
            // the partial twists of this joint and of every ancestor joint.
            fill_mass_matrix_column(model, kin, m, k, r, &ic.mul(s_r));
        }
        // Entries between speeds of bodies on different branches are
        // structurally zero and never written.
        if let Some(p) = j.parent {
            let (c, b, e) = (d.composite[k], d.inertial_bias[k], d.external[k]);
            d.composite[p] += c;
            d.inertial_bias[p] += b;
            d.external[p] += e;
        }
    }
    for r in 0..model.nu {
        d.udot[r] = d.active[r] - d.bias[r];
    }
    solve_mass_matrix(model, d)
}

/// A NaN force would silently poison du/dt: report the body or speed.
fn check_forces_finite(model: &Model, t: f64, d: &DynamicsBuffers) -> Result<(), Error> {
    let finite = |v: &nalgebra::Vector3<f64>| v.iter().all(|x| x.is_finite());
    if let Some(k) = d
        .external
        .iter()
        .position(|w| !(finite(&w.ang) && finite(&w.lin)))
    {
        return Err(Error::NonFiniteInput {
            source_name: format!(
                "the force elements acting on body `{}`",
                model.bodies[k].name()
            ),
            t,
        });
    }
    if let Some(k) = d
        .prescribed_joint_forces
        .iter()
        .position(|f| !f.is_finite())
    {
        return Err(Error::NonFiniteInput {
            source_name: format!("the joint forces on joint `{}`", model.joints[k].joint.name),
            t,
        });
    }
    if let Some(r) = d.joint_forces.iter().position(|f| !f.is_finite()) {
        return Err(Error::NonFiniteInput {
            source_name: format!("the joint forces on speed `{}`", model.speed_names[r]),
            t,
        });
    }
    Ok(())
}

/// Solves `M du/dt = F − C` (right-hand side in `d.udot`) by Cholesky. Small
/// systems (the common case: a free base and a few joints) use a kernel whose
/// size is a compile-time constant, so that every loop unrolls; larger ones
/// factor in the workspace.
fn solve_mass_matrix(model: &Model, d: &mut DynamicsBuffers) -> Result<(), Error> {
    macro_rules! fixed {
        ($($n:literal)*) => {
            match model.nu {
                $($n => solve_fixed::<$n>(d.mass_matrix.as_slice(), &mut d.udot),)*
                _ => {
                    cholesky_in_place(model, &d.mass_matrix, &mut d.factor)?;
                    solve_in_place(&d.factor, &mut d.udot);
                    Ok(())
                }
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8 9 10 11 12).map_err(|(index, pivot)| {
        Error::MassMatrixNotPositiveDefinite {
            index,
            speed: model.speed_names[index].clone(),
            pivot,
        }
    })
}

/// Relative pivot threshold of the Cholesky factorizations: below ~450 ulps
/// (1e-13) of the diagonal entry it came from, the pivot is round-off (the speed is
/// numerically dependent on earlier ones) and du/dt would be noise.
const PIVOT_RTOL: f64 = 1e-13;

/// Cholesky `M = Uᵀ U` of the upper triangle of the column-major `m` (N x N)
/// and the solve of `M x = b` in place, on the stack. Errors give the failing
/// pivot's index and value.
fn solve_fixed<const N: usize>(m: &[f64], x: &mut [f64]) -> Result<(), (usize, f64)> {
    // u[j][i] = U[i][j]: column j of U, rows 0..=j.
    let mut u = [[0.0f64; N]; N];
    // Reciprocals of the diagonal: N divisions instead of N (N + 3) / 2.
    let mut inv = [0.0f64; N];
    for j in 0..N {
        for i in 0..j {
            let dot = dot_prefix(&u[i], &u[j], i);
            u[j][i] = (m[j * N + i] - dot) * inv[i];
        }
        let pivot = m[j * N + j] - dot_prefix(&u[j], &u[j], j);
        if pivot.is_nan() || pivot <= PIVOT_RTOL * m[j * N + j].abs() {
            return Err((j, pivot));
        }
        u[j][j] = pivot.sqrt();
        inv[j] = 1.0 / u[j][j];
    }
    let mut y = [0.0f64; N];
    y.copy_from_slice(&x[..N]);
    for i in 0..N {
        y[i] = (y[i] - dot_prefix(&u[i], &y, i)) * inv[i];
    }
    for i in (0..N).rev() {
        y[i] *= inv[i];
        let yi = y[i];
        for (yk, uik) in y[..i].iter_mut().zip(&u[i][..i]) {
            *yk -= uik * yi;
        }
    }
    x[..N].copy_from_slice(&y);
    Ok(())
}

/// `Σ_{k < n} a_k b_k`.
#[inline(always)]
fn dot_prefix(a: &[f64], b: &[f64], n: usize) -> f64 {
    a[..n].iter().zip(&b[..n]).map(|(x, y)| x * y).sum()
}

/// Composite inertias and the mass matrix only.
fn mass_matrix_pass(model: &Model, kin: &KinematicsBuffers, d: &mut DynamicsBuffers) {
    for k in 0..model.bodies.len() {
        d.composite[k] =
            Inertia::from_body(model.bodies[k].mass(), &kin.com[k], &kin.inertia_world[k]);
    }
    for k in (0..model.bodies.len()).rev() {
        let j = &model.joints[k];
        let ic = d.composite[k];
        for r in j.u_offset..j.u_offset + j.nu {
            fill_mass_matrix_column(
                model,
                kin,
                &mut d.mass_matrix,
                k,
                r,
                &ic.mul(&kin.partial_twist[r]),
            );
        }
        if let Some(p) = j.parent {
            d.composite[p] += ic;
        }
    }
}

/// Writes column `r` of the upper triangle, `M[s][r] = S_s · f` for the
/// speeds `s <= r` of body `k`'s joint and all speeds of its ancestors' joints
/// (which come earlier in u), where `f = I^c_k S_r` is the momentum of body k's
/// subtree per unit `u_r`. Entries between speeds on different branches are
/// structurally zero and never written.
fn fill_mass_matrix_column(
    model: &Model,
    kin: &KinematicsBuffers,
    m: &mut DMatrix<f64>,
    k: usize,
    r: usize,
    f: &Force,
) {
    let nu = model.nu;
    let column = &mut m.as_mut_slice()[r * nu..r * nu + r + 1];
    let j = &model.joints[k];
    let mut fill = |speeds: std::ops::Range<usize>| {
        for (entry, s) in column[speeds.clone()]
            .iter_mut()
            .zip(&kin.partial_twist[speeds])
        {
            *entry = s.dot(f);
        }
    };
    fill(j.u_offset..r + 1);
    let mut anc = j.parent;
    while let Some(a) = anc {
        let ja = &model.joints[a];
        fill(ja.u_offset..ja.u_offset + ja.nu);
        anc = ja.parent;
    }
}

/// Copies the upper triangle of `m` into its lower triangle.
pub(crate) fn symmetrize(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    for c in 0..n {
        for r in c + 1..n {
            m[(r, c)] = m[(c, r)];
        }
    }
}

/// Cholesky factor `M = Uᵀ U` of the upper triangle of `m` (column-major,
/// so every inner product below runs over contiguous column prefixes).
///
/// A pivot that is not positive, or tiny against the diagonal entry it came
/// from (the speed is numerically dependent on earlier ones), is reported with
/// the speed's index and name.
fn cholesky_in_place(model: &Model, m: &DMatrix<f64>, u: &mut DMatrix<f64>) -> Result<(), Error> {
    let n = m.nrows();
    let m = m.as_slice();
    let u = u.as_mut_slice();
    for j in 0..n {
        let (done, rest) = u.split_at_mut(j * n);
        let col_j = &mut rest[..=j];
        col_j.copy_from_slice(&m[j * n..j * n + j + 1]);
        for i in 0..j {
            let col_i = &done[i * n..i * n + i + 1];
            let dot: f64 = col_i[..i].iter().zip(&col_j[..i]).map(|(a, b)| a * b).sum();
            col_j[i] = (col_j[i] - dot) / col_i[i];
        }
        let pivot = col_j[j] - col_j[..j].iter().map(|x| x * x).sum::<f64>();
        if pivot.is_nan() || pivot <= PIVOT_RTOL * m[j * n + j].abs() {
            return Err(Error::MassMatrixNotPositiveDefinite {
                index: j,
                speed: model.speed_names[j].clone(),
                pivot,
            });
        }
        col_j[j] = pivot.sqrt();
    }
    Ok(())
}

/// Solves `Uᵀ U x = b` in place (`x` holds `b` on entry).
fn solve_in_place(u: &DMatrix<f64>, x: &mut [f64]) {
    let n = x.len();
    let u = u.as_slice();
    for i in 0..n {
        let col = &u[i * n..i * n + i + 1];
        let dot: f64 = col[..i].iter().zip(&x[..i]).map(|(a, b)| a * b).sum();
        x[i] = (x[i] - dot) / col[i];
    }
    for i in (0..n).rev() {
        let col = &u[i * n..i * n + i + 1];
        x[i] /= col[i];
        let xi = x[i];
        for (xk, ukj) in x[..i].iter_mut().zip(&col[..i]) {
            *xk -= ukj * xi;
        }
    }
}

/// Spatial accelerations of the bodies at the solved du/dt.
fn body_accelerations(model: &Model, kin: &KinematicsBuffers, d: &mut DynamicsBuffers) {
    for (k, j) in model.joints.iter().enumerate() {
        let (a_par, a0_par) = match j.parent {
            Some(p) => (d.acceleration[p], kin.bias_acceleration[p]),
            None => (Motion::ZERO, Motion::ZERO),
        };
        // a_k = a_parent + (a0_k − a0_parent) + Σ_r S_r du_r/dt
        let mut a = a_par + kin.bias_acceleration[k];
        a.ang -= a0_par.ang;
        a.lin -= a0_par.lin;
        for r in j.u_offset..j.u_offset + j.nu {
            a += kin.partial_twist[r].scaled(d.udot[r]);
        }
        d.acceleration[k] = a;
    }
}

/// A read-only view of one evaluation of the equations of motion, returned by
/// [`Model::dynamics`].
#[derive(Debug, Clone, Copy)]
pub struct Dynamics<'a> {
    kin: Kinematics<'a>,
    dynamics: &'a DynamicsBuffers,
}

impl<'a> Dynamics<'a> {
    /// The kinematics of the state (poses, velocities, partial velocities).
    pub fn kinematics(&self) -> Kinematics<'a> {
        self.kin
    }

    /// The mass matrix `M` (nu x nu, symmetric positive definite).
    pub fn mass_matrix(&self) -> &'a DMatrix<f64> {
        &self.dynamics.mass_matrix
    }

    /// The generalized accelerations du/dt.
    pub fn udot(&self) -> &'a [f64] {
        &self.dynamics.udot
    }

    /// The generalized active forces `F_r`.
    #[doc(alias = "fr")]
    pub fn generalized_active_forces(&self) -> &'a [f64] {
        &self.dynamics.active
    }

    /// The generalized inertia forces `F*_r = −(M du/dt)_r − C_r` for a given
    /// `udot` (any vector, not only the solution), written into `out`.
    #[doc(alias = "fr_star")]
    pub fn generalized_inertia_forces(&self, udot: &[f64], out: &mut [f64]) -> Result<(), Error> {
        let nu = self.kin.model.nu;
        check_len("du/dt", nu, udot.len())?;
        check_len("out", nu, out.len())?;
        let m = &self.dynamics.mass_matrix;
        for r in 0..nu {
            let mut s = self.dynamics.bias[r];
            for c in 0..nu {
                s += m[(r, c)] * udot[c];
            }
            out[r] = -s;
        }
        Ok(())
    }

    /// Angular acceleration of body `body` at the solved du/dt, rad/s², E
    /// components.
    pub fn angular_acceleration(&self, body: BodyId) -> Result<nalgebra::Vector3<f64>, Error> {
        let k = self.kin.model.check_body(body)?;
        Ok(self.body_angular_acceleration(k))
    }

    /// Acceleration of body `body`'s mass centre in E at the solved du/dt, m/s².
    pub fn acceleration(&self, body: BodyId) -> Result<nalgebra::Vector3<f64>, Error> {
        let k = self.kin.model.check_body(body)?;
        Ok(self.com_acceleration(k))
    }

    /// Acceleration of the body point at `point` (body-frame components), m/s².
    pub fn point_acceleration(
        &self,
        body: BodyId,
        point: &nalgebra::Vector3<f64>,
    ) -> Result<nalgebra::Vector3<f64>, Error> {
        let k = self.kin.model.check_body(body)?;
        let p = self.kin.buf.position[k] + self.kin.buf.rotation[k] * point;
        Ok(self.point_acceleration_rel(k, &p))
    }

    pub(crate) fn body_angular_acceleration(&self, k: usize) -> nalgebra::Vector3<f64> {
        self.dynamics.acceleration[k].ang
    }

    pub(crate) fn com_acceleration(&self, k: usize) -> nalgebra::Vector3<f64> {
        self.point_acceleration_rel(k, &self.kin.buf.com[k])
    }

    /// Classical acceleration of the body-k point at `p` (relative to O'):
    /// `a_p = a.lin + α × p + ω × v_p` from the spatial acceleration `a`.
    fn point_acceleration_rel(
        &self,
        k: usize,
        p: &nalgebra::Vector3<f64>,
    ) -> nalgebra::Vector3<f64> {
        let a = &self.dynamics.acceleration[k];
        let tw = &self.kin.buf.twist[k];
        a.lin + a.ang.cross(p) + tw.ang.cross(&tw.velocity_at(p))
    }

    /// Generalized force each prescribed joint's drive exerts (N m or N) at
    /// the solved motion: the inverse dynamics of the prescribed coordinate,
    /// `τ = S · Σ_subtree (I a + v ×* I v − F_ext) − τ_elements`, where
    /// `τ_elements` are the joint force elements acting on the coordinate
    /// (springs, motors), so that `d(T + V)/dt` equals the drive power.
    /// Written into `out`, one
    /// `(body, force)` entry per prescribed joint in body order.
    pub fn drive_forces(&self, out: &mut [(BodyId, f64)]) -> Result<(), Error> {
        let model = self.kin.model;
        let n = model
            .joints
            .iter()
            .filter(|j| j.joint.is_prescribed())
            .count();
        check_len("out", n, out.len())?;
        let prescribed = model
            .joints
            .iter()
            .enumerate()
            .filter(|(_, j)| j.joint.is_prescribed());
        for (slot, (k, _)) in out.iter_mut().zip(prescribed) {
            *slot = (BodyId(k), self.drive_force(k));
        }
        Ok(())
    }

    /// Power delivered by the prescribed-motion drives, W: `Σ_j τ_j dq_j/dt`.
    /// With only conservative force elements it equals `d(T + V)/dt`; with
    /// none, the rate of the kinetic energy.
    pub fn drive_power(&self) -> f64 {
        let model = self.kin.model;
        (0..model.bodies.len())
            .filter(|&k| model.joints[k].joint.is_prescribed())
            .map(|k| self.drive_force(k) * self.kin.buf.joint_sample[k].velocity)
            .sum()
    }

    fn drive_force(&self, k: usize) -> f64 {
        let model = self.kin.model;
        let kin = self.kin.buf;
        let mut total = Force::ZERO - self.dynamics.external[k]; // subtree sum
        for b in (k..model.bodies.len()).filter(|&b| model.supports(k, b)) {
            let inertia =
                Inertia::from_body(model.bodies[b].mass(), &kin.com[b], &kin.inertia_world[b]);
            let tw = &kin.twist[b];
            total += inertia.mul(&self.dynamics.acceleration[b]) + tw.cross_force(&inertia.mul(tw));
        }
        // Joint force elements on the coordinate share the load with the drive.
        kin.joint_axis[k].dot(&total) - self.dynamics.prescribed_joint_forces[k]
    }
}
