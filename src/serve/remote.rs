//! The client of a remote view: a window or a screenshot on a session that
//! another process serves ([`super::view`]). It reads the view frames and,
//! from the operator's seat, sends the operator's actions.

use super::view::{decode, Seat, ViewFrame};
use crate::drive::session::Action;
use std::net::TcpStream;
use std::time::Duration;
use thiserror::Error;
use tungstenite::{Message, WebSocket};

#[derive(Debug, Error)]
pub enum RemoteError {
    #[error("cannot reach {addr}: {why}")]
    Connect { addr: String, why: String },
    #[error("{addr} refused the {seat} seat: {why}")]
    Refused {
        addr: String,
        seat: &'static str,
        why: String,
    },
    #[error("the session at {addr} closed the view: {why}")]
    Closed { addr: String, why: String },
    #[error("{0}")]
    Protocol(String),
}

pub struct RemoteView {
    socket: WebSocket<TcpStream>,
    addr: String,
    pub seat: Seat,
    /// The server's answers to the actions sent (`ok` or `refused`, JSON).
    pub replies: Vec<String>,
}

/// `s` with every byte outside [A-Za-z0-9-._~] percent-escaped (a query value).
fn escaped(s: &str) -> String {
    s.bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' => (b as char).to_string(),
            _ => format!("%{b:02X}"),
        })
        .collect()
}

impl RemoteView {
    /// Connects to the session served at `addr` (`HOST:PORT`) with `token`.
    pub fn connect(addr: &str, token: &str, seat: Seat) -> Result<Self, RemoteError> {
        let unreachable = |why: String| RemoteError::Connect {
            addr: addr.to_string(),
            why,
        };
        let stream = TcpStream::connect(addr).map_err(|e| unreachable(e.to_string()))?;
        stream
            .set_read_timeout(Some(Duration::from_secs(10)))
            .map_err(|e| unreachable(e.to_string()))?;
        let _ = stream.set_nodelay(true);
        let url = format!("ws://{addr}/view?token={}&seat={}", escaped(token), seat.name());
        let (socket, _) = tungstenite::client(url.as_str(), stream).map_err(|e| match e {
            tungstenite::HandshakeError::Failure(tungstenite::Error::Http(r)) => {
                let body = r.body().as_deref().map(String::from_utf8_lossy).unwrap_or_default();
                RemoteError::Refused {
                    addr: addr.to_string(),
                    seat: seat.name(),
                    why: body.trim().to_string(),
                }
            }
            other => unreachable(other.to_string()),
        })?;
        Ok(Self {
            socket,
            addr: addr.to_string(),
            seat,
            replies: Vec::new(),
        })
    }

    /// The next view frame (the server's answers met on the way are kept in
    /// [`Self::replies`]); none within 10 s closes the view.
    pub fn next_frame(&mut self) -> Result<ViewFrame, RemoteError> {
        let until = std::time::Instant::now() + Duration::from_secs(10);
        loop {
            let left = until.saturating_duration_since(std::time::Instant::now());
            if left.is_zero() {
                return Err(RemoteError::Closed {
                    addr: self.addr.clone(),
                    why: "no view frame in 10 s".into(),
                });
            }
            if let Some(frame) = self.poll_frame(left)? {
                return Ok(frame);
            }
        }
    }

    /// The next view frame if one comes within `wait` (`None`: none yet; the
    /// view stays open).
    pub fn poll_frame(&mut self, wait: Duration) -> Result<Option<ViewFrame>, RemoteError> {
        let _ = self
            .socket
            .get_ref()
            .set_read_timeout(Some(wait.max(Duration::from_millis(1))));
        let got = match self.socket.read() {
            Ok(Message::Binary(b)) => Ok(Some(decode(&b).map_err(|e| RemoteError::Protocol(e.to_string()))?)),
            Ok(Message::Text(t)) => {
                self.replies.push(t.to_string());
                Ok(None)
            }
            Ok(Message::Close(frame)) => Err(RemoteError::Closed {
                addr: self.addr.clone(),
                why: frame.map_or("no reason given".into(), |f| f.reason.to_string()),
            }),
            Ok(_) => Ok(None),
            Err(tungstenite::Error::Io(e))
                if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) =>
            {
                Ok(None)
            }
            Err(e) => Err(RemoteError::Closed {
                addr: self.addr.clone(),
                why: e.to_string(),
            }),
        };
        let _ = self.socket.get_ref().set_read_timeout(Some(Duration::from_secs(10)));
        got
    }

    /// Sends `action` as the console protocol's message.
    pub fn send_action(&mut self, action: &Action) -> Result<(), RemoteError> {
        let text = serde_json::json!({ "action": action }).to_string();
        self.socket
            .send(Message::Text(text.into()))
            .map_err(|e| RemoteError::Closed {
                addr: self.addr.clone(),
                why: e.to_string(),
            })
    }

    /// Closes the view.
    pub fn close(mut self) {
        let _ = self.socket.close(None);
        let _ = self.socket.flush();
    }
}
