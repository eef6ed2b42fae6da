//! The self-motion of the S-R-S arm at a fixed tool point: the elbow swivel.
//!
//! With the tool point and the tool axis fixed, the wrist centre `W` is fixed too, and the
//! elbow `E` can only turn on the circle of points at `L₁` from the shoulder `S` and `L₂`
//! from `W` (the swivel circle about the shoulder–wrist line). [`SwivelFrame::elbow`] gives
//! the elbow at swivel angle `φ` (0 at a reference configuration's elbow), and
//! [`swivel_configuration`] the joint angles that put the elbow there while the tool point and
//! axis stay: damped least squares on the 9 rows (tool point, elbow point, tool axis),
//! from several seeds (the reference configuration and its shoulder and wrist flips,
//! `(q₁ + π, −q₂, q₃ + π)` and `(q₅ + π, −q₆, q₇ + π)`, which reach the other joint-space
//! branches of the same elbow), then polished on the tool point alone.
//!
//! Frames: shoulder, elbow and wrist centre are the origins of link frames 1, 3 and 5 (the
//! layout of the S-R-S arm of `models/srs7.toml`: frames 1 and 2, 3 and 4, 5 and 6 share
//! their origins). Bounded: [`IK_ITERATIONS`] per seed, four seeds.

use nalgebra::{RealField, SMatrix, SVector, Vector3};

use super::{position_dls, position_rows};
use crate::kinematics::{BasePose, Cholesky, DampingRule, JOINTS, JointVector, Model, c, el};

/// Damped least-squares iterations per seed.
pub const IK_ITERATIONS: u16 = 150;
/// Tool-point polishing iterations.
const POLISH: u16 = 30;

/// The swivel circle of one tool point and tool axis.
#[derive(Clone, Copy, Debug)]
pub struct SwivelFrame<T: nalgebra::Scalar> {
    centre: Vector3<T>,
    radius: T,
    e1: Vector3<T>,
    e2: Vector3<T>,
    tool: Vector3<T>,
    axis: Vector3<T>,
}

impl<T: RealField + Copy> SwivelFrame<T> {
    /// The circle through the elbow of `q` for the tool point and axis of `q` (base at
    /// `base`); `None` when the arm is stretched or folded (no circle).
    pub fn of(model: &Model<T>, base: &BasePose<T>, q: &JointVector<T>) -> Option<Self> {
        let fk = model.forward(base, q);
        let s = fk.links.first()?.position;
        let e = fk.links.get(2)?.position;
        let w = fk.links.get(4)?.position;
        let (l1, l2) = ((e - s).norm(), (w - e).norm());
        let d = (w - s).norm();
        if !(d > T::zero() && d < l1 + l2 && d > (l1 - l2).abs()) {
            return None;
        }
        let u = (w - s) / d;
        let along = (l1 * l1 - l2 * l2 + d * d) / (d + d);
        let radius = (l1 * l1 - along * along).max(T::zero()).sqrt();
        let centre = s + u * along;
        let off = e - centre;
        let perp = off - u * u.dot(&off);
        let n = perp.norm();
        if n <= T::zero() || !n.is_finite() {
            return None;
        }
        let e1 = perp / n;
        Some(Self {
            centre,
            radius,
            e1,
            e2: u.cross(&e1),
            tool: fk.end_effector.position,
            axis: fk.end_effector.z_axis(),
        })
    }

    /// The elbow at swivel angle `phi` (rad).
    pub fn elbow(&self, phi: T) -> Vector3<T> {
        self.centre + (self.e1 * phi.cos() + self.e2 * phi.sin()) * self.radius
    }
}

fn wrap<T: RealField + Copy>(x: T) -> T {
    let pi = T::pi();
    let two_pi = pi + pi;
    if x > pi {
        x - two_pi
    } else if x < -pi {
        x + two_pi
    } else {
        x
    }
}

