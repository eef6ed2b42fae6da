//! The arm table as the ground sends it to the board (issue 13, "On the target"): every
//! live point's entry of the core's [`ArmPoints::at`], the length cap, and the numbers the
//! board needs to recompute entries itself (the validated model, shapes, placement, placed
//! obstacles, the home pose and the start solution).
//!
//! In flight this would be an uplink; here `firmware-example/build.rs` (feature `arm`) writes
//! [`GroundArm::rust_source`] into the image at build time. Every number is emitted as its
//! IEEE bits, so the board receives exactly the ground's values; the conversions (degrees,
//! the DH convention, the placement of the obstacles) happen once, here, in the loader the
//! host uses (`model_file`, `scene_file`): the board gets their results, not a copy of them.
//! The board recomputes a few entries with the same core function and compares the bits
//! (docs/armplan.md).

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use spacearm_core::kinematics::JointVector;
use spacearm_core::tracking::{ArmPoint, PointClass};

use super::{costs::live_entries, placed, report::plan_context, shortest_paths};
use crate::error::CliError;
use crate::model_file::{LoadedModel, load_model};
use crate::planner::Prepared;
use crate::scene_file::{SceneFile, Workspace};
use crate::tracking::home_pose;

/// Live points whose full `f64` entry is sent for the board to recompute (the start, the
/// goal and this many more spread over the live points by rank).
pub const SPREAD_CHECKS: usize = 4;

/// Everything the board receives for the arm objective on one scene.
pub struct GroundArm {
    /// Scene name.
    pub scene: String,
    /// The validated model.
    pub model: LoadedModel,
    /// The placement of the scene in the inertial frame: scale, origin, rotation.
    pub placement: (f64, Vector3<f64>, Matrix3<f64>),
    /// The placed obstacles' vertices (inertial, m).
    pub obstacles: Vec<Vec<Vector3<f64>>>,
    /// The clearance every body keeps (m).
    pub required: f64,
    /// The home pose the start is solved from.
    pub home: JointVector<f64>,
    /// The start's nearest solution (the branch of every entry).
    pub q_start: JointVector<f64>,
    /// `clearance_weight`, `band` of the point costs.
    pub point_weights: (f64, f64),
    /// Scene units per radian of composed base rotation.
    pub weight_per_rad: f64,
    /// The colony's length cap (scene units): the bound × the grid optimum.
    pub length_cap: f64,
    /// Every live point and its entry, by point index (= by rank).
    pub entries: Vec<(u32, ArmPoint<f64>)>,
    /// Indices into `entries` of the points the board recomputes.
    pub checks: Vec<usize>,
}

impl GroundArm {
    /// The ground's data for the scene file `scene` with the model at `model` (default:
    /// `models/srs7.toml`), on the grid of the scene's own preset (as `host-sim plan`).
    pub fn for_scene(scene: &Path, model: Option<&Path>) -> Result<GroundArm, CliError> {
        let file = SceneFile::load(scene)?;
        let heuristic = file.preset.heuristic();
        let model = load_model(model).map_err(CliError::input)?;
        let p = Prepared::new(file, heuristic)?;
        Self::of(&p, model)
    }

    /// The ground's data for `p` (module docs).
    pub fn of(p: &Prepared, model: LoadedModel) -> Result<GroundArm, CliError> {
        let file = &p.file;
        let workspace = file.workspace.unwrap_or(Workspace::PAPER);
        let (placement, obstacles) = placed(file, &workspace)?;
        let ctx = plan_context(p, &model, placement, &obstacles)?;
        let entries = live_entries(&ctx, p)?;
        let (_, shortest_length) = shortest_paths(p, ctx.weights.length_bound, 1)?;
        let n = entries.len();
        let (start, goal) = (p.grid.start(), p.grid.goal());
        let mut checks: Vec<usize> = entries
            .iter()
            .position(|e| e.0 == start)
            .into_iter()
            .chain(entries.iter().position(|e| e.0 == goal))
            .chain((1..=SPREAD_CHECKS).map(|k| k * (n - 1) / (SPREAD_CHECKS + 1)))
            .collect();
        checks.dedup();
        let w = &ctx.weights;
        let ground = GroundArm {
            scene: file.name.clone(),
            placement: (
                ctx.placement.scale(),
                ctx.placement.origin(),
                ctx.placement.rotation(),
            ),
            obstacles: obstacles.iter().map(|o| o.vertices().to_vec()).collect(),
            required: ctx.required,
            home: home_pose(),
            q_start: ctx.q_start,
            point_weights: (w.clearance_weight, w.band_m),
            weight_per_rad: w.attitude_per_deg * 180.0 / std::f64::consts::PI,
            length_cap: w.length_bound * shortest_length,
            entries,
            checks,
            model,
        };
        Ok(ground)
    }

