//! The live view: a Foxglove WebSocket server (protocol `foxglove.websocket.v1`) on the
//! recording's context, and the pacing that makes a simulation run at real time.

use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{Context, FoxgloveError, WebSocketServer, WebSocketServerHandle};

use super::error::RecordError;

/// The default live address: loopback only. Any other address exposes the run to the network.
pub const DEFAULT_LIVE_ADDR: &str = "127.0.0.1:8765";

/// Notes when a client subscribes to a channel, so the run can wait for a viewer.
#[derive(Default)]
struct SubscribeFlag(AtomicBool);

impl ServerListener for SubscribeFlag {
    fn on_subscribe(&self, _client: Client, _channel: ChannelView) {
        self.0.store(true, Ordering::SeqCst);
    }
}

/// A running live server.
pub struct LiveServer {
    handle: Option<WebSocketServerHandle>,
    addr: SocketAddr,
    subscribed: Arc<SubscribeFlag>,
}

impl std::fmt::Debug for LiveServer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LiveServer")
            .field("addr", &self.addr)
            .finish()
    }
}

/// Splits `HOST:PORT` (IPv6 as `[::1]:PORT`; `localhost` allowed).
pub fn parse_live_addr(addr: &str) -> Result<(String, u16), RecordError> {
    let bad = |reason: &str| RecordError::BadAddress {
        addr: addr.into(),
        reason: reason.into(),
    };
    let (host, port) = addr
        .rsplit_once(':')
        .ok_or_else(|| bad("expected HOST:PORT"))?;
    let port: u16 = port.parse().map_err(|_| bad("the port must be 0-65535"))?;
    let host = host.trim_start_matches('[').trim_end_matches(']');
    if host.is_empty() {
        return Err(bad("the host is empty"));
    }
    let ok = host == "localhost" || host.parse::<std::net::IpAddr>().is_ok();
    if !ok {
        return Err(bad("the host must be an IP address or localhost"));
    }
    Ok((host.to_string(), port))
}

impl LiveServer {
    /// Starts serving `ctx`'s channels at `addr` (`HOST:PORT`, port 0 picks a free one).
    pub fn start(addr: &str, ctx: &Arc<Context>) -> Result<Self, RecordError> {
        let (host, port) = parse_live_addr(addr)?;
        let subscribed = Arc::new(SubscribeFlag::default());
        let handle = WebSocketServer::new()
            .name("safenav")
            .bind(host.clone(), port)
            .context(ctx)
            .listener(subscribed.clone())
            .start_blocking()
            .map_err(|e| match e {
                FoxgloveError::Bind(io) if io.kind() == std::io::ErrorKind::AddrInUse => {
                    RecordError::AddressInUse { addr: addr.into() }
                }
                other => RecordError::Live {
                    addr: addr.into(),
                    reason: other.to_string(),
                },
            })?;
        let ip = if host == "localhost" {
            std::net::IpAddr::from([127, 0, 0, 1])
        } else {
            host.parse().map_err(|_| RecordError::BadAddress {
                addr: addr.into(),
                reason: "the host must be an IP address or localhost".into(),
            })?
        };
        let addr = SocketAddr::new(ip, handle.port());
        Ok(Self {
            handle: Some(handle),
            addr,
            subscribed,
        })
    }

    /// Where it listens (with the actual port).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Blocks until a client subscribed to a channel (then a moment more, so that the rest of
    /// its subscriptions land before the first messages), or `timeout` passed. True when a
    /// client subscribed.
    pub fn wait_for_subscriber(&self, timeout: Option<Duration>) -> bool {
        let t0 = Instant::now();
        while !self.subscribed.0.load(Ordering::SeqCst) {
            if timeout.is_some_and(|t| t0.elapsed() >= t) {
                return false;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(300));
        true
    }

    /// Stops the server.
    pub fn stop(mut self) {
        if let Some(h) = self.handle.take() {
            // Dropping the shutdown handle aborts the client tasks at once; fine at exit.
            drop(h.stop());
        }
    }
}

/// Paces a simulation at `speed` times real time: [`Pacer::wait_until`] sleeps until the wall
/// clock has caught up with simulated time. Only the live view uses it; recordings never see
/// the wall clock.
#[derive(Debug, Clone, Copy)]
pub struct Pacer {
    start: Instant,
    speed: f64,
}

impl Pacer {
    /// A pacer starting now; `speed` must be finite and > 0.
    pub fn new(speed: f64) -> Result<Self, RecordError> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(RecordError::BadSpeed { value: speed });
        }
        Ok(Self {
            start: Instant::now(),
            speed,
        })
    }

    /// Sleeps until `t_s / speed` seconds have passed since the pacer started.
    pub fn wait_until(&self, t_s: f64) {
        if !t_s.is_finite() || t_s <= 0.0 {
            return;
        }
        let due = Duration::from_secs_f64(t_s / self.speed);
        let elapsed = self.start.elapsed();
        if due > elapsed {
            std::thread::sleep(due - elapsed);
        }
    }
}