/// `q` with the shoulder (`shoulder`) and/or wrist (`wrist`) triple flipped.
fn flipped<T: RealField + Copy>(q: &JointVector<T>, shoulder: bool, wrist: bool) -> JointVector<T> {
    let pi = T::pi();
    JointVector::from_fn(|i, _| {
        let x = el(q, i, 0);
        let flip = (shoulder && i < 3) || (wrist && (4..7).contains(&i));
        match (flip, i % 2) {
            (false, _) => x,
            (true, 1) => -x,
            (true, _) => wrap(x + pi),
        }
    })
}

/// 9 rows: tool point, elbow point, tool-axis error; and their Jacobian.
fn residual<T: RealField + Copy>(
    model: &Model<T>,
    base: &BasePose<T>,
    q: &JointVector<T>,
    f: &SwivelFrame<T>,
    elbow: &Vector3<T>,
) -> (SVector<T, 9>, SMatrix<T, 9, JOINTS>) {
    let fk = model.forward(base, q);
    let jt = fk.end_effector_jacobian();
    let ep = fk.links.get(2).map_or(*elbow, |l| l.position);
    let je = fk.point_jacobian(&ep, 3);
    let z7 = fk.end_effector.z_axis();
    let e_tool = f.tool - fk.end_effector.position;
    let e_elbow = elbow - ep;
    let e_axis = z7.cross(&f.axis);
    let r = SVector::<T, 9>::from_fn(|i, _| match i {
        0..=2 => el(&e_tool, i, 0),
        3..=5 => el(&e_elbow, i - 3, 0),
        _ => el(&e_axis, i - 6, 0),
    });
    let j = SMatrix::<T, 9, JOINTS>::from_fn(|i, k| match i {
        0..=2 => el(&jt, i, k),
        3..=5 => el(&je, i - 3, k),
        _ => el(&jt, i - 3, k),
    });
    (r, j)
}

/// Joint angles with the tool point and axis of `frame` and the elbow at swivel angle `phi`,
/// within the limits shrunk by `guard`; `None` if no seed converges to within `1e-9` m.
pub fn swivel_configuration<T: RealField + Copy>(
    model: &Model<T>,
    base: &BasePose<T>,
    seed: &JointVector<T>,
    frame: &SwivelFrame<T>,
    phi: T,
    guard: T,
) -> Option<JointVector<T>> {
    let elbow = frame.elbow(phi);
    let limits = &model.params().limits;
    let clamp = |q: &mut JointVector<T>| {
        for (qi, l) in q.iter_mut().zip(limits.iter()) {
            *qi = qi.max(l.lower + guard).min(l.upper - guard);
        }
    };
    let damping = DampingRule::new(c(0.05), c(0.05)).ok()?;
    let mut best: Option<(T, JointVector<T>)> = None;
    for (sh, wr) in [(false, false), (true, false), (false, true), (true, true)] {
        let mut q = flipped(seed, sh, wr);
        clamp(&mut q);
        for _ in 0..IK_ITERATIONS {
            let (r, j) = residual(model, base, &q, frame, &elbow);
            let jtj: SMatrix<T, JOINTS, JOINTS> =
                j.transpose() * j + SMatrix::<T, JOINTS, JOINTS>::identity() * c::<T>(1e-6);
            let Ok(ch) = Cholesky::new(&jtj) else { break };
            q += ch.solve_vector(&(j.transpose() * r)) * c::<T>(0.7);
            clamp(&mut q);
        }
        for _ in 0..POLISH {
            let fk = model.forward(base, &q);
            let e = frame.tool - fk.end_effector.position;
            let j = position_rows(&fk.end_effector_jacobian());
            let Ok(s) = position_dls(&j, &e, &JointVector::zeros(), &damping) else {
                break;
            };
            q += s.qdot;
            clamp(&mut q);
        }
        let (r, _) = residual(model, base, &q, frame, &elbow);
        let tool_err = (model.forward(base, &q).end_effector.position - frame.tool).norm();
        let score = r.norm();
        if tool_err <= c(1e-9) && best.is_none_or(|(b, _)| score < b) {
            best = Some((score, q));
        }
    }
    best.map(|(_, q)| q)
}
