//! `SPACEARM_FW_SCENES`: extra scenes compiled into the QEMU images (issue 17).
//!
//! The variable holds colon-separated scene TOML paths (relative to the workspace root or
//! absolute). Each scene is checked here against the core's small preset, with the core's
//! own types (`SmallScene`, `SmallGrid`: the capacities the firmware takes), so that a scene
//! that does not fit is a build error naming the capacity it exceeds, and written to
//! `$OUT_DIR/extra_scenes.rs` as exact `f64` numbers (no `f32` wire narrowing: the scene is
//! the file's, bit for bit). Unset or empty: no extra scene, the images as before.
//!
//! Only what the firmware plans is accepted: the `[grid]`, static `[[obstacle]]` vertex
//! lists and `[aco]`'s `preset` and `seed` (default `robust` and 1, as `host-sim`'s loader);
//! a colony override, a moving obstacle or an unknown `[grid]` key is refused, since the
//! target would plan a different problem than `host-sim plan` of the same file. Tables the
//! length planner does not read (`[workspace]`, `[objective]`) are ignored.

use spacearm_core::frame::Frame;
use spacearm_core::params::{Choice, MainAxis, Preset, SceneParams};
use spacearm_core::reference::{
    SMALL_LIVE, SMALL_MOVES, SMALL_OBSTACLES, SMALL_POINTS, SMALL_VERTICES, SmallGrid, SmallScene,
};
use spacearm_core::scene::SceneError;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// The environment variable.
pub const VAR: &str = "SPACEARM_FW_SCENES";

/// One checked scene.
struct Extra {
    name: String,
    preset: Preset,
    seed: u64,
    params: SceneParams,
    obstacles: Vec<Vec<[f64; 3]>>,
}

/// Reads every scene of `list` (colon-separated, relative to `root`) and returns the
/// generated Rust source, or the first error (`path: why`).
pub fn generate(list: &str, root: &Path) -> Result<(String, Vec<PathBuf>), String> {
    let mut scenes = Vec::new();
    let mut paths = Vec::new();
    for p in list.split(':').filter(|p| !p.is_empty()) {
        let path = root.join(p);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("{VAR}: {}: {e}", path.display()))?;
        let scene = parse(&text).map_err(|e| format!("{VAR}: {}: {e}", path.display()))?;
        check(&scene).map_err(|e| format!("{VAR}: {}: {e}", path.display()))?;
        scenes.push(scene);
        paths.push(path);
    }
    Ok((emit(&scenes), paths))
}

fn table<'a>(t: &'a Table, key: &str) -> Result<&'a Table, String> {
    t.get(key)
        .and_then(Value::as_table)
        .ok_or_else(|| format!("`{key}` must be a table"))
}

fn number(v: &Value, what: &str) -> Result<f64, String> {
    match v {
        Value::Float(f) => Ok(*f),
        // Integers the file writes are exact in f64 below 2^53; TOML's are i64.
        Value::Integer(i) if i.unsigned_abs() <= 1 << 53 => Ok(*i as f64),
        _ => Err(format!("{what} must be a number")),
    }
}

fn triple(v: Option<&Value>, what: &str) -> Result<[f64; 3], String> {
    let a = v
        .and_then(Value::as_array)
        .filter(|a| a.len() == 3)
        .ok_or_else(|| format!("{what} must be 3 numbers"))?;
    Ok([
        number(&a[0], what)?,
        number(&a[1], what)?,
        number(&a[2], what)?,
    ])
}

/// Fails on a key of `t` not in `known`.
fn only(t: &Table, known: &[&str], what: &str) -> Result<(), String> {
    match t.keys().find(|k| !known.contains(&k.as_str())) {
        Some(k) => Err(format!(
            "{what}.{k}: not planned on the target (it reads {})",
            known.join(", ")
        )),
        None => Ok(()),
    }
}

