//! The live viewer (issue 14): a page served over HTTP that draws the field, our robots with
//! their ids and roles, the opponents, the ball and its predicted path, SPAR's places, the
//! active action and its value, the score and the game state, fed each tick over a WebSocket.
//!
//! `GET /` is the page ([`PAGE`]), `GET /ws` the WebSocket: first a `hello` message with the
//! field's geometry, then a `view` message per tick, `{"seq": n, "view": FieldView}` (`seq`
//! counts the views shown since the viewer started, from 0). The match never waits on a
//! browser: [`Viewer::show`] keeps only the latest view, and each connection sends the newest it
//! has not sent yet, skipping what a slow browser missed. Loopback only unless the caller
//! allows another address ([`Viewer::serve`]).

use std::{
    io::{BufRead, BufReader, Read, Write},
    net::{SocketAddr, TcpListener, TcpStream},
    sync::{
        Arc, Condvar, Mutex, PoisonError,
        atomic::{AtomicUsize, Ordering},
    },
    thread,
    time::Duration,
};

use proto::geom::{BallModel, FieldGeometry};
use serde_json::json;
use tungstenite::{Message, protocol::Role};

use super::view::FieldView;

/// The page the viewer serves (the canvas's mapping from field to pixels is stated there).
pub const PAGE: &str = include_str!("viewer.html");

/// The address the viewer binds by default.
pub const DEFAULT_ADDR: &str = "127.0.0.1:8099";

/// Browsers served at once; more are answered 503.
pub const MAX_CLIENTS: usize = 16;

/// How long a browser may take to send its whole request head, s.
const REQUEST_TIMEOUT_S: u64 = 5;

/// How long one view may take to go out to a browser before it is given up, s (a browser that
/// stopped reading frees its slot).
const SEND_TIMEOUT_S: u64 = 1;

/// The longest request head read, bytes.
const MAX_REQUEST_BYTES: usize = 8192;

/// Why the viewer could not start.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// The address is not on this machine's loopback and the caller did not allow that.
    #[error(
        "viewer address {0} is not a loopback address (127.0.0.1, ::1): the viewer serves only \
         this machine unless told otherwise (--viewer-public)"
    )]
    NotLoopback(SocketAddr),
    /// The address could not be bound (in use, not this machine's).
    #[error("viewer address {addr}: {reason}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// What the system said.
        reason: String,
    },
}

#[derive(Debug, Default)]
struct Latest {
    /// The newest view, serialized, and its number.
    view: Option<(u64, Arc<str>)>,
    shown: u64,
    closed: bool,
}

#[derive(Debug)]
struct Shared {
    hello: String,
    latest: Mutex<Latest>,
    changed: Condvar,
    clients: AtomicUsize,
}

/// A running viewer. Dropping it stops it (its connections close within a second).
#[derive(Debug)]
pub struct Viewer {
    addr: SocketAddr,
    shared: Arc<Shared>,
}

impl Viewer {
    /// Serves the viewer on `addr` (port 0: one the system picks, see [`Viewer::addr`]) for a
    /// match on `field`. An address off the loopback is refused unless `public`.
    ///
    /// # Errors
    /// The address is not loopback and `public` is false, or it cannot be bound.
    pub fn serve(addr: SocketAddr, public: bool, field: &FieldGeometry) -> Result<Self, ViewerError> {
        if !public && !addr.ip().is_loopback() {
            return Err(ViewerError::NotLoopback(addr));
        }
        let bind = |e: std::io::Error| ViewerError::Bind { addr, reason: e.to_string() };
        let listener = TcpListener::bind(addr).map_err(bind)?;
        let addr = listener.local_addr().map_err(bind)?;
        let shared = Arc::new(Shared {
            hello: json!({ "kind": "hello", "field": field, "ball_radius_m": BallModel::GOLF.radius_m })
                .to_string(),
            latest: Mutex::new(Latest::default()),
            changed: Condvar::new(),
            clients: AtomicUsize::new(0),
        });
        let s = shared.clone();
        thread::Builder::new().name("viewer".into()).spawn(move || accept(&listener, &s)).map_err(bind)?;
        Ok(Self { addr, shared })
    }

