//! LU decomposition with partial pivoting, in place on a preallocated
//! nalgebra matrix, real or complex, for the iteration matrices of the
//! implicit steppers.
//!
//! `nalgebra::linalg::LU::new` takes its matrix by value and allocates the
//! permutation of every decomposition for dynamically sized matrices; an
//! implicit stepper refactors whenever its step size changes, so the
//! decomposition here reuses one matrix and one pivot vector for the whole
//! integration (Doolittle form as LAPACK's `getrf`: unit lower L, upper U).

use nalgebra::{ComplexField, DMatrix};

use super::OdeError;

/// An n×n matrix and, after [`factor`](Self::factor), its LU factors.
#[derive(Debug, Clone)]
pub(crate) struct DenseLu<T: ComplexField> {
    lu: DMatrix<T>,
    piv: Vec<usize>,
}

impl<T: ComplexField<RealField = f64> + Copy> DenseLu<T> {
    /// Allocates an n×n matrix (or reports [`OdeError::DimensionTooLarge`]).
    pub(crate) fn new(what: &'static str, n: usize) -> Result<Self, OdeError> {
        let err = || OdeError::DimensionTooLarge { what, dim: n };
        let len = n.checked_mul(n).ok_or_else(err)?;
        let mut data = Vec::new();
        data.try_reserve_exact(len).map_err(|_| err())?;
        data.resize(len, T::zero());
        let mut piv = Vec::new();
        piv.try_reserve_exact(n).map_err(|_| err())?;
        piv.resize(n, 0);
        Ok(Self {
            lu: DMatrix::from_vec(n, n, data),
            piv,
        })
    }

    /// The matrix to fill before [`factor`](Self::factor).
    pub(crate) fn matrix_mut(&mut self) -> &mut DMatrix<T> {
        &mut self.lu
    }

    /// Factors the matrix in place; `false` if a pivot is zero (the matrix
    /// is singular to working precision) or a column to eliminate holds a
    /// NaN or an infinity.
    pub(crate) fn factor(&mut self) -> bool {
        let n = self.lu.nrows();
        let a = &mut self.lu;
        for k in 0..n {
            let mut p = k;
            let mut best = 0.0;
            for i in k..n {
                let v = a[(i, k)].abs();
                // A NaN or infinity anywhere in the column would spread
                // through the factors: refuse the matrix.
                if !v.is_finite() {
                    return false;
                }
                if v > best {
                    p = i;
                    best = v;
                }
            }
            if best == 0.0 {
                return false;
            }
            self.piv[k] = p;
            if p != k {
                a.swap_rows(k, p);
            }
            let inv = T::one() / a[(k, k)];
            for i in k + 1..n {
                a[(i, k)] *= inv;
            }
            for j in k + 1..n {
                let akj = a[(k, j)];
                if akj == T::zero() {
                    continue;
                }
                for i in k + 1..n {
                    let l = a[(i, k)];
                    a[(i, j)] -= l * akj;
                }
            }
        }
        true
    }

    /// Solves A x = b in place with the factors of the last successful
    /// [`factor`](Self::factor) (`b.len()` must be n).
    pub(crate) fn solve(&self, b: &mut [T]) {
        let n = self.lu.nrows();
        debug_assert_eq!(b.len(), n);
        let a = &self.lu;
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                b.swap(k, p);
            }
        }
        for j in 0..n {
            let bj = b[j];
            if bj != T::zero() {
                for i in j + 1..n {
                    b[i] -= a[(i, j)] * bj;
                }
            }
        }
        for j in (0..n).rev() {
            b[j] /= a[(j, j)];
            let bj = b[j];
            if bj != T::zero() {
                for i in 0..j {
                    b[i] -= a[(i, j)] * bj;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    #[test]
    fn solves_a_pivoting_real_system() {
        // A needs a row swap (zero leading entry); x = (1, 2, 3).
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 1.0], [4.0, -1.0, 2.0]];
        let x = [1.0, 2.0, 3.0];
        let mut lu = DenseLu::<f64>::new("test", 3).unwrap();
        let mut b = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                lu.matrix_mut()[(i, j)] = a[i][j];
                b[i] += a[i][j] * x[j];
            }
        }
        assert!(lu.factor());
        lu.solve(&mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn solves_a_complex_system_and_reports_singular_ones() {
        let a = [
            [Complex::new(1.0, 2.0), Complex::new(0.0, -1.0)],
            [Complex::new(3.0, 0.0), Complex::new(2.0, 1.0)],
        ];
        let x = [Complex::new(1.0, -1.0), Complex::new(0.5, 2.0)];
        let mut lu = DenseLu::<Complex<f64>>::new("test", 2).unwrap();
        let mut b = [Complex::new(0.0, 0.0); 2];
        for i in 0..2 {
            for j in 0..2 {
                lu.matrix_mut()[(i, j)] = a[i][j];
                b[i] += a[i][j] * x[j];
            }
        }
        assert!(lu.factor());
        lu.solve(&mut b);
        for i in 0..2 {
            assert!((b[i] - x[i]).norm() < 1e-14, "{b:?}");
        }
        let mut s = DenseLu::<f64>::new("test", 2).unwrap();
        s.matrix_mut().copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert!(!s.factor());
        s.matrix_mut().copy_from_slice(&[1.0, f64::NAN, 0.0, 1.0]);
        assert!(!s.factor());
    }
}
