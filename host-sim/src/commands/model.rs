//! `host-sim model`: prints the robot model (SPEC section 7 schema, modified DH, SI units).

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use super::{pretty, rows, v3};
use crate::error::CliError;
use crate::model_file::{LoadedModel, load_model};
use crate::output::{Finished, Report};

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

/// The report of `model`: the robot model in the schema of SPEC §7 (plus `joint_limits`).
#[derive(Clone, Debug, Serialize)]
pub struct ModelReport {
    /// Modified-DH rows, joint 1 first.
    pub dh: Vec<DhJson>,
    /// Pose of arm frame 0 in the base frame.
    pub base_to_joint1: MountJson,
    /// Base mass properties.
    pub base: BaseJson,
    /// Link mass properties, link 1 first.
    pub links: Vec<LinkJson>,
    /// End-effector point in link frame 7 (m).
    pub tool: [f64; 3],
    /// Joint limits (rad), joint 1 first.
    pub joint_limits: Vec<LimitJson>,
    /// Collision shapes: the base box and one capsule per link.
    pub collision: CollisionJson,
    /// The model, for the text.
    #[serde(skip)]
    pub loaded: LoadedModel,
}

/// One modified-DH row (rad, m).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DhJson {
    /// alpha_{i-1}.
    pub alpha: f64,
    /// a_{i-1}.
    pub a: f64,
    /// d_i.
    pub d: f64,
    /// theta offset.
    pub theta_offset: f64,
}

/// The mount pose.
#[derive(Clone, Debug, Serialize)]
pub struct MountJson {
    /// Position (m).
    pub position: [f64; 3],
    /// Rotation, as rows.
    pub rotation: Vec<Vec<f64>>,
}

/// Base mass properties.
#[derive(Clone, Debug, Serialize)]
pub struct BaseJson {
    /// kg.
    pub mass: f64,
    /// About the base CoM, base frame (kg·m²), as rows.
    pub inertia: Vec<Vec<f64>>,
}

/// Link mass properties.
#[derive(Clone, Debug, Serialize)]
pub struct LinkJson {
    /// kg.
    pub mass: f64,
    /// CoM in link frame i (m).
    pub com: [f64; 3],
    /// About the link CoM, link frame i (kg·m²), as rows.
    pub inertia: Vec<Vec<f64>>,
}

/// A joint's travel (rad).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct LimitJson {
    /// Lowest angle.
    pub lower: f64,
    /// Highest angle.
    pub upper: f64,
}

impl ModelReport {
    /// The report of a loaded model.
    pub fn of(m: &LoadedModel) -> ModelReport {
        let p = m.model.params();
        ModelReport {
            dh: p
                .dh
                .iter()
                .map(|r| DhJson {
                    alpha: r.alpha,
                    a: r.a,
                    d: r.d,
                    theta_offset: r.theta_offset,
                })
                .collect(),
            base_to_joint1: MountJson {
                position: v3(&p.base_to_joint1.position),
                rotation: rows(&p.base_to_joint1.rotation),
            },
            base: BaseJson {
                mass: p.base.mass,
                inertia: rows(&p.base.inertia),
            },
            links: p
                .links
                .iter()
                .map(|l| LinkJson {
                    mass: l.mass,
                    com: v3(&l.com),
                    inertia: rows(&l.inertia),
                })
                .collect(),
            tool: v3(&p.tool),
            joint_limits: p
                .limits
                .iter()
                .map(|l| LimitJson {
                    lower: l.lower,
                    upper: l.upper,
                })
                .collect(),
            collision: CollisionJson::of(m),
            loaded: m.clone(),
        }
    }
}

impl Report for ModelReport {
    fn text(&self) -> String {
        model_text(&self.loaded)
    }
}

/// The collision shapes: the base box (base frame) and one capsule per link (link frame i).
#[derive(Clone, Debug, Serialize)]
pub struct CollisionJson {
    /// `{"box": {...}}`.
    pub base: BaseShapeJson,
    /// `{"capsule": {...}}` per link, link 1 first.
    pub links: Vec<LinkShapeJson>,
}

/// The base's shape.
#[derive(Clone, Debug, Serialize)]
pub struct BaseShapeJson {
    /// The box, in the base frame.
    #[serde(rename = "box")]
    pub cuboid: BoxJson,
}

/// A box by centre and half-extents (m).
#[derive(Clone, Debug, Serialize)]
pub struct BoxJson {
    /// Centre.
    pub center: [f64; 3],
    /// Half-extents along the frame's axes.
    pub half_extents: [f64; 3],
}

/// A link's shape.
#[derive(Clone, Debug, Serialize)]
pub struct LinkShapeJson {
    /// The capsule, in link frame i.
    pub capsule: CapsuleJson,
}

/// A capsule: its axis segment and radius (m).
#[derive(Clone, Debug, Serialize)]
pub struct CapsuleJson {
    /// Axis start.
    pub from: [f64; 3],
    /// Axis end.
    pub to: [f64; 3],
    /// Radius.
    pub radius: f64,
}

impl CollisionJson {
    fn of(m: &LoadedModel) -> CollisionJson {
        let b = m.shapes.base();
        CollisionJson {
            base: BaseShapeJson {
                cuboid: BoxJson {
                    center: v3(&b.center),
                    half_extents: v3(&b.half_extents),
                },
            },
            links: m
                .shapes
                .links()
                .iter()
                .map(|c| LinkShapeJson {
                    capsule: CapsuleJson {
                        from: v3(&c.from),
                        to: v3(&c.to),
                        radius: c.radius,
                    },
                })
                .collect(),
        }
    }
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

/// Runs `host-sim model`.
pub fn run(args: &ModelArgs) -> Result<Finished<ModelReport>, CliError> {
    let m = load_model(args.model.as_deref()).map_err(CliError::input)?;
    Ok(Finished::report(ModelReport::of(&m)))
}
