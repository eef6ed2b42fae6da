//! Colony parameters, the presets' values, and their validation.

use crate::params::{Algorithm, Preset};
use core::fmt;

/// Table 4 of the paper ([`Preset::Paper`]).
const PAPER: ColonyConfig = ColonyConfig {
    algorithm: Algorithm::Improved,
    ants: 20,
    iterations: 100,
    q0: 0.5,
    local_decay: 0.9,
    rho: 0.2,
    deposit: 100.0,
    tau0_ratio: 0.01,
    tau_min_ratio: 0.001,
    alpha: 1,
    beta: 1,
    restart_after: 0,
    stop_after: 0,
};

/// [`Preset::Tuned`]: the paper's rules and numbers but for the greedy share and the local
/// decay.
const TUNED: ColonyConfig = ColonyConfig {
    q0: 0.95,
    local_decay: 0.3,
    ..PAPER
};

/// [`Preset::Robust`]: tuned's numbers with the two mechanisms; their counts were measured
/// on the random tuning scenes (`tests/src/bin/scenes.rs`), see the README.
const ROBUST: ColonyConfig = ColonyConfig {
    restart_after: 10,
    stop_after: 60,
    ..TUNED
};

/// Smallest `tau_min_ratio` (and so `tau0_ratio`): one unit of the fixed kernel's Q16
/// pheromone. A smaller ratio rounds to 0 there while the `f32` kernel keeps it, so the two
/// kernels would run different colonies (issue 16).
pub const MIN_TAU_RATIO: f64 = 1.0 / 65535.0;

/// Range of the pheromone scale a run may have: τmax = K / |SG| for the improved colony, the
/// steady state ants·Q / (ρ·|SG|) for the classic one. The `f32` kernel's weights stay
/// finite up to about 1.4e27 (τ·η·f summed over 56 candidates) and its smallest detour
/// weight normal down to τmax near 3e-24; these bounds keep eight orders of magnitude from
/// either (before: K = 1e38 planned 32.62 on the paper scene, where K = 100 gives 27.25,
/// with exit 0).
pub const PHEROMONE_SCALE: [f64; 2] = [1e-20, 1e20];

/// Every number a colony run depends on (with the seed and the grid).
///
/// Pheromone is kept in `[τmin, τmax]` (SPEC §3). For the improved colony
/// τmax = K / |SG|: since no path is shorter than the straight line, the global update's
/// target K / L_best never exceeds it. τmin = `tau_min_ratio`·τmax and τ0 = `tau0_ratio`·τmax.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColonyConfig {
    /// Which colony: [`Algorithm::Improved`] or [`Algorithm::Classic`] ([`Algorithm::Optimal`]
    /// is not a colony and does not validate).
    pub algorithm: Algorithm,
    /// Ants per iteration.
    pub ants: u16,
    /// Iterations per run.
    pub iterations: u16,
    /// Improved: probability of the greedy choice (eq. 10), in [0, 1].
    pub q0: f64,
    /// Improved: local decay ς of eq. (11), in [0, 1].
    pub local_decay: f64,
    /// Improved: global update ρ of eq. (12); classic: evaporation ρ. In (0, 1].
    pub rho: f64,
    /// Improved: K of eq. (13); classic: the deposit constant Q. Positive, and on a grid the
    /// pheromone scale it makes must lie in [`PHEROMONE_SCALE`] ([`ColonyConfig::check_scale`]).
    pub deposit: f64,
    /// Improved: τ0 / τmax, in [[`MIN_TAU_RATIO`], 1]. Both presets start low (0.01) so that
    /// the first global update makes the best path stand out against unvisited points.
    pub tau0_ratio: f64,
    /// Improved: τmin / τmax, in [[`MIN_TAU_RATIO`], `tau0_ratio`].
    pub tau_min_ratio: f64,
    /// Classic: α, the pheromone exponent (only 1 is supported: Ant System's standard value).
    pub alpha: u8,
    /// Heuristic exponent β, 0..=8: classic τ·η^β; the improved colony uses 1 (the paper's
    /// τ·H) unless changed. On a [`Detour`](crate::params::Heuristic::Detour) grid,
    /// η^β = S^β·e^(−β·λ·(D + Q*)).
    pub beta: u8,
    /// Improved: stagnation-triggered pheromone reinitialisation (a stated change to the
    /// paper's algorithm; 0 = off, the paper's behaviour). When the best path since the last
    /// (re)initialisation has not improved for this many iterations, every point's τ goes
    /// back to τ0 and that path is forgotten, so the global update (eq. 12) reinforces the
    /// new colony's own best from then on. The run's best path is kept and reported. Why: a
    /// colony that has converged into a corridor stays there; a fresh one with the same
    /// heuristic often finds another (random scenes: 90% → 96% optimal, README).
    pub restart_after: u16,
    /// Stopping rule (0 = off): the run ends when its best path has not improved for this
    /// many iterations, before `iterations` if it comes first. The best path is the same as
    /// without the rule whenever no later iteration would have improved it.
    pub stop_after: u16,
}

