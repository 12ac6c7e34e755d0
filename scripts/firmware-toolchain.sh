#!/usr/bin/env bash
# Prepares a toolchain that can build the firmware for thumbv7em-none-eabihf and prints, on its
# last line, the environment to use it (eval-able `export` statements).
#
# 1. Where `rustup target add thumbv7em-none-eabihf` works (a normal machine with internet), that
#    is all it takes: the stable toolchain then builds the firmware with plain `cargo build`.
# 2. Otherwise (an offline machine that reaches only Debian's archive), Debian's rustc-web 1.96
#    with its `core` sources is unpacked into `.toolchain/` of this repo (ignored by git, no system
#    change) and `core` is compiled for the target with `-Zbuild-std=core`, linking with the
#    rust-lld that rustup's host toolchain ships.
#
# FW_FORCE_DEBIAN=1 skips step 1 (to test the offline route on a machine where rustup works).
#
# Usage: eval "$(scripts/firmware-toolchain.sh)"   then   scripts/build-firmware.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
target=thumbv7em-none-eabihf
log() { printf '%s\n' "$*" >&2; }

if [ "${FW_FORCE_DEBIAN:-0}" != 1 ] && { rustup target list --installed 2>/dev/null | grep -qx "$target" \
   || rustup target add "$target" >/dev/null 2>&1; }; then
  log "firmware-toolchain: rustup has $target"
  echo "export FW_BUILD_STD=0"
  exit 0
fi

log "firmware-toolchain: rustup cannot add $target here; using Debian's rustc-web"
dir="$root/.toolchain"
mkdir -p "$dir/debs"
pkgs=(rustc-web rust-web-src libllvm22 libstd-rust-web-1.96 libstd-rust-web-dev)
# The marker records what was unpacked, so a changed package list unpacks afresh.
if [ "$(cat "$dir/root/.complete" 2>/dev/null)" != "${pkgs[*]}" ]; then
  rm -rf "$dir/root" "$dir/debs" && mkdir -p "$dir/debs"
  command -v apt-get >/dev/null || { log "no apt-get: cannot fetch Debian's rustc-web"; exit 1; }
  [ -n "$(ls /var/lib/apt/lists/ 2>/dev/null | grep -i security)" ] || apt-get update -qq >&2
  # libstd-rust-web-1.96 is the runtime of rustc; libstd-rust-web-dev holds the host's std,
  # which build scripts need.
  (cd "$dir/debs" && apt-get download -qq "${pkgs[@]}" >&2)
  for d in "$dir"/debs/*.deb; do dpkg -x "$d" "$dir/root"; done
  echo "${pkgs[*]}" > "$dir/root/.complete"
fi
rustc="$dir/root/usr/bin/rustc"
libdir="$dir/root/usr/lib/x86_64-linux-gnu"
sysroot_src=$(find "$dir/root/usr" -type d -path '*library/core' -print -quit)
[ -x "$rustc" ] || { log "rustc-web did not unpack to $rustc"; exit 1; }
[ -n "$sysroot_src" ] || { log "rust-web-src did not unpack core sources"; exit 1; }
lld=$(find "$(rustc --print sysroot)/lib/rustlib" -name rust-lld -type f -print -quit)
[ -n "$lld" ] || { log "rust-lld not found in the rustup toolchain"; exit 1; }
LD_LIBRARY_PATH="$libdir" "$rustc" --version >&2
echo "export FW_BUILD_STD=1 FW_RUSTC='$rustc' FW_LD_LIBRARY_PATH='$libdir' FW_LLD='$lld'"