    /// The address served.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's address.
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    /// Shows `view` to every browser connected (the newest view replaces one not yet sent).
    pub fn show(&self, view: &FieldView) {
        // (A FieldView always serializes: plain numbers and strings.)
        if let Ok(text) = serde_json::to_string(view) {
            self.show_json(&text);
        }
    }

    /// Shows a view given as JSON text (a [`FieldView`] that came over the process bus, checked
    /// there).
    pub fn show_json(&self, view: &str) {
        let mut latest = self.shared.latest.lock().unwrap_or_else(PoisonError::into_inner);
        let seq = latest.shown;
        let text = format!(r#"{{"kind":"view","seq":{seq},"view":{view}}}"#);
        latest.view = Some((seq, text.into()));
        latest.shown += 1;
        drop(latest);
        self.shared.changed.notify_all();
    }

    /// Views shown so far.
    pub fn shown(&self) -> u64 {
        self.shared.latest.lock().unwrap_or_else(PoisonError::into_inner).shown
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        self.shared.latest.lock().unwrap_or_else(PoisonError::into_inner).closed = true;
        self.shared.changed.notify_all();
        // Wakes the accepting thread so that it sees the viewer closed.
        let _ = TcpStream::connect_timeout(&self.addr, Duration::from_millis(100));
    }
}

fn closed(shared: &Shared) -> bool {
    shared.latest.lock().unwrap_or_else(PoisonError::into_inner).closed
}

fn accept(listener: &TcpListener, shared: &Arc<Shared>) {
    for stream in listener.incoming() {
        if closed(shared) {
            return;
        }
        let Ok(mut stream) = stream else { continue };
        if shared.clients.fetch_add(1, Ordering::SeqCst) >= MAX_CLIENTS {
            shared.clients.fetch_sub(1, Ordering::SeqCst);
            let _ = respond(&mut stream, "503 Service Unavailable", "text/plain", b"too many viewers\n");
            continue;
        }
        let s = shared.clone();
        let spawned = thread::Builder::new().name("viewer client".into()).spawn(move || {
            if let Err(e) = client(stream, &s) {
                tracing::debug!("viewer: a browser's connection ended: {e}");
            }
            s.clients.fetch_sub(1, Ordering::SeqCst);
        });
        if spawned.is_err() {
            shared.clients.fetch_sub(1, Ordering::SeqCst);
        }
    }
}

/// A request's line and the headers the viewer reads.
#[derive(Debug, Default, PartialEq, Eq)]
struct Request {
    method: String,
    path: String,
    websocket_key: Option<String>,
    upgrade: bool,
}

/// Reads a request head (up to the blank line), at most [`MAX_REQUEST_BYTES`]; `more_time`
/// sets the time left for the next read (the whole head has one deadline).
fn read_request<R: BufRead>(
    reader: &mut R,
    mut more_time: impl FnMut() -> std::io::Result<()>,
) -> std::io::Result<Request> {
    let bad = |what: &str| std::io::Error::new(std::io::ErrorKind::InvalidData, what.to_string());
    let mut request = Request::default();
    let mut read = 0;
    let mut line = String::new();
    for i in 0.. {
        more_time()?;
        line.clear();
        let n = <&mut R as std::io::Read>::take(&mut *reader, (MAX_REQUEST_BYTES - read) as u64)
            .read_line(&mut line)?;
        read += n;
        if n == 0 || !line.ends_with('\n') {
            return Err(bad("request cut short or too long"));
        }
        let line = line.trim_end();
        if i == 0 {
            let mut parts = line.split(' ');
            request.method = parts.next().unwrap_or_default().to_string();
            request.path = parts.next().ok_or_else(|| bad("no path in the request line"))?.to_string();
            continue;
        }
        if line.is_empty() {
            break;
        }
        let Some((name, value)) = line.split_once(':') else { return Err(bad("a header without ':'")) };
        let value = value.trim();
        if name.eq_ignore_ascii_case("sec-websocket-key") {
            request.websocket_key = Some(value.to_string());
        } else if name.eq_ignore_ascii_case("upgrade") {
            request.upgrade = value.eq_ignore_ascii_case("websocket");
        }
    }
    Ok(request)
}

fn respond(stream: &mut TcpStream, status: &str, kind: &str, body: &[u8]) -> std::io::Result<()> {
    write!(
        stream,
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-store\r\n\
         Connection: close\r\n\r\n",
        body.len()
    )?;
    stream.write_all(body)?;
    stream.flush()
}

fn client(mut stream: TcpStream, shared: &Shared) -> std::io::Result<()> {
    let deadline = std::time::Instant::now() + Duration::from_secs(REQUEST_TIMEOUT_S);
    let timer = stream.try_clone()?;
    let more_time = || {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        if left.is_zero() {
            return Err(std::io::Error::new(std::io::ErrorKind::TimedOut, "request head too slow"));
        }
        timer.set_read_timeout(Some(left))
    };
    let mut reader = BufReader::new(stream.try_clone()?);
    let request = match read_request(&mut reader, more_time) {
        Ok(r) => r,
        Err(e) => {
            let _ = respond(&mut stream, "400 Bad Request", "text/plain", format!("{e}\n").as_bytes());
            // What the browser still sends is read and dropped, so that closing does not reset
            // the connection before it has read the answer.
            let _ = stream.shutdown(std::net::Shutdown::Write);
            let _ = stream.set_read_timeout(Some(Duration::from_millis(200)));
            let _ = std::io::copy(&mut (&mut reader).take(1 << 16), &mut std::io::sink());
            return Err(e);
        }
    };
    match (request.method.as_str(), request.path.as_str()) {
        ("GET", "/" | "/index.html") => {
            respond(&mut stream, "200 OK", "text/html; charset=utf-8", PAGE.as_bytes())
        }
        ("GET", "/ws") => match (request.upgrade, request.websocket_key) {
            (true, Some(key)) => {
                let accept = tungstenite::handshake::derive_accept_key(key.as_bytes());
                write!(
                    stream,
                    "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
                     Sec-WebSocket-Accept: {accept}\r\n\r\n"
                )?;
                // What the browser sent after its request (nothing, usually) goes to the socket.
                let early = reader.buffer().to_vec();
                stream.set_read_timeout(None)?;
                stream.set_write_timeout(Some(Duration::from_secs(SEND_TIMEOUT_S)))?;
                send_views(
                    tungstenite::WebSocket::from_partially_read(stream, early, Role::Server, None),
                    shared,
                )
            }
            _ => respond(&mut stream, "400 Bad Request", "text/plain", b"expected a WebSocket upgrade\n"),
        },
        ("GET", _) => respond(&mut stream, "404 Not Found", "text/plain", b"not found\n"),
        _ => respond(&mut stream, "405 Method Not Allowed", "text/plain", b"only GET\n"),
    }
}

fn send_views(mut ws: tungstenite::WebSocket<TcpStream>, shared: &Shared) -> std::io::Result<()> {
    let lost = |e: tungstenite::Error| std::io::Error::other(e.to_string());
    ws.send(Message::text(shared.hello.clone())).map_err(lost)?;
    let mut sent: Option<u64> = None;
    loop {
        let next = {
            let mut latest = shared.latest.lock().unwrap_or_else(PoisonError::into_inner);
            loop {
                if latest.closed {
                    let _ = ws.close(None);
                    let _ = ws.flush();
                    return Ok(());
                }
                match &latest.view {
                    Some((seq, text)) if sent.is_none_or(|s| *seq > s) => break (*seq, text.clone()),
                    _ => {}
                }
                latest = shared
                    .changed
                    .wait_timeout(latest, Duration::from_secs(1))
                    .unwrap_or_else(PoisonError::into_inner)
                    .0;
            }
        };
        ws.send(Message::text(next.1.to_string())).map_err(lost)?;
        sent = Some(next.0);
    }
}

#[cfg(test)]
mod tests {
    use std::io::Read;

