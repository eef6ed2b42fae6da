//! Hb and Hbm: the momentum equations of the free-floating system.
//!
//! With `v_i = v_b + ω_b × (r_i − r_b) + J_Ti·q̇` and `ω_i = ω_b + J_Ri·q̇` for each body,
//! the linear momentum `P = Σ m_i v_i` and the angular momentum **about the base CoM**
//! `L_b = Σ I_i ω_i + m_i (r_i − r_b) × v_i` are `[P; L_b] = Hb·[v_b; ω_b] + Hbm·q̇` with
//!
//! ```text
//! Hb  = [[ M·E,        −[M·r_bg]× ],
//!        [ [M·r_bg]×,   H_ω       ]],   H_ω = Σ I_i − m_i [r_i − r_b]×²
//! Hbm = [[ Σ m_i J_Ti ],
//!        [ Σ I_i J_Ri + m_i [r_i − r_b]× J_Ti ]]
//! ```
//!
//! (`M` total mass, `r_bg` base CoM to system CoM). Hb is the inertia of the system locked
//! at `q`, seen from the base: symmetric positive-definite.

use nalgebra::{Matrix3, RealField, Vector3};

use super::{ForwardKinematics, JOINTS, Jacobian, Matrix6, Model, Vector6};

/// Hb (6×6) and Hbm (6×7) at one state.
#[derive(Clone, Copy, Debug)]
pub struct MomentumMatrices<T: nalgebra::Scalar> {
    /// Base inertia of the locked system (about the base CoM).
    pub hb: Matrix6<T>,
    /// Coupling from joint rates to momentum.
    pub hbm: Jacobian<T>,
}

impl<T: RealField + Copy> MomentumMatrices<T> {
    /// `[P; L_b]` for base twist `[v_b; ω_b]` and joint rates `qdot`.
    pub fn momentum(&self, base_twist: &Vector6<T>, qdot: &super::JointVector<T>) -> Vector6<T> {
        self.hb * base_twist + self.hbm * qdot
    }
}

fn set_block<T: RealField + Copy>(m: &mut Matrix6<T>, r0: usize, c0: usize, b: &Matrix3<T>) {
    for (i, row) in b.row_iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            super::set_el(m, r0 + i, c0 + j, *v);
        }
    }
}

impl<T: RealField + Copy> Model<T> {
    /// Hb and Hbm for the state `fk`.
    pub fn momentum_matrices(&self, fk: &ForwardKinematics<T>) -> MomentumMatrices<T> {
        let p = self.params();
        let rb = fk.base.position;
        let world_inertia = |r: &Matrix3<T>, i: &Matrix3<T>| r * i * r.transpose();
        let rbase = &fk.base.rotation;
        let mut h_w = world_inertia(rbase, &p.base.inertia);
        let mut m_rbg = Vector3::<T>::zeros();
        let mut inertias = [Matrix3::<T>::zeros(); JOINTS];
        let bodies = p.links.iter().zip(fk.links.iter()).zip(fk.link_coms.iter());
        for (dst, ((link, frame), com)) in inertias.iter_mut().zip(bodies) {
            let d = com - rb;
            *dst = world_inertia(&frame.rotation, &link.inertia);
            // −[d]×[d]× = (dᵀd)·E − d·dᵀ (parallel-axis term about the base CoM)
            h_w += *dst + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * link.mass;
            m_rbg += d * link.mass;
        }
        let mut hb = Matrix6::<T>::zeros();
        let skew = m_rbg.cross_matrix();
        set_block(&mut hb, 0, 0, &(Matrix3::identity() * self.total_mass));
        set_block(&mut hb, 0, 3, &(-skew));
        set_block(&mut hb, 3, 0, &skew);
        set_block(&mut hb, 3, 3, &h_w);

        let mut hbm = Jacobian::<T>::zeros();
        for (j, (mut col, fj)) in hbm.column_iter_mut().zip(fk.links.iter()).enumerate() {
            let z = fj.z_axis();
            let mut lin = Vector3::<T>::zeros();
            let mut ang = Vector3::<T>::zeros();
            let moved = p
                .links
                .iter()
                .zip(fk.link_coms.iter())
                .zip(inertias.iter())
                .skip(j);
            for ((link, com), iw) in moved {
                let v = z.cross(&(com - fj.position)) * link.mass;
                lin += v;
                ang += iw * z + (com - rb).cross(&v);
            }
            let entries = lin.iter().chain(ang.iter());
            col.iter_mut().zip(entries).for_each(|(d, s)| *d = *s);
        }
        MomentumMatrices { hb, hbm }
    }
}
