//! Reading and recomputing a tracking run (issues 13–14): the CSV rows of `host-sim track`,
//! every row rechecked with the independent model of [`crate::arm_ref`], and the real binary
//! built for the tests.

use std::path::Path;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::arm_ref::{ArmFile, SceneRef};

/// One row of `host-sim track --csv` (the columns SPEC §7 fixes).
#[derive(Clone, Copy, Debug)]
pub struct Row {
    /// Time (s).
    pub t: f64,
    /// Joint angles.
    pub q: [f64; 7],
    /// Joint rates.
    pub qdot: [f64; 7],
    /// Base CoM.
    pub base: Vector3<f64>,
    /// Base attitude.
    pub quat: UnitQuaternion<f64>,
    /// End-effector (as the tracker computed it).
    pub ee: Vector3<f64>,
    /// Reference point.
    pub reference: Vector3<f64>,
}

/// Parses the CSV text; the header must start with the fixed columns.
pub fn read_csv(text: &str) -> Vec<Row> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header[0], "t");
    assert_eq!(header[1], "q1");
    assert_eq!(header[15], "base_x");
    assert_eq!(header[25], "ref_x");
    lines
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .take(28)
                .map(|x| x.parse().expect("number"))
                .collect();
            Row {
                t: v[0],
                q: std::array::from_fn(|i| v[1 + i]),
                qdot: std::array::from_fn(|i| v[8 + i]),
                base: Vector3::new(v[15], v[16], v[17]),
                quat: UnitQuaternion::from_quaternion(Quaternion::new(v[18], v[19], v[20], v[21])),
                ee: Vector3::new(v[22], v[23], v[24]),
                reference: Vector3::new(v[25], v[26], v[27]),
            }
        })
        .collect()
}

/// What [`check_run`] recomputed from a tracking CSV.
#[derive(Clone, Copy, Debug)]
pub struct RunCheck {
    /// Rows checked.
    pub rows: usize,
    /// Smallest clearance of any link capsule or of the base box from any obstacle (m; the
    /// base's is a lower bound), its body (0 base, 1..=7 links), obstacle (1-based) and time.
    pub min_clearance: (f64, usize, usize, f64),
    /// Largest distance of the independently computed tool point from the CSV's reference.
    pub max_tracking_error: f64,
    /// Largest distance of the independent tool point from the CSV's `ee` columns.
    pub max_fk_disagreement: f64,
    /// Largest angle between the CSV's base attitude and the independent integration of the
    /// base from the previous row's state and joint rates (rad).
    pub max_attitude_step_error: f64,
    /// The same for the base position (m).
    pub max_position_step_error: f64,
    /// Base rotation from the first row to the state after the last row's period, integrated
    /// independently over the whole run from the first row (deg).
    pub integrated_drift_deg: f64,
    /// Largest system CoM displacement from the first row (m).
    pub com_drift: f64,
    /// Length of the polyline through the rows' reference points (m): the path followed,
    /// from below (a corner between two samples is cut by at most one sample's step).
    pub reference_length: f64,
    /// Angle between the first and the last row's base attitude (deg).
    pub csv_drift_deg: f64,
}

