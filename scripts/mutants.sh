#!/usr/bin/env bash
# Shows that the tests guard what they claim to (issue 13): on a scratch copy of the committed
# tree, applies each mutation below one at a time, runs the tests that must catch it and
# reports each as killed (the tests fail) or SURVIVED. The same tests are first run on the
# unmutated copy, where they must pass. Two checks that are not code mutations follow: the
# QEMU test with an image missing under CI, and with an image older than its sources.
#
# Slow (a fresh debug build, and the firmware images rebuilt for every QEMU run): run by hand,
# not in CI. Needs what .ci/run installs (qemu-system-arm, the firmware toolchain).
#
# Usage: scripts/mutants.sh            (exit status: 0 when every mutation is killed)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scratch=$(mktemp -d /tmp/cmunited-mutants.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
git -C "$root" archive HEAD | tar -x -C "$scratch"
cd "$scratch"
# The toolchain script finds rustup's target or Debian's rustc-web by itself.
log="$scratch/log"

qemu_test() { scripts/build-firmware.sh >>"$log" 2>&1 && REQUIRE_QEMU=1 cargo test -q -p system-tests --test qemu_firmware; }
fuzz() { cargo test -q -p firmware --test fuzz; }
core_tests() { cargo test -q -p firmware --test core; }
failsafe_unit() { cargo test -q -p firmware --lib failsafe; }
closed_loop() { cargo test -q -p system-tests --test closed_loop; }
perception() { cargo test -q -p system-tests --test perception; }

# name | file | text | replacement | tests that must fail
mutations=(
  "CRC check removed|proto/src/wire.rs|if computed != carried {|if false \&\& computed != carried {|fuzz qemu_test"
  "sequence check removed|firmware/src/link.rs|&& !is_newer(frame.seq, last)|\&\& false \&\& !is_newer(frame.seq, last)|fuzz core_tests qemu_test"
  "failsafe never trips|firmware/src/failsafe.rs|Some(t) if now - t < self.timeout => true,|Some(_) => true,|fuzz failsafe_unit qemu_test"
  "failsafe default 200 ms|firmware/src/failsafe.rs|Duration::from_millis(100);|Duration::from_millis(200);|failsafe_unit"
  "team check removed|proto/src/downlink.rs|wire::check_team(frame.team, team)?;|let _ = team;|closed_loop"
  "friction-free ball predict step|host/src/filter/ball.rs|-v / speed * (c.rolling_deceleration * h).min(speed)|-v / speed * (0.0 * h).min(speed)|perception"
)

replace() { # file text replacement: exactly one occurrence, or the script stops
  python3 - "$@" <<'EOF'
import sys
path, old, new = sys.argv[1:4]
new = new.replace("\\&", "&")
s = open(path).read()
if s.count(old) != 1:
    sys.exit(f"{path}: {old!r} found {s.count(old)} times")
open(path, "w").write(s.replace(old, new))
EOF
}

echo "baseline (every test must pass on the unmutated copy; first build takes a few minutes)"
for t in fuzz core_tests failsafe_unit closed_loop perception qemu_test; do
  if "$t" >>"$log" 2>&1; then echo "  $t: passes"; else echo "  $t: FAILS on the unmutated copy (see $log)"; exit 1; fi
done

survived=0
printf '\n| mutation | test | result |\n|---|---|---|\n'
for m in "${mutations[@]}"; do
  IFS='|' read -r name file text repl tests <<<"$m"
  cp "$file" "$file.orig"
  replace "$file" "$text" "$repl"
  for t in $tests; do
    if "$t" >"$log.one" 2>&1; then
      echo "| $name | $t | **SURVIVED** |"
      survived=$((survived + 1))
    elif grep -q "could not compile" "$log.one"; then
      # A mutation that does not build proves nothing.
      echo "| $name | $t | **does not compile** |"
      survived=$((survived + 1))
    else
      echo "| $name | $t | killed |"
    fi
    cat "$log.one" >>"$log"
  done
  mv "$file.orig" "$file"
done

# Not mutations: what the QEMU test does when it cannot run properly.
scripts/build-firmware.sh >>"$log" 2>&1
if CI=1 FIRMWARE_QEMU_ELF=/nonexistent cargo test -q -p system-tests --test qemu_firmware >>"$log" 2>&1; then
  echo "| image missing, CI set | qemu_firmware | **PASSED** |"; survived=$((survived + 1))
else
  echo "| image missing, CI set | qemu_firmware | fails |"
fi
touch firmware/src/link.rs
if REQUIRE_QEMU=1 cargo test -q -p system-tests --test qemu_firmware >>"$log" 2>&1; then
  echo "| image older than a source | qemu_firmware | **PASSED** |"; survived=$((survived + 1))
else
  echo "| image older than a source | qemu_firmware | fails |"
fi
echo
echo "$survived survived"
[ "$survived" = 0 ]
