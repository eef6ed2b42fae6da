//! Colony parameters, the presets, and their validation.

use crate::grid::Heuristic;
use core::fmt;

/// Which colony to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    /// The paper's improved ant colony (SPEC §3).
    Improved,
    /// The classic Ant System baseline (SPEC §4).
    Classic,
}

impl Algorithm {
    /// The name used on command lines and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Improved => "improved",
            Algorithm::Classic => "classic",
        }
    }
}

/// Named parameter sets of the improved colony.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Preset {
    /// Table 4 of the paper: 20 ants, ς = 0.9, ρ = 0.2, 100 iterations, K = 100, q0 = 0.5;
    /// τ0 = 0.01·τmax, τmin = 0.001·τmax (the paper has none). Meant for a
    /// [`Heuristic::Ratio`] grid (η = S/(D·Q), SPEC §3), where it keeps exactly the paper's
    /// rules. Paper scene, seeds 1..=100: mean +14% over the grid optimum, none optimal.
    Paper,
    /// The project's measured best, the default: the paper's rules (eqs. 9–13, q0 rule,
    /// clamp) with q0 = 0.95, ς = 0.3, ρ = 0.2, 20 ants, 100 iterations, K = 100,
    /// τ0 = 0.01·τmax, τmin = 0.001·τmax, on a [`Heuristic::Detour`] grid (λ = 3). Paper
    /// scene, seeds 1..=100: every run reaches the grid optimum (on a Ratio grid the same
    /// numbers give +3.1%: the ratio heuristic's preference for straight moves, not the
    /// parameters, was the limit). Measured with `examples/tune.rs`.
    #[default]
    Tuned,
}

impl Preset {
    /// The grid heuristic this preset's parameters are meant for: build the grid with it
    /// (`Paper`: [`Heuristic::Ratio`], the SPEC default η = S/(D·Q); `Tuned`:
    /// [`Heuristic::Detour`]). A colony runs on whatever grid it is given; this says which one
    /// the measured figures refer to.
    pub const fn heuristic(self) -> Heuristic {
        match self {
            Preset::Paper => Heuristic::Ratio,
            Preset::Tuned => Heuristic::Detour,
        }
    }

    /// The name used in scene files and on command lines.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Tuned => "tuned",
        }
    }
}

/// Every number a colony run depends on (with the seed and the grid).
///
/// Pheromone is kept in `[τmin, τmax]` (SPEC §3). For the improved colony
/// τmax = K / |SG|: since no path is shorter than the straight line, the global update's
/// target K / L_best never exceeds it. τmin = `tau_min_ratio`·τmax and τ0 = `tau0_ratio`·τmax.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColonyConfig {
    /// Which colony.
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
    /// Improved: K of eq. (13); classic: the deposit constant Q. Positive.
    pub deposit: f64,
    /// Improved: τ0 / τmax, in (0, 1]. Both presets start low (0.01) so that the first
    /// global update makes the best path stand out against unvisited points.
    pub tau0_ratio: f64,
    /// Improved: τmin / τmax, in (0, 1].
    pub tau_min_ratio: f64,
    /// Classic: α, the pheromone exponent (only 1 is supported: Ant System's standard value).
    pub alpha: u8,
    /// Heuristic exponent β, 0..=8: classic τ·η^β; the improved colony uses 1 (the paper's
    /// τ·H) unless changed. On a [`Heuristic::Detour`] grid, η^β = S^β·e^(−β·λ·(D + Q*)).
    pub beta: u8,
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
    };

    /// The improved colony with a preset (build the grid with [`Preset::heuristic`]).
    pub const fn improved(preset: Preset) -> Self {
        match preset {
            Preset::Paper => ColonyConfig {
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
            },
            Preset::Tuned => ColonyConfig {
                algorithm: Algorithm::Improved,
                ants: 20,
                iterations: 100,
                q0: 0.95,
                local_decay: 0.3,
                rho: 0.2,
                deposit: 100.0,
                tau0_ratio: 0.01,
                tau_min_ratio: 0.001,
                alpha: 1,
                beta: 1,
            },
        }
    }

    /// The classic Ant System with the standard α = 1, β = 2, ρ = 0.5, Q = 100 (Dorigo,
    /// Maniezzo & Colorni 1996), and the paper preset's 20 ants × 100 iterations. It runs on
    /// any grid; on a [`Heuristic::Detour`] grid its η^β uses that heuristic (see `beta`).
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
        }
    }

    /// The default configuration of an algorithm (improved: the tuned preset).
    pub const fn for_algorithm(algorithm: Algorithm, preset: Preset) -> Self {
        match algorithm {
            Algorithm::Improved => Self::improved(preset),
            Algorithm::Classic => Self::classic(),
        }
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
                if !pos_unit(self.tau0_ratio)
                    || !pos_unit(self.tau_min_ratio)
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
    /// Need 0 < τmin/τmax <= τ0/τmax <= 1.
    TauBounds,
    /// Only α = 1 is supported.
    Alpha,
    /// β above 8.
    Beta,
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
            ConfigError::TauBounds => "need 0 < tau_min_ratio <= tau0_ratio <= 1",
            ConfigError::Alpha => "alpha must be 1",
            ConfigError::Beta => "beta must be at most 8",
        };
        f.write_str(s)
    }
}

impl core::error::Error for ConfigError {}
