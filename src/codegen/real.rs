//! The scalar the traced algorithm is written over, and the small vectors,
//! matrices and spatial quantities it needs: one implementation, run on
//! `f64` (a direct evaluation) and on [`Sym`] (a recording).

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::expr::Sym;

/// A real number as the traced algorithm uses it.
pub(crate) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn c(x: f64) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
}

impl Real for f64 {
    fn c(x: f64) -> f64 {
        x
    }
    fn sin(self) -> f64 {
        crate::math::trig::sin(self)
    }
    fn cos(self) -> f64 {
        crate::math::trig::cos(self)
    }
}

impl Real for Sym {
    fn c(x: f64) -> Sym {
        Sym::constant(x)
    }
    fn sin(self) -> Sym {
        Sym::sin(self)
    }
    fn cos(self) -> Sym {
        Sym::cos(self)
    }
}

/// A 3-vector.
#[derive(Debug, Clone, Copy)]
pub(crate) struct V3<T>(pub [T; 3]);

/// A 3x3 matrix, row-major.
#[derive(Debug, Clone, Copy)]
pub(crate) struct M3<T>(pub [[T; 3]; 3]);

impl<T: Real> V3<T> {
    pub fn zero() -> Self {
        V3([T::c(0.0); 3])
    }
    pub fn unit(i: usize) -> Self {
        let mut v = Self::zero();
        v.0[i] = T::c(1.0);
        v
    }
    pub fn from_f64(v: &nalgebra::Vector3<f64>) -> Self {
        V3([T::c(v.x), T::c(v.y), T::c(v.z)])
    }
    pub fn add(&self, b: &Self) -> Self {
        V3([self.0[0] + b.0[0], self.0[1] + b.0[1], self.0[2] + b.0[2]])
    }
    pub fn sub(&self, b: &Self) -> Self {
        V3([self.0[0] - b.0[0], self.0[1] - b.0[1], self.0[2] - b.0[2]])
    }
    pub fn scale(&self, s: T) -> Self {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
    pub fn dot(&self, b: &Self) -> T {
        self.0[0] * b.0[0] + self.0[1] * b.0[1] + self.0[2] * b.0[2]
    }
    pub fn cross(&self, b: &Self) -> Self {
        let (a, b) = (&self.0, &b.0);
        V3([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ])
    }
}

impl<T: Real> M3<T> {
    pub fn identity() -> Self {
        let (o, z) = (T::c(1.0), T::c(0.0));
        M3([[o, z, z], [z, o, z], [z, z, o]])
    }
    pub fn from_f64(m: &nalgebra::Matrix3<f64>) -> Self {
        M3(std::array::from_fn(|i| {
            std::array::from_fn(|j| T::c(m[(i, j)]))
        }))
    }
    pub fn col(&self, j: usize) -> V3<T> {
        V3([self.0[0][j], self.0[1][j], self.0[2][j]])
    }
    pub fn mul_v(&self, v: &V3<T>) -> V3<T> {
        V3(std::array::from_fn(|i| {
            self.0[i][0] * v.0[0] + self.0[i][1] * v.0[1] + self.0[i][2] * v.0[2]
        }))
    }
    /// `selfᵀ v`.
    pub fn tr_mul_v(&self, v: &V3<T>) -> V3<T> {
        V3(std::array::from_fn(|i| {
            self.0[0][i] * v.0[0] + self.0[1][i] * v.0[1] + self.0[2][i] * v.0[2]
        }))
    }
    pub fn mul(&self, b: &Self) -> Self {
        M3(std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                self.0[i][0] * b.0[0][j] + self.0[i][1] * b.0[1][j] + self.0[i][2] * b.0[2][j]
            })
        }))
    }
    pub fn transpose(&self) -> Self {
        M3(std::array::from_fn(|i| {
            std::array::from_fn(|j| self.0[j][i])
        }))
    }
}

/// A twist or spatial acceleration `(ω, v_O)` about the origin O'.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Motion<T> {
    pub ang: V3<T>,
    pub lin: V3<T>,
}

/// A wrench or momentum `(n_O, f)` about O'.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Force<T> {
    pub ang: V3<T>,
    pub lin: V3<T>,
}

impl<T: Real> Motion<T> {
    pub fn zero() -> Self {
        Motion {
            ang: V3::zero(),
            lin: V3::zero(),
        }
    }
    pub fn add(&self, b: &Self) -> Self {
        Motion {
            ang: self.ang.add(&b.ang),
            lin: self.lin.add(&b.lin),
        }
    }
    pub fn scale(&self, s: T) -> Self {
        Motion {
            ang: self.ang.scale(s),
            lin: self.lin.scale(s),
        }
    }
    /// The rotation about the line through `p` along `a`: `(a, p × a)`.
    pub fn rotation_about(a: V3<T>, p: &V3<T>) -> Self {
        Motion {
            lin: p.cross(&a),
            ang: a,
        }
    }
    pub fn translation(d: V3<T>) -> Self {
        Motion {
            ang: V3::zero(),
            lin: d,
        }
    }
    /// `self ×ᵐ m` (the motion cross product).
    pub fn cross_motion(&self, m: &Self) -> Self {
        Motion {
            ang: self.ang.cross(&m.ang),
            lin: self.ang.cross(&m.lin).add(&self.lin.cross(&m.ang)),
        }
    }
    /// The power pairing `m · f`.
    pub fn dot(&self, f: &Force<T>) -> T {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }
}

