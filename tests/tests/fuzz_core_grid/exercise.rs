//! One case through scene validation, grid build, the optimum and short colony runs, with
//! the invariants checked at every step.

use super::*;

fn scene_label(e: &SceneError) -> String {
    let s = format!("{e:?}");
    let head = s.split('(').next().unwrap_or("?").to_string();
    format!("scene:{head}")
}

/// Runs one case; `Err` when an invariant is broken.
pub(crate) fn exercise(case: &Case, report: &mut Report) -> Result<(), String> {
    let slices: Vec<&[P3]> = case.obstacles.iter().map(Vec::as_slice).collect();
    let scene = match Scene::<16>::new_checked(case.params, &slices) {
        Ok(s) => s,
        Err(e) => {
            report.count(scene_label(&e));
            return Ok(());
        }
    };
    // Validated numbers are finite, the box is not empty, spacings are positive.
    let p = scene.params();
    let finite = |v: &P3| v.iter().all(|x| x.is_finite());
    if !(finite(&p.bounds_min) && finite(&p.bounds_max) && finite(&p.spacing) && finite(&p.start))
        || (0..3).any(|a| p.bounds_min[a] >= p.bounds_max[a] || p.spacing[a] <= 0.0)
    {
        return Err(format!("accepted a scene with bad numbers: {p:?}"));
    }
    if !scene.is_free(&vec3(p.start)) || !scene.is_free(&vec3(p.goal)) {
        return Err("accepted a scene whose start or goal is not free".into());
    }
    let mut grid = Box::new(SmallGrid::new());
    let stats = match grid.build(&scene, case.heuristic) {
        Ok(s) => s,
        Err(e) => {
            match e {
                GridError::TooManyPoints { .. } => report.count("grid:TooManyPoints"),
                GridError::TooManyLivePoints { .. } => report.count("grid:TooManyLivePoints"),
                other => report.count(format!("grid:{other:?}")),
            }
            return Ok(());
        }
    };
    let frame = *grid.frame().ok_or("built grid has no frame")?;
    if stats.points != frame.len() || stats.live > stats.free || stats.free > stats.points {
        return Err(format!("inconsistent stats {stats:?}"));
    }
    let (start, goal) = (grid.start(), grid.goal());
    if start >= stats.points || goal >= stats.points {
        return Err("start or goal index outside the grid".into());
    }
    if stats.reachable != grid.is_live(start) {
        return Err("reachable flag disagrees with the start's liveness".into());
    }
    // Every mask bit: live -> live, next plane, clear segment; bits only within the offsets.
    let planes = frame.dims()[0];
    let offsets = grid.offsets().count();
    let mut live = 0u32;
    for g in 0..stats.points {
        if !grid.is_live(g) {
            if grid.mask(g) != 0 {
                return Err(format!("dead point {g} has a mask"));
            }
            continue;
        }
        live += 1;
        let m = grid.mask(g);
        if g != goal && m == 0 {
            return Err(format!("live point {g} has no move"));
        }
        if offsets < 64 && m >> offsets != 0 {
            return Err(format!("mask of {g} has bits beyond {offsets} offsets"));
        }
        let plane = grid.coord(g)[0];
        for o in (0..offsets).filter(|o| m >> o & 1 == 1) {
            let t = grid.target(g, o);
            if t >= stats.points || !grid.is_live(t) || grid.coord(t)[0] != plane + 1 {
                return Err(format!(
                    "move {g} -o{o}-> {t} does not land on a live point"
                ));
            }
            if !scene.segment_is_clear(&grid.world(g), &grid.world(t)) {
                return Err(format!("move {g} -> {t} crosses an obstacle"));
            }
        }
    }
    if live != stats.live {
        return Err(format!("{live} live points, stats say {}", stats.live));
    }
    if !stats.reachable {
        report.count("grid:unreachable");
        return Ok(());
    }
    let mut dp = Box::new(GridOptimum::<SMALL_POINTS>::new());
    if planes as usize > SMALL_MOVES + 1 {
        // More planes than the small capacities hold paths for: typed refusals, not panics.
        let r: Result<SmallPath, _> = dp.solve(&grid);
        if r != Err(OptimumError::PathTooLong) {
            return Err(format!("{planes} planes: optimum gave {r:?}"));
        }
        let mut c: Box<SmallColonyOf<Fixed>> = Box::new(SmallColonyOf::<Fixed>::new());
        let r = c.start(&grid, &ColonyConfig::classic(), 1);
        if r != Err(ColonyError::GridTooLarge) {
            return Err(format!("{planes} planes: colony start gave {r:?}"));
        }
        report.count("capacity:too-many-planes");
        return Ok(());
    }
    let best: SmallPath = dp
        .solve(&grid)
        .map_err(|e| format!("reachable grid, no optimum: {e:?}"))?;
    if best.points().len() != planes as usize
        || best.points().first() != Some(&start)
        || best.points().last() != Some(&goal)
    {
        return Err("optimum does not go start to goal, one point per plane".into());
    }
    for w in best.points().windows(2) {
        if !scene.segment_is_clear(&grid.world(w[0]), &grid.world(w[1])) {
            return Err("optimum crosses an obstacle".into());
        }
    }
    colony::<Fixed>(&grid, best.length(), report)?;
    colony::<Float>(&grid, best.length(), report)?;
    report.count("planned");
    Ok(())
}

fn colony<K: Kernel>(grid: &SmallGrid, optimum: f64, report: &mut Report) -> Result<(), String> {
    let grid_h = grid.heuristic();
    let mut cfg = if grid_h == Heuristic::Product {
        ColonyConfig::improved(Preset::Paper)
    } else {
        ColonyConfig::classic()
    };
    cfg.ants = 3;
    cfg.iterations = 2;
    let mut c: Box<SmallColonyOf<K>> = Box::new(SmallColonyOf::<K>::new());
    match c.start(grid, &cfg, 7) {
        Ok(()) => {}
        Err(e) => {
            report.count(format!("colony:{e:?}"));
            return Ok(());
        }
    }
    c.run(grid)
        .map_err(|e| format!("colony run failed: {e:?}"))?;
    let path: SmallPath = c.best_path(grid).ok_or("colony has no valid best path")?;
    if path.length() + 1e-9 * optimum.max(1.0) < optimum {
        return Err(format!(
            "colony path {} shorter than the optimum {optimum}",
            path.length()
        ));
    }
    Ok(())
}
