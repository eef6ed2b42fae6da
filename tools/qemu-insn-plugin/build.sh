#!/usr/bin/env bash
# Builds the instruction-count QEMU plugin. Prints the path of the .so.
# Usage: tools/qemu-insn-plugin/build.sh [OUT_DIR]   (default: $CARGO_TARGET_DIR or target)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-${CARGO_TARGET_DIR:-$root/target}/qemu-insn-plugin}"
mkdir -p "$out"
cc="${CC:-gcc}"
"$cc" -O2 -std=c11 -Wall -Wextra -Werror -fPIC -shared -fvisibility=hidden \
    -o "$out/libinsn_count.so" "$here/insn_count.c"
echo "$out/libinsn_count.so"
