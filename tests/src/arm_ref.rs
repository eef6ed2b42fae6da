//! An independent model of the whole arm for the tracking tests (issues 13–14), written
//! without the core's kinematics, geometry or file loader:
//!
//! - [`ArmFile`]: `models/srs7.toml` read with `toml` directly (standard-DH rows, mount, mass
//!   properties, collision shapes); [`SceneRef`]: a scene file's obstacles placed by its
//!   `[workspace]` table, and its clearance in metres.
//! - [`ArmFile::frames`]: forward kinematics by the standard-DH chain of
//!   [`crate::kinematics_ref::standard_dh_chain`]; the modified link frame `i` (in which the
//!   file gives link CoMs, inertias and capsules) is derived here as standard frame `i` times
//!   `RotX(−α_i)`, and [`Frames::consistent`] checks that derivation (joint `i`'s axis is
//!   both modified frame `i`'s z and standard frame `i − 1`'s z).
//! - [`ArmFile::base_twist`]: the base twist of zero total momentum, summed body by body
//!   (CoM velocities from the joint axes, angular momentum about the inertial origin),
//!   solved by an LU factorisation: no Hb, no Hbm, no J*.
//! - [`ArmFile::integrate_period`]: the base over one control period with the joint rates
//!   held, by classical RK4 on the quaternion's components (renormalised), with sub-steps:
//!   a different scheme from the core's Runge–Kutta–Munthe-Kaas.

use std::path::Path;

use nalgebra::{Matrix3, Matrix4, Matrix6, Quaternion, UnitQuaternion, Vector3, Vector6};

use crate::kinematics_ref::standard_dh_chain;

/// A capsule: axis ends and radius.
#[derive(Clone, Copy, Debug)]
pub struct Cap {
    /// First end.
    pub a: Vector3<f64>,
    /// Second end.
    pub b: Vector3<f64>,
    /// Radius (m).
    pub r: f64,
}

/// The model file's numbers.
#[derive(Clone, Debug)]
pub struct ArmFile {
    /// Standard-DH rows `(alpha, a, d, theta_offset)`, radians and metres.
    pub dh: Vec<(f64, f64, f64, f64)>,
    /// Mount: position and rotation of arm frame 0 in the base frame.
    pub mount: (Vector3<f64>, Matrix3<f64>),
    /// Tool point in link frame 7.
    pub tool: Vector3<f64>,
    /// Base mass and inertia (base frame).
    pub base_mass: (f64, Matrix3<f64>),
    /// Base box: centre and half-extents (base frame).
    pub base_box: (Vector3<f64>, Vector3<f64>),
    /// Links: mass, CoM and inertia in modified frame `i`.
    pub links: Vec<(f64, Vector3<f64>, Matrix3<f64>)>,
    /// Link capsules in modified frame `i`.
    pub caps: Vec<Cap>,
}

fn v3(v: &toml::Value) -> Vector3<f64> {
    let a = v.as_array().expect("3-vector");
    Vector3::from_fn(|i, _| num(&a[i]))
}

fn num(v: &toml::Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .expect("number")
}

fn m3(v: &toml::Value) -> Matrix3<f64> {
    let a = v.as_array().expect("matrix or diagonal");
    if a[0].is_array() {
        Matrix3::from_fn(|i, j| num(&a[i].as_array().unwrap()[j]))
    } else {
        Matrix3::from_diagonal(&v3(v))
    }
}

/// Every body's frame at one state.
#[derive(Clone, Debug)]
pub struct Frames {
    /// Base frame (rotation, origin = base CoM).
    pub base: (Matrix3<f64>, Vector3<f64>),
    /// Standard-DH frames 0..=7 (0 is the arm's frame 0).
    pub standard: Vec<(Matrix3<f64>, Vector3<f64>)>,
    /// Modified link frames 1..=7.
    pub modified: Vec<(Matrix3<f64>, Vector3<f64>)>,
}

impl Frames {
    /// The modified frame `i`'s z is joint `i`'s axis, which is also standard frame `i−1`'s z.
    pub fn consistent(&self) -> bool {
        (0..7).all(|i| {
            let z_mod = self.modified[i].0.column(2).into_owned();
            let z_std = self.standard[i].0.column(2).into_owned();
            (z_mod - z_std).norm() < 1e-12
                && (self.modified[i].1 - self.standard[i + 1].1).norm() < 1e-12
        })
    }

    /// Joint `i`'s (1-based) axis and a point on it.
    fn joint(&self, i: usize) -> (Vector3<f64>, Vector3<f64>) {
        let f = &self.modified[i - 1];
        (f.0.column(2).into_owned(), f.1)
    }
}

