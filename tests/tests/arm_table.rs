//! The arm planner's table entries (`tracking::arm_table`, issue 13) against the test's own
//! kinematics and distances (`spacearm_tests::arm_ref`, `clearance_ref`): on sampled live
//! points of the paper scene, the configuration an entry holds puts the test's own tool
//! point on the grid point (placed by the test's own reading of `[workspace]`), stays inside
//! the joint limits, and the entry's cost is the documented clearance formula applied to the
//! test's own capsule-versus-hull clearance of that configuration.

use std::path::{Path, PathBuf};

use host_sim::armplan::costs::{arm_points, arm_points_weighted};
use host_sim::armplan::{ArmContext, ArmWeights, placed};
use host_sim::model_file::load_model_file;
use host_sim::planner::Prepared;
use host_sim::scene_file::SceneFile;
use nalgebra::{UnitQuaternion, Vector3};
use spacearm_core::grid::Heuristic;
use spacearm_core::tracking::{ArmPoints, PointClass, PointWeights, TrackerConfig};
use spacearm_tests::arm_ref::{ArmFile, SceneRef};
use spacearm_tests::clearance_ref::SegmentHull;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs `f` on the paper scene's grid, arm context (weights `w`) and per-point computation.
fn with_paper_points(
    w: ArmWeights,
    f: impl FnOnce(&Prepared, &ArmContext<'_>, &ArmPoints<'_, '_, f64>),
) {
    let file = SceneFile::load(&root().join("scenes/paper.toml")).expect("paper scene");
    let workspace = file.workspace.expect("[workspace]");
    let p = Prepared::new(file, Heuristic::Ratio).expect("grid");
    let model = load_model_file(&root().join("models/srs7.toml")).expect("model");
    let (placement, obstacles) = placed(&p.file, &workspace).expect("placement");
    let config = TrackerConfig::<f64>::reference();
    let ctx = ArmContext::new(
        &p,
        &model.model,
        &model.shapes,
        placement,
        &obstacles,
        config,
        1.0,
        w,
    )
    .expect("context");
    let points = arm_points(&ctx).expect("points");
    f(&p, &ctx, &points);
}

#[test]
fn paper_table_entries_match_an_independent_recomputation() {
    let w = ArmWeights::DEFAULT;
    with_paper_points(w, |p, ctx, points| check_entries(p, ctx, points, w));
}

fn check_entries(
    p: &Prepared,
    ctx: &ArmContext<'_>,
    points: &ArmPoints<'_, '_, f64>,
    w: ArmWeights,
) {
    let scene_path = root().join("scenes/paper.toml");
    let model_path = root().join("models/srs7.toml");
    // The test's own arm, obstacles and placement.
    let arm = ArmFile::load(&model_path);
    let sref = SceneRef::load(&scene_path);
    let hulls: Vec<SegmentHull> = sref.obstacles.iter().map(|o| SegmentHull::new(o)).collect();
    let text = std::fs::read_to_string(&scene_path).expect("scene text");
    let t: toml::Table = text.parse().expect("toml");
    let ws = t["workspace"].as_table().expect("[workspace]");
    let num = |v: &toml::Value| v.as_float().expect("number");
    let scale = num(&ws["scale"]);
    let v3 = |v: &toml::Value| {
        let a = v.as_array().expect("array");
        Vector3::new(num(&a[0]), num(&a[1]), num(&a[2]))
    };
    let origin = v3(&ws["origin"]);
    let rows = ws["rotation"].as_array().expect("rotation");
    let rot = nalgebra::Matrix3::from_rows(&[
        v3(&rows[0]).transpose(),
        v3(&rows[1]).transpose(),
        v3(&rows[2]).transpose(),
    ]);
    let lim = ctx.model.params().limits;

    let (mut checked, mut penalised, mut clear) = (0, 0, 0);
    let live: Vec<u32> = (0..p.stats.points).filter(|&g| p.grid.is_live(g)).collect();
    assert!(live.len() > 3000, "{} live points", live.len());
    for &g in live.iter().step_by(41) {
        let s = p.grid.world(g);
        let e = points.at(&Vector3::new(s.x, s.y, s.z));
        // The paper grid is within reach everywhere (docs/armplan.md: 0 unreachable points).
        assert_ne!(e.class, PointClass::Unreachable, "point {g}");
        let q = e.q.expect("a configuration");
        let qa: [f64; 7] = std::array::from_fn(|i| q[i]);
        for (i, (x, l)) in qa.iter().zip(lim.iter()).enumerate() {
            assert!(
                *x >= l.lower && *x <= l.upper,
                "point {g} joint {}: {x}",
                i + 1
            );
        }
        let f = arm.frames(&Vector3::zeros(), &UnitQuaternion::identity(), &qa);
        let target = origin + rot * Vector3::new(s.x, s.y, s.z) * scale;
        let miss = (arm.tool_point(&f) - target).norm();
        assert!(
            miss < 1e-8,
            "point {g}: tool {miss:e} m from the grid point"
        );
        let mut clr = f64::INFINITY;
        for h in &hulls {
            for c in arm.capsules(&f) {
                clr = clr.min(h.capsule_clearance(&c.a, &c.b, c.r));
            }
            clr = clr.min(h.points_distance_lower(&arm.base_corners(&f)));
        }
        let deficit = ((sref.clearance + w.band_m - clr) / w.band_m).clamp(0.0, 2.0);
        let want = w.clearance_weight * deficit;
        assert!(
            (e.cost - want).abs() < 1e-7,
            "point {g}: cost {} against {want} (clearance {clr} m)",
            e.cost
        );
        match e.class {
            PointClass::Penalised => penalised += 1,
            _ => clear += 1,
        }
        assert_eq!(e.class == PointClass::Penalised, want > 0.0, "point {g}");
        assert!(e.map.iter().all(|m| m.is_finite()), "point {g}");
        checked += 1;
    }
    // Both kinds of points were sampled (so the formula was checked on both sides).
    assert!(
        checked >= 75 && penalised > 5 && clear > 5,
        "{checked} {penalised} {clear}"
    );
}

#[test]
fn a_point_beyond_reach_is_charged_as_unreachable() {
    let w = ArmWeights {
        clearance_weight: 1.5,
        ..ArmWeights::DEFAULT
    };
    with_paper_points(w, |_, ctx, points| {
        // 200 scene units = 10 m from the workspace: far beyond the 3 m arm.
        let e = points.at(&Vector3::new(200.0, 0.0, 0.0));
        assert_eq!(e.class, PointClass::Unreachable);
        assert_eq!(e.q, None);
        assert_eq!(e.map, [0.0; 9]);
        assert_eq!(e.cost, 1.5 * 4.0);
        // Bad weights are refused at construction.
        for (cw, band) in [
            (1.0, 0.0),
            (-1.0, 0.05),
            (f64::NAN, 0.05),
            (1.0, f64::INFINITY),
        ] {
            let bad = PointWeights {
                clearance_weight: cw,
                band,
            };
            assert!(arm_points_weighted(ctx, bad).is_err(), "{cw} {band}");
        }
    });
}
