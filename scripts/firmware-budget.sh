#!/usr/bin/env bash
# Counts the instructions the firmware executes to decode one full 5-robot command frame,
# byte by byte, and apply it (one control tick): the `qemu-bench` image runs in QEMU with one
# instruction per translation block (-singlestep) and every block logged (-d exec,nochain);
# the instructions between the markers `bench_start` and `bench_end` are counted. Fails when
# the count is over the budget (5,000). Needs scripts/build-firmware.sh to have run.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
elf="$root/firmware/boards/target/thumbv7em-none-eabihf/release/qemu-bench"
budget=5000
[ -f "$elf" ] || { echo "no $elf: run scripts/build-firmware.sh first" >&2; exit 1; }
command -v qemu-system-arm >/dev/null || { echo "qemu-system-arm is not installed" >&2; exit 1; }
addr() { # a Thumb symbol's address, without the Thumb bit, as 8 hex digits
  local v
  v=$(readelf -s -W "$elf" | awk -v s="$1" '$8 == s { print $2; exit }')
  [ -n "$v" ] || { echo "symbol $1 not in $elf" >&2; exit 1; }
  printf '%08x' $(( 16#$v & ~1 ))
}
start=$(addr bench_start)
end=$(addr bench_end)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
timeout 120 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -display none -monitor none \
  -serial null -semihosting-config enable=on,target=native -singlestep -d exec,nochain \
  -D "$log" -kernel "$elf" || { echo "the bench image failed (its self-check or QEMU)" >&2; exit 1; }
# Log lines: "Trace N: HOSTPTR [cs_base/PC/flags/cflags] symbol"; one per instruction here.
count=$(awk -v s="$start" -v e="$end" '
  /^Trace/ { split($4, f, "/"); pc = f[2];
             if (pc == s && !on) { on = 1; n = 0; next }
             if (pc == e && on) { print n; exit }
             if (on) n++ }' "$log")
[ -n "$count" ] || { echo "markers not found in the trace" >&2; exit 1; }
verdict=ok
[ "$count" -le "$budget" ] || verdict="OVER BUDGET"
echo "decode + apply a full 5-robot frame: $count instructions (budget $budget) $verdict"
[ "$count" -le "$budget" ]
