//! Decides whether the QEMU tests run: they are marked ignored (with the reason, in the normal
//! `cargo test` output) when `qemu-system-arm` or a firmware image is missing, unless
//! `REQUIRE_QEMU=1` or `CI` is set, where they run and fail on whatever is missing.

use std::path::{Path, PathBuf};

fn main() {
    println!("cargo::rustc-check-cfg=cfg(qemu_missing)");
    for v in ["REQUIRE_QEMU", "CI", "PATH", "FIRMWARE_QEMU_ELF", "FIRMWARE_QEMU_PANIC_ELF"] {
        println!("cargo::rerun-if-env-changed={v}");
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf();
    let release = root.join("firmware/boards/target/thumbv7em-none-eabihf/release");
    // The QEMU test looks for the images where this script does (the place stated once).
    println!("cargo::rustc-env=QEMU_IMAGES_DIR={}", release.display());
    let image =
        |env: &str, name: &str| std::env::var_os(env).map_or_else(|| release.join(name), PathBuf::from);
    let images = [image("FIRMWARE_QEMU_ELF", "qemu"), image("FIRMWARE_QEMU_PANIC_ELF", "qemu-panic")];
    for i in &images {
        // (A missing file reruns this script on every build, so a new image is seen.)
        println!("cargo::rerun-if-changed={}", i.display());
    }
    let required = std::env::var_os("REQUIRE_QEMU").is_some_and(|v| v == "1")
        || std::env::var_os("CI").is_some_and(|v| !v.is_empty());
    let qemu = std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join("qemu-system-arm").is_file()));
    let present = qemu && images.iter().all(|i| i.is_file());
    if !(required || present) {
        println!("cargo::rustc-cfg=qemu_missing");
    }
}
