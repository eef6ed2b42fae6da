//! The arm law's constraint rows in the null-space coordinates `y` (`q̇ = q̇_task + N·y`).
//!
//! - **Joint bounds**, two rows per joint: `lo ≤ q̇ ≤ hi` with
//!   `hi = min(r, (q_hi − guard − q)/dt)`, `lo = max(−r, (q_lo + guard − q)/dt)`; the rate
//!   bound `r` may be left out (then only the angle guard remains).
//! - **Clearance dampers** (Faverjon & Tournassoud), one row per (body, obstacle) pair closer
//!   than `floor + influence`, closest first, at most [`MAX_DAMPERS`]:
//!   `ḋ = (nᵀ·J*_p)·q̇ ≥ −(d − floor)/τ`. With one more variable (`N = 5`) the rows get a
//!   common slack `σ ≥ 0`: `ḋ ≥ −(d − floor)/τ − σ`.

use nalgebra::{RealField, SMatrix};

use super::TrackerConfig;
use super::arm_law::ArmLawConfig;
use super::clearance::{ArmScene, Nearest, Proximity, gap_rate_row};
use super::ldp::{MAX_ROWS, Rows, Var};
use super::nullspace::{NULL_DIM, NullBasis};
use crate::kinematics::{JOINTS, JointVector, KinematicState, Model, el};

/// Damper rows at most (the rest of [`MAX_ROWS`] holds the joint bounds and the slack's).
pub const MAX_DAMPERS: usize = MAX_ROWS - 2 * JOINTS - 1;

/// The damper rows, closest first: `(clearance, nᵀ·J*_p)`.
#[derive(Clone, Copy, Debug)]
pub struct Dampers<T: nalgebra::Scalar> {
    rows: [(T, SMatrix<T, 1, JOINTS>); MAX_DAMPERS],
    len: usize,
}

impl<T: RealField + Copy> Dampers<T> {
    /// Every pair of `scene` at `ks` closer than `reach` (m), closest first, and the nearest
    /// pair of all (one distance computation per pair serves both).
    pub fn collect(
        scene: &ArmScene<'_, T>,
        ks: &KinematicState<T>,
        reach: T,
    ) -> (Self, Option<Nearest<T>>) {
        let mut d = Self {
            rows: [(T::zero(), SMatrix::zeros()); MAX_DAMPERS],
            len: 0,
        };
        let mut nearest: Option<Nearest<T>> = None;
        let placed = scene.shapes().place(&ks.fk);
        scene.proximities(&placed, |p: Proximity<T>| {
            if nearest.is_none_or(|n| p.clearance < n.clearance) {
                nearest = Some(Nearest {
                    clearance: p.clearance,
                    body: p.body,
                    obstacle: p.obstacle,
                });
            }
            if p.clearance < reach {
                if let Some(row) = gap_rate_row(ks, &p) {
                    d.insert(p.clearance, row);
                }
            }
        });
        (d, nearest)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True without rows.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Inserts by clearance, dropping the farthest row when full.
    fn insert(&mut self, clearance: T, row: SMatrix<T, 1, JOINTS>) {
        let at = self
            .rows
            .iter()
            .take(self.len)
            .position(|r| clearance < r.0)
            .unwrap_or(self.len);
        if at >= MAX_DAMPERS {
            return;
        }
        let last = self.len.min(MAX_DAMPERS - 1);
        for i in (at..last).rev() {
            if let Some(&r) = self.rows.get(i) {
                if let Some(next) = self.rows.get_mut(i + 1) {
                    *next = r;
                }
            }
        }
        if let Some(slot) = self.rows.get_mut(at) {
            *slot = (clearance, row);
        }
        self.len = (self.len + 1).min(MAX_DAMPERS);
    }
}

/// `g` (null-space part) with the slack coefficient `slack` in column 4 when `N = 5`.
pub fn lift<T: RealField + Copy, const N: usize>(g: &Var<T, NULL_DIM>, slack: T) -> Var<T, N> {
    Var::<T, N>::from_fn(|k, _| if k < NULL_DIM { el(g, k, 0) } else { slack })
}

/// Everything the rows of one period are built from.
#[derive(Clone, Copy, Debug)]
pub struct RowSource<'p, T: RealField + Copy> {
    /// The arm (joint limits).
    pub model: &'p Model<T>,
    /// Rate limits, guard, period.
    pub cfg: &'p TrackerConfig<T>,
    /// Damper time constant.
    pub law: &'p ArmLawConfig<T>,
    /// Clearance the dampers keep (m).
    pub floor: T,
    /// The damper rows.
    pub dampers: &'p Dampers<T>,
    /// Null-space basis.
    pub n: &'p NullBasis<T>,
    /// Joint angles.
    pub q: &'p JointVector<T>,
}

impl<T: RealField + Copy> RowSource<'_, T> {
    /// The rows for task rates `task`: joint bounds (rate bounds included when `rates`),
    /// then the dampers (with the slack column and `σ ≥ 0` when `N = 5`).
    pub fn rows<const N: usize>(&self, task: &JointVector<T>, rates: bool) -> Rows<T, N> {
        let mut rows = Rows::new();
        let big = T::max_value().unwrap_or_else(T::one);
        let cfg = self.cfg;
        let limits = &self.model.params().limits;
        let per_joint = limits.iter().zip(cfg.rate_limits.iter()).zip(self.q.iter());
        for (i, ((l, &r), &qi)) in per_joint.enumerate() {
            let rate = if rates { r } else { big };
            let hi = rate.min((l.upper - cfg.limit_guard - qi) / cfg.dt);
            let lo = (-rate).max((l.lower + cfg.limit_guard - qi) / cfg.dt);
            let ni = Var::<T, NULL_DIM>::from_fn(|k, _| el(self.n, i, k));
            let ti = el(task, i, 0);
            rows.push(lift(&ni, T::zero()), hi - ti);
            rows.push(lift(&(-ni), T::zero()), ti - lo);
        }
        let elastic = N > NULL_DIM;
        let slack = if elastic { -T::one() } else { T::zero() };
        for (d, row) in self.dampers.rows.iter().take(self.dampers.len) {
            // ḋ ≥ −(d − floor)/τ, i.e. −(row·N)·y − σ ≤ (d − floor)/τ + row·task.
            let allowed = (*d - self.floor) / self.law.time_constant;
            let rn = row * self.n;
            let g = Var::<T, NULL_DIM>::from_fn(|k, _| -el(&rn, 0, k));
            rows.push(lift(&g, slack), allowed + (row * task).x);
        }
        if elastic {
            rows.push(lift(&Var::zeros(), -T::one()), T::zero());
        }
        rows
    }
}
