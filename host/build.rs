//! Decides whether the viewer's browser test runs: it is marked ignored (with the reason, in the
//! normal `cargo test` output) when `chromium` is not on the PATH, unless `REQUIRE_CHROMIUM=1` or
//! `CI` is set, where it runs and fails when the browser is missing.

fn main() {
    println!("cargo::rustc-check-cfg=cfg(chromium_missing)");
    for v in ["REQUIRE_CHROMIUM", "CI", "PATH"] {
        println!("cargo::rerun-if-env-changed={v}");
    }
    println!("cargo::rerun-if-changed=build.rs");
    let required = std::env::var_os("REQUIRE_CHROMIUM").is_some_and(|v| v == "1")
        || std::env::var_os("CI").is_some_and(|v| !v.is_empty());
    let present = std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join("chromium").is_file()));
    if !(required || present) {
        println!("cargo::rustc-cfg=chromium_missing");
    }
}
