#!/usr/bin/env bash
# Counts guest instructions executed between spacearm_mark_begin() and
# spacearm_mark_end() in the firmware, with the project's QEMU TCG plugin.
#
# Usage: scripts/fw-insn-count.sh <target> [--calibrate | --f32 | --replan]
#   target: thumbv7em-none-eabihf (m4) or thumbv7m-none-eabi (m3)
#   (default)    the bench image (src/bin/bench.rs, the fixed-point colony).
#   --calibrate: the bench image with feature insn-calibrate (loops of 1000, 2000, 4000
#                iterations between markers); checks the counts are linear.
#   --f32:       the f32-reference image (the f32 colony kernel).
#   --replan:    the replan image (src/bin/replan.rs): the cold timed plan, the warm replan
#                of the first update and the warm replan of the first update after the
#                surprise (scenes/moving/crossing-fw.toml).
#   --replan-periods: the replan image with feature replan-periods: every control period's
#                planning slice is a segment; prints their number, the largest (and which)
#                and the mean.
#   --arm:       the arm image (src/bin/arm.rs, M4F only): the start solve, the six entries
#                recomputed on board (tracking::ArmPoints::at, soft f64) and the arm colony's
#                run (Colony::step_arm, preset paper, seed 1).
# Prints: INSNS target=<t> kernel=<fixed|f32> segment=<i> what=<w> count=<n>
#         (calibrate: one line per segment)
set -euo pipefail
source "$(dirname "$0")/fw-common.sh"

[[ $# -ge 1 ]] || { sed -n 2,10p "$0" >&2; exit 2; }
fw_resolve "$1"
calibrate=0
kernel=fixed
case "${2:-}" in
    "") ;;
    --calibrate) calibrate=1 ;;
    --f32) kernel=f32 ;;
    --replan) kernel=replan ;;
    --replan-periods) kernel=replan-periods ;;
    --arm) kernel=arm ;;
    *) echo "unknown option '$2'" >&2; exit 2 ;;
esac

plugin="$("$fw_root/tools/qemu-insn-plugin/build.sh" "$fw_target_dir/qemu-insn-plugin")"
image=bench
features=()
[[ $calibrate == 1 ]] && features=(--features insn-calibrate)
[[ $kernel == f32 ]] && image=f32-reference
[[ $kernel == replan ]] && image=replan
[[ $kernel == replan-periods ]] && image=replan && features=(--features replan-periods)
[[ $kernel == arm ]] && image=arm
fw_build "$image" "${features[@]}"
elf="$(fw_elf "$image")"

fw_markers "$elf"

# The replan image's cold plan is its first 300 periods (crossing-fw.toml: 30 iterations of
# 20 ants, 2 a period); the plugin reports the largest period after it too.
tail=""
[[ $kernel == replan-periods ]] && tail=",tail_from=300"
log="$(mktemp)"
out="$(mktemp)"
trap 'rm -f "$log" "$out"' EXIT
set +e
# shellcheck disable=SC2046
qemu-system-arm $(fw_qemu_args) -kernel "$elf" \
    -plugin "$plugin,begin=$begin,end=$end$tail" -d plugin -D "$log" >"$out" 2>&1
rc=$?
set -e
if [[ $rc -ne 0 ]]; then
    cat "$out" >&2
    echo "firmware exited with status $rc" >&2
    exit 1
fi
grep -E '^(MEASURED|CALIBRATE|REPLAN scene|ARMENTRY|ARMCHECK|PLAN .*objective=arm)' "$out" || true
grep '^insn_count:' "$log" >&2 || { echo "plugin printed nothing" >&2; exit 1; }

mapfile -t counts < <(sed -n 's/^insn_count: segment=[0-9]* count=\([0-9]*\)$/\1/p' "$log")
if [[ $kernel == replan-periods ]]; then
    summary="$(grep '^insn_count: segments=' "$log")"
    n="$(sed -n 's/.*segments=\([0-9]*\).*/\1/p' <<<"$summary")"
    sum="$(sed -n 's/.* total=\([0-9]*\).*/\1/p' <<<"$summary")"
    max="$(sed -n 's/^insn_count: max=\([0-9]*\) segment=\([0-9]*\)$/\1 \2/p' "$log")"
    [[ -n "$max" && "$n" -gt 0 ]] || { echo "no period measured" >&2; exit 1; }
    echo "INSNS target=$FW_TARGET kernel=fixed what=planning-periods count=$n mean=$((sum / n)) max=${max% *} max_period=${max#* }"
    warm="$(sed -n 's/^insn_count: tail_from=300 max=\([0-9]*\) segment=\([0-9]*\)$/\1 \2/p' "$log")"
    echo "INSNS target=$FW_TARGET kernel=fixed what=replanning-periods from=300 max=${warm% *} max_period=${warm#* }"
elif [[ $kernel == replan ]]; then
    [[ ${#counts[@]} -eq 3 ]] || { echo "expected 3 measured segments, got ${#counts[@]}" >&2; exit 1; }
    what=(cold-plan warm-replan-first warm-replan-after-surprise)
    for i in 0 1 2; do
        echo "INSNS target=$FW_TARGET kernel=fixed segment=$i what=${what[$i]} count=${counts[$i]}"
    done
elif [[ $kernel == arm ]]; then
    # Segments, as src/bin/arm.rs runs them: 0 the start solve, 1-6 the entries recomputed
    # on board (ARMENTRY lines, in order), 7 the arm colony's run.
    [[ ${#counts[@]} -eq 8 ]] || { echo "expected 8 measured segments, got ${#counts[@]}" >&2; exit 1; }
    what=(start-solve entry-1 entry-2 entry-3 entry-4 entry-5 entry-6 arm-colony-run)
    for i in 0 1 2 3 4 5 6 7; do
        echo "INSNS target=$FW_TARGET kernel=fixed segment=$i what=${what[$i]} count=${counts[$i]}"
    done
elif [[ $calibrate == 0 ]]; then
    # Segments, as the image's MEASURED lines say: 0 load_scene of the ratio grid,
    # 1 full improved run preset=paper, 2 full improved run preset=tuned (detour grid),
    # 3 full improved run preset=robust (same grid; restarts, stopping rule),
    # 4 load_scene of the detour grid.
    [[ ${#counts[@]} -eq 5 ]] || { echo "expected 5 measured segments, got ${#counts[@]}" >&2; exit 1; }
    what=(load_scene-ratio run-paper run-tuned run-robust load_scene-detour)
    for i in 0 1 2 3 4; do
        echo "INSNS target=$FW_TARGET kernel=$kernel segment=$i what=${what[$i]} count=${counts[$i]}"
    done
else
    iters=(1000 2000 4000)
    [[ ${#counts[@]} -eq 3 ]] || { echo "expected 3 calibration segments, got ${#counts[@]}" >&2; exit 1; }
    for i in 0 1 2; do
        echo "INSNS target=$FW_TARGET segment=$i iters=${iters[$i]} count=${counts[$i]}"
    done
    d1=$((counts[1] - counts[0]))   # 1000 more iterations
    d2=$((counts[2] - counts[1]))   # 2000 more iterations
    echo "INSNS-CAL target=$FW_TARGET per_iter=$((d1 / 1000)) (d(2000-1000)=$d1 d(4000-2000)=$d2) fixed=$((counts[0] - d1))"
    if [[ $d2 -ne $((2 * d1)) || $d1 -le 0 ]]; then
        echo "counts are not linear in the iteration count" >&2
        exit 1
    fi
fi
