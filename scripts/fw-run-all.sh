#!/usr/bin/env bash
# Builds both firmware images and runs them in QEMU; fails if either exits
# non-zero or does not print its PLAN, MEM, STACK and DONE lines.
#
# Usage: scripts/fw-run-all.sh [--selftests]
#   --selftests  also build each deliberate-failure image (selftest-panic,
#                selftest-hardfault, selftest-default-handler) and require a
#                non-zero exit from each.
# Without QEMU or a Rust target: fails when CI is set, otherwise skips (exit 0)
# saying why.
set -euo pipefail
source "$(dirname "$0")/fw-common.sh"

selftests=0
[[ "${1:-}" == "--selftests" ]] && selftests=1
timeout_s="${FW_QEMU_TIMEOUT:-120}"

missing=()
command -v qemu-system-arm >/dev/null || missing+=("qemu-system-arm not installed (apt-get install qemu-system-arm)")
for t in thumbv7em-none-eabihf thumbv7m-none-eabi; do
    [[ -d "$(rustc --print sysroot)/lib/rustlib/$t" ]] || missing+=("Rust target $t not installed (rustup target add $t)")
done
if [[ ${#missing[@]} -gt 0 ]]; then
    for m in "${missing[@]}"; do echo "fw-run-all: $m" >&2; done
    if [[ -n "${CI:-}" ]]; then
        echo "fw-run-all: FAILED (CI is set and the firmware cannot be run)" >&2
        exit 1
    fi
    echo "fw-run-all: SKIPPED (CI not set)"
    exit 0
fi

run_image() { # target features... ; sets RUN_RC and RUN_OUT
    local feats=()
    [[ $# -gt 1 ]] && feats=(--features "$2")
    (cd "$fw_root" && cargo build -q -p firmware-example --release --target "$FW_TARGET" "${feats[@]}")
    set +e
    # shellcheck disable=SC2046
    RUN_OUT="$(timeout "$timeout_s" qemu-system-arm $(fw_qemu_args) -kernel "$(fw_elf)" 2>&1)"
    RUN_RC=$?
    set -e
}

passed=0
failed=0
for t in thumbv7em-none-eabihf thumbv7m-none-eabi; do
    fw_resolve "$t"
    run_image "$t"
    echo "--- $FW_TARGET on $FW_MACHINE (exit $RUN_RC)"
    echo "$RUN_OUT"
    ok=1
    [[ $RUN_RC -eq 0 ]] || { echo "FAIL $FW_TARGET: exit status $RUN_RC" >&2; ok=0; }
    # SPEC section 7's four fields first; the image appends preset, kernel, ...
    for want in '^PLAN scene=[^ ]+ seed=[0-9]+ length=-?[0-9]+\.[0-9]+ hash=[0-9a-f]{16}( |$)' '^MEM ' '^STACK ' '^DONE ok$'; do
        grep -Eq "$want" <<<"$RUN_OUT" || { echo "FAIL $FW_TARGET: no line matching /$want/" >&2; ok=0; }
    done
    plans="$(grep -c '^PLAN ' <<<"$RUN_OUT" || true)"
    [[ $plans -eq 6 ]] || { echo "FAIL $FW_TARGET: $plans PLAN lines, expected 6 (3 seeds x 2 presets)" >&2; ok=0; }
    if [[ $ok == 1 ]]; then passed=$((passed + 1)); else failed=$((failed + 1)); fi

    if [[ $selftests == 1 ]]; then
        for f in selftest-panic selftest-hardfault selftest-default-handler; do
            run_image "$t" "$f"
            if [[ $RUN_RC -ne 0 && $RUN_RC -ne 124 ]]; then
                echo "ok   $FW_TARGET $f: exit $RUN_RC ($(grep -E '^(PANIC|HARDFAULT|UNEXPECTED)' <<<"$RUN_OUT" | head -1))"
                passed=$((passed + 1))
            else
                echo "FAIL $FW_TARGET $f: exit $RUN_RC, expected a non-zero exit (124 = timeout)" >&2
                failed=$((failed + 1))
            fi
        done
    fi
done
# Leave the normal images built (the selftest builds replace the ELF).
if [[ $selftests == 1 ]]; then
    for t in thumbv7em-none-eabihf thumbv7m-none-eabi; do
        (cd "$fw_root" && cargo build -q -p firmware-example --release --target "$t")
    done
fi
echo "fw-run-all: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
