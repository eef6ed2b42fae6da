//! Cholesky factorisation `A = L·Lᵀ` of a small symmetric positive-definite matrix.
//!
//! Hand-written because nalgebra's `try_inverse`/`cholesky` keep panic branches and
//! because the caller must learn *that* a matrix is not positive-definite instead of
//! getting garbage: a non-positive (or non-finite) pivot is returned as an error.

use core::fmt;

use nalgebra::{RealField, SMatrix, SVector};

use super::{c, el, set_el};

/// Why a factorisation failed.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CholeskyError {
    /// Pivot `pivot` (0-based) was not clearly positive: the matrix is not
    /// positive-definite, or too close to singular for the working precision.
    NotPositiveDefinite {
        /// Index of the failing pivot.
        pivot: usize,
    },
    /// The matrix contains NaN or infinity.
    NonFinite,
}

impl fmt::Display for CholeskyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositiveDefinite { pivot } => {
                write!(f, "matrix is not positive-definite (pivot {pivot})")
            }
            Self::NonFinite => f.write_str("matrix contains a non-finite number"),
        }
    }
}

impl core::error::Error for CholeskyError {}

/// Lower-triangular Cholesky factor of an `N×N` SPD matrix.
#[derive(Clone, Copy, Debug)]
pub struct Cholesky<T, const N: usize> {
    l: SMatrix<T, N, N>,
}

impl<T: RealField + Copy, const N: usize> Cholesky<T, N> {
    /// Factors `a`, reading only its lower triangle (the caller guarantees symmetry).
    ///
    /// A pivot must exceed `N·ε·|a_jj|`: below that, rounding alone could have produced it
    /// and the factor would be meaningless.
    pub fn new(a: &SMatrix<T, N, N>) -> Result<Self, CholeskyError> {
        if a.iter().any(|x| !x.is_finite()) {
            return Err(CholeskyError::NonFinite);
        }
        let rel = T::default_epsilon() * c(N as f64);
        let mut l = SMatrix::<T, N, N>::zeros();
        for j in 0..N {
            let ajj = el(a, j, j);
            let mut d = ajj;
            for k in 0..j {
                let ljk = el(&l, j, k);
                d -= ljk * ljk;
            }
            // Written so that a NaN pivot also fails.
            let positive = d > rel * ajj.abs() && d.is_finite();
            if !positive {
                return Err(CholeskyError::NotPositiveDefinite { pivot: j });
            }
            let ljj = d.sqrt();
            set_el(&mut l, j, j, ljj);
            for i in (j + 1)..N {
                let mut s = el(a, i, j);
                for k in 0..j {
                    s -= el(&l, i, k) * el(&l, j, k);
                }
                set_el(&mut l, i, j, s / ljj);
            }
        }
        Ok(Self { l })
    }

    /// The lower-triangular factor `L`.
    pub fn l(&self) -> &SMatrix<T, N, N> {
        &self.l
    }

    /// `det(A) = Π L_jj²`.
    pub fn determinant(&self) -> T {
        let p = self.l.diagonal().iter().fold(T::one(), |p, &x| p * x);
        p * p
    }

    /// `sqrt(det(A)) = Π L_jj`, without squaring (keeps the range of `f32`).
    pub fn sqrt_determinant(&self) -> T {
        self.l.diagonal().iter().fold(T::one(), |p, &x| p * x)
    }

    /// Solves `A·x = b` by forward then backward substitution.
    pub fn solve_vector(&self, b: &SVector<T, N>) -> SVector<T, N> {
        self.backward(&self.forward(b))
    }

    /// `L⁻¹·b` (forward substitution).
    pub fn forward(&self, b: &SVector<T, N>) -> SVector<T, N> {
        let l = &self.l;
        let mut y = *b;
        for i in 0..N {
            let mut s = el(&y, i, 0);
            for k in 0..i {
                s -= el(l, i, k) * el(&y, k, 0);
            }
            set_el(&mut y, i, 0, s / el(l, i, i));
        }
        y
    }

    /// `L⁻ᵀ·b` (backward substitution).
    pub fn backward(&self, b: &SVector<T, N>) -> SVector<T, N> {
        let l = &self.l;
        let mut y = *b;
        for i in (0..N).rev() {
            let mut s = el(&y, i, 0);
            for k in (i + 1)..N {
                s -= el(l, k, i) * el(&y, k, 0);
            }
            set_el(&mut y, i, 0, s / el(l, i, i));
        }
        y
    }

    /// Solves `A·X = B` column by column.
    pub fn solve<const C: usize>(&self, b: &SMatrix<T, N, C>) -> SMatrix<T, N, C> {
        let mut x = *b;
        for mut col in x.column_iter_mut() {
            let mut v = SVector::<T, N>::zeros();
            v.iter_mut().zip(col.iter()).for_each(|(d, s)| *d = *s);
            let s = self.solve_vector(&v);
            col.iter_mut().zip(s.iter()).for_each(|(d, s)| *d = *s);
        }
        x
    }
}
