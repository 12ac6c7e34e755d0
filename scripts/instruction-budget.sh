#!/usr/bin/env bash
# Instruction counts of the host's hot paths, held to budgets (issue 16): each workload of
# host/examples/instructions.rs runs under callgrind, counting only inside its `measured_*`
# function, and the count is compared with host/instruction-budgets.txt. Fails when a count is
# more than 10 % over its budget. `--update` writes the counts measured as the new budgets:
# do that on purpose, in the commit that changes them, and say why in its message.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
budgets="$root/host/instruction-budgets.txt"
update=${1:-}
command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
(cd "$root" && cargo build --release -q -p host --example instructions)
bin="$root/target/release/examples/instructions"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# workload, the function counted, the units the count is for
workloads="brain-tick measured_brain_ticks 3000 vision measured_vision 10 match-second measured_match_second 1"
status=0
new=""
set -- $workloads
while [ $# -gt 0 ]; do
  name=$1 fn=$2 units=$3
  shift 3
  valgrind --tool=callgrind --callgrind-out-file="$out/$name.out" --toggle-collect="*$fn*" \
    "$bin" "$name" >/dev/null 2>"$out/$name.err" || { cat "$out/$name.err" >&2; echo "$name: the workload failed" >&2; exit 1; }
  count=$(awk '/^summary:/ { print $2; exit }' "$out/$name.out")
  [ -n "$count" ] && [ "$count" -gt 0 ] || { echo "$name: no count in callgrind's output" >&2; exit 1; }
  per=$(( count / units ))
  new="$new$name $per"$'\n'
  budget=$(awk -v n="$name" '$1 == n { print $2; exit }' "$budgets" 2>/dev/null || true)
  if [ -z "$budget" ]; then
    printf '%-13s %12d instructions per unit (no budget)\n' "$name" "$per"
    status=1
    continue
  fi
  limit=$(( budget + budget / 10 ))
  verdict=ok
  [ "$per" -le "$limit" ] || { verdict="OVER BUDGET (more than 10 % over)"; status=1; }
  printf '%-13s %12d instructions per unit, budget %12d (%+.1f %%) %s\n' "$name" "$per" "$budget" \
    "$(awk -v a="$per" -v b="$budget" 'BEGIN { print 100 * (a - b) / b }')" "$verdict"
done
if [ "$update" = "--update" ]; then
  {
    echo "# Instruction budgets (callgrind Ir) per unit: a brain tick of 5 v 5, a 640x480 vision frame,"
    echo "# one simulated second of the default match. scripts/instruction-budget.sh fails when a count"
    echo "# grows more than 10 % over its budget; --update rewrites this file from a run."
    printf '%s' "$new"
  } > "$budgets"
  echo "budgets written to $budgets"
  exit 0
fi
exit $status
