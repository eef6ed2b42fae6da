//! Denavit–Hartenberg rows in both conventions and the exact conversion between them.
//!
//! Standard DH chains `RotZ(θ_i)·TransZ(d_i)·TransX(a_i)·RotX(α_i)`; modified DH chains
//! `RotX(α_{i-1})·TransX(a_{i-1})·RotZ(θ_i)·TransZ(d_i)`. Regrouping the standard product
//! shows that the modified row `i` takes `α, a` from standard row `i-1` (zero for `i = 1`)
//! and `d, θ` from row `i`. The two chains agree on every frame origin; modified frame `i` is
//! standard frame `i` rotated by `RotX(-α_i)`, so its z axis is joint `i` instead of `i+1`.
//! They agree on the last frame only when the standard row 7 has `α_7 = a_7 = 0`, and on
//! frame 0 only when the modified row 1 has `α_0 = a_0 = 0`; the conversions require that.

use core::fmt;

use nalgebra::{Matrix3, RealField, Vector3};

use super::JOINTS;

/// One modified-DH (Craig) row: the form the [`Model`](super::Model) stores and SPEC §7 exports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhRow<T> {
    /// `alpha_{i-1}` (rad): twist about `x_{i-1}`.
    pub alpha: T,
    /// `a_{i-1}` (m): offset along `x_{i-1}`.
    pub a: T,
    /// `d_i` (m): offset along `z_i`.
    pub d: T,
    /// Constant added to the joint angle `q_i` (rad).
    pub theta_offset: T,
}

/// One standard-DH row (`alpha_i`, `a_i`, `d_i`, `theta_i`): how the project reads Table 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StandardDhRow<T> {
    /// `alpha_i` (rad): twist about `x_i`.
    pub alpha: T,
    /// `a_i` (m): offset along `x_i`.
    pub a: T,
    /// `d_i` (m): offset along `z_{i-1}`.
    pub d: T,
    /// Constant added to the joint angle `q_i` (rad).
    pub theta_offset: T,
}

/// Why a DH table cannot be converted without changing the end frames.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DhConversionError {
    /// Standard row 7 has a non-zero `alpha_7` or `a_7`: frame 7 would differ between forms.
    StandardLastRowNotZero,
    /// Modified row 1 has a non-zero `alpha_0` or `a_0`: frame 0 would differ between forms.
    ModifiedFirstRowNotZero,
    /// A row contains NaN or infinity.
    NonFinite,
}

impl fmt::Display for DhConversionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::StandardLastRowNotZero => {
                f.write_str("standard DH row 7 must have alpha = a = 0 to convert to modified DH")
            }
            Self::ModifiedFirstRowNotZero => {
                f.write_str("modified DH row 1 must have alpha = a = 0 to convert to standard DH")
            }
            Self::NonFinite => f.write_str("DH table contains a non-finite number"),
        }
    }
}

impl core::error::Error for DhConversionError {}

fn finite4<T: RealField + Copy>(a: T, b: T, c: T, d: T) -> bool {
    a.is_finite() && b.is_finite() && c.is_finite() && d.is_finite()
}

/// Converts a standard-DH table into the equivalent modified-DH table (same frame origins,
/// same frame 0 and frame 7).
pub fn modified_from_standard<T: RealField + Copy>(
    rows: &[StandardDhRow<T>; JOINTS],
) -> Result<[DhRow<T>; JOINTS], DhConversionError> {
    let zero = T::zero();
    let mut out = [DhRow {
        alpha: zero,
        a: zero,
        d: zero,
        theta_offset: zero,
    }; JOINTS];
    let (mut prev_alpha, mut prev_a) = (zero, zero);
    for (dst, src) in out.iter_mut().zip(rows.iter()) {
        if !finite4(src.alpha, src.a, src.d, src.theta_offset) {
            return Err(DhConversionError::NonFinite);
        }
        *dst = DhRow {
            alpha: prev_alpha,
            a: prev_a,
            d: src.d,
            theta_offset: src.theta_offset,
        };
        prev_alpha = src.alpha;
        prev_a = src.a;
    }
    if prev_alpha != zero || prev_a != zero {
        return Err(DhConversionError::StandardLastRowNotZero);
    }
    Ok(out)
}

/// Converts a modified-DH table into the equivalent standard-DH table (inverse of
/// [`modified_from_standard`]).
pub fn standard_from_modified<T: RealField + Copy>(
    rows: &[DhRow<T>; JOINTS],
) -> Result<[StandardDhRow<T>; JOINTS], DhConversionError> {
    let zero = T::zero();
    if rows
        .iter()
        .any(|r| !finite4(r.alpha, r.a, r.d, r.theta_offset))
    {
        return Err(DhConversionError::NonFinite);
    }
    if rows.first().is_some_and(|r| r.alpha != zero || r.a != zero) {
        return Err(DhConversionError::ModifiedFirstRowNotZero);
    }
    let mut out = [StandardDhRow {
        alpha: zero,
        a: zero,
        d: zero,
        theta_offset: zero,
    }; JOINTS];
    let nexts = rows.iter().skip(1).map(Some).chain(core::iter::once(None));
    for ((dst, cur), next) in out.iter_mut().zip(rows.iter()).zip(nexts) {
        let (alpha, a) = next.map_or((zero, zero), |n| (n.alpha, n.a));
        *dst = StandardDhRow {
            alpha,
            a,
            d: cur.d,
            theta_offset: cur.theta_offset,
        };
    }
    Ok(out)
}

/// Local transform of one modified-DH row at joint angle `q`, with `sin/cos(alpha)`
/// precomputed: returns `(R, p)` of frame `i` in frame `i-1`.
#[inline]
pub(crate) fn local_transform<T: RealField + Copy>(
    row: &DhRow<T>,
    sin_alpha: T,
    cos_alpha: T,
    q: T,
) -> (Matrix3<T>, Vector3<T>) {
    let (st, ct) = (q + row.theta_offset).sin_cos();
    let (sa, ca) = (sin_alpha, cos_alpha);
    // RotX(α)·RotZ(θ)
    let r = Matrix3::new(
        ct,
        -st,
        T::zero(),
        ca * st,
        ca * ct,
        -sa,
        sa * st,
        sa * ct,
        ca,
    );
    // TransX(a) then, in the rotated frame, TransZ(d): the z column of R is (0, -sa, ca).
    let p = Vector3::new(row.a, -sa * row.d, ca * row.d);
    (r, p)
}
