//! The sub-simplex step of GJK ([`super::capsule`]): the point of a simplex (point, segment,
//! triangle, tetrahedron of Minkowski-difference vertices) closest to the origin, with its
//! barycentric weights and the smallest face that supports it (Ericson, *Real-Time Collision
//! Detection* §5.1.5–5.1.6, with the origin as the query point). A degenerate simplex (a
//! collinear triangle, a flat tetrahedron) falls back to its lower-dimensional faces. Generic
//! over the scalar, no heap, no panics.

use nalgebra::{RealField, Vector3};

#[derive(Clone, Copy, Debug)]
pub(super) struct Vert<T: nalgebra::Scalar> {
    pub(super) w: Vector3<T>,
    pub(super) ia: u8,
    pub(super) ib: u8,
}

#[derive(Clone, Copy, Debug)]
pub(super) struct Simplex<T: nalgebra::Scalar> {
    pub(super) v: [Vert<T>; 4],
    pub(super) l: [T; 4],
    pub(super) n: usize,
}

impl<T: RealField + Copy> Simplex<T> {
    pub(super) fn one(a: Vert<T>) -> Self {
        Self {
            v: [a; 4],
            l: [T::one(), T::zero(), T::zero(), T::zero()],
            n: 1,
        }
    }

    fn two(a: Vert<T>, b: Vert<T>, la: T, lb: T) -> Self {
        Self {
            v: [a, b, a, a],
            l: [la, lb, T::zero(), T::zero()],
            n: 2,
        }
    }

    fn three(a: Vert<T>, b: Vert<T>, c: Vert<T>, l: [T; 3]) -> Self {
        let [la, lb, lc] = l;
        Self {
            v: [a, b, c, a],
            l: [la, lb, lc, T::zero()],
            n: 3,
        }
    }

    pub(super) fn point(&self) -> Vector3<T> {
        self.v
            .iter()
            .zip(self.l.iter())
            .take(self.n)
            .fold(Vector3::zeros(), |s, (v, &l)| s + v.w * l)
    }

    pub(super) fn contains(&self, ia: u8, ib: u8) -> bool {
        self.v.iter().take(self.n).any(|v| v.ia == ia && v.ib == ib)
    }

    pub(super) fn push(&mut self, x: Vert<T>) {
        if let Some(slot) = self.v.get_mut(self.n) {
            *slot = x;
            self.n += 1;
        }
    }
}

/// Closest point of segment `ab` to the origin.
fn segment<T: RealField + Copy>(a: Vert<T>, b: Vert<T>) -> Simplex<T> {
    let ab = b.w - a.w;
    let den = ab.dot(&ab);
    if den <= T::zero() {
        return Simplex::one(a);
    }
    let t = -a.w.dot(&ab) / den;
    if t <= T::zero() {
        Simplex::one(a)
    } else if t >= T::one() {
        Simplex::one(b)
    } else {
        Simplex::two(a, b, T::one() - t, t)
    }
}

fn nearer<T: RealField + Copy>(x: Simplex<T>, y: Simplex<T>) -> Simplex<T> {
    if y.point().norm_squared() < x.point().norm_squared() {
        y
    } else {
        x
    }
}

/// Closest point of triangle `abc` to the origin (Ericson §5.1.5 with `p = 0`).
fn triangle<T: RealField + Copy>(a: Vert<T>, b: Vert<T>, c: Vert<T>) -> Simplex<T> {
    let z = T::zero();
    let ab = b.w - a.w;
    let ac = c.w - a.w;
    let d1 = -ab.dot(&a.w);
    let d2 = -ac.dot(&a.w);
    if d1 <= z && d2 <= z {
        return Simplex::one(a);
    }
    let d3 = -ab.dot(&b.w);
    let d4 = -ac.dot(&b.w);
    if d3 >= z && d4 <= d3 {
        return Simplex::one(b);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= z && d1 >= z && d3 <= z {
        let v = d1 / (d1 - d3);
        return Simplex::two(a, b, T::one() - v, v);
    }
    let d5 = -ab.dot(&c.w);
    let d6 = -ac.dot(&c.w);
    if d6 >= z && d5 <= d6 {
        return Simplex::one(c);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= z && d2 >= z && d6 <= z {
        let w = d2 / (d2 - d6);
        return Simplex::two(a, c, T::one() - w, w);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= z && d4 - d3 >= z && d5 - d6 >= z {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return Simplex::two(b, c, T::one() - w, w);
    }
    let sum = va + vb + vc;
    // A (nearly) collinear triangle has no interior region: its nearest edge decides.
    let scale = ab.norm_squared() * ac.norm_squared();
    let flat = scale * T::default_epsilon() * nalgebra::convert::<f64, T>(16.0);
    if sum <= flat || !sum.is_finite() {
        return nearer(nearer(segment(a, b), segment(a, c)), segment(b, c));
    }
    let v = vb / sum;
    let w = vc / sum;
    Simplex::three(a, b, c, [T::one() - v - w, v, w])
}

/// `(n·(−a), n·(d − a))` with `n = (b − a) × (c − a)`: the origin is outside face `abc`
/// (on the side away from `d`) when their product is negative.
fn face_signs<T: RealField + Copy>(a: &Vert<T>, b: &Vert<T>, c: &Vert<T>, d: &Vert<T>) -> (T, T) {
    let n = (b.w - a.w).cross(&(c.w - a.w));
    (-n.dot(&a.w), n.dot(&(d.w - a.w)))
}

/// Closest point of tetrahedron `abcd` to the origin (Ericson §5.1.6); `None` when the
/// origin lies inside it.
fn tetrahedron<T: RealField + Copy>(
    a: Vert<T>,
    b: Vert<T>,
    c: Vert<T>,
    d: Vert<T>,
) -> Option<Simplex<T>> {
    let faces = [(a, b, c, d), (a, c, d, b), (a, d, b, c), (b, d, c, a)];
    let e = (b.w - a.w).norm() + (c.w - a.w).norm() + (d.w - a.w).norm();
    let flat_tol = e * e * e * T::default_epsilon() * nalgebra::convert::<f64, T>(64.0);
    let mut best: Option<Simplex<T>> = None;
    for (p, q, r, s) in faces {
        let (sp, sd) = face_signs(&p, &q, &r, &s);
        // A flat tetrahedron has no inside: every face is a candidate.
        let outside = sd.abs() <= flat_tol || sp * sd < T::zero();
        if outside {
            let t = triangle(p, q, r);
            best = Some(match best {
                Some(x) => nearer(x, t),
                None => t,
            });
        }
    }
    best
}

/// Closest point of the simplex to the origin and the sub-simplex that supports it;
/// `None` when the origin is enclosed by a tetrahedron.
pub(super) fn reduce<T: RealField + Copy>(s: &Simplex<T>) -> Option<Simplex<T>> {
    let [a, b, c, d] = s.v;
    match s.n {
        1 => Some(Simplex::one(a)),
        2 => Some(segment(a, b)),
        3 => Some(triangle(a, b, c)),
        _ => tetrahedron(a, b, c, d),
    }
}
