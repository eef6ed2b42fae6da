//! A small inequality-constrained least-squares problem, solved exactly with bounded work.
//!
//! `min ½·yᵀ·H·y + cᵀ·y` subject to `gᵢᵀ·y ≤ hᵢ` (`y` of dimension `N`: the 4-dimensional
//! null space of the position task, plus one slack when the arm law softens its clearance
//! rows; `H` positive-definite, at most [`MAX_ROWS`] rows), by the route of Lawson &
//! Hanson, *Solving Least Squares Problems* (1974), ch. 23:
//!
//! 1. `H = L·Lᵀ` (Cholesky), `y₀ = −H⁻¹·c`; with `y = y₀ + L⁻ᵀ·u` the problem becomes the
//!    **least-distance problem** `min |u|` s.t. `ĝᵢᵀ·u ≤ ĥᵢ`, `ĝᵢ = L⁻¹·gᵢ`, `ĥᵢ = hᵢ − gᵢᵀ·y₀`
//!    (each row scaled to `|ĝᵢ| = 1`). If every `ĥᵢ ≥ 0`, `u = 0` and `y = y₀`.
//! 2. Otherwise the LDP's dual is a non-negative least-squares problem
//!    `min |E·λ − f|`, `λ ≥ 0`, with `E = [−ĝ₁ … −ĝₘ; −ĥ₁ … −ĥₘ]` ((N+1)×m) and `f = e_{N+1}`,
//!    solved by the Lawson–Hanson active-set NNLS; with the residual `r = E·λ − f`,
//!    `u = −r₁..N / r_{N+1}`, and `|r| = 0` means the rows contradict each other
//!    (**infeasible**).
//!
//! NNLS adds one row to its passive set per outer iteration and drops rows in inner
//! iterations; both loops are capped ([`MAX_OUTER`], [`MAX_INNER`]), and its passive set never
//! holds more than N + 1 rows (the rank of `E`). Every sub-solve is a small Cholesky on
//! fixed-size storage. The result is checked against every row before it is returned.

use core::fmt;

use nalgebra::{RealField, SMatrix, SVector};

use crate::kinematics::{Cholesky, c, el, set_el};

/// Most constraint rows.
pub const MAX_ROWS: usize = 32;
/// Outer NNLS iterations at most.
pub const MAX_OUTER: u16 = 3 * MAX_ROWS as u16;
/// Inner NNLS iterations per outer one at most.
pub const MAX_INNER: u16 = 16;
/// Most passive rows of the NNLS: one more than the largest `N` used (5).
const P: usize = 6;

/// Variable vector of a problem of dimension `N`.
pub type Var<T, const N: usize> = SVector<T, N>;

/// Why [`solve`] found no solution.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QpError {
    /// `H` is not positive-definite (or not finite).
    NotPositiveDefinite,
    /// No `y` satisfies every row.
    Infeasible,
    /// The iteration caps were hit, or rounding left a row violated.
    NotConverged,
}

impl fmt::Display for QpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::NotPositiveDefinite => "objective is not positive-definite",
            Self::Infeasible => "constraints are infeasible",
            Self::NotConverged => "solver did not converge",
        })
    }
}

impl core::error::Error for QpError {}

/// Rows `gᵢᵀ·y ≤ hᵢ` in caller-visible fixed storage.
#[derive(Clone, Copy, Debug)]
pub struct Rows<T: nalgebra::Scalar, const N: usize> {
    g: [Var<T, N>; MAX_ROWS],
    h: [T; MAX_ROWS],
    len: usize,
}

impl<T: RealField + Copy, const N: usize> Default for Rows<T, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: RealField + Copy, const N: usize> Rows<T, N> {
    /// No rows.
    pub fn new() -> Self {
        Self {
            g: [Var::zeros(); MAX_ROWS],
            h: [T::zero(); MAX_ROWS],
            len: 0,
        }
    }

