//! `host-sim kinematics`: forward kinematics, Jm, Jb, Hb, Hbm, J* and the induced base twist
//! at one state, in f64 and the inertial frame (SPEC section 7).

use std::path::PathBuf;

use clap::Args;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::Serialize;
use spacearm_core::kinematics::{
    BasePose, JOINTS, JointVector, KinematicState, MAX_INERTIAL_POSITION,
};

use super::{parse_list, pretty, rows};
use crate::error::CliError;
use crate::model_file::load_model;
use crate::output::{Finished, Report};

/// Arguments of `host-sim kinematics`.
#[derive(Args, Debug, Clone)]
pub struct KinematicsArgs {
    /// Joint angles q1,…,q7 (rad).
    #[arg(long, value_name = "Q1,...,Q7", allow_hyphen_values = true)]
    pub q: String,
    /// Position of the base centre of mass x,y,z (m).
    #[arg(
        long,
        value_name = "X,Y,Z",
        allow_hyphen_values = true,
        default_value = "0,0,0"
    )]
    pub base_pos: String,
    /// Base attitude w,x,y,z (Hamilton, scalar first, body-to-inertial); normalised if its
    /// norm is within 1e-3 of 1, rejected otherwise.
    #[arg(
        long,
        value_name = "W,X,Y,Z",
        allow_hyphen_values = true,
        default_value = "1,0,0,0"
    )]
    pub base_quat: String,
    /// Model file (default: models/srs7.toml of the repository, else the built-in copy).
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Output flags (`--quiet` is accepted for consistency: this command prints no progress).
    #[command(flatten)]
    pub common: crate::cli::CommonFlags,
}

/// Parses the base pose options.
pub fn parse_base_pose(pos: &str, quat: &str) -> Result<BasePose<f64>, String> {
    let [x, y, z] = parse_list::<3>(pos, "base-pos")?;
    if [x, y, z].iter().any(|c| c.abs() > MAX_INERTIAL_POSITION) {
        return Err(format!(
            "--base-pos: every coordinate must be within ±{MAX_INERTIAL_POSITION:e} m (farther out \
             f64 cannot resolve the arm's metre-sized offsets from the base)"
        ));
    }
    let [w, i, j, k] = parse_list::<4>(quat, "base-quat")?;
    let q = Quaternion::new(w, i, j, k);
    let n = q.norm();
    if (n - 1.0).abs() > 1e-3 {
        return Err(format!(
            "--base-quat must be a unit quaternion (norm {n:.6})"
        ));
    }
    Ok(BasePose {
        position: Vector3::new(x, y, z),
        orientation: UnitQuaternion::new_normalize(q),
    })
}

/// The report of `kinematics`: the state in the schema of SPEC §7 (f64, inertial frame,
/// matrices as lists of rows).
#[derive(Clone, Debug, Serialize)]
pub struct KinematicsReport {
    /// End-effector position (m).
    pub r_e: [f64; 3],
    /// End-effector rotation.
    #[serde(rename = "R_e")]
    pub r_e_rotation: Vec<Vec<f64>>,
    /// Fixed-base Jacobian, [v; w].
    #[serde(rename = "Jm")]
    pub jm: Vec<Vec<f64>>,
    /// Jb.
    #[serde(rename = "Jb")]
    pub jb: Vec<Vec<f64>>,
    /// Hb.
    #[serde(rename = "Hb")]
    pub hb: Vec<Vec<f64>>,
    /// Hbm.
    #[serde(rename = "Hbm")]
    pub hbm: Vec<Vec<f64>>,
    /// The Generalized Jacobian J*.
    #[serde(rename = "Jstar")]
    pub jstar: Vec<Vec<f64>>,
    /// Base twist per joint rate, −Hb⁻¹·Hbm.
    pub base_twist_per_qdot: Vec<Vec<f64>>,
    /// The readable text.
    #[serde(skip)]
    pub text: String,
}

impl KinematicsReport {
    /// The report of one state; `name` and `q` label the text.
    pub fn of(s: &KinematicState<f64>, name: &str, q: &JointVector<f64>) -> KinematicsReport {
        let r = &s.fk.end_effector.position;
        KinematicsReport {
            r_e: [r.x, r.y, r.z],
            r_e_rotation: rows(&s.fk.end_effector.rotation),
            jm: rows(&s.jm),
            jb: rows(&s.jb),
            hb: rows(&s.hb),
            hbm: rows(&s.hbm),
            jstar: rows(&s.jstar),
            base_twist_per_qdot: rows(&s.base_twist_per_qdot),
            text: kinematics_text(s, name, q),
        }
    }
}

impl Report for KinematicsReport {
    fn text(&self) -> String {
        self.text.clone()
    }
}

fn kinematics_text(s: &KinematicState<f64>, name: &str, q: &JointVector<f64>) -> String {
    let r = &s.fk.end_effector.position;
    let qs: Vec<String> = q.iter().map(|x| format!("{x:.6}")).collect();
    let mut out = format!("model {name}, q = [{}] rad\n", qs.join(", "));
    out += &format!("r_e (m): [{:.6}, {:.6}, {:.6}]\n", r.x, r.y, r.z);
    let blocks = [
        ("R_e", pretty(&s.fk.end_effector.rotation, "    ")),
        ("Jm (fixed-base Jacobian, [v; w])", pretty(&s.jm, "    ")),
        ("Jb", pretty(&s.jb, "    ")),
        ("Hb (momentum about the base CoM)", pretty(&s.hb, "    ")),
        ("Hbm", pretty(&s.hbm, "    ")),
        ("Jstar (generalized Jacobian)", pretty(&s.jstar, "    ")),
        (
            "base twist per qdot (-Hb^-1 Hbm)",
            pretty(&s.base_twist_per_qdot, "    "),
        ),
    ];
    let parts: Vec<String> = blocks.iter().map(|(t, m)| format!("{t}:\n{m}")).collect();
    out + &parts.join("\n")
}

/// Runs `host-sim kinematics`.
pub fn run(args: &KinematicsArgs) -> Result<Finished<KinematicsReport>, CliError> {
    let q = JointVector::from(parse_list::<JOINTS>(&args.q, "q").map_err(CliError::input)?);
    let base = parse_base_pose(&args.base_pos, &args.base_quat).map_err(CliError::input)?;
    let m = load_model(args.model.as_deref()).map_err(CliError::input)?;
    let state = m
        .model
        .evaluate(&base, &q)
        .map_err(|e| CliError::input(format!("{}: at this state: {e}", m.source)))?;
    Ok(Finished::report(KinematicsReport::of(&state, &m.name, &q)))
}
