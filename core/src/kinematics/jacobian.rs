//! Fixed-base Jacobians: the end-effector's (Jm) and each link CoM's.
//!
//! Column `j` of the Jacobian of a point `r` carried by link `k` is `[z_j × (r − p_j); z_j]`
//! for `j <= k` and zero beyond, with `z_j`, `p_j` the axis and origin of link frame `j`.
//! "Fixed base" means the base twist is held at zero; the base motion enters through Jb.

use nalgebra::{RealField, Vector3};

use super::{ForwardKinematics, JOINTS, Jacobian};

impl<T: RealField + Copy> ForwardKinematics<T> {
    /// Jacobian of the point `point` (inertial) rigidly attached to link `link` (1..=7):
    /// only joints `1..=link` move it. `link = 0` gives zeros, larger values mean link 7.
    pub fn point_jacobian(&self, point: &Vector3<T>, link: usize) -> Jacobian<T> {
        let mut j = Jacobian::<T>::zeros();
        for (mut col, f) in j
            .column_iter_mut()
            .zip(self.links.iter())
            .take(link.min(JOINTS))
        {
            let z = f.z_axis();
            let v = z.cross(&(point - f.position));
            let entries = v.iter().chain(z.iter());
            col.iter_mut().zip(entries).for_each(|(d, s)| *d = *s);
        }
        j
    }

    /// Jm: Jacobian of the end-effector point and of link 7's angular velocity.
    pub fn end_effector_jacobian(&self) -> Jacobian<T> {
        self.point_jacobian(&self.end_effector.position, JOINTS)
    }

    /// `[J_T; J_R]` of link `link`'s CoM (1..=7); `None` for an out-of-range link.
    pub fn com_jacobian(&self, link: usize) -> Option<Jacobian<T>> {
        let com = self.link_coms.get(link.checked_sub(1)?)?;
        Some(self.point_jacobian(com, link))
    }
}