    use super::*;

    fn get(addr: SocketAddr, request: &str) -> String {
        let mut s = TcpStream::connect(addr).expect("connect");
        s.write_all(request.as_bytes()).expect("write");
        let mut out = String::new();
        s.read_to_string(&mut out).expect("read");
        out
    }

    #[test]
    fn serves_the_page_and_refuses_what_it_does_not_know() {
        let v = Viewer::serve("127.0.0.1:0".parse().expect("addr"), false, &FieldGeometry::ROBOCUP99)
            .expect("serve");
        let page = get(v.addr(), "GET / HTTP/1.1\r\nHost: x\r\n\r\n");
        assert!(page.starts_with("HTTP/1.1 200 OK"), "{page}");
        assert!(page.contains("<canvas"), "the page is served whole");
        assert!(get(v.addr(), "GET /nothing HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 404"));
        assert!(get(v.addr(), "POST / HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 405"));
        assert!(get(v.addr(), "GET /ws HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 400"), "no upgrade");
        assert!(get(v.addr(), "GET\r\n\r\n").starts_with("HTTP/1.1 400"), "no path");
        let long = format!("GET / HTTP/1.1\r\nX: {}\r\n\r\n", "a".repeat(MAX_REQUEST_BYTES));
        assert!(get(v.addr(), &long).starts_with("HTTP/1.1 400"), "a head too long");
    }

