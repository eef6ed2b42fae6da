#!/usr/bin/env bash
# Where the instructions of one measured segment go: runs the firmware with the
# instruction-count plugin's per-address profile and sums the counts by
# function (llvm-nm) and by source line (llvm-objdump -l, innermost inlined
# line), hottest first.
#
# Usage: scripts/fw-insn-profile.sh <target> [--f32] [segment] [top]
#   target:  thumbv7em-none-eabihf (m4) or thumbv7m-none-eabi (m3)
#   --f32:   the f32-reference image (default: the bench image)
#   segment: 0 load_scene, 1 run preset=paper (default), 2 run preset=tuned
#   top:     rows per table (default 25)
# Prints: PROFILE total=<n> (equals the segment's INSNS count), then the tables.
# Leaves the raw profile in $CARGO_TARGET_DIR/fw-profile-<label>-<kernel>-<segment>.txt
set -euo pipefail
source "$(dirname "$0")/fw-common.sh"

[[ $# -ge 1 ]] || { sed -n 2,13p "$0" >&2; exit 2; }
fw_resolve "$1"
shift
kernel=fixed
image=bench
if [[ "${1:-}" == "--f32" ]]; then
    kernel=f32
    image=f32-reference
    shift
fi
segment="${1:-1}"
top="${2:-25}"

plugin="$("$fw_root/tools/qemu-insn-plugin/build.sh" "$fw_target_dir/qemu-insn-plugin")"
fw_build "$image"
elf="$(fw_elf "$image")"
bin="$(fw_llvm_bin)"
fw_markers "$elf"

prof="$fw_target_dir/fw-profile-$FW_LABEL-$kernel-$segment.txt"
log="$(mktemp)"
out="$(mktemp)"
dis="$(mktemp)"
syms="$(mktemp)"
trap 'rm -f "$log" "$out" "$dis" "$syms"' EXIT
set +e
# shellcheck disable=SC2046
qemu-system-arm $(fw_qemu_args) -kernel "$elf" \
    -plugin "$plugin,begin=$begin,end=$end,profile=$prof,profile_segment=$segment" \
    -d plugin -D "$log" >"$out" 2>&1
rc=$?
set -e
[[ $rc -eq 0 ]] || { cat "$out" >&2; echo "firmware exited with status $rc" >&2; exit 1; }
grep -q "profile segment=$segment written" "$log" || { cat "$log" >&2; exit 1; }
grep "^insn_count: segment=$segment " "$log"

"$bin/llvm-nm" -n -S -C --defined-only "$elf" >"$syms"
"$bin/llvm-objdump" -d -l --no-show-raw-insn -C "$elf" >"$dis"
python3 - "$prof" "$syms" "$dis" "$top" "$fw_root" <<'EOF'
import bisect, collections, re, sys
prof, syms, dis, top, root = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
counts = {}
for line in open(prof):
    a, n = line.split()
    counts[int(a, 16)] = int(n)
total = sum(counts.values())
print(f"PROFILE total={total}")

# Functions: text symbols with sizes.
funcs = []
for line in open(syms):
    p = line.split(None, 3)
    if len(p) == 4 and p[2] in "tTwW":
        funcs.append((int(p[0], 16) & ~1, int(p[1], 16), p[3].strip()))
funcs.sort()
starts = [f[0] for f in funcs]
by_func = collections.Counter()
for a, n in counts.items():
    i = bisect.bisect_right(starts, a) - 1
    name = "?"
    if i >= 0 and a < funcs[i][0] + max(funcs[i][1], 2):
        name = re.sub(r"::h[0-9a-f]{16}$", "", funcs[i][2])
    by_func[name] += n

# Source lines: llvm-objdump -l prints "; /path/file.rs:LINE" before the
# instructions it covers (the innermost inlined location).
by_line = collections.Counter()
loc = "?"
insn = re.compile(r"^\s*([0-9a-f]+):\s")
for line in open(dis):
    if line.startswith("; ") and re.search(r":\d+$", line.strip()):
        loc = line[2:].strip().replace(root + "/", "")
        loc = re.sub(r"^.*/(rustc|\.cargo/registry/src)/[^/]+/", r"<\1>/", loc)
        continue
    m = insn.match(line)
    if m:
        a = int(m.group(1), 16)
        if a in counts:
            by_line[loc] += counts[a]

def table(title, c):
    print(f"\n{title}  (instructions, share of {total})")
    for k, v in c.most_common(top):
        print(f"{v:>12} {100.0 * v / total:6.2f}%  {k[:150]}")

table("by function", by_func)
table("by source line (innermost inlined)", by_line)
EOF
