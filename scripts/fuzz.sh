#!/usr/bin/env bash
# Bounded fuzz run of the fuzz targets (issues 7 and 16), then the corpus replays.
#
#   scripts/fuzz.sh [SECONDS] [--release]
#
# SECONDS is the time budget per target (default $SPACEARM_FUZZ_SECS, else 20). The targets
# (scene TOML; model, golden and raw-byte files; core grid; link frames) run in parallel
# test threads of their own test binaries, two binaries at a time.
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

# Two binaries at a time (the machines have two cores; each fuzz loop is one thread), built
# first so that the two never wait on each other's build lock; the logs print in order.
targets=(fuzz_scene_toml fuzz_cli_files fuzz_core_grid fuzz_frames)
logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
cargo test -q "${profile[@]}" -p spacearm-tests --no-run $(printf -- '--test %s ' "${targets[@]}") >/dev/null 2>&1 || true
run() {
    cargo test -q "${profile[@]}" -p spacearm-tests --test "$1" -- --nocapture >"$logs/$1.log" 2>&1
    echo $? >"$logs/$1.rc"
}
status=0
for ((i = 0; i < ${#targets[@]}; i += 2)); do
    run "${targets[i]}" &
    run "${targets[i + 1]}" &
    wait
done
for t in "${targets[@]}"; do
    [[ "$(cat "$logs/$t.rc")" == 0 ]] || status=1
    grep -E '^\.?FUZZ|test result|FAILED|panicked' "$logs/$t.log" | sed 's/^\.//' || true
done
exit "$status"