    /// The data as Rust constants of primitive types (every real as its IEEE bits), for
    /// `include!` by the firmware's `arm` module.
    pub fn rust_source(&self) -> String {
        let mut s = String::new();
        let m = self.model.model.params();
        let sh = &self.model.shapes;
        let _ = writeln!(
            s,
            "// Generated by host-sim's armplan::ground; do not edit."
        );
        let _ = writeln!(s, "pub const SCENE: &str = {:?};", self.scene);
        let _ = writeln!(s, "pub const MODEL: &str = {:?};", self.model.name);
        let dh = m.dh.map(|r| [r.alpha, r.a, r.d, r.theta_offset]);
        konst(&mut s, "DH", "[[u64; 4]; 7]", &list(&dh, |r| bits(r)));
        let mount = [
            m.base_to_joint1.position.as_slice(),
            m.base_to_joint1.rotation.transpose().as_slice(),
        ]
        .concat();
        konst(&mut s, "MOUNT", "[u64; 12]", &bits(&mount));
        let base = [&[m.base.mass][..], m.base.inertia.transpose().as_slice()].concat();
        konst(&mut s, "BASE", "[u64; 10]", &bits(&base));
        let links = m.links.map(|l| {
            [
                &[l.mass][..],
                l.com.as_slice(),
                l.inertia.transpose().as_slice(),
            ]
            .concat()
        });
        konst(
            &mut s,
            "LINKS",
            "[[u64; 13]; 7]",
            &list(&links, |l| bits(l)),
        );
        konst(&mut s, "TOOL", "[u64; 3]", &bits(m.tool.as_slice()));
        let limits = m.limits.map(|l| [l.lower, l.upper]);
        konst(
            &mut s,
            "LIMITS",
            "[[u64; 2]; 7]",
            &list(&limits, |l| bits(l)),
        );
        let b = sh.base();
        let base_box = [b.center.as_slice(), b.half_extents.as_slice()].concat();
        konst(&mut s, "BASE_BOX", "[u64; 6]", &bits(&base_box));
        let caps = sh
            .links()
            .map(|c| [c.from.as_slice(), c.to.as_slice(), &[c.radius]].concat());
        konst(
            &mut s,
            "CAPSULES",
            "[[u64; 7]; 7]",
            &list(&caps, |c| bits(c)),
        );
        let (scale, origin, rot) = &self.placement;
        let place = [&[*scale][..], origin.as_slice(), rot.transpose().as_slice()].concat();
        konst(&mut s, "PLACEMENT", "[u64; 13]", &bits(&place));
        let obstacles: Vec<String> = self
            .obstacles
            .iter()
            .map(|o| format!("&{}", list(o, |v| bits(v.as_slice()))))
            .collect();
        konst(
            &mut s,
            "OBSTACLES",
            "&[&[[u64; 3]]]",
            &format!("&[{}]", obstacles.join(", ")),
        );
        konst(&mut s, "REQUIRED", "u64", &bit(self.required));
        konst(&mut s, "HOME", "[u64; 7]", &bits(self.home.as_slice()));
        konst(
            &mut s,
            "Q_START",
            "[u64; 7]",
            &bits(self.q_start.as_slice()),
        );
        let (cw, band) = self.point_weights;
        konst(&mut s, "POINT_WEIGHTS", "[u64; 2]", &bits(&[cw, band]));
        konst(&mut s, "WEIGHT_PER_RAD", "u64", &bit(self.weight_per_rad));
        konst(&mut s, "LENGTH_CAP", "u64", &bit(self.length_cap));
        // The table: point index, then the entry as the colony stores it (f32 bits).
        let table = list(&self.entries, |(g, e)| {
            let f: Vec<u32> = e
                .map
                .iter()
                .chain([&e.cost])
                .map(|&v| (v as f32).to_bits())
                .collect();
            format!("({g}, {})", list(&f, |v| format!("{v:#x}")))
        });
        let n = self.entries.len();
        let _ = writeln!(s, "pub static TABLE: [(u32, [u32; 10]); {n}] = {table};");
        // The checked entries in full: point, solved (0/1), q, map, cost, class.
        let checks = list(&self.checks, |&i| {
            let (g, e) = self
                .entries
                .get(i)
                .map_or((0, None), |(g, e)| (*g, Some(e)));
            let e = e.copied().unwrap_or(ArmPoint {
                q: None,
                map: [0.0; 9],
                cost: 0.0,
                class: PointClass::Unreachable,
            });
            let q = e.q.map_or([0.0; 7], |q| std::array::from_fn(|k| q[k]));
            let class = match e.class {
                PointClass::Unreachable => 0,
                PointClass::Penalised => 1,
                PointClass::Clear => 2,
            };
            format!(
                "({g}, {}, {}, {}, {}, {class})",
                e.q.is_some(),
                bits(&q),
                bits(&e.map),
                bit(e.cost)
            )
        });
        let k = self.checks.len();
        let _ = writeln!(
            s,
            "pub type Check = (u32, bool, [u64; 7], [u64; 9], u64, u8);\n\
             pub static CHECKS: [Check; {k}] = {checks};"
        );
        s
    }
}

fn konst(s: &mut String, name: &str, ty: &str, value: &str) {
    let _ = writeln!(s, "pub const {name}: {ty} = {value};");
}

fn bit(x: f64) -> String {
    format!("{:#x}", x.to_bits())
}

fn bits(xs: &[f64]) -> String {
    list(xs, |&x| bit(x))
}

fn list<T>(xs: &[T], f: impl Fn(&T) -> String) -> String {
    let items: Vec<String> = xs.iter().map(f).collect();
    format!("[{}]", items.join(", "))
}
