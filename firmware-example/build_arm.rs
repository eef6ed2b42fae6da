//! The arm image's data (feature `arm`, M4F only): the ground's arm table of
//! `scenes/paper.toml`, computed here on the build host by host-sim's library
//! (`armplan::ground`, the core's `ArmPoints::at` per live point) and written to
//! `OUT_DIR/arm_ground.rs` for `src/qemu/arm.rs` to `include!`. In flight this would be an
//! uplink; nothing generated is checked in.

use std::path::Path;

pub fn generate(out: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let scene = root.join("scenes/paper.toml");
    let model = root.join("models/srs7.toml");
    println!("cargo:rerun-if-changed={}", scene.display());
    println!("cargo:rerun-if-changed={}", model.display());
    let ground = host_sim::armplan::ground::GroundArm::for_scene(&scene, Some(&model))
        .unwrap_or_else(|e| panic!("the ground's arm table: {}", e.message));
    std::fs::write(out.join("arm_ground.rs"), ground.rust_source())
        .expect("write OUT_DIR/arm_ground.rs");
}
