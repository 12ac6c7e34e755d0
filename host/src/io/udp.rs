//! UDP for the leagues' protocols: sockets that receive (a multicast group joined, its port
//! shared so that two clients can run on one machine) and send, and [`Datagrams`], a source's
//! wait for the next datagram that ends when asked to (Ctrl-C) and counts what it refuses.

use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};

use super::camera::SourceError;

/// A UDP socket bound to `addr` to receive on: a multicast group is joined on the interface
/// the system picks for it (its route for the group; on a machine with a field network and
/// another, route the group to the field's), bound to the group's port on every address and
/// shared, so that a client of each colour can run on one machine; a unicast address is bound
/// as it is. (Bound so, a socket hears any datagram to that port: a datagram of another
/// protocol on the same port is refused by its decoder and counted.)
///
/// # Errors
/// The address cannot be bound (in use, not this machine's), named.
pub fn receiver(addr: SocketAddr) -> Result<UdpSocket, std::io::Error> {
    use socket2::{Domain, Protocol, Socket, Type};
    let named = |e: std::io::Error| std::io::Error::new(e.kind(), format!("{addr}: {e}"));
    let socket = Socket::new(Domain::for_address(addr), Type::DGRAM, Some(Protocol::UDP)).map_err(named)?;
    match addr {
        SocketAddr::V4(v4) if v4.ip().is_multicast() => {
            socket.set_reuse_address(true).map_err(named)?;
            let any = SocketAddrV4::new(Ipv4Addr::UNSPECIFIED, v4.port());
            socket.bind(&SocketAddr::V4(any).into()).map_err(named)?;
            socket.join_multicast_v4(v4.ip(), &Ipv4Addr::UNSPECIFIED).map_err(named)?;
        }
        _ => socket.bind(&addr.into()).map_err(named)?,
    }
    Ok(socket.into())
}

/// A UDP socket to send to `to` from (multicast stays on this machine unless a router
/// forwards it: its TTL is 1).
///
/// # Errors
/// No socket could be made.
pub fn sender(to: SocketAddr) -> Result<UdpSocket, std::io::Error> {
    let from: SocketAddr =
        if to.is_ipv4() { "0.0.0.0:0" } else { "[::]:0" }.parse().map_err(std::io::Error::other)?;
    let socket = UdpSocket::bind(from)?;
    if to.ip().is_multicast() {
        socket.set_multicast_loop_v4(true)?;
        socket.set_multicast_ttl_v4(1)?;
    }
    Ok(socket)
}

/// The largest datagram a [`Datagrams`] reads, bytes.
const MAX_DATAGRAM: usize = 64 * 1024;

/// A source's datagrams: [`Datagrams::wait`] waits for one (looking at the stop flag every
/// 50 ms and on a signal), [`Datagrams::refuse`] counts one that made nothing, warning the
/// first time and telling the rest with `-vv`.
#[derive(Debug)]
pub struct Datagrams {
    socket: UdpSocket,
    buf: Vec<u8>,
    what: String,
    stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Datagrams refused so far.
    pub refused: u64,
}

impl Datagrams {
    /// Listening on `addr` for `what` (named in errors and warnings).
    ///
    /// # Errors
    /// The address cannot be bound (named).
    pub fn open(addr: SocketAddr, what: &str) -> Result<Self, SourceError> {
        let failed = |e: std::io::Error| SourceError::Capture {
            device: format!("{what} {addr}").into(),
            reason: e.to_string(),
        };
        let socket = receiver(addr).map_err(failed)?;
        socket.set_read_timeout(Some(std::time::Duration::from_millis(50))).map_err(failed)?;
        Ok(Self { socket, buf: vec![0; MAX_DATAGRAM], what: what.into(), stop: None, refused: 0 })
    }

    /// Listening on `addr` for `what` without waiting: for a source read between ticks
    /// ([`Datagrams::poll`]), a referee say.
    ///
    /// # Errors
    /// The address cannot be bound (named).
    pub fn open_polled(addr: SocketAddr, what: &str) -> Result<Self, std::io::Error> {
        let socket = receiver(addr)?;
        socket.set_nonblocking(true)?;
        Ok(Self { socket, buf: vec![0; MAX_DATAGRAM], what: what.into(), stop: None, refused: 0 })
    }

    /// The next datagram waiting, if any (a socket error is warned of and ends the poll).
    pub fn poll(&mut self) -> Option<&[u8]> {
        loop {
            match self.socket.recv(&mut self.buf) {
                Ok(n) => return Some(&self.buf[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => return None,
                Err(e) => {
                    tracing::warn!("{}: {e}", self.what);
                    return None;
                }
            }
        }
    }

    /// Ends the wait (`Ok(None)`) once `stop` is set.
    pub fn with_stop(mut self, stop: std::sync::Arc<std::sync::atomic::AtomicBool>) -> Self {
        self.stop = Some(stop);
        self
    }

    /// The address it listens on.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.socket.local_addr().ok()
    }

    /// The next datagram; `None` once asked to stop.
    ///
    /// # Errors
    /// The socket failed.
    pub fn wait(&mut self) -> Result<Option<&[u8]>, SourceError> {
        use std::io::ErrorKind::{Interrupted, TimedOut, WouldBlock};
        loop {
            if self.stop.as_ref().is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed)) {
                return Ok(None);
            }
            match self.socket.recv(&mut self.buf) {
                Ok(n) => return Ok(Some(&self.buf[..n])),
                // A timeout, or a signal (Ctrl-C): the stop flag is looked at again.
                Err(e) if matches!(e.kind(), WouldBlock | TimedOut | Interrupted) => {}
                Err(e) => {
                    return Err(SourceError::Capture {
                        device: self.what.clone().into(),
                        reason: e.to_string(),
                    });
                }
            }
        }
    }

    /// Counts a datagram that made nothing, and why (warned of the first time, each later one
    /// a detail).
    pub fn refuse(&mut self, why: &dyn std::fmt::Display) {
        if self.refused == 0 {
            tracing::warn!("{}: a datagram refused ({why}); more are told with -vv", self.what);
        } else {
            tracing::debug!("{}: a datagram refused ({why})", self.what);
        }
        self.refused += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_port_in_use_is_named() {
        let first = receiver("127.0.0.1:0".parse().expect("addr")).expect("bind");
        let taken = first.local_addr().expect("its address");
        let e = receiver(taken).expect_err("the port is taken");
        assert!(e.to_string().contains(&taken.to_string()), "{e}");
    }
}