impl ArmFile {
    /// Reads `path` (a model file in the standard-DH convention).
    pub fn load(path: &Path) -> ArmFile {
        let text = std::fs::read_to_string(path).expect("model file");
        let t: toml::Table = text.parse().expect("model TOML");
        assert_eq!(t["dh_convention"].as_str(), Some("standard"));
        let rad = |v: &toml::Value| num(v).to_radians();
        let dh = t["joint"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| {
                let off = j.get("theta_offset_deg").map_or(0.0, rad);
                (rad(&j["alpha_deg"]), num(&j["a"]), num(&j["d"]), off)
            })
            .collect();
        let mount = &t["base_to_joint1"];
        let base = &t["base"];
        let links = t["link"].as_array().unwrap();
        ArmFile {
            dh,
            mount: (v3(&mount["position"]), m3(&mount["rotation"])),
            tool: v3(&t["tool"]),
            base_mass: (num(&base["mass"]), m3(&base["inertia"])),
            base_box: (
                v3(&base["collision"]["center"]),
                v3(&base["collision"]["half_extents"]),
            ),
            links: links
                .iter()
                .map(|l| (num(&l["mass"]), v3(&l["com"]), m3(&l["inertia"])))
                .collect(),
            caps: links
                .iter()
                .map(|l| {
                    let c = &l["collision"];
                    Cap {
                        a: v3(&c["from"]),
                        b: v3(&c["to"]),
                        r: num(&c["radius"]),
                    }
                })
                .collect(),
        }
    }

