#!/usr/bin/env bash
# Section sizes of the firmware images (llvm-size from rustup's llvm-tools), checked against
# issue 4's flash budget (whole image <= 128 KiB; the replan and arm images have their own).
#
# Usage: scripts/fw-size.sh [target...]   (default: both targets; every binary)
# Prints: SIZE target=<t> bin=<b> text=<n> data=<n> bss=<n> flash=<text+data>
set -euo pipefail
source "$(dirname "$0")/fw-common.sh"

targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(thumbv7em-none-eabihf thumbv7m-none-eabi)
size="$(fw_llvm_bin)/llvm-size"
[[ -x "$size" ]] || { echo "llvm-size not found: rustup component add llvm-tools" >&2; exit 1; }
status=0
for t in "${targets[@]}"; do
    fw_resolve "$t"
    for bin in $FW_BINS; do
        fw_build "$bin"
        # Berkeley format: text (incl. .rodata and vector table), data, bss.
        read -r text data bss _ < <("$size" -B "$(fw_elf "$bin")" | awk 'NR == 2 { print $1, $2, $3 }')
        flash=$((text + data))
        # The replan image (M4F board: 4 MiB of flash; M3: 256 KiB) has 32 KiB more: both
        # colonies, the moving test's f32 certificates, and since the mover updates come
        # over the link the control loop and the protocol too
        # (firmware-example/src/qemu/mod.rs, REPLAN_FLASH_BUDGET; stated in the README).
        flash_budget=$((128 * 1024))
        [[ $bin == replan ]] && flash_budget=$((160 * 1024))
        # The arm image (M4F only; the M3's refuses the objective) carries the ground's arm
        # table (145 KB) and its table's initial image (164 KB of .data): 512 KiB
        # (firmware-example/src/bin/arm.rs, ARM_FLASH_BUDGET; stated in the README).
        [[ $bin == arm ]] && flash_budget=$((512 * 1024))
        echo "SIZE target=$FW_TARGET bin=$bin text=$text data=$data bss=$bss flash=$flash"
        if [[ $flash -gt $flash_budget ]]; then
            echo "  over the flash budget of $flash_budget bytes" >&2
            status=1
        fi
    done
done
exit $status
