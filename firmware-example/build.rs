//! Selects the linker memory map for the target being built.
//!
//! The two QEMU boards have different memory maps, so each target gets its own
//! `memory.x` (copied to `OUT_DIR`, where cortex-m-rt's `link.x` finds it). The
//! board is also exposed as a cfg so the binary can name it and pick its clock.
//! Host builds (tests, `cargo build --workspace`) need neither.
//!
//! It also compiles the extra scenes of `SPACEARM_FW_SCENES` in (`build/scenes.rs`), on
//! every target, so that the host tests see the same list as the images.

use std::{env, fs, path::PathBuf};

#[cfg(feature = "arm")]
#[path = "build_arm.rs"]
mod arm;
#[path = "build/scenes.rs"]
mod scenes;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=build/scenes.rs");
    extra_scenes();
    println!("cargo:rerun-if-changed=memory-mps2-an386.x");
    println!("cargo:rerun-if-changed=memory-lm3s6965.x");
    println!("cargo:rustc-check-cfg=cfg(board_mps2_an386)");
    println!("cargo:rustc-check-cfg=cfg(board_lm3s6965)");

    let target = env::var("TARGET").unwrap_or_default();
    let (memory, board) = match target.as_str() {
        "thumbv7em-none-eabihf" => ("memory-mps2-an386.x", "board_mps2_an386"),
        "thumbv7m-none-eabi" => ("memory-lm3s6965.x", "board_lm3s6965"),
        _ => return,
    };
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    fs::copy(memory, out.join("memory.x")).expect("copy memory map to OUT_DIR");
    println!("cargo:rustc-cfg={board}");
    #[cfg(feature = "arm")]
    if board == "board_mps2_an386" {
        // The arm image alone gets the board's 4 MiB of RAM: its own memory.x, in a
        // directory searched before the shared one (linker arguments keep this order).
        println!("cargo:rerun-if-changed=memory-mps2-an386-arm.x");
        let dir = out.join("arm");
        fs::create_dir_all(&dir).expect("create OUT_DIR/arm");
        fs::copy("memory-mps2-an386-arm.x", dir.join("memory.x")).expect("copy arm memory map");
        println!("cargo:rustc-link-arg-bin=arm=-L{}", dir.display());
        arm::generate(&out);
    }
    // For the binaries only (a `rustc-link-search` would come before every linker argument).
    println!("cargo:rustc-link-arg-bins=-L{}", out.display());
}

/// Writes `$OUT_DIR/extra_scenes.rs` from `SPACEARM_FW_SCENES`; a scene that cannot be read
/// or does not fit the firmware is a build error.
fn extra_scenes() {
    println!("cargo:rerun-if-env-changed={}", scenes::VAR);
    let list = env::var(scenes::VAR).unwrap_or_default();
    let manifest = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let root = manifest.parent().map(PathBuf::from).unwrap_or(manifest);
    let (source, paths) = match scenes::generate(&list, &root) {
        Ok(done) => done,
        Err(why) => {
            // Cargo fails the build with this message.
            println!("cargo::error={why}");
            return;
        }
    };
    for p in paths {
        println!("cargo:rerun-if-changed={}", p.display());
    }
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    fs::write(out.join("extra_scenes.rs"), source).expect("write extra_scenes.rs");
}