    /// Frames at base pose `(r_b, q_b)` and joint angles `q`.
    pub fn frames(&self, rb: &Vector3<f64>, qb: &UnitQuaternion<f64>, q: &[f64; 7]) -> Frames {
        let rbase = *qb.to_rotation_matrix().matrix();
        let r0 = rbase * self.mount.1;
        let p0 = rb + rbase * self.mount.0;
        let rows: [(f64, f64, f64); 7] =
            std::array::from_fn(|i| (self.dh[i].0, self.dh[i].1, self.dh[i].2));
        let qq = nalgebra::SVector::<f64, 7>::from_fn(|i, _| q[i] + self.dh[i].3);
        let chain: [Matrix4<f64>; 7] = standard_dh_chain(&rows, &qq);
        let mut standard = vec![(r0, p0)];
        for t in &chain {
            let r = r0 * t.fixed_view::<3, 3>(0, 0);
            let p = p0 + r0 * t.fixed_view::<3, 1>(0, 3);
            standard.push((r, p));
        }
        let modified = (0..7)
            .map(|i| {
                let rx = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), -self.dh[i].0);
                (standard[i + 1].0 * rx.matrix(), standard[i + 1].1)
            })
            .collect();
        Frames {
            base: (rbase, *rb),
            standard,
            modified,
        }
    }

    /// The tool point.
    pub fn tool_point(&self, f: &Frames) -> Vector3<f64> {
        let (r, p) = f.modified[6];
        p + r * self.tool
    }

    /// Link capsules in the inertial frame.
    pub fn capsules(&self, f: &Frames) -> Vec<Cap> {
        self.caps
            .iter()
            .zip(f.modified.iter())
            .map(|(c, (r, p))| Cap {
                a: p + r * c.a,
                b: p + r * c.b,
                r: c.r,
            })
            .collect()
    }

    /// The base box's corners in the inertial frame.
    pub fn base_corners(&self, f: &Frames) -> Vec<Vector3<f64>> {
        let (c, h) = self.base_box;
        (0..8)
            .map(|i| {
                let s = |bit: usize, e: f64| if i & bit == 0 { -e } else { e };
                f.base.1 + f.base.0 * (c + Vector3::new(s(1, h.x), s(2, h.y), s(4, h.z)))
            })
            .collect()
    }

    /// Linear momentum and angular momentum about the inertial origin, body by body, for
    /// base twist `[v_b; ω_b]` and joint rates `qdot`.
    pub fn momentum(&self, f: &Frames, tb: &Vector6<f64>, qdot: &[f64; 7]) -> Vector6<f64> {
        let vb = Vector3::new(tb[0], tb[1], tb[2]);
        let wb = Vector3::new(tb[3], tb[4], tb[5]);
        let (rbase, rb) = f.base;
        let ib = rbase * self.base_mass.1 * rbase.transpose();
        let mut p = vb * self.base_mass.0;
        let mut l = ib * wb + rb.cross(&(vb * self.base_mass.0));
        for (i, (m, com, inertia)) in self.links.iter().enumerate() {
            let (r, o) = f.modified[i];
            let ri = o + r * com;
            let mut v = vb + wb.cross(&(ri - rb));
            let mut w = wb;
            for j in 1..=i + 1 {
                let (z, pj) = f.joint(j);
                v += z.cross(&(ri - pj)) * qdot[j - 1];
                w += z * qdot[j - 1];
            }
            p += v * *m;
            l += r * inertia * r.transpose() * w + ri.cross(&(v * *m));
        }
        Vector6::new(p.x, p.y, p.z, l.x, l.y, l.z)
    }

    /// The base twist that makes the total momentum zero.
    pub fn base_twist(&self, f: &Frames, qdot: &[f64; 7]) -> Vector6<f64> {
        let zero = [0.0; 7];
        let mut a = Matrix6::zeros();
        for k in 0..6 {
            let mut e = Vector6::zeros();
            e[k] = 1.0;
            a.set_column(k, &self.momentum(f, &e, &zero));
        }
        let b = self.momentum(f, &Vector6::zeros(), qdot);
        a.lu().solve(&(-b)).expect("locked inertia is regular")
    }

    /// System centre of mass.
    pub fn system_com(&self, f: &Frames) -> Vector3<f64> {
        let mut s = f.base.1 * self.base_mass.0;
        let mut m = self.base_mass.0;
        for (i, (mi, com, _)) in self.links.iter().enumerate() {
            let (r, o) = f.modified[i];
            s += (o + r * com) * *mi;
            m += mi;
        }
        s / m
    }

    /// The base pose after holding `qdot` for `dt` from `(q, r_b, q_b)`, RK4 with `n` steps.
    pub fn integrate_period(
        &self,
        q: &[f64; 7],
        qdot: &[f64; 7],
        rb: Vector3<f64>,
        qb: UnitQuaternion<f64>,
        dt: f64,
        n: usize,
    ) -> (Vector3<f64>, UnitQuaternion<f64>) {
        let h = dt / n as f64;
        let deriv = |s: f64, r: &Vector3<f64>, quat: &Quaternion<f64>| {
            let qs: [f64; 7] = std::array::from_fn(|i| q[i] + qdot[i] * s);
            let unit = UnitQuaternion::from_quaternion(*quat);
            let tw = self.base_twist(&self.frames(r, &unit, &qs), qdot);
            let w = Quaternion::new(0.0, tw[3], tw[4], tw[5]);
            (Vector3::new(tw[0], tw[1], tw[2]), w * quat * 0.5)
        };
        let mut r = rb;
        let mut quat = *qb.quaternion();
        for k in 0..n {
            let s = k as f64 * h;
            let (v1, q1) = deriv(s, &r, &quat);
            let (v2, q2) = deriv(s + h / 2.0, &(r + v1 * h / 2.0), &(quat + q1 * (h / 2.0)));
            let (v3, q3) = deriv(s + h / 2.0, &(r + v2 * h / 2.0), &(quat + q2 * (h / 2.0)));
            let (v4, q4) = deriv(s + h, &(r + v3 * h), &(quat + q3 * h));
            r += (v1 + (v2 + v3) * 2.0 + v4) * (h / 6.0);
            quat += (q1 + (q2 + q3) * 2.0 + q4) * (h / 6.0);
            quat = quat.normalize();
        }
        (r, UnitQuaternion::from_quaternion(quat))
    }
}

/// A scene's obstacles in the inertial frame (placed by its `[workspace]` table) and its
/// clearance in metres, read with `toml` directly.
#[derive(Clone, Debug)]
pub struct SceneRef {
    /// Obstacle vertex lists (inertial, m).
    pub obstacles: Vec<Vec<Vector3<f64>>>,
    /// The clearance every body must keep (m).
    pub clearance: f64,
}

impl SceneRef {
    /// Reads `path`; the scene must have a `[workspace]` table.
    pub fn load(path: &Path) -> SceneRef {
        let text = std::fs::read_to_string(path).expect("scene file");
        let t: toml::Table = text.parse().expect("scene TOML");
        let ws = t["workspace"].as_table().expect("[workspace]");
        let scale = num(&ws["scale"]);
        let origin = v3(&ws["origin"]);
        let rot = ws.get("rotation").map_or_else(Matrix3::identity, m3);
        let obstacles = t
            .get("obstacle")
            .and_then(|o| o.as_array())
            .map(|list| {
                list.iter()
                    .map(|o| {
                        o["vertices"]
                            .as_array()
                            .unwrap()
                            .iter()
                            .map(|p| origin + rot * v3(p) * scale)
                            .collect()
                    })
                    .collect()
            })
            .unwrap_or_default();
        SceneRef {
            obstacles,
            clearance: num(&t["grid"]["clearance"]) * scale,
        }
    }
}
