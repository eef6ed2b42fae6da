//! Reads a model file (`models/srs7.toml`) into the core's [`ModelParams`] and validates it.
//!
//! The file format is documented in `models/srs7.toml` itself. Angles are in degrees in the
//! file and radians in the core; the DH table may be given in either convention and is
//! converted to the modified form the core stores. Every body carries a collision shape
//! (`collision = {...}`: a box for the base, a capsule for each link), validated into the
//! core's [`ArmShapes`]. Every failure is one line of text.
//!
//! As for scene files (issue 16): a file larger than [`MAX_INPUT_BYTES`] is refused before
//! parsing, every fixed-length array must have exactly its length ([`Exact`]), and `name` is
//! a plain identifier ([`check_name`]).

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use serde::de::{Deserializer, Error as _};

use crate::exact::Exact;
use crate::files::read_text;
use crate::limits::MAX_INPUT_BYTES;
use crate::scene_file::check_name;
use spacearm_core::kinematics::{
    ArmShapes, BaseBox, BaseInertia, DhRow, JOINTS, JointLimit, LinkCapsule, LinkInertia, Model,
    ModelParams, Mount, StandardDhRow, modified_from_standard,
};

/// The reference model, built into the binary so that it works from any directory.
pub const EMBEDDED_SRS7: &str = include_str!("../../models/srs7.toml");

/// Where the default model is looked for, relative to the repository root.
pub const DEFAULT_MODEL_PATH: &str = "models/srs7.toml";

