//! The instructor console: an HTTP + WebSocket server in the simulator's
//! process, beside the window or headless (`serve`). It is a front end on
//! the one session: it reads the simulation thread's latest status and sends
//! its commands through the same channel as the window's panels, so every
//! console action is an [`Action`](crate::drive::session::Action) on the session,
//! recorded and replayed like any other. The simulation never waits on it: a
//! slow console loses frames, not the session's pace.
//!
//! Every request carries a role's token; the page, its script and its style
//! are compiled in (no CDN), so it works offline.

mod console;
pub mod frame;
mod http;
pub mod protocol;
mod records;
pub mod remote;
mod seats;
pub mod tokens;
pub mod view;

pub use http::{MESSAGES_PER_S, MESSAGE_BURST};
pub use tokens::{Role, TokenError, Tokens};

use crate::drive::live::sim_thread::{latest_of, Latest, Published, SimHandle};
use crate::drive::live::Command;
use std::net::SocketAddr;
use std::sync::mpsc::Sender;
use std::sync::Arc;
use std::thread::JoinHandle;

/// The address the server listens on unless told otherwise: this machine only.
pub const DEFAULT_ADDR: &str = "127.0.0.1:8765";

/// Why the server did not start.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        addr: SocketAddr,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Tokens(#[from] TokenError),
    #[error("cannot start the server's runtime: {0}")]
    Runtime(#[source] std::io::Error),
}

/// What the server needs of the simulation thread: its command channel and
/// its latest status.
#[derive(Clone)]
pub struct SessionLink {
    pub commands: Sender<Command>,
    pub latest: Latest,
    /// The training record the console's records page reads (`None`: it has none).
    pub records: Option<std::path::PathBuf>,
}

impl SessionLink {
    pub fn of(sim: &SimHandle) -> Self {
        Self {
            commands: sim.commands.clone(),
            latest: sim.latest.clone(),
            records: None,
        }
    }

    fn published(&self) -> Arc<Published> {
        latest_of(&self.latest)
    }
}

/// A running server; dropping it stops it (open connections are closed).
pub struct Server {
    addr: SocketAddr,
    tokens: Tokens,
    shutdown: Option<tokio::sync::oneshot::Sender<()>>,
    join: Option<JoinHandle<()>>,
}

impl Server {
    /// Listens on `addr` with `tokens` and serves the session behind `link`.
    pub fn start(link: SessionLink, addr: SocketAddr, tokens: Tokens) -> Result<Self, ServeError> {
        let listener = std::net::TcpListener::bind(addr).map_err(|source| ServeError::Bind { addr, source })?;
        listener
            .set_nonblocking(true)
            .map_err(|source| ServeError::Bind { addr, source })?;
        let addr = listener
            .local_addr()
            .map_err(|source| ServeError::Bind { addr, source })?;
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .thread_name("console-server")
            .enable_io()
            .enable_time()
            .build()
            .map_err(ServeError::Runtime)?;
        let (tx, rx) = tokio::sync::oneshot::channel();
        let shared = http::Shared::new(link, tokens.clone());
        let join = std::thread::Builder::new()
            .name("console-server".into())
            .spawn(move || runtime.block_on(http::serve(listener, shared, rx)))
            .map_err(ServeError::Runtime)?;
        Ok(Self {
            addr,
            tokens,
            shutdown: Some(tx),
            join: Some(join),
        })
    }

    /// The address it listens on (the port chosen, where 0 was asked for).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The console's address for `role`, with its token.
    pub fn url(&self, role: Role) -> String {
        format!("http://{}/?token={}", self.addr, self.tokens.token(role))
    }

    /// The lines a user reads at start: one URL per role.
    pub fn banner(&self) -> String {
        let mut out = format!(
            "instructor console on http://{}/ (one address per role; keep them private):\n",
            self.addr
        );
        for r in Role::ALL {
            out.push_str(&format!("  {:<10} {}\n", r.name(), self.url(r)));
        }
        out
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        if let Some(tx) = self.shutdown.take() {
            let _ = tx.send(());
        }
        if let Some(j) = self.join.take() {
            let _ = j.join();
        }
    }
}

/// Checks the address a user asked for: anything but this machine's own
/// needs `allow_remote`, since the console then answers the network.
pub fn listen_address(asked: Option<&str>, allow_remote: bool) -> Result<SocketAddr, AddressError> {
    let text = asked.unwrap_or(DEFAULT_ADDR);
    let addr: SocketAddr = text.parse().map_err(|_| AddressError::NotAnAddress(text.to_string()))?;
    if !addr.ip().is_loopback() && !allow_remote {
        return Err(AddressError::Remote(addr));
    }
    Ok(addr)
}

/// An address the console may not listen on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AddressError {
    #[error("{0:?} is not an address and port (as in {DEFAULT_ADDR})")]
    NotAnAddress(String),
    #[error(
        "{0} answers the network, not only this machine: add --allow-remote to listen there \
         (and put TLS in front: see the book's instructor-console page)"
    )]
    Remote(SocketAddr),
}
