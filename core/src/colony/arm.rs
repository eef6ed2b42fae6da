//! The arm objective's path score (issues 13–14): length plus what the arm pays for the path.
//!
//! The colony walks the grid as for the length objective; only the score an ant's path is
//! ranked and rewarded by changes. With an [`ArmCosts`] table the score of a path is
//!
//! `S = L + Σ_points c(p) + w·|Θ|`, with `Θ = exp([θ_n]×)···exp([θ_1]×)`,
//!
//! `L` the path's length, `c(p)` the cost the table charges for visiting grid point `p`
//! (the caller's arm-aware grid: e.g. the link clearance of the arm's configuration there)
//! and `θ_k = ½(D(a) + D(b))·δ(o)` the predicted base rotation vector of the move `a → b`
//! (offset `o`, world step `δ(o)`) from the per-point disturbance maps `D` (rad per scene
//! unit). `|Θ|` is the angle of the composed rotation: base attitude change is path
//! dependent (rotations do not commute), so it is composed, not summed. Everything the
//! score needs is precomputed by the caller per live point (the tracking stack is a layer
//! the colony may not use): the colony only reads the table.
//!
//! Bit-exactness host ↔ target: the composition is `f32` basic operations in a fixed order
//! with `libm` (`sinf`, `cosf`, `sqrtf`, `atan2f`) only, never a platform's maths library, and
//! the sum of the costs is `f64` basic operations (IEEE on every target). So the same table
//! gives the same scores, and therefore the same decisions, on the host and the firmware.

use super::iteration::Begun;
use super::walk::rule;
use super::wheel::Wheel;
use super::{Colony, ColonyError, Kernel, Progress};
use super::{NB, NS};
use crate::grid::{Grid, MAX_OFFSETS, Offsets};
use rand_core::Rng;

/// Extra score per scene unit of length beyond [`ArmCosts::set_length_cap`].
pub const OVER_CAP: f64 = 16.0;

/// Per-live-point data of the arm objective, built by the caller for one grid build
/// (capacity `L` live points; the grid's own capacity may be larger).
#[derive(Clone, Debug)]
pub struct ArmCosts<const L: usize> {
    /// `D` of every live point (by rank), row-major, rad of base rotation per scene unit of
    /// end-effector motion, in the frame the rotations are composed in (the inertial one).
    maps: [[f32; 9]; L],
    /// Cost of visiting every live point (by rank), in scene length units, finite, ≥ 0.
    costs: [f32; L],
    /// World step of every offset (scene units).
    steps: [[f32; 3]; MAX_OFFSETS],
    /// Scene length units charged per radian of composed base rotation.
    weight: f32,
    /// Longest path length (scene units) charged at the plain rate; every unit beyond it
    /// costs [`OVER_CAP`] units more.
    length_cap: f64,
    /// The grid generation the table was made for.
    generation: u32,
}

/// Why an [`ArmCosts`] entry was refused.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmCostsError {
    /// A map entry, cost or weight is not finite, or a cost or the weight is negative.
    NotFinite,
    /// The point is not live on the grid the table was made for.
    NotLive,
    /// The grid has not been built.
    GridNotBuilt,
    /// The grid has more live points than the table's capacity.
    TooManyLivePoints,
}

impl core::fmt::Display for ArmCostsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ArmCostsError::NotFinite => "arm cost or map entry not finite and non-negative",
            ArmCostsError::NotLive => "arm cost for a point that is not live",
            ArmCostsError::GridNotBuilt => "arm costs for a grid that has not been built",
            ArmCostsError::TooManyLivePoints => "more live points than the arm table's capacity",
        })
    }
}

impl core::error::Error for ArmCostsError {}

impl<const L: usize> ArmCosts<L> {
    /// An empty table (every map zero, every cost zero, weight zero); `const` for a `static`.
    pub const fn new() -> Self {
        ArmCosts {
            maps: [[0.0; 9]; L],
            costs: [0.0; L],
            steps: [[0.0; 3]; MAX_OFFSETS],
            weight: 0.0,
            length_cap: f64::INFINITY,
            generation: u32::MAX,
        }
    }