impl ColonyConfig {
    /// All zeros: the placeholder of an idle colony (it does not validate).
    pub const IDLE: ColonyConfig = ColonyConfig {
        algorithm: Algorithm::Improved,
        ants: 0,
        iterations: 0,
        q0: 0.0,
        local_decay: 0.0,
        rho: 0.0,
        deposit: 0.0,
        tau0_ratio: 0.0,
        tau_min_ratio: 0.0,
        alpha: 0,
        beta: 0,
        restart_after: 0,
        stop_after: 0,
    };

    /// The improved colony with a preset (build the grid with [`Preset::heuristic`]).
    pub const fn improved(preset: Preset) -> Self {
        match preset {
            Preset::Paper => PAPER,
            Preset::Tuned => TUNED,
            Preset::Robust => ROBUST,
        }
    }

    /// The classic Ant System with the standard α = 1, β = 2, ρ = 0.5, Q = 100 (Dorigo,
    /// Maniezzo & Colorni 1996), and the paper preset's 20 ants × 100 iterations. It runs on
    /// any grid; on a [`Detour`](crate::params::Heuristic::Detour) grid its η^β uses that
    /// heuristic (see `beta`).
    pub const fn classic() -> Self {
        ColonyConfig {
            algorithm: Algorithm::Classic,
            ants: 20,
            iterations: 100,
            q0: 0.0,
            local_decay: 0.0,
            rho: 0.5,
            deposit: 100.0,
            tau0_ratio: 1.0,
            tau_min_ratio: 1.0,
            alpha: 1,
            beta: 2,
            restart_after: 0,
            stop_after: 0,
        }
    }

    /// The default configuration of a colony algorithm: [`ColonyConfig::improved`] with
    /// `preset`, or [`ColonyConfig::classic`]. For [`Algorithm::Optimal`], which no colony
    /// runs, the improved one marked `Optimal`, which [`ColonyConfig::validate`] refuses.
    pub const fn for_algorithm(algorithm: Algorithm, preset: Preset) -> Self {
        match algorithm {
            Algorithm::Improved => Self::improved(preset),
            Algorithm::Classic => Self::classic(),
            Algorithm::Optimal => ColonyConfig {
                algorithm,
                ..Self::improved(preset)
            },
        }
    }

    /// [`ColonyConfig::validate`], then [`ColonyConfig::check_scale`]: everything a run on
    /// a grid whose start and goal are `straight` apart needs.
    pub fn validate_for(&self, straight: f64) -> Result<(), ConfigError> {
        self.validate()?;
        self.check_scale(straight)
    }

