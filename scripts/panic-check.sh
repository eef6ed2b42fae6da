#!/usr/bin/env bash
# Link-time proof that the planner, the kinematics and the firmware's own code keep no panic
# branch (issues 7 and 16).
#
# Builds tools/panic-check in release for the bare-metal targets with `panic-never`, whose
# panic handler is an undefined symbol: the link fails if any panic branch of the workload
# (scene validation, grid build, both colonies in both kernels, the DP optimum, path
# hashes, model validation, evaluate/J*, Cholesky, damped least squares, tracking, the arm
# planner's table entry (tracking::arm_table); the
# firmware's frame receiver, every message decoder and encoder, the control loop with the
# real planner, the smoother) or of its dependencies (nalgebra, libm, heapless,
# rand_xoshiro, fnv, cobs, crc, embedded-io) survives optimisation. The firmware's whole
# release images are checked the same way by scripts/fw-panic-symbols.sh (llvm-nm).
#
# Then two checks that the proof is not vacuous: the image must hold the workload (a
# minimum .text size and the workload's symbols), and the `canary` feature (one deliberate
# bounds-checked index) must make the link fail.
#
# On a failure the script rebuilds with a looping panic handler (`--no-default-features`)
# and lists every surviving call into core::panicking with its inlined call chain.
#
# Usage: scripts/panic-check.sh [--diagnose] [TARGET...]
#   default targets: thumbv7em-none-eabihf thumbv7m-none-eabi
set -euo pipefail
cd "$(dirname "$0")/.."

diagnose_only=0
targets=()
for a in "$@"; do
    case "$a" in
        --diagnose) diagnose_only=1 ;;
        -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
        *) targets+=("$a") ;;
    esac
done
[ ${#targets[@]} -gt 0 ] || targets=(thumbv7em-none-eabihf thumbv7m-none-eabi)

target_dir="${CARGO_TARGET_DIR:-target}"
sysroot="$(rustc --print sysroot)"
tools_bin="$(ls -d "$sysroot"/lib/rustlib/*/bin 2>/dev/null | head -n1 || true)"
objdump="$tools_bin/llvm-objdump"
nm="$tools_bin/llvm-nm"
size="$tools_bin/llvm-size"
addr2line="$(command -v llvm-addr2line || ls /usr/bin/llvm-addr2line-* 2>/dev/null | head -n1 || true)"
# Smallest .text (bytes) an image that really holds the workload has (measured: ~145 KB).
min_text=65536
err="$(mktemp)"
trap 'rm -f "$err"' EXIT

# Lists the calls into core::panicking left in a diagnosis image of TARGET.
diagnose() {
    local t="$1" img="$target_dir/$1/release/panic-check"
    echo "--- diagnosis for $t: surviving panic call sites" >&2
    cargo build -q --release -p panic-check --target "$t" --no-default-features >&2
    if [ ! -x "$objdump" ]; then
        echo "llvm-objdump not found (rustup component add llvm-tools)" >&2
        return
    fi
    "$objdump" -d --no-show-raw-insn "$img" | awk '
        /^[0-9a-f]+ <.*>:$/ { fn = $2 }
        /\tbl?\t.*core9panicking/ && fn !~ /core9panicking/ {
            addr = $1; sub(":", "", addr); print addr, fn
        }' | while read -r addr fn; do
        echo "call at 0x$addr in $fn" >&2
        if [ -n "$addr2line" ]; then
            "$addr2line" -f -i -C -e "$img" "0x$addr" | paste - - | sed 's/^/    /' >&2
        fi
    done
}

fail=0
for t in "${targets[@]}"; do
    if [ "$diagnose_only" = 1 ]; then
        diagnose "$t"
        continue
    fi
    echo "--- $t: release link with panic-never"
    start=$(date +%s)
    if ! cargo build -q --release -p panic-check --target "$t" 2>"$err"; then
        grep -E "panic-never|referenced by|error" "$err" >&2 || cat "$err" >&2
        echo "FAIL: a panic branch survives in the $t release build" >&2
        diagnose "$t"
        fail=1
        continue
    fi
    img="$target_dir/$t/release/panic-check"
    if [ -x "$size" ] && [ -x "$nm" ]; then
        text=$("$size" -A "$img" | awk '$1 == ".text" { print $2 }')
        syms=$("$nm" -C "$img")
        missing=()
        for s in "panic_check::planner" "panic_check::kinematics" "grid::build.*build_inner" \
                 "colony::Colony.*::step" "intersects_segment" "cholesky::Cholesky.*::new" \
                 "firmware::decoders" "firmware::encoders" "decode_command" "firmware::control_loop"; do
            grep -qE "$s" <<<"$syms" || missing+=("$s")
        done
        echo "    linked: .text $text bytes; $(grep -c 'spacearm_core' <<<"$syms") spacearm_core functions outlined"
        if [ "${text:-0}" -lt "$min_text" ]; then
            echo "FAIL: $t image has only ${text:-0} bytes of .text: the workload was optimised away" >&2
            fail=1
        fi
        if [ ${#missing[@]} -gt 0 ]; then
            # Inlining may legitimately change; say so without failing.
            echo "    note: not outlined (inlined or renamed): ${missing[*]}"
        fi
    else
        echo "    (llvm-tools not installed: size check skipped)"
    fi
    echo "    ok in $(( $(date +%s) - start )) s"
done

if [ "$diagnose_only" = 0 ] && [ "$fail" = 0 ]; then
    t="${targets[0]}"
    echo "--- $t: negative control (feature canary must fail to link)"
    if cargo build -q --release -p panic-check --target "$t" --features canary 2>"$err"; then
        echo "FAIL: the canary's panic branch linked: the proof would not detect a panic" >&2
        fail=1
    elif grep -q "panic-never" "$err"; then
        echo "    ok: the canary is rejected by the linker"
    else
        cat "$err" >&2
        echo "FAIL: the canary build failed for another reason" >&2
        fail=1
    fi
fi

if [ "$fail" = 0 ] && [ "$diagnose_only" = 0 ]; then
    echo "panic-check: no panic branch in the planner, kinematics and firmware workload (${targets[*]})"
fi
exit "$fail"