    /// Starts a table for `grid` (which must be built): every entry zero, the offsets' world
    /// steps from the grid's frame, `weight` scene units per radian of base rotation.
    pub fn begin<const P: usize, const GL: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, GL, W>,
        weight: f64,
    ) -> Result<(), ArmCostsError> {
        let frame = grid.frame().ok_or(ArmCostsError::GridNotBuilt)?;
        if grid.stats().live as usize > L {
            return Err(ArmCostsError::TooManyLivePoints);
        }
        if !(weight.is_finite() && weight >= 0.0) {
            return Err(ArmCostsError::NotFinite);
        }
        let axes = frame.axes();
        let step = frame.step();
        let offsets: &Offsets = grid.offsets();
        for (o, s) in self.steps.iter_mut().enumerate() {
            let (dj, dk) = if o < offsets.count() {
                offsets.step(o)
            } else {
                (0, 0)
            };
            let d = axes[0] * step[0]
                + axes[1] * (f64::from(dj) * step[1])
                + axes[2] * (f64::from(dk) * step[2]);
            *s = [d.x as f32, d.y as f32, d.z as f32];
        }
        self.maps.iter_mut().for_each(|m| *m = [0.0; 9]);
        self.costs.iter_mut().for_each(|c| *c = 0.0);
        self.weight = weight as f32;
        self.generation = grid.generation();
        Ok(())
    }

    /// Sets live point `g`'s disturbance map (row-major, rad per scene unit) and cost
    /// (scene length units).
    pub fn set<const P: usize, const GL: usize, const W: usize>(
        &mut self,
        grid: &Grid<P, GL, W>,
        g: u32,
        map: [f64; 9],
        cost: f64,
    ) -> Result<(), ArmCostsError> {
        let ok = map.iter().all(|v| v.is_finite() && v.abs() < 1e30)
            && cost.is_finite()
            && (0.0..1e30).contains(&cost);
        if !ok {
            return Err(ArmCostsError::NotFinite);
        }
        let r = grid.rank(g).ok_or(ArmCostsError::NotLive)? as usize;
        let (Some(m), Some(c)) = (self.maps.get_mut(r), self.costs.get_mut(r)) else {
            return Err(ArmCostsError::NotLive);
        };
        *m = map.map(|v| v as f32);
        *c = cost as f32;
        Ok(())
    }

    /// Charges every scene unit of path length beyond `cap` [`OVER_CAP`] units more (the
    /// caller's length bound, e.g. 1.1 × the shortest path); default: no cap.
    pub fn set_length_cap(&mut self, cap: f64) -> Result<(), ArmCostsError> {
        if cap.is_nan() || cap < 0.0 {
            return Err(ArmCostsError::NotFinite);
        }
        self.length_cap = cap;
        Ok(())
    }

    /// The predicted base rotation vector of the move `o` from live point `g` (rad).
    pub fn move_rotation<const P: usize, const GL: usize, const W: usize>(
        &self,
        grid: &Grid<P, GL, W>,
        g: u32,
        o: u8,
    ) -> [f32; 3] {
        let to = grid.target(g, usize::from(o));
        let s = self.steps.get(usize::from(o)).copied().unwrap_or([0.0; 3]);
        mean_map_times(&self.map_of(grid, g), &self.map_of(grid, to), &s)
    }

    /// The cost of visiting live point `g` (scene units; 0 when not live).
    pub fn point_cost<const P: usize, const GL: usize, const W: usize>(
        &self,
        grid: &Grid<P, GL, W>,
        g: u32,
    ) -> f64 {
        grid.rank(g)
            .and_then(|r| self.costs.get(r as usize))
            .map_or(0.0, |&c| f64::from(c))
    }

    fn map_of<const P: usize, const GL: usize, const W: usize>(
        &self,
        grid: &Grid<P, GL, W>,
        g: u32,
    ) -> [f32; 9] {
        grid.rank(g)
            .and_then(|r| self.maps.get(r as usize))
            .copied()
            .unwrap_or([0.0; 9])
    }

    /// Whether the table was made for this build of `grid`.
    pub fn matches<const P: usize, const GL: usize, const W: usize>(
        &self,
        grid: &Grid<P, GL, W>,
    ) -> bool {
        self.generation == grid.generation()
    }

    /// The predicted composed base rotation of a path (`moves` from the start) as a unit
    /// quaternion `[w, x, y, z]` (module docs).
    pub fn rotation<const P: usize, const GL: usize, const W: usize>(
        &self,
        grid: &Grid<P, GL, W>,
        moves: &[u8],
    ) -> [f32; 4] {
        self.along(grid, moves).0
    }

    /// The extra score of a path over its length: `Σ c(p) + w·|Θ|` (scene units), plus
    /// [`OVER_CAP`] per unit of length beyond the cap.
    pub fn extra<const P: usize, const GL: usize, const W: usize>(
        &self,
        grid: &Grid<P, GL, W>,
        moves: &[u8],
    ) -> f64 {
        let (q, sum) = self.along(grid, moves);
        sum + f64::from(self.weight) * f64::from(angle(&q))
    }

    /// The composed rotation and the sum of the point costs along `moves`. Any grid
    /// capacity reads the table through the grid's ranks ([`ArmCosts::begin`] refuses a grid
    /// with more live points than `L`).
    fn along<const P: usize, const GL: usize, const W: usize>(
        &self,
        grid: &Grid<P, GL, W>,
        moves: &[u8],
    ) -> ([f32; 4], f64) {
        let mut q = [1.0f32, 0.0, 0.0, 0.0];
        let mut sum = 0.0f64;
        let mut length = 0.0f64;
        let mut at = grid.start();
        let mut d_at = self.map_of(grid, at);
        for &o in moves {
            let to = grid.target(at, usize::from(o));
            let d_to = self.map_of(grid, to);
            let s = self.steps.get(usize::from(o)).copied().unwrap_or([0.0; 3]);
            q = compose(&q, &mean_map_times(&d_at, &d_to, &s));
            sum += self.point_cost(grid, to);
            length += grid.offsets().exact(usize::from(o));
            at = to;
            d_at = d_to;
        }
        if length > self.length_cap {
            sum += OVER_CAP * (length - self.length_cap);
        }
        (q, sum)
    }
}