    /// Adds `gᵀ·y ≤ h`; false (and nothing added) when full, or when a number is not finite.
    pub fn push(&mut self, g: Var<T, N>, h: T) -> bool {
        let finite = h.is_finite() && g.iter().all(|x| x.is_finite());
        match (self.g.get_mut(self.len), self.h.get_mut(self.len)) {
            (Some(gs), Some(hs)) if finite => {
                *gs = g;
                *hs = h;
                self.len += 1;
                true
            }
            _ => false,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True without rows.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Keeps the first `n` rows.
    pub fn truncate(&mut self, n: usize) {
        self.len = self.len.min(n);
    }

    fn iter(&self) -> impl Iterator<Item = (&Var<T, N>, &T)> {
        self.g.iter().zip(self.h.iter()).take(self.len)
    }

    /// Largest `gᵢᵀ·y − hᵢ` (≤ 0 when every row holds; −∞ without rows).
    pub fn violation(&self, y: &Var<T, N>) -> T {
        let low = T::min_value().unwrap_or_else(|| -T::one());
        self.iter().fold(low, |m, (g, &h)| m.max(g.dot(y) - h))
    }
}

/// What [`solve`] found.
#[derive(Clone, Copy, Debug)]
pub struct Solution<T: nalgebra::Scalar, const N: usize> {
    /// The minimiser.
    pub y: Var<T, N>,
    /// NNLS outer iterations (0 when the unconstrained minimum was feasible).
    pub iterations: u16,
    /// Rows in the final passive set (those that bind).
    pub active: u8,
}

/// Solves the problem of the module docs (`N` at most 5).
pub fn solve<T: RealField + Copy, const N: usize>(
    h: &SMatrix<T, N, N>,
    cvec: &Var<T, N>,
    rows: &Rows<T, N>,
) -> Result<Solution<T, N>, QpError> {
    if N + 1 > P {
        return Err(QpError::NotConverged);
    }
    let chol = Cholesky::new(h).map_err(|_| QpError::NotPositiveDefinite)?;
    if !cvec.iter().all(|x| x.is_finite()) {
        return Err(QpError::NotPositiveDefinite);
    }
    let y0 = -chol.solve_vector(cvec);
    let mut e = [SVector::<T, P>::zeros(); MAX_ROWS];
    let mut all_hold = true;
    for ((col, (g, &hi)), _) in e.iter_mut().zip(rows.iter()).zip(0..rows.len) {
        let gh = chol.forward(g);
        let norm = gh.norm();
        let hh = hi - g.dot(&y0);
        all_hold &= hh >= T::zero();
        if norm > T::zero() {
            *col = SVector::<T, P>::from_fn(|i, _| {
                if i < N {
                    -el(&gh, i, 0) / norm
                } else if i == N {
                    -hh / norm
                } else {
                    T::zero()
                }
            });
        } else if hh < T::zero() {
            return Err(QpError::Infeasible); // 0 ≤ negative
        }
    }
    if all_hold {
        return Ok(Solution {
            y: y0,
            iterations: 0,
            active: 0,
        });
    }
    let cols = e.get(..rows.len).unwrap_or(&e);
    let (lambda, iterations, active) = nnls(cols, N)?;
    let mut r = SVector::<T, P>::zeros();
    set_el(&mut r, N, 0, -T::one());
    for (col, &l) in cols.iter().zip(lambda.iter()) {
        r += col * l;
    }
    // At the NNLS solution r_{N+1} = −1/(1 + |u|²) < 0; r ≈ 0 means the rows contradict.
    let rn = el(&r, N, 0);
    if rn >= -c::<T>(10.0) * T::default_epsilon() || !rn.is_finite() {
        return Err(QpError::Infeasible);
    }
    let u = Var::<T, N>::from_fn(|i, _| -el(&r, i, 0) / rn);
    let y = y0 + chol.backward(&u);
    let tol = c::<T>(1e3) * T::default_epsilon() * (T::one() + y.norm());
    let violation = rows.violation(&y);
    if violation > tol * (T::one() + max_rhs(rows)) || !violation.is_finite() {
        return Err(QpError::NotConverged);
    }
    Ok(Solution {
        y,
        iterations,
        active,
    })
}

fn max_rhs<T: RealField + Copy, const N: usize>(rows: &Rows<T, N>) -> T {
    rows.iter()
        .fold(T::zero(), |m, (g, &h)| m.max(h.abs()).max(g.amax()))
}

/// Lawson–Hanson NNLS on the columns `e` (entries beyond `n` are zero) with `f = e_{n+1}`:
/// returns `λ`, the outer iterations and the size of the final passive set.
fn nnls<T: RealField + Copy>(
    e: &[SVector<T, P>],
    n: usize,
) -> Result<([T; MAX_ROWS], u16, u8), QpError> {
    let m = e.len();
    let mut x = [T::zero(); MAX_ROWS];
    let mut passive = [false; MAX_ROWS];
    let mut excluded = [false; MAX_ROWS];
    let colmax = e.iter().fold(T::zero(), |a, col| a.max(col.norm()));
    let tol = c::<T>(1e3) * T::default_epsilon() * (T::one() + colmax);
    for outer in 0..MAX_OUTER {
        let w = gradient(e, &x, n);
        let mut pick: Option<(usize, T)> = None;
        for (i, (&wi, (&p, &ex))) in w
            .iter()
            .zip(passive.iter().zip(excluded.iter()))
            .take(m)
            .enumerate()
        {
            if !p && !ex && wi > tol && pick.is_none_or(|(_, b)| wi > b) {
                pick = Some((i, wi));
            }
        }
        let Some((t, _)) = pick else {
            let active = passive.iter().take(m).filter(|&&p| p).count() as u8;
            return Ok((x, outer, active));
        };
        set(&mut passive, t, true);
        let mut first = true;
        for _ in 0..MAX_INNER {
            let Some(z) = passive_solve(e, &passive, n) else {
                // The new column depends on the passive ones: never pick it again.
                set(&mut passive, t, false);
                set(&mut excluded, t, true);
                break;
            };
            let bad = passive
                .iter()
                .zip(z.iter())
                .take(m)
                .any(|(&p, &zi)| p && zi <= T::zero());
            if !bad {
                x = z;
                break;
            }
            if first && z.get(t).is_some_and(|&zt| zt <= T::zero()) {
                // Rounding: the entering column cannot carry weight; drop it for good.
                set(&mut passive, t, false);
                set(&mut excluded, t, true);
                break;
            }
            first = false;
            let mut alpha = T::one();
            for ((&p, &xi), &zi) in passive.iter().zip(x.iter()).zip(z.iter()).take(m) {
                if p && zi <= T::zero() {
                    let d = xi - zi;
                    if d > T::zero() {
                        alpha = alpha.min(xi / d);
                    }
                }
            }
            for ((xi, zi), p) in x.iter_mut().zip(z.iter()).zip(passive.iter_mut()).take(m) {
                *xi += alpha * (*zi - *xi);
                if *p && *xi <= tol * c::<T>(1e-3) {
                    *xi = T::zero();
                    *p = false;
                }
            }
        }
    }
    Err(QpError::NotConverged)
}

fn set(v: &mut [bool; MAX_ROWS], i: usize, b: bool) {
    if let Some(x) = v.get_mut(i) {
        *x = b;
    }
}

/// `w = Eᵀ·(f − E·x)`.
fn gradient<T: RealField + Copy>(
    e: &[SVector<T, P>],
    x: &[T; MAX_ROWS],
    n: usize,
) -> [T; MAX_ROWS] {
    let mut res = SVector::<T, P>::zeros();
    set_el(&mut res, n, 0, T::one());
    for (col, &xi) in e.iter().zip(x.iter()) {
        res -= col * xi;
    }
    let mut w = [T::zero(); MAX_ROWS];
    for (wi, col) in w.iter_mut().zip(e.iter()) {
        *wi = col.dot(&res);
    }
    w
}

/// Least squares `min |E_P·z − f|` on the passive columns (at most `n + 1`); `None` when
/// they are linearly dependent (or too many).
fn passive_solve<T: RealField + Copy>(
    e: &[SVector<T, P>],
    passive: &[bool; MAX_ROWS],
    n: usize,
) -> Option<[T; MAX_ROWS]> {
    let mut idx = [0usize; P];
    let mut k = 0usize;
    for (i, _) in passive
        .iter()
        .take(e.len())
        .enumerate()
        .filter(|(_, p)| **p)
    {
        if k > n {
            return None;
        }
        *idx.get_mut(k)? = i;
        k += 1;
    }
    let col = |a: usize| e.get(*idx.get(a).unwrap_or(&0)).copied();
    let mut m = SMatrix::<T, P, P>::identity();
    let mut rhs = SVector::<T, P>::zeros();
    for a in 0..k {
        let ca = col(a)?;
        for b in 0..k {
            set_el(&mut m, a, b, ca.dot(&col(b)?));
        }
        set_el(&mut rhs, a, 0, el(&ca, n, 0));
    }
    let z = Cholesky::new(&m).ok()?.solve_vector(&rhs);
    let mut out = [T::zero(); MAX_ROWS];
    for (a, &i) in idx.iter().enumerate().take(k) {
        *out.get_mut(i)? = el(&z, a, 0);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(a: [f64; 4]) -> Var<f64, 4> {
        Var::from(a)
    }

    #[test]
    fn unconstrained_minimum_when_feasible_and_projection_otherwise() {
        let h = SMatrix::<f64, 4, 4>::identity() * 2.0;
        let c = v([-2.0, 0.0, 0.0, 0.0]); // minimum at y = (1, 0, 0, 0)
        let mut rows = Rows::new();
        assert!(rows.push(v([1.0, 0.0, 0.0, 0.0]), 5.0));
        let s = solve(&h, &c, &rows).unwrap();
        assert!((s.y - v([1.0, 0.0, 0.0, 0.0])).norm() < 1e-15 && s.iterations == 0);
        // y1 + y2 <= 0.5 cuts it off: the answer is the projection (0.75, -0.25, 0, 0).
        assert!(rows.push(v([1.0, 1.0, 0.0, 0.0]), 0.5));
        let s = solve(&h, &c, &rows).unwrap();
        assert!(
            (s.y - v([0.75, -0.25, 0.0, 0.0])).norm() < 1e-12,
            "{:?}",
            s.y
        );
        assert_eq!(s.active, 1);
        // y1 >= 1 contradicts y1 + y2 <= 0.5 only together with y2 >= 0.
        assert!(rows.push(v([-1.0, 0.0, 0.0, 0.0]), -1.0));
        let s = solve(&h, &c, &rows).unwrap();
        assert!((s.y - v([1.0, -0.5, 0.0, 0.0])).norm() < 1e-12, "{:?}", s.y);
        assert!(rows.push(v([0.0, -1.0, 0.0, 0.0]), 0.0));
        assert_eq!(solve(&h, &c, &rows).unwrap_err(), QpError::Infeasible);
    }
}
