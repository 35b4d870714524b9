//! `GET /view?token=T&seat=viewer|operator`: a remote window's WebSocket
//! ([`super::view`]) and the team seats it takes: binary view frames at
//! 30 Hz, and the operator seat's actions as the console's messages.

use super::frame::Client;
use super::http::*;
use super::protocol::{self, ClientMessage, Refused};
use super::tokens::Role;
use super::view::Seat;
use crate::drive::live::Command;
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{ConnectInfo, Query, State};
use axum::http::{HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use std::net::SocketAddr;
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Instant;

#[derive(Deserialize)]
pub(super) struct ViewQuery {
    token: Option<String>,
    seat: Option<String>,
}

fn plain(status: StatusCode, text: String) -> Response {
    (status, format!("{}: {text}\n", status.as_u16())).into_response()
}

pub(super) async fn view(
    State(shared): State<Arc<Shared>>,
    Query(q): Query<ViewQuery>,
    ConnectInfo(peer): ConnectInfo<SocketAddr>,
    headers: HeaderMap,
    upgrade: WebSocketUpgrade,
) -> Response {
    let tq = TokenQuery { token: q.token.clone() };
    let Some(role) = role_of(&shared, &tq, &headers) else {
        shared.event(format!("refused a remote view from {peer}: no valid token"));
        return unauthorised();
    };
    let seat_name = q.seat.as_deref().unwrap_or("viewer");
    let Some(seat) = Seat::parse(seat_name) else {
        return plain(
            StatusCode::BAD_REQUEST,
            format!("no seat '{seat_name}' (viewer, operator or deck)"),
        );
    };
    if seat == Seat::Operator && role == Role::Viewer {
        shared.event(format!("refused the operator's seat to viewer {peer}"));
        return plain(
            StatusCode::FORBIDDEN,
            "a viewer's token cannot take the operator's seat".into(),
        );
    }
    if !shared.admit(peer.ip()) {
        return plain(
            StatusCode::TOO_MANY_REQUESTS,
            "too many connections from this address".into(),
        );
    }
    let id = shared.next_id.fetch_add(1, Ordering::Relaxed);
    // a team seat is claimed now, before the handshake's answer, so that a
    // second window is refused at once; the claim goes if the upgrade fails
    let claim = match SeatClaim::take(&shared, seat, id, peer) {
        Ok(c) => c,
        Err(why) => {
            shared.event(format!("refused a second {} seat to {peer}: {why}", seat.name()));
            return plain(StatusCode::CONFLICT, why.to_string());
        }
    };
    upgrade
        .max_message_size(FRAME_MAX_BYTES)
        .max_frame_size(FRAME_MAX_BYTES)
        .on_upgrade(move |socket| view_connection(socket, shared, role, seat, peer, id, claim))
}

/// A team seat held by one connection, freed when it is dropped.
/// A team seat another connection holds.
#[derive(Debug, thiserror::Error)]
#[error("the {seat}'s seat is taken (connection #{held} from {at}); one at a time")]
struct SeatTaken {
    seat: &'static str,
    held: u64,
    at: SocketAddr,
}

struct SeatClaim {
    shared: Arc<Shared>,
    id: u64,
}

impl SeatClaim {
    /// Claims `seat` for connection `id` (a viewer's seat needs no claim).
    fn take(shared: &Arc<Shared>, seat: Seat, id: u64, peer: SocketAddr) -> Result<Option<SeatClaim>, SeatTaken> {
        if seat == Seat::Viewer {
            return Ok(None);
        }
        let mut team = lock(&shared.team_seats);
        if let Some((_, held, at)) = team.iter().find(|(s, _, _)| *s == seat) {
            return Err(SeatTaken {
                seat: seat.name(),
                held: *held,
                at: *at,
            });
        }
        team.push((seat, id, peer));
        Ok(Some(SeatClaim {
            shared: shared.clone(),
            id,
        }))
    }
}

impl Drop for SeatClaim {
    fn drop(&mut self) {
        lock(&self.shared.team_seats).retain(|(_, held, _)| *held != self.id);
    }
}

/// The seats an exercise waits for that are not taken yet.
pub(super) fn seats_missing(shared: &Shared) -> Vec<String> {
    let p = shared.link.published();
    let Some(ex) = &p.status.exercise else {
        return Vec::new();
    };
    let team = lock(&shared.team_seats);
    let clients = lock(&shared.clients);
    ex.seats
        .iter()
        .filter(|s| match s.as_str() {
            "instructor" => !clients.iter().any(|(c, _, _)| c.role == Role::Instructor),
            name => !team.iter().any(|(seat, _, _)| seat.name() == name),
        })
        .cloned()
        .collect()
}

/// Records a team seat's coming or going in the session (for the debrief;
/// only a connection holding a [`SeatClaim`] calls it).
fn record_seat(shared: &Shared, seat: Seat, role: Role, id: u64, peer: SocketAddr, taken: bool) {
    let _ = shared
        .link
        .commands
        .send(Command::Session(crate::drive::session::Action::Seat {
            seat: seat.name().into(),
            by: format!("{role} #{id} from {peer}"),
            taken,
        }));
}

async fn view_connection(
    mut socket: WebSocket,
    shared: Arc<Shared>,
    role: Role,
    seat: Seat,
    peer: SocketAddr,
    id: u64,
    claim: Option<SeatClaim>,
) {
    if claim.is_some() {
        record_seat(&shared, seat, role, id, peer, true);
    }
    lock(&shared.clients).push((
        Client {
            id,
            role,
            address: format!("{peer}, {} seat", seat.name()),
            connected_s: 0.0,
        },
        Instant::now(),
        peer.ip(),
    ));
    shared.event(format!("{role} #{id} took the {} seat from {peer}", seat.name()));
    let mut frames = shared.frames.subscribe();
    let mut bucket = Bucket {
        tokens: MESSAGE_BURST,
        at: Instant::now(),
    };
    let bytes_of = |f: &Frames| {
        if seat == Seat::Operator {
            f.operator_view.clone()
        } else {
            f.view.clone()
        }
    };
    let first = bytes_of(&frames.borrow_and_update());
    let mut open = socket.send(Message::Binary(first.into())).await.is_ok();
    while open {
        tokio::select! {
            changed = frames.changed() => {
                if changed.is_err() {
                    break;
                }
                let bytes = bytes_of(&frames.borrow_and_update());
                open = socket.send(Message::Binary(bytes.into())).await.is_ok();
            }
            incoming = socket.recv() => {
                let reply = match incoming {
                    Some(Ok(Message::Text(t))) if seat == Seat::Operator => {
                        Some(handle(&shared, Role::Operator, id, peer, t.as_str(), &mut bucket))
                    }
                    Some(Ok(Message::Text(t))) if seat == Seat::Deck => {
                        Some(deck_message(&shared, role, id, peer, t.as_str(), &mut bucket))
                    }
                    Some(Ok(Message::Text(_))) => Some(refusal(&shared, role, id, peer, Refused::Role { role, what: "actions from a viewer seat".into() })),
                    Some(Ok(Message::Binary(b))) => Some(refusal(&shared, role, id, peer, Refused::Schema(format!("a binary message of {} bytes (a seat sends JSON text)", b.len())))),
                    Some(Ok(Message::Close(_))) | None | Some(Err(_)) => { open = false; None }
                    Some(Ok(_)) => None,
                };
                if let Some(r) = reply {
                    open = socket.send(Message::Text(r.into())).await.is_ok();
                }
            }
        }
    }
    if claim.is_some() {
        drop(claim);
        record_seat(&shared, seat, role, id, peer, false);
    }
    lock(&shared.clients).retain(|(c, _, _)| c.id != id);
    shared.event(format!("{role} #{id} left the {} seat ({peer})", seat.name()));
}

/// A deck seat's message: the clear to land, and nothing else.
fn deck_message(shared: &Shared, role: Role, id: u64, peer: SocketAddr, text: &str, bucket: &mut Bucket) -> String {
    if !bucket.take() {
        return refusal(shared, role, id, peer, Refused::Rate(MESSAGES_PER_S));
    }
    match protocol::parse(text, Role::Instructor) {
        Ok(ClientMessage::Action(crate::drive::session::Action::ClearToLand)) => {
            let sent = shared
                .link
                .commands
                .send(Command::Session(crate::drive::session::Action::ClearToLand));
            if sent.is_err() {
                return refusal(shared, role, id, peer, Refused::Range("the session has ended".into()));
            }
            shared.event(format!("deck #{id}: clear to land"));
            serde_json::json!({"type": "ok", "what": "clear_to_land"}).to_string()
        }
        Ok(_) => {
            let what = "anything from the deck seat but clear_to_land".to_string();
            refusal(shared, role, id, peer, Refused::Role { role, what })
        }
        Err(why) => refusal(shared, role, id, peer, why),
    }
}
