//! `plan --smooth` (SPEC §7): smoothing from several corridors or candidates.

use super::*;

/// How many distinct candidate paths `--smooth` smooths for a colony (the shortest by grid
/// length among its best, its epochs' bests and its last ants).
pub const SMOOTH_CANDIDATES: usize = 4;

/// How many of the grid's distinct corridors `--smooth` smooths for the optimum (on the
/// held-out scene field-2001 the shortest smooth path comes from the fifth).
pub const SMOOTH_CORRIDORS: usize = 8;

/// A smoothed path (`plan --smooth`, `bench`).
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothOutcome {
    /// World waypoints, start first, goal last.
    pub world: Vec<[f64; 3]>,
    /// Euclidean length.
    pub length: f64,
    /// Grid-length rank (0 = shortest) of the candidate the result came from.
    pub rank: usize,
    /// Distinct candidates smoothed.
    pub candidates: usize,
    /// Wall time of the smoothing alone, milliseconds.
    pub millis: f64,
}

/// Runs `req`, then smooths its result (SPEC §7 `--smooth`) from several corridors: for a
/// colony the [`SMOOTH_CANDIDATES`] shortest distinct paths among its best path, its epochs'
/// bests and the last iteration's ants, for the optimum the best paths of up to
/// [`SMOOTH_CORRIDORS`] distinct corridors of the grid (the first is the optimum itself).
/// Each is screened with [`SMOOTH_SCREEN_ROUNDS`] rounds; the shortest is smoothed on and kept.
pub fn run_smoothed<
    const P: usize,
    const L: usize,
    const W: usize,
    const S: usize,
    const B: usize,
>(
    p: &Prepared<P, L, W, S, B>,
    req: &Request,
) -> Result<(Outcome, SmoothOutcome), CliError> {
    use spacearm_core::smooth::{SmoothConfig, smooth, smooth_screened};
    let mut population = Vec::new();
    // The optimum's path comes from the corridor search's own sweeps (the same path, bit for
    // bit, as `run`'s: `Swept::optimum_path`), so the DP is not swept twice.
    let (out, corridors) = if req.method == Algorithm::Optimal {
        let t = Instant::now();
        let (path, corridors) = dp_corridors(p)?;
        let millis = t.elapsed().as_secs_f64() * 1e3;
        (outcome_of(p, &path, 0, Vec::new(), millis), corridors)
    } else {
        (run_inner(p, req, Some(&mut population))?, Vec::new())
    };
    let t = Instant::now();
    let config = SmoothConfig::new();
    let bad = |e: spacearm_core::smooth::SmoothError| {
        CliError::internal(format!("smoothing failed: {e}"))
    };
    let (smoothed, rank, candidates) = if population.is_empty() {
        if corridors.is_empty() {
            let s: spacearm_core::smooth::Smoothed<SMOOTH_WAYPOINTS> =
                smooth(&p.file.scene, &out.world, &config).map_err(bad)?;
            (s, 0, 1)
        } else {
            let (s, rank) =
                smooth_screened::<_, _, _, _, _, _, _, _, SMOOTH_WAYPOINTS, SMOOTH_CORRIDORS>(
                    &p.file.scene,
                    &p.grid,
                    corridors.iter().map(|c| c.as_slice()),
                    &config,
                    SMOOTH_SCREEN_ROUNDS,
                )
                .map_err(bad)?;
            (s, rank, corridors.len())
        }
    } else {
        let mut distinct: Vec<&[u8]> = Vec::new();
        for m in &population {
            if !distinct.contains(&m.as_slice()) {
                distinct.push(m);
            }
        }
        let (s, rank) =
            smooth_screened::<_, _, _, _, _, _, _, _, SMOOTH_WAYPOINTS, SMOOTH_CANDIDATES>(
                &p.file.scene,
                &p.grid,
                population.iter().map(Vec::as_slice),
                &config,
                SMOOTH_SCREEN_ROUNDS,
            )
            .map_err(bad)?;
        (s, rank, distinct.len().min(SMOOTH_CANDIDATES))
    };
    let millis = t.elapsed().as_secs_f64() * 1e3;
    Ok((
        out,
        SmoothOutcome {
            world: smoothed.points().to_vec(),
            length: smoothed.length(),
            rank,
            candidates,
            millis,
        },
    ))
}

/// Rounds every candidate is smoothed with before the shortest is smoothed on to the full
/// count (`smooth_screened`): on 20 random tuning scenes 4 picked the same candidates as 32.
pub const SMOOTH_SCREEN_ROUNDS: u8 = 4;

/// Waypoint capacity of a smoothed path on the host (the host grid's longest path).
pub const SMOOTH_WAYPOINTS: usize = spacearm_core::reference::HOST_MOVES + 1;
