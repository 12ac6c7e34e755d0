#!/usr/bin/env bash
# Builds the firmware for thumbv7em-none-eabihf (Cortex-M4F) in release, with whichever
# toolchain scripts/firmware-toolchain.sh found: rustup's target where it can be had, else
# Debian's rustc-web with `core` built from source.
#
# Usage: scripts/build-firmware.sh        (prints the size of each artefact)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
target=thumbv7em-none-eabihf
eval "$(scripts/firmware-toolchain.sh)"

cargo_fw() {
  if [ "$FW_BUILD_STD" = 1 ]; then
    RUSTC="$FW_RUSTC" LD_LIBRARY_PATH="$FW_LD_LIBRARY_PATH" RUSTC_BOOTSTRAP=1 \
      cargo "$@" -Zbuild-std=core --target "$target"
  else
    cargo "$@" --target "$target"
  fi
}

# The hardware-independent core, as a no_std library (with proto under it).
cargo_fw build --release -p firmware --target-dir target/firmware
ls -l "target/firmware/$target/release/libfirmware.rlib"
echo "firmware: built for $target"
