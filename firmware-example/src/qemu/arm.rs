//! The arm objective on the board (issue 13, "On the target"; docs/armplan.md): the arm
//! table is data the board receives (in flight an uplink; here the ground's values compiled
//! in by `build.rs` from `host-sim`'s `armplan::ground`), the board checks it against its own
//! grid, recomputes a few entries with the core's own `ArmPoints::at` and compares them bit
//! for bit, then runs the arm colony (`Colony::step_arm`) and prints its `PLAN` line with
//! `objective=arm`.
//!
//! Why received rather than built here: the entries are soft `f64` on this FPU (single
//! precision only), 1.8–3.5 M instructions each, about 10 G for the paper grid's 3,285 live
//! points (≈ 400 s at 25 MHz). The recomputed entries show the board computes the same bits.

use cortex_m_semihosting::hprintln;
use heapless::Vec;
use nalgebra::{Matrix3, Vector3};
use spacearm_core::colony::{ArmCosts, ColonyConfig, Fixed};
use spacearm_core::kinematics::{
    ArmShapes, BaseBox, BaseInertia, BasePose, DhRow, JOINTS, JointLimit, JointVector, LinkCapsule,
    LinkInertia, Model, ModelParams, Mount,
};
use spacearm_core::tracking::{
    ArmLawConfig, ArmPoint, ArmPoints, ArmScene, InitialConfig, Obstacle, Placement, PointClass,
    PointWeights, TrackerConfig, solve_initial,
};

use super::measure::{spacearm_mark_begin, spacearm_mark_end};
use super::plan::{Run, check_grid, load_paper_scene, print_plan_with};
use super::{FwError, MAX_STEPS};
use crate::core_planner::CorePlanner;
use crate::decimal::Decimal9;
use crate::protocol::{Algorithm, Preset};
use spacearm_core::reference::SmallPath;

/// The ground's data (generated; every real as its IEEE bits).
#[allow(missing_docs, clippy::unreadable_literal)]
mod ground {
    include!(concat!(env!("OUT_DIR"), "/arm_ground.rs"));
}

/// Live-point capacity of the board's arm table (the paper grid has 3,285).
pub const ARM_LIVE: usize = 4096;

/// The board's arm table: 40 B per live point (164 KB).
pub type ArmTable = ArmCosts<ARM_LIVE>;

/// Most obstacles the board places (the planner's capacity).
const OBSTACLES: usize = crate::capacity::SCENE_OBSTACLES;

/// The preset and seed of the arm plan (`host-sim plan scenes/paper.toml`'s defaults).
pub const PRESET: Preset = Preset::Paper;
/// The seed.
pub const SEED: u64 = super::SEEDS[0];

fn f(b: u64) -> f64 {
    f64::from_bits(b)
}

fn v3(b: &[u64; 3]) -> Vector3<f64> {
    Vector3::new(f(b[0]), f(b[1]), f(b[2]))
}

/// A row-major 3×3 matrix from the 9 bits at `b[at..]` (zero where `b` is short).
fn m3(b: &[u64], at: usize) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| f(b.get(at + 3 * i + j).copied().unwrap_or(0)))
}

fn v3_at(b: &[u64], at: usize) -> Vector3<f64> {
    Vector3::from_fn(|i, _| f(b.get(at + i).copied().unwrap_or(0)))
}

fn joints(b: &[u64; JOINTS]) -> JointVector<f64> {
    JointVector::from_fn(|i, _| f(b.get(i).copied().unwrap_or(0)))
}

/// The model as the ground validated it.
fn model() -> Result<Model<f64>, FwError> {
    let params = ModelParams {
        dh: ground::DH.map(|r| DhRow {
            alpha: f(r[0]),
            a: f(r[1]),
            d: f(r[2]),
            theta_offset: f(r[3]),
        }),
        base_to_joint1: Mount {
            position: v3_at(&ground::MOUNT, 0),
            rotation: m3(&ground::MOUNT, 3),
        },
        base: BaseInertia {
            mass: f(ground::BASE[0]),
            inertia: m3(&ground::BASE, 1),
        },
        links: ground::LINKS.map(|l| LinkInertia {
            mass: f(l[0]),
            com: v3_at(&l, 1),
            inertia: m3(&l, 4),
        }),
        tool: v3(&ground::TOOL),
        limits: ground::LIMITS.map(|l| JointLimit {
            lower: f(l[0]),
            upper: f(l[1]),
        }),
    };
    Model::new_checked(params).map_err(|_| FwError::ArmData("model"))
}

