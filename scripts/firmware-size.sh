#!/usr/bin/env bash
# Prints "<flash bytes> <static RAM bytes>" of an ARM ELF image: flash is every allocated
# section loaded from flash (vector table, code, read-only data, the initial values of .data);
# static RAM is .data + .bss + .uninit. Uses readelf, which reads any ELF whatever the host.
set -euo pipefail
command -v readelf >/dev/null || { echo "firmware-size: readelf not found (Debian: binutils)" >&2; exit 1; }
sections=$(readelf -S -W "$1") || { echo "firmware-size: cannot read $1" >&2; exit 1; }
flash=0 ram=0 found=0
while read -r name type _addr _off size _es flags _rest; do
  [[ "$flags" == *A* ]] || continue
  n=$((16#$size))
  found=1
  case "$name" in
    .data) flash=$((flash + n)); ram=$((ram + n)) ;;
    *) if [ "$type" = NOBITS ]; then ram=$((ram + n)); else flash=$((flash + n)); fi ;;
  esac
done < <(sed -n 's/^ *\[ *[0-9]*\] //p' <<< "$sections")
[ "$found" = 1 ] || { echo "firmware-size: no allocated sections in $1" >&2; exit 1; }
echo "$flash $ram"
