//! Forward kinematics: every link frame, every link CoM and the end-effector, in the
//! inertial frame, from the base pose and the joint angles.

use nalgebra::{Matrix3, RealField, UnitQuaternion, Vector3};

use super::dh::local_transform;
use super::{JOINTS, JointVector, Model};

/// Pose of the base: its CoM position and its attitude (body-to-inertial, Hamilton).
#[derive(Clone, Copy, Debug)]
pub struct BasePose<T: nalgebra::Scalar> {
    /// Position of the base centre of mass (m).
    pub position: Vector3<T>,
    /// Rotation from the base frame to the inertial frame.
    pub orientation: UnitQuaternion<T>,
}

impl<T: RealField + Copy> BasePose<T> {
    /// Base at the origin, aligned with the inertial axes.
    pub fn identity() -> Self {
        Self {
            position: Vector3::zeros(),
            orientation: UnitQuaternion::identity(),
        }
    }
}

/// A rigid frame in the inertial frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame<T: nalgebra::Scalar> {
    /// Rotation from this frame to the inertial frame.
    pub rotation: Matrix3<T>,
    /// Origin in the inertial frame (m).
    pub position: Vector3<T>,
}

impl<T: RealField + Copy> Frame<T> {
    /// Maps a point given in this frame to the inertial frame.
    pub fn transform_point(&self, p: &Vector3<T>) -> Vector3<T> {
        self.position + self.rotation * p
    }

    /// The frame's z axis in the inertial frame (the joint axis, for link frames).
    pub fn z_axis(&self) -> Vector3<T> {
        self.rotation.column(2).into_owned()
    }

    fn then(&self, r: &Matrix3<T>, p: &Vector3<T>) -> Self {
        Self {
            rotation: self.rotation * r,
            position: self.position + self.rotation * p,
        }
    }
}

/// Result of [`Model::forward`].
#[derive(Clone, Copy, Debug)]
pub struct ForwardKinematics<T: nalgebra::Scalar> {
    /// Base frame (origin at the base CoM).
    pub base: Frame<T>,
    /// Arm frame 0, fixed to the base at `base_to_joint1`.
    pub frame0: Frame<T>,
    /// Modified-DH link frames 1..=7: z on joint `i`, origin on that axis.
    pub links: [Frame<T>; JOINTS],
    /// Link centres of mass (m).
    pub link_coms: [Vector3<T>; JOINTS],
    /// End-effector: link-7 orientation, tool-point position.
    pub end_effector: Frame<T>,
}

impl<T: RealField + Copy> Model<T> {
    /// Forward kinematics of every frame for the base pose `base` and joint angles `q`.
    pub fn forward(&self, base: &BasePose<T>, q: &JointVector<T>) -> ForwardKinematics<T> {
        let p = self.params();
        let base_frame = Frame {
            rotation: base.orientation.to_rotation_matrix().into_inner(),
            position: base.position,
        };
        let frame0 = base_frame.then(&p.base_to_joint1.rotation, &p.base_to_joint1.position);
        let mut links = [frame0; JOINTS];
        let mut prev = frame0;
        let rows =
            p.dh.iter()
                .zip(self.sin_alpha.iter())
                .zip(self.cos_alpha.iter());
        for ((dst, ((row, &sa), &ca)), &qi) in links.iter_mut().zip(rows).zip(q.iter()) {
            let (r, t) = local_transform(row, sa, ca, qi);
            prev = prev.then(&r, &t);
            *dst = prev;
        }
        let mut link_coms = [Vector3::zeros(); JOINTS];
        for ((dst, f), l) in link_coms.iter_mut().zip(links.iter()).zip(p.links.iter()) {
            *dst = f.transform_point(&l.com);
        }
        let end_effector = Frame {
            rotation: prev.rotation,
            position: prev.transform_point(&p.tool),
        };
        ForwardKinematics {
            base: base_frame,
            frame0,
            links,
            link_coms,
            end_effector,
        }
    }
}
