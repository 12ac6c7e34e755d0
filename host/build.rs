//! Decides whether the viewer's browser test runs: it is marked ignored (with the reason, in the
//! normal `cargo test` output) when `chromium` is not on the PATH, unless `REQUIRE_CHROMIUM=1` or
//! `CI` is set, where it runs and fails when the browser is missing. The same for the leagues'
//! multicast test: ignored when a datagram sent to a multicast group on this machine does not
//! come back to a socket that joined it (some containers), unless `REQUIRE_MULTICAST=1` or `CI`.

fn main() {
    println!("cargo::rustc-check-cfg=cfg(chromium_missing)");
    println!("cargo::rustc-check-cfg=cfg(multicast_missing)");
    for v in ["REQUIRE_CHROMIUM", "REQUIRE_MULTICAST", "CI", "PATH"] {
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
    let multicast_required = std::env::var_os("REQUIRE_MULTICAST").is_some_and(|v| v == "1")
        || std::env::var_os("CI").is_some_and(|v| !v.is_empty());
    if !(multicast_required || multicast_loops_back()) {
        println!("cargo::rustc-cfg=multicast_missing");
    }
}

/// Whether a datagram sent to 224.0.0.1 comes back to a socket on this machine that joined it.
fn multicast_loops_back() -> bool {
    use std::net::{Ipv4Addr, UdpSocket};
    let group = Ipv4Addr::new(224, 0, 0, 1);
    let Ok(rx) = UdpSocket::bind((Ipv4Addr::UNSPECIFIED, 0)) else { return false };
    let Ok(port) = rx.local_addr().map(|a| a.port()) else { return false };
    let ready = rx.join_multicast_v4(&group, &Ipv4Addr::UNSPECIFIED).is_ok()
        && rx.set_read_timeout(Some(std::time::Duration::from_millis(500))).is_ok();
    let Ok(tx) = UdpSocket::bind((Ipv4Addr::UNSPECIFIED, 0)) else { return false };
    let sent = tx.set_multicast_ttl_v4(1).is_ok() && tx.send_to(b"cmunited", (group, port)).is_ok();
    let mut buf = [0u8; 16];
    ready && sent && rx.recv(&mut buf).is_ok_and(|n| &buf[..n] == b"cmunited")
}