fn shapes() -> Result<ArmShapes<f64>, FwError> {
    let b = &ground::BASE_BOX;
    let base = BaseBox {
        center: v3_at(b, 0),
        half_extents: v3_at(b, 3),
    };
    let links = ground::CAPSULES.map(|c| LinkCapsule {
        from: v3_at(&c, 0),
        to: v3_at(&c, 3),
        radius: f(c[6]),
    });
    ArmShapes::new_checked(base, links).map_err(|_| FwError::ArmData("shapes"))
}

fn obstacles() -> Result<Vec<Obstacle<f64>, OBSTACLES>, FwError> {
    let mut out = Vec::new();
    for o in ground::OBSTACLES {
        let mut v: Vec<Vector3<f64>, 8> = Vec::new();
        for p in o.iter() {
            v.push(v3(p))
                .map_err(|_| FwError::ArmData("obstacle vertices"))?;
        }
        let ob = Obstacle::new_checked(&v).ok_or(FwError::ArmData("obstacle"))?;
        out.push(ob).map_err(|_| FwError::ArmData("obstacles"))?;
    }
    Ok(out)
}

fn placement() -> Result<Placement<f64>, FwError> {
    let p = &ground::PLACEMENT;
    Placement::new_checked(f(p[0]), v3_at(p, 1), m3(p, 4))
        .map_err(|_| FwError::ArmData("placement"))
}

/// Fills `table` from the received entries for the planner's grid: every live point of the
/// grid must have exactly one entry, in order (the table is the ground's for this grid).
#[inline(never)]
pub fn load_table(planner: &CorePlanner<Fixed>, table: &mut ArmTable) -> Result<(), FwError> {
    let grid = planner.grid();
    let bad = |_| FwError::ArmData("table");
    table.begin(grid, f(ground::WEIGHT_PER_RAD)).map_err(bad)?;
    let mut live = 0u32;
    let mut entries = ground::TABLE.iter();
    for g in 0..grid.stats().points {
        if !grid.is_live(g) {
            continue;
        }
        live += 1;
        let (eg, e) = entries.next().ok_or(FwError::ArmData("table too short"))?;
        if *eg != g {
            return Err(FwError::ArmData("table point order"));
        }
        let map: [f64; 9] =
            core::array::from_fn(|i| f64::from(f32::from_bits(e.get(i).copied().unwrap_or(0))));
        let cost = f64::from(f32::from_bits(e[9]));
        table.set(grid, g, map, cost).map_err(bad)?;
    }
    if entries.next().is_some() {
        return Err(FwError::ArmData("table too long"));
    }
    table.set_length_cap(f(ground::LENGTH_CAP)).map_err(bad)?;
    hprintln!(
        "ARMTABLE scene={} model={} live={} entries={} bytes={} length_cap={}",
        ground::SCENE,
        ground::MODEL,
        live,
        ground::TABLE.len(),
        core::mem::size_of_val(&ground::TABLE),
        Decimal9(f(ground::LENGTH_CAP))
    );
    Ok(())
}

/// Whether a recomputed entry has the received entry's bits (full `f64`, and the table's
/// `f32`).
fn same(e: &ArmPoint<f64>, c: &ground::Check, table: &[u32; 10]) -> bool {
    let q_ok = match e.q {
        Some(q) => c.1 && q.iter().zip(&c.2).all(|(a, b)| a.to_bits() == *b),
        None => !c.1,
    };
    let class = match e.class {
        PointClass::Unreachable => 0,
        PointClass::Penalised => 1,
        PointClass::Clear => 2,
    };
    let map_ok = e.map.iter().zip(&c.3).all(|(a, b)| a.to_bits() == *b);
    let f32_ok = e
        .map
        .iter()
        .chain([&e.cost])
        .zip(table)
        .all(|(a, b)| (*a as f32).to_bits() == *b);
    q_ok && map_ok && e.cost.to_bits() == c.4 && class == c.5 && f32_ok
}