/// A validated model and where it came from.
#[derive(Debug, Clone)]
pub struct LoadedModel {
    /// `name` from the file.
    pub name: String,
    /// File path, or `<embedded models/srs7.toml>`.
    pub source: String,
    /// The validated model in `f64`.
    pub model: Model<f64>,
    /// The validated collision shapes.
    pub shapes: ArmShapes<f64>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum Convention {
    Standard,
    Modified,
}

/// An inertia tensor: `[Ixx, Iyy, Izz]` (diagonal) or three rows of three.
struct InertiaSpec(Matrix3<f64>);

impl InertiaSpec {
    fn matrix(&self) -> Matrix3<f64> {
        self.0
    }
}

impl<'de> Deserialize<'de> for InertiaSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Values {
            Diagonal(Vec<f64>),
            Full(Vec<Vec<f64>>),
        }
        const EXPECTED: &str = "expected [Ixx, Iyy, Izz] or three rows of three numbers";
        let bad = |found: String| D::Error::custom(format!("{EXPECTED}, found {found}"));
        match Values::deserialize(d).map_err(|_| D::Error::custom(EXPECTED))? {
            Values::Diagonal(v) => match <[f64; 3]>::try_from(v.as_slice()) {
                Ok(diag) => Ok(Self(Matrix3::from_diagonal(&Vector3::from(diag)))),
                Err(_) => Err(bad(format!("{} numbers", v.len()))),
            },
            Values::Full(rows) => {
                let lens: Vec<usize> = rows.iter().map(Vec::len).collect();
                if lens != [3, 3, 3] {
                    return Err(bad(format!("rows of {lens:?} numbers")));
                }
                Ok(Self(Matrix3::from_fn(|i, j| rows[i][j])))
            }
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointSpec {
    alpha_deg: f64,
    a: f64,
    d: f64,
    #[serde(default)]
    theta_offset_deg: f64,
    lower_deg: f64,
    upper_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BaseSpec {
    mass: f64,
    #[serde(default)]
    #[allow(dead_code)]
    length: Option<f64>,
    inertia: InertiaSpec,
    collision: BoxSpec,
}

/// `collision = { center = [..], half_extents = [..] }` of the base (base frame, m).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxSpec {
    center: Exact<f64, 3>,
    half_extents: Exact<f64, 3>,
}

/// `collision = { from = [..], to = [..], radius = r }` of a link (link frame, m).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CapsuleSpec {
    from: Exact<f64, 3>,
    to: Exact<f64, 3>,
    radius: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkSpec {
    mass: f64,
    #[serde(default)]
    #[allow(dead_code)]
    length: Option<f64>,
    com: Exact<f64, 3>,
    inertia: InertiaSpec,
    collision: CapsuleSpec,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MountSpec {
    position: Exact<f64, 3>,
    rotation: Exact<Exact<f64, 3>, 3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    name: String,
    dh_convention: Convention,
    tool: Exact<f64, 3>,
    base_to_joint1: MountSpec,
    base: BaseSpec,
    joint: Vec<JointSpec>,
    link: Vec<LinkSpec>,
}

fn rows_to_matrix(rows: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| rows[i][j])
}

fn exactly_seven<T>(v: Vec<T>, what: &str) -> Result<[T; JOINTS], String> {
    let n = v.len();
    v.try_into()
        .map_err(|_| format!("expected {JOINTS} [[{what}]] tables, found {n}"))
}

/// One-line description of a TOML error: message plus line number.
fn toml_error(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    match e.span() {
        Some(span) => {
            let line = text
                .get(..span.start)
                .map_or(1, |s| s.matches('\n').count() + 1);
            format!("line {line}: {msg}")
        }
        None => msg,
    }
}

/// Parses and validates model-file text; `source` only labels the result.
pub fn parse_model(text: &str, source: &str) -> Result<LoadedModel, String> {
    let file: ModelFile =
        toml::from_str(text).map_err(|e| format!("{source}: {}", toml_error(text, &e)))?;
    let fail = |m: String| format!("{source}: {m}");
    check_name(&file.name).map_err(|e| fail(format!("name: {e}")))?;
    let joints = exactly_seven(file.joint, "joint").map_err(fail)?;
    let links = exactly_seven(file.link, "link").map_err(fail)?;
    let dh = match file.dh_convention {
        Convention::Modified => joints.each_ref().map(|j| DhRow {
            alpha: j.alpha_deg.to_radians(),
            a: j.a,
            d: j.d,
            theta_offset: j.theta_offset_deg.to_radians(),
        }),
        Convention::Standard => {
            let std_rows = joints.each_ref().map(|j| StandardDhRow {
                alpha: j.alpha_deg.to_radians(),
                a: j.a,
                d: j.d,
                theta_offset: j.theta_offset_deg.to_radians(),
            });
            modified_from_standard(&std_rows).map_err(|e| fail(e.to_string()))?
        }
    };
    let params = ModelParams {
        dh,
        base_to_joint1: Mount {
            position: Vector3::from(file.base_to_joint1.position.into_inner()),
            rotation: rows_to_matrix(&file.base_to_joint1.rotation.rows()),
        },
        base: BaseInertia {
            mass: file.base.mass,
            inertia: file.base.inertia.matrix(),
        },
        links: links.each_ref().map(|l| LinkInertia {
            mass: l.mass,
            com: Vector3::from(l.com.into_inner()),
            inertia: l.inertia.matrix(),
        }),
        tool: Vector3::from(file.tool.into_inner()),
        limits: joints.each_ref().map(|j| JointLimit {
            lower: j.lower_deg.to_radians(),
            upper: j.upper_deg.to_radians(),
        }),
    };
    let model = Model::new_checked(params).map_err(|e| fail(e.to_string()))?;
    let shapes = ArmShapes::new_checked(
        BaseBox {
            center: Vector3::from(file.base.collision.center.0),
            half_extents: Vector3::from(file.base.collision.half_extents.0),
        },
        links.each_ref().map(|l| LinkCapsule {
            from: Vector3::from(l.collision.from.0),
            to: Vector3::from(l.collision.to.0),
            radius: l.collision.radius,
        }),
    )
    .map_err(|e| fail(e.to_string()))?;
    Ok(LoadedModel {
        name: file.name,
        source: source.to_string(),
        model,
        shapes,
    })
}

/// Reads and validates the model file at `path`.
pub fn load_model_file(path: &Path) -> Result<LoadedModel, String> {
    let text = read_text(path, MAX_INPUT_BYTES, "a model file")
        .map_err(|e| format!("model file {}", e.message))?;
    parse_model(&text, &path.display().to_string())
}

/// The default model file on disk: `models/srs7.toml` in the current directory or an
/// ancestor of it, then next to this crate's sources. `None` if neither exists.
pub fn find_default_model() -> Option<PathBuf> {
    let from_cwd = std::env::current_dir().ok().and_then(|cwd| {
        cwd.ancestors()
            .map(|d| d.join(DEFAULT_MODEL_PATH))
            .find(|p| p.is_file())
    });
    from_cwd.or_else(|| {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(DEFAULT_MODEL_PATH);
        p.is_file().then_some(p)
    })
}

/// Loads `path` if given, else the default model file, else the embedded copy.
pub fn load_model(path: Option<&Path>) -> Result<LoadedModel, String> {
    match path {
        Some(p) => load_model_file(p),
        None => match find_default_model() {
            Some(p) => load_model_file(&p),
            None => parse_model(EMBEDDED_SRS7, "<embedded models/srs7.toml>"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_copy_parses_like_the_file() {
        let embedded = parse_model(EMBEDDED_SRS7, "embedded").expect("embedded model is valid");
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(DEFAULT_MODEL_PATH);
        let file = load_model_file(&path).expect("file model is valid");
        assert_eq!(embedded.model.params(), file.model.params());
        assert_eq!(embedded.shapes, file.shapes);
        assert_eq!(embedded.name, "srs7");
    }

    #[test]
    fn link_capsules_follow_the_chain() {
        // B1..B5 start where the previous body ended (the frame origins of the DH chain);
        // B6 and B7 overlap; no capsule reaches the tool point (models/srs7.toml, CHOICE).
        let m = parse_model(EMBEDDED_SRS7, "embedded").expect("valid");
        let q = spacearm_core::kinematics::JointVector::from([0.3, 0.7, -0.4, 1.2, 0.5, -0.6, 0.2]);
        let fk = m
            .model
            .forward(&spacearm_core::kinematics::BasePose::identity(), &q);
        let placed = m.shapes.place(&fk);
        for w in placed.links.windows(2).take(4) {
            assert!((w[0].b - w[1].a).norm() < 1e-12, "{:?} {:?}", w[0], w[1]);
        }
        assert!((placed.links[0].a - fk.frame0.position).norm() < 1e-12);
        let tool = fk.end_effector.position;
        for c in &placed.links {
            let ab = c.b - c.a;
            let t = ((tool - c.a).dot(&ab) / ab.norm_squared().max(1e-300)).clamp(0.0, 1.0);
            let far = (c.a + ab * t - tool).norm() - c.radius;
            assert!(far >= 0.01 - 1e-12, "{c:?} reaches the tool point");
        }
    }

    #[test]
    fn errors_are_one_line() {
        for text in ["name = 1", "", "name = \"x\"\ndh_convention = \"other\""] {
            let e = parse_model(text, "t").expect_err("invalid");
            assert_eq!(e.lines().count(), 1, "{e:?}");
        }
    }
}
