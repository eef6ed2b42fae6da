//! Planner benchmarks on the paper scene: grid build, one improved run (20 ants × 100
//! iterations, both presets), one classic run, the grid optimum, and the `pathfinding`
//! crate's Dijkstra on the same layered graph for comparison.
//!
//! Run: `cargo bench -p spacearm-core --bench planner`.
#![allow(missing_docs)] // criterion_group! generates undocumented functions

use criterion::{Criterion, criterion_group, criterion_main};
use spacearm_core::colony::{ColonyConfig, Preset};
use spacearm_core::grid::Heuristic;
use spacearm_core::reference::{
    SmallColony, SmallFloatColony, SmallGrid, SmallOptimum, SmallPath, paper_scene,
};
use std::hint::black_box;

/// The paper scene's grid with the heuristic `preset` runs on.
fn paper_grid(preset: Preset) -> Box<SmallGrid> {
    let scene = paper_scene().expect("paper scene");
    let mut grid = Box::new(SmallGrid::new());
    grid.build(&scene, preset.heuristic()).expect("paper grid");
    grid
}

fn grid_build(c: &mut Criterion) {
    let scene = paper_scene().expect("paper scene");
    let mut grid = Box::new(SmallGrid::new());
    for (name, h) in [
        ("grid_build_paper_ratio", Heuristic::Ratio),
        ("grid_build_paper_detour", Heuristic::Detour),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| grid.build(black_box(&scene), h).expect("build"))
        });
    }
}

fn colonies(c: &mut Criterion) {
    let mut colony = Box::new(SmallColony::new());
    let mut float = Box::new(SmallFloatColony::new());
    // Each preset on its own grid; the classic colony on the paper preset's (ratio) grid.
    let cases = [
        (
            "improved_tuned_fixed",
            Preset::Tuned,
            ColonyConfig::improved(Preset::Tuned),
        ),
        (
            "improved_paper_fixed",
            Preset::Paper,
            ColonyConfig::improved(Preset::Paper),
        ),
        ("classic_fixed", Preset::Paper, ColonyConfig::classic()),
    ];
    for (name, preset, cfg) in cases {
        let grid = paper_grid(preset);
        c.bench_function(name, |b| {
            b.iter(|| {
                colony.start(&grid, &cfg, black_box(7)).expect("start");
                colony.run(&grid).expect("run").best_length
            })
        });
    }
    let grid = paper_grid(Preset::Tuned);
    let cfg = ColonyConfig::improved(Preset::Tuned);
    c.bench_function("improved_tuned_f32", |b| {
        b.iter(|| {
            float.start(&grid, &cfg, black_box(7)).expect("start");
            float.run(&grid).expect("run").best_length
        })
    });
}

fn optimum(c: &mut Criterion) {
    let grid = paper_grid(Preset::Paper);
    let mut dp = Box::new(SmallOptimum::new());
    c.bench_function("grid_optimum_dp", |b| {
        b.iter(|| {
            let p: SmallPath = dp.solve(&grid).expect("dp");
            p.length()
        })
    });
    // The same layered graph through a general-purpose crate: Dijkstra over live points,
    // with the grid's fixed-point move lengths as integer costs.
    let succ = |&g: &u32| -> Vec<(u32, u64)> {
        let mut out = Vec::new();
        let mut m = grid.mask(g);
        while m != 0 {
            let o = m.trailing_zeros() as usize;
            m &= m - 1;
            out.push((grid.target(g, o), grid.offsets().fixed(o)));
        }
        out
    };
    let goal = grid.goal();
    let (path, _) =
        pathfinding::prelude::dijkstra(&grid.start(), succ, |&g| g == goal).expect("dijkstra");
    let exact: f64 = path
        .windows(2)
        .map(|w| (grid.world(w[1]) - grid.world(w[0])).norm())
        .sum();
    let dp_len = dp.solve::<_, _, _, _, _, 25>(&grid).expect("dp").length();
    assert!(
        (exact - dp_len).abs() < 1e-9,
        "dijkstra {exact} vs dp {dp_len}"
    );
    c.bench_function("pathfinding_dijkstra", |b| {
        b.iter(|| pathfinding::prelude::dijkstra(&grid.start(), succ, |&g| g == goal))
    });
}

criterion_group!(benches, grid_build, colonies, optimum);
criterion_main!(benches);
