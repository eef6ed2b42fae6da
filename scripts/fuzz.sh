#!/usr/bin/env bash
# Bounded fuzz run of the fuzz targets (issues 7 and 16), then the corpus replays.
#
#   scripts/fuzz.sh [SECONDS] [--release]
#
# SECONDS is the time budget per target (default $SPACEARM_FUZZ_SECS, else 20). The targets
# (scene TOML; model, golden and raw-byte files; core grid; link frames) run in parallel
# test threads of their own test binaries, one binary after the other.
# The default profile is the dev profile: overflow checks and debug assertions are on, so
# an arithmetic overflow is a finding (two such core bugs were found this way), and the
# binaries are the ones `cargo test --workspace` already built. `--release` trades those
# checks for about 10-60x more cases per second.
#
# Seeds are deterministic: SPACEARM_FUZZ_SEED (hex, default 5eed). A finding prints its case
# seed and writes its input to SPACEARM_FUZZ_OUT (default: the system temp directory);
# add it under tests/fuzz-corpus/ to keep it as a regression test.
set -euo pipefail
cd "$(dirname "$0")/.."

secs="${SPACEARM_FUZZ_SECS:-20}"
profile=()
for a in "$@"; do
    case "$a" in
        --release) profile=(--release) ;;
        -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
        *) secs="$a" ;;
    esac
done
export SPACEARM_FUZZ_SECS="$secs"

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
status=0
for t in fuzz_scene_toml fuzz_cli_files fuzz_core_grid fuzz_frames; do
    if ! cargo test -q "${profile[@]}" -p spacearm-tests --test "$t" -- --nocapture >"$log" 2>&1; then
        status=1
    fi
    grep -E '^\.?FUZZ|test result|FAILED|panicked' "$log" | sed 's/^\.//' || true
done
exit "$status"