/// Recomputes a tracking run: every row's link capsules and base box from its joint angles
/// and base pose with [`ArmFile::frames`], their clearance from `scene`'s obstacles by
/// [`crate::clearance_ref`], the tool point against the reference, and the base motion by
/// integrating the CSV's joint rates with this module's momentum model (`substeps` RK4 steps
/// per period, period `dt`): from every row to the next (the step errors), and with
/// `whole_run` also from the first row alone over the whole run (the drift).
pub fn check_run(
    arm: &ArmFile,
    scene: &SceneRef,
    rows: &[Row],
    dt: f64,
    substeps: usize,
    whole_run: bool,
) -> RunCheck {
    use crate::clearance_ref::SegmentHull;
    let hulls: Vec<SegmentHull> = scene
        .obstacles
        .iter()
        .map(|o| SegmentHull::new(o))
        .collect();
    let mut out = RunCheck {
        rows: rows.len(),
        min_clearance: (f64::INFINITY, 0, 0, 0.0),
        max_tracking_error: 0.0,
        max_fk_disagreement: 0.0,
        max_attitude_step_error: 0.0,
        max_position_step_error: 0.0,
        integrated_drift_deg: 0.0,
        com_drift: 0.0,
        reference_length: 0.0,
        csv_drift_deg: 0.0,
    };
    let first = rows.first().expect("rows");
    let com0 = arm.system_com(&arm.frames(&first.base, &first.quat, &first.q));
    // The whole run integrated from the first row only.
    let (mut rb, mut qb) = (first.base, first.quat);
    for (k, row) in rows.iter().enumerate() {
        let f = arm.frames(&row.base, &row.quat, &row.q);
        assert!(f.consistent(), "frame derivation");
        let tool = arm.tool_point(&f);
        out.max_tracking_error = out.max_tracking_error.max((tool - row.reference).norm());
        out.max_fk_disagreement = out.max_fk_disagreement.max((tool - row.ee).norm());
        out.com_drift = out.com_drift.max((arm.system_com(&f) - com0).norm());
        let near = scene.clearance + 0.02;
        for (o, h) in hulls.iter().enumerate() {
            for (i, c) in arm.capsules(&f).iter().enumerate() {
                if h.far_enough(&c.a, &c.b, c.r + near) {
                    continue;
                }
                let d = h.capsule_clearance(&c.a, &c.b, c.r);
                if d < out.min_clearance.0 {
                    out.min_clearance = (d, i + 1, o + 1, row.t);
                }
            }
            let d = h.points_distance_lower(&arm.base_corners(&f));
            if d < out.min_clearance.0 {
                out.min_clearance = (d, 0, o + 1, row.t);
            }
        }
        if let Some(next) = rows.get(k + 1) {
            out.reference_length += (next.reference - row.reference).norm();
            out.csv_drift_deg = next.quat.angle_to(&first.quat).to_degrees();
            let (r1, q1) =
                arm.integrate_period(&row.q, &row.qdot, row.base, row.quat, dt, substeps);
            out.max_attitude_step_error = out.max_attitude_step_error.max(q1.angle_to(&next.quat));
            out.max_position_step_error = out.max_position_step_error.max((r1 - next.base).norm());
        }
        if whole_run {
            let (r2, q2) = arm.integrate_period(&row.q, &row.qdot, rb, qb, dt, substeps);
            rb = r2;
            qb = q2;
        }
    }
    out.integrated_drift_deg = qb.angle_to(&first.quat).to_degrees();
    out
}

/// The `host-sim` binary of this checkout, built once per test process with the dev profile
/// (`cargo build -p host-sim`), so that a test never runs a stale binary.
pub fn host_sim() -> &'static Path {
    static BIN: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    BIN.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map_or_else(|| root.join("target"), |d| root.join(d));
        let status =
            std::process::Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
                .args(["build", "-q", "-p", "host-sim"])
                .current_dir(&root)
                .env("CARGO_TARGET_DIR", &target)
                .status()
                .expect("run cargo");
        assert!(status.success(), "cargo build -p host-sim failed");
        target
            .join("debug")
            .join(format!("host-sim{}", std::env::consts::EXE_SUFFIX))
    })
}

/// The shortest grid path of `raw` (scene units) by the independent checker's own plane
/// sweep over its own graph ([`crate::Checker::graph`]); both readings of ambiguous moves
/// must agree.
pub fn independent_shortest(raw: &crate::RawScene) -> f64 {
    let answer = crate::Checker::new(raw).expect("checker").graph().answer();
    assert!(answer.is_certain(), "{answer:?}");
    answer.strict.expect("goal reachable")
}

/// Issue 14's length target: the path followed (the CSV's reference polyline, and the
/// tracker's `path_length_m`, which must agree to 1 mm) at most `bound` × the shortest path
/// `shortest_m` (m). Returns the ratio.
pub fn check_length_bound(check: &RunCheck, reported_m: f64, shortest_m: f64, bound: f64) -> f64 {
    assert!(
        (check.reference_length - reported_m).abs() <= 1e-3,
        "reference polyline {} m vs reported {reported_m} m",
        check.reference_length
    );
    let ratio = reported_m.max(check.reference_length) / shortest_m;
    assert!(
        ratio <= bound + 1e-9,
        "path {reported_m} m is {ratio:.4} x the shortest {shortest_m} m (bound {bound})"
    );
    ratio
}