    #[test]
    fn refuses_an_address_off_the_loopback_unless_allowed() {
        let addr: SocketAddr = "0.0.0.0:0".parse().expect("addr");
        let e = Viewer::serve(addr, false, &FieldGeometry::ROBOCUP99).expect_err("not loopback");
        assert!(e.to_string().contains("not a loopback address"), "{e}");
        assert!(Viewer::serve(addr, true, &FieldGeometry::ROBOCUP99).is_ok());
    }

    #[test]
    fn a_browser_gets_the_field_then_the_newest_view() {
        let v =
            Viewer::serve("127.0.0.1:0".parse().expect("addr"), false, &FieldGeometry::VSS3).expect("serve");
        let view = FieldView {
            t_s: 1.5,
            us: "blue",
            robot: proto::geom::RobotModel::CMUNITED99,
            game: GameView::from(&proto::msg::GameState::RUNNING),
            ours: vec![],
            theirs: vec![[0.25, -0.5]],
            ball: Some([0.1, 0.2]),
            ball_velocity: [0.0, 0.0],
            ball_filter: None,
            path: vec![],
            places: vec![],
            action: None,
        };
        v.show(&view);
        v.show(&FieldView { t_s: 2.0, ..view.clone() });
        let (mut ws, _) =
            tungstenite::client(format!("ws://{}/ws", v.addr()), TcpStream::connect(v.addr()).expect("tcp"))
                .expect("handshake");
        let hello: serde_json::Value =
            serde_json::from_str(ws.read().expect("hello").to_text().expect("text")).expect("json");
        assert_eq!(hello["kind"], "hello");
        assert!((hello["field"]["length"].as_f64().expect("length") - 1.5).abs() < 1e-6);
        let first: serde_json::Value =
            serde_json::from_str(ws.read().expect("view").to_text().expect("text")).expect("json");
        assert_eq!(first["seq"], 1, "the view not yet sent is the newest");
        assert_eq!(first["view"]["t_s"], 2.0);
        assert_eq!(first["view"]["theirs"][0][1], -0.5);
        v.show(&FieldView { t_s: 3.0, ..view });
        let next: serde_json::Value =
            serde_json::from_str(ws.read().expect("view").to_text().expect("text")).expect("json");
        assert_eq!(next["seq"], 2);
        assert_eq!(v.shown(), 3);
    }

    use crate::io::view::GameView;
}