/// Recomputes the start solution and the checked entries on the board with the core's own
/// functions, measured (one marker pair around all of it), and prints `ARMCHECK`. Returns
/// the number of mismatches (the test requires zero).
#[inline(never)]
pub fn check_entries(planner: &CorePlanner<Fixed>) -> Result<u32, FwError> {
    let grid = planner.grid();
    let model = model()?;
    let shapes = shapes()?;
    let obstacles = obstacles()?;
    let placement = placement()?;
    let scene = ArmScene::new_checked(&shapes, &obstacles, f(ground::REQUIRED))
        .map_err(|_| FwError::ArmData("arm scene"))?;
    let law = ArmLawConfig::<f64>::reference();
    let config = TrackerConfig::<f64>::reference();
    let weights = PointWeights {
        clearance_weight: f(ground::POINT_WEIGHTS[0]),
        band: f(ground::POINT_WEIGHTS[1]),
    };
    let world = |g: u32| {
        let w = grid.world(g);
        Vector3::new(w.x, w.y, w.z)
    };
    let base = BasePose::identity();
    let home = joints(&ground::HOME);
    spacearm_mark_begin();
    let first = placement.to_inertial(&world(grid.start()));
    let start = solve_initial(&model, &base, &home, &first, &InitialConfig::reference());
    spacearm_mark_end();
    let q_start = start.map_err(|_| FwError::ArmData("start solve"))?.q;
    let start_ok = q_start
        .iter()
        .zip(&ground::Q_START)
        .all(|(a, b)| a.to_bits() == *b);
    let points =
        ArmPoints::new_checked(&model, &placement, &scene, &law, &config, q_start, weights)
            .map_err(|_| FwError::ArmData("arm points"))?;
    let mut mismatches = u32::from(!start_ok);
    for c in &ground::CHECKS {
        let table = ground::TABLE
            .iter()
            .find(|t| t.0 == c.0)
            .map_or([0; 10], |t| t.1);
        spacearm_mark_begin();
        let e = points.at(&world(c.0));
        spacearm_mark_end();
        let ok = same(&e, c, &table);
        mismatches += u32::from(!ok);
        hprintln!(
            "ARMENTRY point={} cost={} bits={}",
            c.0,
            Decimal9(e.cost),
            if ok { "same" } else { "DIFFERENT" }
        );
    }
    hprintln!(
        "ARMCHECK start_solve={} entries={} mismatches={}",
        if start_ok { "same" } else { "DIFFERENT" },
        ground::CHECKS.len(),
        mismatches
    );
    Ok(mismatches)
}

/// The arm colony's run on the loaded paper grid (preset [`PRESET`], seed [`SEED`]),
/// measured, and its `PLAN … objective=arm` line.
#[inline(never)]
pub fn plan_arm(planner: &mut CorePlanner<Fixed>, table: &ArmTable) -> Result<(), FwError> {
    let config = ColonyConfig::for_algorithm(Algorithm::Improved, PRESET);
    let (grid, colony) = planner.grid_and_colony().map_err(FwError::Planner)?;
    spacearm_mark_begin();
    let result = run(grid, colony, &config, table);
    spacearm_mark_end();
    result?;
    let path: SmallPath = colony.best_path(grid).ok_or(FwError::PlanFailed(SEED))?;
    let run = Run {
        scene: ground::SCENE,
        seed: SEED,
        preset: PRESET,
        kernel: "fixed",
    };
    print_plan_with(
        &run,
        path.length(),
        path.hash(grid),
        path.points().len(),
        " objective=arm",
    );
    Ok(())
}

fn run(
    grid: &spacearm_core::reference::SmallGrid,
    colony: &mut crate::core_planner::ColonyOf<Fixed>,
    config: &ColonyConfig,
    table: &ArmTable,
) -> Result<(), FwError> {
    let colony_err = |e| FwError::Planner(crate::core_planner::PlanError::Colony(e));
    colony.start(grid, config, SEED).map_err(colony_err)?;
    for _ in 0..MAX_STEPS {
        if colony.step_arm(grid, table).map_err(colony_err)?.done {
            return Ok(());
        }
    }
    Err(FwError::StepLimit)
}

/// Loads the paper scene with the arm preset's grid.
pub fn load(planner: &mut CorePlanner<Fixed>) -> Result<(), FwError> {
    let h = PRESET.heuristic();
    load_paper_scene(planner, h).map_err(FwError::Planner)?;
    check_grid(planner, h)
}
