# Shared helpers for the firmware scripts (sourced, not run).
# Maps a target (or m4/m3 shorthand) to its QEMU machine, finds tools.

fw_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
fw_target_dir="${CARGO_TARGET_DIR:-$fw_root/target}"

# fw_resolve TARGET -> sets FW_TARGET FW_MACHINE FW_CPU FW_LABEL
fw_resolve() {
    case "$1" in
        m4 | m4f | thumbv7em-none-eabihf)
            FW_TARGET=thumbv7em-none-eabihf FW_MACHINE=mps2-an386 FW_CPU=cortex-m4 FW_LABEL=m4f ;;
        m3 | thumbv7m-none-eabi)
            FW_TARGET=thumbv7m-none-eabi FW_MACHINE=lm3s6965evb FW_CPU=cortex-m3 FW_LABEL=m3 ;;
        *)
            echo "unknown target '$1' (use thumbv7em-none-eabihf|m4 or thumbv7m-none-eabi|m3)" >&2
            return 2 ;;
    esac
}

# The firmware's binaries (firmware-example/src/bin/), flight first.
FW_BINS="flight scenario bench f32-reference replan arm"

# fw_elf BIN -> the release ELF of firmware binary BIN (flight, scenario, bench, f32-reference,
# replan, arm)
fw_elf() {
    echo "$fw_target_dir/$FW_TARGET/release/$1"
}

# fw_build BIN [cargo args...] -> builds that release binary for $FW_TARGET (the scenario
# needs the ground station's half of the protocol: feature `ground`; the arm image its
# ground-computed table: feature `arm`)
fw_build() {
    local bin="$1" feats=()
    shift
    [[ "$bin" == scenario || "$bin" == replan ]] && feats=(--features ground)
    [[ "$bin" == arm ]] && feats=(--features arm)
    (cd "$fw_root" && cargo build -q -p firmware-example --release --target "$FW_TARGET" --bin "$bin" "${feats[@]}" "$@")
}

# LLVM binutils shipped with rustup's llvm-tools component.
fw_llvm_bin() {
    local sysroot host
    sysroot="$(rustc --print sysroot)"
    host="$(rustc -vV | sed -n 's/^host: //p')"
    echo "$sysroot/lib/rustlib/$host/bin"
}

# Sets `begin` and `end` to the addresses (0x...) of the instruction-count markers
# spacearm_mark_begin and spacearm_mark_end in ELF $1 (llvm-nm, else the system's nm); exits
# when either is missing.
fw_markers() {
    local elf="$1" nm
    nm="$(fw_llvm_bin)/llvm-nm"
    [[ -x "$nm" ]] || nm=nm
    begin="$("$nm" "$elf" | awk '$3 == "spacearm_mark_begin" { print "0x" $1 }')"
    end="$("$nm" "$elf" | awk '$3 == "spacearm_mark_end" { print "0x" $1 }')"
    [[ -n "$begin" && -n "$end" ]] || { echo "marker symbols not found in $elf" >&2; exit 1; }
}

fw_qemu_args() {
    echo "-machine $FW_MACHINE -cpu $FW_CPU -nographic -semihosting-config enable=on,target=native"
}
