//! Model validation: unphysical and out-of-range numbers refused, with messages naming the
//! bounds.

use super::*;

/// The reference model with `f` applied is refused with `want`.
fn refused_as(f: &dyn Fn(&mut ModelParams<f64>), want: ModelError) {
    let mut p = *reference_model().params();
    f(&mut p);
    assert_eq!(Model::new_checked(p).err(), Some(want));
}

#[test]
fn model_validation_rejects_unphysical_models() {
    let good = *reference_model().params();
    let check = refused_as;
    // Table 2's own B6 moments (0.066, 0.004, 0.004) break the triangle inequality.
    check(
        &|p| p.links[5].inertia = Matrix3::from_diagonal(&Vector3::new(0.066, 0.004, 0.004)),
        ModelError::InertiaNotPhysical(Body::Link(6)),
    );
    check(
        &|p| p.links[2].mass = -1.0,
        ModelError::NonPositiveMass(Body::Link(3)),
    );
    check(
        &|p| p.base.mass = 0.0,
        ModelError::NonPositiveMass(Body::Base),
    );
    check(
        &|p| p.links[0].inertia[(0, 1)] = 0.001,
        ModelError::InertiaNotSymmetric(Body::Link(1)),
    );
    check(
        &|p| p.base.inertia = Matrix3::zeros(),
        ModelError::BaseInertiaSingular,
    );
    check(
        &|p| p.links[3].inertia[(1, 1)] = -7.0,
        ModelError::InertiaNotPhysical(Body::Link(4)),
    );
    check(
        &|p| p.limits[4].lower = p.limits[4].upper,
        ModelError::BadJointLimits(5),
    );
    check(
        &|p| p.base_to_joint1.rotation[(0, 0)] = -1.0,
        ModelError::MountNotRotation,
    );
    check(
        &|p| p.dh[2].d = f64::INFINITY,
        ModelError::NonFinite(Part::Dh(3)),
    );
    // A point-mass link (zero inertia, like B7 in Table 2) is physical.
    let mut p = good;
    p.links[3].inertia = Matrix3::zeros();
    assert!(Model::new_checked(p).is_ok());
    // A non-finite state is an error, not NaN.
    let m = reference_model();
    let mut q = JointVector::zeros();
    q[2] = f64::NAN;
    assert!(m.evaluate(&BasePose::identity(), &q).is_err());
}

/// Issue 16: numbers where the kinematics means nothing or overflows are refused by the
/// model, naming the part (before: lengths near 1e308 passed, `host-sim model` printed the
/// model and `track` blamed the scene file; a subnormal base mass passed).
#[test]
fn model_validation_rejects_numbers_out_of_range() {
    let good = *reference_model().params();
    let check = refused_as;
    check(
        &|p| p.dh[2].d = 1e308,
        ModelError::LengthOutOfRange(Part::Dh(3)),
    );
    check(
        &|p| p.dh[0].a = -2e3,
        ModelError::LengthOutOfRange(Part::Dh(1)),
    );
    check(
        &|p| p.dh[6].alpha = 1e10,
        ModelError::AngleOutOfRange(Part::Dh(7)),
    );
    check(
        &|p| p.base_to_joint1.position.z = 1e300,
        ModelError::LengthOutOfRange(Part::Mount),
    );
    check(
        &|p| p.tool.x = 1e4,
        ModelError::LengthOutOfRange(Part::Tool),
    );
    check(
        &|p| p.limits[3].upper = 1e308,
        ModelError::AngleOutOfRange(Part::Limit(4)),
    );
    check(
        &|p| p.base.mass = 5e-324,
        ModelError::MassOutOfRange(Body::Base),
    );
    check(
        &|p| p.links[4].mass = 1e16,
        ModelError::MassOutOfRange(Body::Link(5)),
    );
    check(
        &|p| p.base.inertia = Matrix3::identity() * 1e-310,
        ModelError::InertiaOutOfRange(Body::Base),
    );
    check(
        &|p| p.links[1].inertia = Matrix3::identity() * 1e22,
        ModelError::InertiaOutOfRange(Body::Link(2)),
    );
    check(
        &|p| p.links[6].com.y = -1e5,
        ModelError::LengthOutOfRange(Part::Body(Body::Link(7))),
    );
    // The bounds themselves are accepted, and in f32 too.
    let mut p = good;
    p.links[4].mass = 1e15;
    p.dh[2].d = 1e3;
    let m = Model::new_checked(p).expect("at the bounds");
    assert!(m.cast::<f32>().is_ok());
}

/// The model's messages spell their bounds as text (float formatting would add kilobytes to
/// the flight image): the text must be the constants'.
#[test]
fn model_messages_name_the_bounds_the_checks_use() {
    use spacearm_core::kinematics::{
        MASS_RANGE, MAX_ANGLE, MAX_INERTIA, MAX_LENGTH, MIN_BASE_INERTIA,
    };
    let cases = [
        (
            ModelError::LengthOutOfRange(Part::Tool),
            format!("±{MAX_LENGTH:e} m"),
        ),
        (
            ModelError::AngleOutOfRange(Part::Dh(1)),
            format!("±{MAX_ANGLE:e} rad"),
        ),
        (
            ModelError::MassOutOfRange(Body::Base),
            format!("[{:e}, {:e}] kg", MASS_RANGE[0], MASS_RANGE[1]),
        ),
        (
            ModelError::InertiaOutOfRange(Body::Base),
            format!("±{MAX_INERTIA:e}"),
        ),
        (
            ModelError::InertiaOutOfRange(Body::Base),
            format!("least {MIN_BASE_INERTIA:e}"),
        ),
    ];
    for (e, text) in cases {
        assert!(e.to_string().contains(&text), "{e} lacks {text:?}");
    }
}
