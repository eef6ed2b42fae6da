//! The planner's named choices: grid heuristic, algorithm, colony preset, objective and
//! colony arithmetic. Each is defined here once; the grid, the colonies, host-sim and the
//! firmware's wire format use these names and codes.

use super::choice::choice;

choice! {
    /// Which heuristic a grid's η table holds (SPEC §3).
    #[derive(Default)]
    pub enum Heuristic {
        /// The SPEC default.
        #[default]
        Ratio = (0, "ratio", "η = S / (D·Q) (project default)"),
        /// Kept so that both can be measured.
        Product = (1, "product", "The paper's literal H = D·S·Q"),
        /// η = S · e^(−λ·(D + Q*)/h0), the project's lookahead heuristic (the tuned preset's):
        /// `D` the move length, `Q*` the window-aware lower bound of the remaining length from
        /// the candidate (`Grid::lower_bound_to_goal`: a lower bound of the shortest sequence of
        /// window moves to the goal, obstacles ignored, so it never overestimates), `h0` the
        /// plane spacing and `λ` the sharpness (`grid::DETOUR_LAMBDA` unless the grid was built
        /// with `Grid::build_detour`).
        ///
        /// Why: the ratio S/(D·Q) compares a move's length with the *product* of lengths, so a
        /// straight move beats a diagonal one by √2 while Q barely differs between neighbours;
        /// ants go straight and pay with steep moves near the goal. `D + Q*` is the estimated
        /// length of the whole remaining path through the candidate, so candidates are compared
        /// by the detour they cost. Since `e^(−λ·D/h0)·e^(−λ·Q*/h0)` factors into an offset part
        /// and a point part, the tables keep their shape: the η table holds
        /// `c(p) = code(λ·Q*(p)/h0 − ln S(p))` and `Offsets::detour` holds `code(λ·D(o)/h0)`,
        /// in `grid::detour_code`'s log-domain units (1/64 halving, wrapping). The colony weighs
        /// `τ · 2^(−x/64)` with `x = d(o) + c(t) − c(here) + bias`: exactly τ·η up to a factor
        /// common to all candidates of one decision, with no dynamic-range limit (the relevant
        /// points of a plane can be e^40 apart, which no Q16 table holds), in integers (a
        /// 64-entry table and a shift).
        Detour = (
            2,
            "detour",
            "S·e^(−λ(D+Q*)) with an obstacle-blind lower bound Q* (the tuned preset's grid)"
        ),
    }
}

choice! {
    /// Which planner to run (SPEC §2–§4).
    pub enum Algorithm {
        /// The paper's algorithm, run by a colony.
        Improved = (0, "improved", "The improved ant colony (SPEC §3)"),
        /// The baseline of Table 5, run by a colony.
        Classic = (1, "classic", "The classic Ant System (SPEC §4)"),
        /// Not a colony: `optimum::GridOptimum` solves it, and a colony configuration with
        /// this algorithm does not validate.
        Optimal = (2, "optimal", "The exact grid optimum (dynamic programming)"),
    }
}

impl Algorithm {
    /// Whether an ant colony runs this algorithm (improved and classic).
    pub const fn is_colony(self) -> bool {
        !matches!(self, Algorithm::Optimal)
    }
}

choice! {
    /// Named parameter sets of the improved colony (`colony::ColonyConfig::improved`).
    #[derive(Default)]
    pub enum Preset {
        /// 20 ants, ς = 0.9, ρ = 0.2, 100 iterations, K = 100, q0 = 0.5; τ0 = 0.01·τmax,
        /// τmin = 0.001·τmax (the paper has none). Meant for a [`Heuristic::Ratio`] grid,
        /// where it keeps exactly the paper's rules. Paper scene, seeds 1..=100: mean +14% over
        /// the grid optimum, none optimal.
        Paper = (0, "paper", "The paper's Table 4"),
        /// The paper's rules (eqs. 9–13, q0 rule, clamp) with q0 = 0.95, ς = 0.3, ρ = 0.2, 20
        /// ants, 100 iterations, K = 100, τ0 = 0.01·τmax, τmin = 0.001·τmax, on a
        /// [`Heuristic::Detour`] grid (λ = 3), tuned on the paper scene. Paper scene, seeds
        /// 1..=100: every run reaches the grid optimum (on a Ratio grid the same numbers give
        /// +3.1%: the ratio heuristic's preference for straight moves, not the parameters, was
        /// the limit). Measured with `examples/tune.rs`. On the random tuning scenes
        /// (`spacearm-tests`' `scenes` tool) it is optimal in 90% of runs and three of 96
        /// scenes end above +0.5%: hence [`Preset::Robust`].
        Tuned = (1, "tuned", "Tuned on the paper scene (the previous default)"),
        /// The default: [`Preset::Tuned`]'s numbers plus two stated changes to the paper's
        /// algorithm, settled on 96 random scenes (frustum fields and cluttered scenes, not the
        /// paper scene): stagnation-triggered pheromone reinitialisation after 10 iterations
        /// without a shorter path since the last (re)initialisation, and a stop after 60
        /// iterations without a shorter path in the run (`ColonyConfig::restart_after`,
        /// `ColonyConfig::stop_after`). Figures: README, "Robust defaults".
        #[default]
        Robust = (2, "robust", "The project's default: settled on random scenes, restarts and stops"),
    }
}

impl Preset {
    /// The grid heuristic this preset's parameters are meant for: build the grid with it
    /// (`Paper`: [`Heuristic::Ratio`], the SPEC default η = S/(D·Q); `Tuned` and `Robust`:
    /// [`Heuristic::Detour`]). A colony runs on whatever grid it is given; this says which one
    /// the measured figures refer to.
    pub const fn heuristic(self) -> Heuristic {
        match self {
            Preset::Paper => Heuristic::Ratio,
            Preset::Tuned | Preset::Robust => Heuristic::Detour,
        }
    }
}

choice! {
    /// What a plan optimises (SPEC §7 `--objective`). Only [`Objective::Length`] is planned
    /// today; `host-sim track` follows a path with the arm law for [`Objective::Arm`]
    /// (`tracking::arm_law`). The name is defined here so that every tool spells it the same
    /// way.
    pub enum Objective {
        /// The paper's problem and what every planner of this crate does.
        Length = (0, "length", "The shortest valid path"),
        /// Every link of the free-floating arm clear of every obstacle, least base attitude
        /// disturbance. Tracked (the arm law), not yet planned.
        Arm = (1, "arm", "Plan for the arm: links clear, least base disturbance"),
    }
}

choice! {
    /// The arithmetic of a colony run (`colony::Kernel`).
    #[derive(Default)]
    pub enum KernelKind {
        /// `colony::Fixed`.
        #[default]
        Fixed = (0, "fixed", "Integer / fixed point: the flight kernel"),
        /// `colony::Float`: the same algorithm, decisions differ by rounding.
        Float = (1, "f32", "`f32`: the reference kernel"),
    }
}
