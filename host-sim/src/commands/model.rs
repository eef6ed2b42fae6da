//! `host-sim model`: prints the robot model (SPEC section 7 schema, modified DH, SI units).

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::{pretty, rows};
use crate::model_file::{LoadedModel, load_model};

/// Arguments of `host-sim model`.
#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Model file (default: models/srs7.toml of the repository, else the built-in copy).
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Output flags (`--quiet` is accepted for consistency: this command prints no progress).
    #[command(flatten)]
    pub common: crate::cli::CommonFlags,
}

/// The model as the JSON value of SPEC section 7 (plus `joint_limits`).
pub fn model_json(m: &LoadedModel) -> serde_json::Value {
    let p = m.model.params();
    let v3 = |v: &nalgebra::Vector3<f64>| vec![v.x, v.y, v.z];
    json!({
        "dh": p.dh.iter().map(|r| json!({
            "alpha": r.alpha, "a": r.a, "d": r.d, "theta_offset": r.theta_offset,
        })).collect::<Vec<_>>(),
        "base_to_joint1": {
            "position": v3(&p.base_to_joint1.position),
            "rotation": rows(&p.base_to_joint1.rotation),
        },
        "base": { "mass": p.base.mass, "inertia": rows(&p.base.inertia) },
        "links": p.links.iter().map(|l| json!({
            "mass": l.mass, "com": v3(&l.com), "inertia": rows(&l.inertia),
        })).collect::<Vec<_>>(),
        "tool": v3(&p.tool),
        "joint_limits": p.limits.iter().map(|l| json!({
            "lower": l.lower, "upper": l.upper,
        })).collect::<Vec<_>>(),
        "collision": collision_json(m),
    })
}

/// The collision shapes: the base box (base frame) and one capsule per link (link frame i).
pub fn collision_json(m: &LoadedModel) -> serde_json::Value {
    let v3 = |v: &nalgebra::Vector3<f64>| vec![v.x, v.y, v.z];
    let b = m.shapes.base();
    json!({
        "base": { "box": { "center": v3(&b.center), "half_extents": v3(&b.half_extents) } },
        "links": m.shapes.links().iter().map(|c| json!({
            "capsule": { "from": v3(&c.from), "to": v3(&c.to), "radius": c.radius },
        })).collect::<Vec<_>>(),
    })
}

fn model_text(m: &LoadedModel) -> String {
    let p = m.model.params();
    let mut s = format!("model {} ({})\n", m.name, m.source);
    s += "modified DH, T = RotX(alpha)·TransX(a)·RotZ(q + theta_offset)·TransZ(d):\n";
    s += "  i  alpha(deg)      a (m)      d (m)  offset(deg)  lower(deg)  upper(deg)\n";
    for (i, (r, l)) in p.dh.iter().zip(p.limits.iter()).enumerate() {
        s += &format!(
            "  {}  {:>10.3} {:>10.4} {:>10.4} {:>12.3} {:>11.2} {:>11.2}\n",
            i + 1,
            r.alpha.to_degrees(),
            r.a,
            r.d,
            r.theta_offset.to_degrees(),
            l.lower.to_degrees(),
            l.upper.to_degrees()
        );
    }
    let m0 = &p.base_to_joint1;
    s += &format!(
        "base_to_joint1: position [{:.4}, {:.4}, {:.4}] m, rotation\n{}\n",
        m0.position.x,
        m0.position.y,
        m0.position.z,
        pretty(&m0.rotation, "    ")
    );
    s += &format!(
        "base: mass {:.3} kg, inertia about CoM (kg·m²)\n{}\n",
        p.base.mass,
        pretty(&p.base.inertia, "    ")
    );
    s += "links (CoM and inertia in link frame i):\n";
    s += "  i   mass (kg)   com x    com y    com z      Ixx       Iyy       Izz\n";
    for (i, l) in p.links.iter().enumerate() {
        let d = l.inertia.diagonal();
        s += &format!(
            "  {}  {:>9.3} {:>8.4} {:>8.4} {:>8.4} {:>9.4} {:>9.4} {:>9.4}\n",
            i + 1,
            l.mass,
            l.com.x,
            l.com.y,
            l.com.z,
            d.x,
            d.y,
            d.z
        );
    }
    let b = m.shapes.base();
    s += &format!(
        "collision shapes:\n  base box (base frame): centre [{:.4}, {:.4}, {:.4}] m, half-extents [{:.4}, {:.4}, {:.4}] m\n",
        b.center.x, b.center.y, b.center.z, b.half_extents.x, b.half_extents.y, b.half_extents.z
    );
    s += "  i  capsule axis in link frame i: from (m)        to (m)              radius (m)\n";
    for (i, c) in m.shapes.links().iter().enumerate() {
        s += &format!(
            "  {}  [{:>7.4}, {:>7.4}, {:>7.4}]  [{:>7.4}, {:>7.4}, {:>7.4}]  {:.4}\n",
            i + 1,
            c.from.x,
            c.from.y,
            c.from.z,
            c.to.x,
            c.to.y,
            c.to.z,
            c.radius
        );
    }
    s += &format!(
        "tool (link frame 7): [{:.4}, {:.4}, {:.4}] m\ntotal mass: {:.3} kg",
        p.tool.x,
        p.tool.y,
        p.tool.z,
        m.model.total_mass()
    );
    s
}

/// Runs `host-sim model`: stdout text, or a one-line error.
pub fn run(args: &ModelArgs) -> Result<String, String> {
    let m = load_model(args.model.as_deref())?;
    if args.common.json {
        Ok(model_json(&m).to_string())
    } else {
        Ok(model_text(&m))
    }
}