    /// The pheromone scale for a start–goal distance of `straight` must lie in
    /// [`PHEROMONE_SCALE`].
    pub fn check_scale(&self, straight: f64) -> Result<(), ConfigError> {
        let scale = match self.algorithm {
            Algorithm::Classic => f64::from(self.ants) * self.deposit / (self.rho * straight),
            // The improved colony (the optimum is no colony: `validate` refuses it).
            _ => self.deposit / straight,
        };
        let [lo, hi] = PHEROMONE_SCALE;
        if !(scale >= lo && scale <= hi) {
            return Err(ConfigError::PheromoneScale);
        }
        Ok(())
    }

    /// Checks every number against its documented range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let unit = |x: f64| (0.0..=1.0).contains(&x);
        let pos_unit = |x: f64| x > 0.0 && x <= 1.0;
        if self.ants == 0 {
            return Err(ConfigError::Ants);
        }
        if self.iterations == 0 {
            return Err(ConfigError::Iterations);
        }
        if !pos_unit(self.rho) {
            return Err(ConfigError::Rho);
        }
        if !(self.deposit.is_finite() && self.deposit > 0.0) {
            return Err(ConfigError::Deposit);
        }
        match self.algorithm {
            Algorithm::Improved => {
                if !unit(self.q0) {
                    return Err(ConfigError::Q0);
                }
                if !unit(self.local_decay) {
                    return Err(ConfigError::LocalDecay);
                }
                let ratio = |x: f64| (MIN_TAU_RATIO..=1.0).contains(&x);
                if !ratio(self.tau0_ratio)
                    || !ratio(self.tau_min_ratio)
                    || self.tau_min_ratio > self.tau0_ratio
                {
                    return Err(ConfigError::TauBounds);
                }
            }
            Algorithm::Classic => {
                if self.alpha != 1 {
                    return Err(ConfigError::Alpha);
                }
                if self.beta > 8 {
                    return Err(ConfigError::Beta);
                }
            }
            Algorithm::Optimal => return Err(ConfigError::NotAColony),
        }
        Ok(())
    }
}

/// Which parameter is out of range.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigError {
    /// `ants` is 0 (the capacity check is a separate error).
    Ants,
    /// `iterations` is 0.
    Iterations,
    /// `q0` not in [0, 1].
    Q0,
    /// `local_decay` not in [0, 1].
    LocalDecay,
    /// `rho` not in (0, 1].
    Rho,
    /// `deposit` not finite and positive.
    Deposit,
    /// Need 1/65535 <= τmin/τmax <= τ0/τmax <= 1.
    TauBounds,
    /// Only α = 1 is supported.
    Alpha,
    /// β above 8.
    Beta,
    /// The algorithm is [`Algorithm::Optimal`], which no colony runs.
    NotAColony,
    /// The pheromone scale is outside [`PHEROMONE_SCALE`].
    PheromoneScale,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            ConfigError::Ants => "ants must be at least 1",
            ConfigError::Iterations => "iterations must be at least 1",
            ConfigError::Q0 => "q0 must be in [0, 1]",
            ConfigError::LocalDecay => "local_decay must be in [0, 1]",
            ConfigError::Rho => "rho must be in (0, 1]",
            ConfigError::Deposit => "deposit (K or Q) must be finite and positive",
            ConfigError::TauBounds => {
                "need 1/65535 <= tau_min_ratio <= tau0_ratio <= 1 (1/65535: the fixed kernel's \
                 pheromone unit)"
            }
            ConfigError::Alpha => "alpha must be 1",
            ConfigError::Beta => "beta must be at most 8",
            ConfigError::NotAColony => "the optimal planner is not an ant colony",
            ConfigError::PheromoneScale => {
                "the pheromone scale (K / |SG|, for the classic colony ants * Q / (rho * |SG|)) \
                 must be within [1e-20, 1e20], where the f32 kernel's weights stay finite and \
                 normal"
            }
        };
        f.write_str(s)
    }
}

impl core::error::Error for ConfigError {}
