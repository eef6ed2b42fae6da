//! The measured segments: the planner alone between the instruction-count markers.
//!
//! The QEMU plugin (`tools/qemu-insn-plugin`) counts guest instructions executed between a
//! call of [`spacearm_mark_begin`] and the next call of [`spacearm_mark_end`], finding them by
//! symbol name (`scripts/fw-insn-count.sh`). The bodies differ (the value stored) so LLVM
//! cannot merge the two into one address, and go through `black_box` so the calls are not
//! deleted as side-effect free.

use core::sync::atomic::{AtomicU32, Ordering};

use cortex_m_semihosting::hprintln;
use spacearm_core::colony::Kernel;

use super::plan::{PRESETS, check_grid, load_paper_scene, run_to_end};
use super::{FwError, SEEDS};
use crate::core_planner::CorePlanner;
use crate::decimal::Decimal9;
use crate::planner::StepPlanner;
use crate::protocol::{Algorithm, PlanRequest, Preset};

static MARK: AtomicU32 = AtomicU32::new(0);

/// Start of a measured region.
// `no_mangle` is unsafe in edition 2024 (symbol clashes); the name is project-prefixed and
// unique, and the plugin script looks it up.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn spacearm_mark_begin() {
    MARK.store(core::hint::black_box(1), Ordering::SeqCst);
}

/// End of a measured region.
#[allow(unsafe_code)] // as for `spacearm_mark_begin`
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn spacearm_mark_end() {
    MARK.store(core::hint::black_box(2), Ordering::SeqCst);
}

/// Five segments, in time order (the plugin numbers them so): 0 = `load_scene` of the paper
/// preset's grid (scene validation + ratio grid build), 1 = one full improved run (start +
/// all iterations), preset `paper`, seed 1, on it; 2 = the same with preset `tuned` on its
/// detour grid (loaded, unmeasured, between 1 and 2); 3 = the same with preset `robust` (its
/// pheromone reinitialisations and its stopping rule) on that grid; 4 = `load_scene` of the
/// detour grid, measured. Each run prints a `MEASURED` line with its hash and exact length; with
/// `reference` (the seed-1 results of an earlier unmeasured run in the same image) they
/// must be equal bit for bit.
pub fn measured_run<K: Kernel>(
    planner: &mut CorePlanner<K>,
    reference: Option<[Option<(u64, f64)>; 2]>,
) -> Result<(), FwError> {
    let ratio = Preset::Paper.heuristic();
    spacearm_mark_begin();
    let loaded = load_paper_scene(planner, ratio);
    spacearm_mark_end();
    loaded.map_err(FwError::Planner)?;
    check_grid(planner, ratio)?;
    hprintln!(
        "MEASURED segment=0 what=load_scene heuristic={} (scene checks + grid build)",
        ratio.name()
    );
    // The presets the images plan, then the robust preset (the host's default, with its
    // stopping rule), measured only.
    let measured = [PRESETS[0], PRESETS[1], Preset::Robust];
    for (i, preset) in measured.into_iter().enumerate() {
        let heuristic = preset.heuristic();
        if check_grid(planner, heuristic).is_err() {
            load_paper_scene(planner, heuristic).map_err(FwError::Planner)?;
            check_grid(planner, heuristic)?;
        }
        let req = PlanRequest {
            seed: SEEDS[0],
            algorithm: Algorithm::Improved,
            preset,
        };
        spacearm_mark_begin();
        let started = planner.start(&req);
        let steps = match started {
            Ok(()) => run_to_end(planner),
            Err(e) => Err(FwError::Planner(e)),
        };
        spacearm_mark_end();
        let steps = steps?;
        let mut points = heapless::Vec::new();
        let _ = planner.best(&mut points);
        let hash = planner.hash().ok_or(FwError::PlanFailed(req.seed))?;
        let length = planner
            .best_length_f64()
            .ok_or(FwError::PlanFailed(req.seed))?;
        hprintln!(
            "MEASURED segment={} what=run preset={} heuristic={} seed={} slices={} hash={:016x} length={} waypoints={}",
            i + 1,
            preset.name(),
            heuristic.name(),
            req.seed,
            steps,
            hash,
            Decimal9(length),
            points.len()
        );
        if let Some(r) = reference {
            // The robust run has no earlier run to compare with (the images plan `PRESETS`).
            match r.get(i).copied() {
                None => {}
                Some(Some((h, l))) if h == hash && l.to_bits() == length.to_bits() => {}
                _ => return Err(FwError::Nondeterministic),
            }
        }
    }
    let detour = Preset::Tuned.heuristic();
    spacearm_mark_begin();
    let loaded = load_paper_scene(planner, detour);
    spacearm_mark_end();
    loaded.map_err(FwError::Planner)?;
    check_grid(planner, detour)?;
    hprintln!(
        "MEASURED segment={} what=load_scene heuristic={} (scene checks + grid build)",
        measured.len() + 1,
        detour.name()
    );
    Ok(())
}

/// Calibration workload for the plugin: loops of N, 2N and 4N iterations, each between its
/// own pair of markers, so the counts must scale linearly.
pub fn calibrate() {
    #[inline(never)]
    fn workload(n: u32) -> u32 {
        let mut acc = 0u32;
        for i in 0..core::hint::black_box(n) {
            acc = acc.wrapping_mul(31).wrapping_add(core::hint::black_box(i));
        }
        acc
    }
    for (segment, n) in [1000u32, 2000, 4000].into_iter().enumerate() {
        spacearm_mark_begin();
        let acc = workload(n);
        spacearm_mark_end();
        hprintln!("CALIBRATE segment={} iters={} acc={}", segment, n, acc);
    }
}