impl<T: Real> Force<T> {
    pub fn add(&self, b: &Self) -> Self {
        Force {
            ang: self.ang.add(&b.ang),
            lin: self.lin.add(&b.lin),
        }
    }
}

/// A spatial inertia about O': mass `m`, first moment `h = m c` (c the mass
/// centre), rotational inertia `i` about O' (symmetric).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inertia<T> {
    pub m: T,
    pub h: V3<T>,
    pub i: M3<T>,
}

impl<T: Real> Inertia<T> {
    /// A body of mass `m`, mass centre `c` (relative to O') and central
    /// inertia `i_c` (both in the computation frame's components):
    /// `I_O = I_c + m (|c|² 1 − c cᵀ)`.
    pub fn from_body(m: T, c: &V3<T>, i_c: &M3<T>) -> Self {
        let h = c.scale(m);
        let c = &c.0;
        let hh = &h.0;
        let mut i = *i_c;
        // m (|c|² δ_ab − c_a c_b) = h·c δ_ab − h_a c_b, one triangle mirrored.
        i.0[0][0] = i.0[0][0] + (hh[1] * c[1] + hh[2] * c[2]);
        i.0[1][1] = i.0[1][1] + (hh[0] * c[0] + hh[2] * c[2]);
        i.0[2][2] = i.0[2][2] + (hh[0] * c[0] + hh[1] * c[1]);
        for (a, b) in [(0, 1), (0, 2), (1, 2)] {
            let x = i.0[a][b] - hh[a] * c[b];
            i.0[a][b] = x;
            i.0[b][a] = x;
        }
        Inertia { m, h, i }
    }
    pub fn add(&self, b: &Self) -> Self {
        let mut i = self.i;
        for (a, c) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
            i.0[a][c] = self.i.0[a][c] + b.i.0[a][c];
            i.0[c][a] = i.0[a][c];
        }
        Inertia {
            m: self.m + b.m,
            h: self.h.add(&b.h),
            i,
        }
    }
    /// `I v`: `(I_O ω + h × v_O, m v_O − h × ω)`.
    pub fn mul(&self, v: &Motion<T>) -> Force<T> {
        Force {
            ang: self.i.mul_v(&v.ang).add(&self.h.cross(&v.lin)),
            lin: v.lin.scale(self.m).sub(&self.h.cross(&v.ang)),
        }
    }
}

/// `r i rᵀ` for a symmetric `i`: one triangle formed, the other mirrored.
pub(crate) fn rotate_symmetric<T: Real>(r: &M3<T>, i: &M3<T>) -> M3<T> {
    let ri = r.mul(i);
    let mut out = M3::identity();
    for (a, b) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
        let x = ri.0[a][0] * r.0[b][0] + ri.0[a][1] * r.0[b][1] + ri.0[a][2] * r.0[b][2];
        out.0[a][b] = x;
        out.0[b][a] = x;
    }
    out
}

/// The rotation matrix of the quaternion `(w, x, y, z)` of any non-zero
/// norm, as of its unit quaternion: `R = 1 + s (w [v]× + [v]×²)` with
/// `s = 2 / |q|²`, which needs no square root.
pub(crate) fn quaternion_rotation<T: Real>(w: T, x: T, y: T, z: T) -> M3<T> {
    let s = T::c(2.0) / (w * w + x * x + y * y + z * z);
    let (xs, ys, zs) = (x * s, y * s, z * s);
    let (wx, wy, wz) = (w * xs, w * ys, w * zs);
    let (xx, xy, xz) = (x * xs, x * ys, x * zs);
    let (yy, yz, zz) = (y * ys, y * zs, z * zs);
    let one = T::c(1.0);
    M3([
        [one - (yy + zz), xy - wz, xz + wy],
        [xy + wz, one - (xx + zz), yz - wx],
        [xz - wy, yz + wx, one - (xx + yy)],
    ])
}

/// `Rot(a, θ) = c 1 + s [a]× + (1 − c) a aᵀ` for the unit axis `a`, from
/// `s = sin θ`, `c = cos θ` (zero entries of `a` fold away).
pub(crate) fn axis_rotation<T: Real>(a: &nalgebra::Vector3<f64>, s: T, c: T) -> M3<T> {
    let t = T::c(1.0) - c;
    let ax: [T; 3] = [T::c(a.x), T::c(a.y), T::c(a.z)];
    let mut r = M3::identity();
    for i in 0..3 {
        for j in 0..3 {
            let diag = if i == j { c } else { T::c(0.0) };
            r.0[i][j] = diag + t * (ax[i] * ax[j]);
        }
    }
    // The skew part s [a]×.
    r.0[0][1] = r.0[0][1] - s * ax[2];
    r.0[1][0] = r.0[1][0] + s * ax[2];
    r.0[0][2] = r.0[0][2] + s * ax[1];
    r.0[2][0] = r.0[2][0] - s * ax[1];
    r.0[1][2] = r.0[1][2] - s * ax[0];
    r.0[2][1] = r.0[2][1] + s * ax[0];
    r
}