impl<const L: usize> Default for ArmCosts<L> {
    fn default() -> Self {
        Self::new()
    }
}

/// `½(A + B)·s` for row-major 3×3 `A`, `B`.
fn mean_map_times(a: &[f32; 9], b: &[f32; 9], s: &[f32; 3]) -> [f32; 3] {
    let mut out = [0.0f32; 3];
    for (r, o) in out.iter_mut().enumerate() {
        let mut acc = 0.0f32;
        for (k, sk) in s.iter().enumerate() {
            let i = 3 * r + k;
            let m = a.get(i).copied().unwrap_or(0.0) + b.get(i).copied().unwrap_or(0.0);
            acc += 0.5 * m * sk;
        }
        *o = acc;
    }
    out
}

/// `exp([θ]×)·q` for a unit quaternion `q = [w, x, y, z]`, renormalised.
pub fn compose(q: &[f32; 4], theta: &[f32; 3]) -> [f32; 4] {
    let [tx, ty, tz] = *theta;
    let angle = libm::sqrtf(tx * tx + ty * ty + tz * tz);
    let half = 0.5 * angle;
    // sin(θ/2)/θ by its series near 0 (no division by a tiny angle).
    let k = if angle > 1e-3 {
        libm::sinf(half) / angle
    } else {
        0.5 - angle * angle / 48.0
    };
    let (dw, dx, dy, dz) = (libm::cosf(half), tx * k, ty * k, tz * k);
    let [w, x, y, z] = *q;
    let r = [
        dw * w - dx * x - dy * y - dz * z,
        dw * x + dx * w + dy * z - dz * y,
        dw * y - dx * z + dy * w + dz * x,
        dw * z + dx * y - dy * x + dz * w,
    ];
    let n = libm::sqrtf(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    if n > 0.0 {
        r.map(|c| c / n)
    } else {
        [1.0, 0.0, 0.0, 0.0]
    }
}

/// Rotation angle of a unit quaternion, in `[0, π]` rad.
pub fn angle(q: &[f32; 4]) -> f32 {
    let [w, x, y, z] = *q;
    let v = libm::sqrtf(x * x + y * y + z * z);
    2.0 * libm::atan2f(v, libm::fabsf(w))
}

impl<K: Kernel, const P: usize, const N: usize, const A: usize, const I: usize>
    Colony<K, P, N, A, I>
{
    /// [`Colony::step`] under the arm objective: every ant's path is ranked and rewarded by
    /// its arm score (module docs) instead of its length. The best path's reported
    /// `length` stays its exact length; [`ArmCosts::extra`] gives the rest of its score.
    ///
    /// A step of its own rather than a parameter of [`Colony::step`]: the flight length
    /// objective then compiles exactly as before (its instruction count is unchanged).
    pub fn step_arm<const L: usize, const W: usize, const C: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        costs: &ArmCosts<C>,
    ) -> Result<Progress, ColonyError> {
        if !costs.matches(grid) {
            return Err(ColonyError::GridChanged);
        }
        let mut rng = match self.begin_iteration(grid)? {
            Begun::Finished(progress) => return Ok(progress),
            Begun::Walk(rng) => rng,
        };
        let walked = self.walk_all_scored(grid, &mut rng, costs);
        self.rng = Some(rng);
        walked?;
        self.update_pheromone(grid);
        self.count_iteration();
        Ok(self.progress())
    }

    /// Every ant walks as in [`Colony::step`]; its length is then replaced by its score
    /// before it is offered as the best.
    fn walk_all_scored<R: Rng, const L: usize, const W: usize, const C: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        rng: &mut R,
        costs: &ArmCosts<C>,
    ) -> Result<(), ColonyError> {
        let mut wheel = Wheel::<K>::new();
        let rule = self.rule();
        for a in 0..usize::from(self.config.ants).min(A) {
            match rule {
                rule::RATIO => {
                    self.walk::<R, L, W, { NS }, { NB }, { rule::RATIO }>(grid, rng, a, &mut wheel)
                }
                rule::DETOUR => {
                    self.walk::<R, L, W, { NS }, { NB }, { rule::DETOUR }>(grid, rng, a, &mut wheel)
                }
                rule::BETA => {
                    self.walk::<R, L, W, { NS }, { NB }, { rule::BETA }>(grid, rng, a, &mut wheel)
                }
                _ => self
                    .walk::<R, L, W, { NS }, { NB }, { rule::CLASSIC }>(grid, rng, a, &mut wheel),
            }?;
            if let (Some(path), Some(len)) = (self.paths.get(a), self.lens.get_mut(a)) {
                let extra = costs.extra(grid, path.get(..self.moves).unwrap_or(&[]));
                *len = K::len_add(*len, K::world_len(grid.offsets(), extra));
            }
            self.offer_best(grid, a);
        }
        Ok(())
    }

    /// [`Colony::run`] under the arm objective ([`Colony::step_arm`]).
    pub fn run_arm<const L: usize, const W: usize, const C: usize>(
        &mut self,
        grid: &Grid<P, L, W>,
        costs: &ArmCosts<C>,
    ) -> Result<Progress, ColonyError> {
        let mut last = self.step_arm(grid, costs)?;
        for _ in 1..self.config.iterations {
            if last.done {
                break;
            }
            last = self.step_arm(grid, costs)?;
        }
        Ok(last)
    }
}