fn parse(text: &str) -> Result<Extra, String> {
    let file: Table = toml::from_str(text).map_err(|e| e.message().trim().to_string())?;
    let name = file
        .get("name")
        .and_then(Value::as_str)
        .ok_or("`name` must be a string")?
        .to_string();
    if name.is_empty() || !name.bytes().all(|b| b.is_ascii_graphic()) {
        return Err(format!(
            "name {name:?}: printable ASCII without spaces only (it is printed in PLAN lines)"
        ));
    }
    for moving in ["motion", "replan"] {
        if file.contains_key(moving) {
            return Err(format!(
                "[{moving}]: moving obstacles are not planned by these images"
            ));
        }
    }
    let g = table(&file, "grid")?;
    only(
        g,
        &[
            "main_axis",
            "bounds",
            "spacing",
            "window",
            "clearance",
            "start",
            "goal",
        ],
        "grid",
    )?;
    let axis = g.get("main_axis").and_then(Value::as_str).unwrap_or("");
    let main_axis = MainAxis::from_name(axis).ok_or_else(|| format!("grid.main_axis {axis:?}"))?;
    let bounds = table(g, "bounds")?;
    let window = g
        .get("window")
        .and_then(Value::as_array)
        .filter(|a| a.len() == 2)
        .and_then(|a| {
            let w = |v: &Value| v.as_integer().and_then(|i| u16::try_from(i).ok());
            Some([w(&a[0])?, w(&a[1])?])
        })
        .ok_or("grid.window must be 2 integers")?;
    let params = SceneParams {
        main_axis,
        bounds_min: triple(bounds.get("min"), "grid.bounds.min")?,
        bounds_max: triple(bounds.get("max"), "grid.bounds.max")?,
        spacing: triple(g.get("spacing"), "grid.spacing")?,
        window,
        clearance: number(
            g.get("clearance").ok_or("grid.clearance missing")?,
            "grid.clearance",
        )?,
        start: triple(g.get("start"), "grid.start")?,
        goal: triple(g.get("goal"), "grid.goal")?,
    };
    let mut obstacles = Vec::new();
    let list = match file.get("obstacle") {
        None => &Vec::new(),
        Some(v) => v
            .as_array()
            .ok_or("[[obstacle]] must be an array of tables")?,
    };
    for (i, o) in list.iter().enumerate() {
        let o = o
            .as_table()
            .ok_or("[[obstacle]] must be an array of tables")?;
        only(o, &["vertices"], &format!("obstacle {i}"))?;
        let vs = o
            .get("vertices")
            .and_then(Value::as_array)
            .ok_or_else(|| format!("obstacle {i}: vertices must be an array"))?;
        let vs: Result<Vec<_>, _> = vs
            .iter()
            .map(|v| triple(Some(v), &format!("obstacle {i}: a vertex")))
            .collect();
        obstacles.push(vs?);
    }
    let empty = Table::new();
    let aco = match file.get("aco") {
        None => &empty,
        Some(_) => table(&file, "aco")?,
    };
    only(aco, &["preset", "seed"], "aco")?;
    let preset = match aco.get("preset") {
        None => Preset::default(),
        Some(v) => {
            let p = v.as_str().unwrap_or("");
            Preset::from_name(p).ok_or_else(|| format!("aco.preset {p:?}"))?
        }
    };
    let seed = match aco.get("seed") {
        None => 1,
        Some(v) => v
            .as_integer()
            .and_then(|i| u64::try_from(i).ok())
            .ok_or("aco.seed must be a non-negative integer")?,
    };
    Ok(Extra {
        name,
        preset,
        seed,
        params,
        obstacles,
    })
}

/// The scene against the small preset's capacities, with the core's types: the error names
/// the capacity exceeded.
fn check(s: &Extra) -> Result<(), String> {
    if s.obstacles.len() > SMALL_OBSTACLES {
        return Err(format!(
            "{} obstacles exceed the firmware's capacity of {SMALL_OBSTACLES} (SMALL_OBSTACLES)",
            s.obstacles.len()
        ));
    }
    if let Some((i, o)) = s
        .obstacles
        .iter()
        .enumerate()
        .find(|(_, o)| o.len() > SMALL_VERTICES)
    {
        return Err(format!(
            "obstacle {i}: {} vertices exceed the firmware's capacity of {SMALL_VERTICES} (SMALL_VERTICES)",
            o.len()
        ));
    }
    let refs: Vec<&[[f64; 3]]> = s.obstacles.iter().map(Vec::as_slice).collect();
    let scene = SmallScene::new_checked(s.params, &refs).map_err(|e| match e {
        SceneError::Obstacle(i, h) => format!("obstacle {i}: {h}"),
        e => format!("{e}"),
    })?;
    let frame = Frame::new(scene.params()).map_err(|e| format!("{e}"))?;
    let points = frame.len() as usize;
    if points > SMALL_POINTS {
        return Err(format!(
            "{points} grid points exceed the firmware's capacity of {SMALL_POINTS} (SMALL_POINTS)"
        ));
    }
    let moves = frame.dims()[0] as usize - 1;
    if moves > SMALL_MOVES {
        return Err(format!(
            "{} planes ({moves} moves per path) exceed the firmware's capacity of {SMALL_MOVES} moves (SMALL_MOVES)",
            moves + 1
        ));
    }
    let mut grid = Box::new(SmallGrid::new());
    let stats = grid
        .build(&scene, s.preset.heuristic())
        .map_err(|e| format!("{e} (SmallGrid: {SMALL_POINTS} points, {SMALL_LIVE} live points (SMALL_LIVE), {} window offsets)", SmallGrid::MAX_OFFSETS))?;
    if !stats.reachable {
        return Err("the goal is not reachable on the grid".to_string());
    }
    Ok(())
}

fn emit(scenes: &[Extra]) -> String {
    let t = |v: &[f64; 3]| format!("[{:?}, {:?}, {:?}]", v[0], v[1], v[2]);
    let mut out = String::from(
        "// Generated by build.rs from SPACEARM_FW_SCENES (build/scenes.rs). Do not edit.\n\
         /// The scenes of `SPACEARM_FW_SCENES`, in its order.\n\
         pub const EXTRA_SCENES: &[ExtraScene] = &[\n",
    );
    for s in scenes {
        let p = &s.params;
        let _ = writeln!(
            out,
            "    ExtraScene {{\n        name: {:?},\n        preset: spacearm_core::params::Preset::{:?},\n        seed: {},\n        \
             params: spacearm_core::params::SceneParams {{\n            main_axis: spacearm_core::params::MainAxis::{:?},\n            bounds_min: {},\n            \
             bounds_max: {},\n            spacing: {},\n            window: [{}, {}],\n            clearance: {:?},\n            \
             start: {},\n            goal: {},\n        }},\n        obstacles: &[",
            s.name,
            s.preset,
            s.seed,
            p.main_axis,
            t(&p.bounds_min),
            t(&p.bounds_max),
            t(&p.spacing),
            p.window[0],
            p.window[1],
            p.clearance,
            t(&p.start),
            t(&p.goal),
        );
        for o in &s.obstacles {
            let vs: Vec<String> = o.iter().map(t).collect();
            let _ = writeln!(out, "            &[{}],", vs.join(", "));
        }
        out += "        ],\n    },\n";
    }
    out += "];\n";
    out
}
