//! The routes and the WebSocket loop of the console server.
//!
//! - `GET /?token=T`: the console page (401 without a valid token);
//!   `GET /console.js`, `GET /console.css`: its script and style, the two
//!   public paths (compiled in, the same in every build, no session data).
//! - `GET /state?token=T`: the role's current frame as JSON.
//! - `GET /ws?token=T`: the WebSocket. The server sends `hello` (the role,
//!   the last 60 s of plots, the fault catalogue), then `state` at 30 Hz;
//!   it answers each message with `ok` or `refused`.
//! - `GET /view?token=T&seat=viewer|operator`: a remote window's WebSocket
//!   and its seats ([`super::seats`]).

use super::console::{CONSOLE_CSS, CONSOLE_JS, INDEX_HTML};
use super::frame::{Client, Frame, PlotHistory, PlotPoint};
use super::protocol::{self, ClientMessage, Refused, SessionControl};
use super::seats::{seats_missing, view};
use super::tokens::{Role, Tokens};
use super::view::{Seat, ViewFrame};
use super::SessionLink;
use crate::drive::live::Command;
use crate::plant::safety::FaultKind;
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{ConnectInfo, Query, State};
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use serde::Deserialize;
use std::collections::{HashMap, VecDeque};
use std::net::{IpAddr, SocketAddr};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::sync::watch;

/// The state stream's rate, Hz.
pub const FRAME_HZ: f64 = 30.0;
/// Messages a connection may send per second (sustained), and in a burst.
pub const MESSAGES_PER_S: u32 = 20;
pub const MESSAGE_BURST: f64 = 40.0;
/// Connections open at once from one address, and new ones per minute.
const CONNECTIONS_PER_ADDRESS: usize = 32;
const NEW_CONNECTIONS_PER_MINUTE: usize = 120;
/// A WebSocket frame larger than this closes the connection (the message
/// limit itself, with its clear refusal, is [`protocol::MESSAGE_MAX_BYTES`]).
pub(super) const FRAME_MAX_BYTES: usize = 64 * 1024;
/// Server events the instructor's console lists.
const EVENTS_KEPT: usize = 30;

/// The frames of the moment, one per role, already serialised.
#[derive(Debug, Default)]
pub(super) struct Frames {
    pub(super) instructor: String,
    /// The operator's and the viewers'.
    pub(super) trainee: String,
    /// The remote viewers' and the deck's [`ViewFrame`], encoded.
    pub(super) view: Vec<u8>,
    /// The operator seat's: the view frame with the operator's panels.
    pub(super) operator_view: Vec<u8>,
}

impl Frames {
    fn of(&self, role: Role) -> &str {
        match role {
            Role::Instructor => &self.instructor,
            Role::Operator | Role::Viewer => &self.trainee,
        }
    }
}

/// What every connection shares.
pub struct Shared {
    pub(super) link: SessionLink,
    pub(super) tokens: Tokens,
    pub(super) frames: watch::Sender<Arc<Frames>>,
    pub(super) history: Mutex<PlotHistory>,
    /// Who is connected: each with when it came and its address.
    pub(super) clients: Mutex<Vec<(Client, Instant, IpAddr)>>,
    pub(super) events: Mutex<VecDeque<String>>,
    pub(super) admissions: Mutex<HashMap<IpAddr, VecDeque<Instant>>>,
    pub(super) next_id: AtomicU64,
    /// The live team seats (operator, deck): each one's connection id and address.
    pub(super) team_seats: Mutex<Vec<(Seat, u64, SocketAddr)>>,
}

impl Shared {
    pub fn new(link: SessionLink, tokens: Tokens) -> Arc<Self> {
        Arc::new(Self {
            link,
            tokens,
            frames: watch::channel(Arc::new(Frames::default())).0,
            history: Mutex::new(PlotHistory::default()),
            clients: Mutex::new(Vec::new()),
            events: Mutex::new(VecDeque::new()),
            admissions: Mutex::new(HashMap::new()),
            next_id: AtomicU64::new(1),
            team_seats: Mutex::new(Vec::new()),
        })
    }

    fn clients(&self) -> Vec<Client> {
        lock(&self.clients)
            .iter()
            .map(|(c, since, _)| Client {
                connected_s: since.elapsed().as_secs_f64(),
                ..c.clone()
            })
            .collect()
    }

    /// Logs a server event (stderr, and the instructor's list).
    pub(super) fn event(&self, text: String) {
        eprintln!("gangway-sim serve: {text}");
        let mut e = lock(&self.events);
        e.push_back(text);
        while e.len() > EVENTS_KEPT {
            e.pop_front();
        }
    }

    /// Builds this moment's frames for every role and publishes them.
    fn tick(&self) {
        let p = self.link.published();
        let clients = self.clients();
        let events: Vec<String> = lock(&self.events).iter().cloned().collect();
        let frame = Frame::of(&p, &clients, events);
        lock(&self.history).push(frame.plot_point());
        // at the trace's precision: ten significant digits
        let json = |f: &Frame| {
            let f = crate::output::trace::json::to_value_ten_digits(f).unwrap_or_default();
            serde_json::json!({"type": "state", "frame": f}).to_string()
        };
        let mut view_frame = ViewFrame {
            sample: p.status.sample,
            sea: p.vessel.clone().into(),
            epoch: p.epoch,
            panels: None,
        };
        let view = super::view::encode(&view_frame);
        view_frame.panels = Some(super::view::OperatorPanels::of(&p.status));
        let frames = Frames {
            instructor: json(&frame),
            trainee: json(&frame.for_trainee()),
            view,
            operator_view: super::view::encode(&view_frame),
        };
        self.frames.send_replace(Arc::new(frames));
    }

    /// Whether `ip` may open another connection now (and counts it).
    pub(super) fn admit(&self, ip: IpAddr) -> bool {
        let open = lock(&self.clients).iter().filter(|(_, _, from)| *from == ip).count();
        let mut a = lock(&self.admissions);
        // an address quiet for a minute is forgotten
        a.retain(|_, times| times.back().is_some_and(|t| t.elapsed() < Duration::from_secs(60)));
        let times = a.entry(ip).or_default();
        while times.front().is_some_and(|t| t.elapsed() > Duration::from_secs(60)) {
            times.pop_front();
        }
        if open >= CONNECTIONS_PER_ADDRESS || times.len() >= NEW_CONNECTIONS_PER_MINUTE {
            return false;
        }
        times.push_back(Instant::now());
        true
    }
}

pub(super) fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    match m.lock() {
        Ok(g) => g,
        Err(p) => p.into_inner(),
    }
}

/// Serves until `stop` fires.
pub async fn serve(listener: std::net::TcpListener, shared: Arc<Shared>, stop: tokio::sync::oneshot::Receiver<()>) {
    let listener = match tokio::net::TcpListener::from_std(listener) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("gangway-sim serve: cannot listen: {e}");
            return;
        }
    };
    // the first frame exists before the first request is read
    shared.tick();
    let ticker = {
        let shared = shared.clone();
        tokio::spawn(async move {
            let mut every = tokio::time::interval(Duration::from_secs_f64(1.0 / FRAME_HZ));
            every.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
            loop {
                every.tick().await;
                shared.tick();
            }
        })
    };
    let app = Router::new()
        .route("/", get(page))
        .route(
            "/console.js",
            get(|| async { asset(CONSOLE_JS, "text/javascript; charset=utf-8") }),
        )
        .route(
            "/console.css",
            get(|| async { asset(CONSOLE_CSS, "text/css; charset=utf-8") }),
        )
        .route("/state", get(state))
        .route("/ws", get(ws))
        .route("/view", get(view))
        .route("/records", get(super::records::records))
        .route("/records/report", get(super::records::report))
        .with_state(shared);
    let served = axum::serve(listener, app.into_make_service_with_connect_info::<SocketAddr>())
        .with_graceful_shutdown(async {
            let _ = stop.await;
        })
        .await;
    ticker.abort();
    if let Err(e) = served {
        eprintln!("gangway-sim serve: the server stopped: {e}");
    }
}

#[derive(Deserialize)]
pub(super) struct TokenQuery {
    pub(super) token: Option<String>,
}

/// The role of a request's token: `?token=` or `Authorization: Bearer`.
pub(super) fn role_of(shared: &Shared, q: &TokenQuery, headers: &HeaderMap) -> Option<Role> {
    let bearer = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "));
    let token = q.token.as_deref().or(bearer)?;
    shared.tokens.role_of(token)
}

pub(super) fn unauthorised() -> Response {
    let mut r = (
        StatusCode::UNAUTHORIZED,
        "401: this console needs the address with its token, as `gangway-sim` printed it at start\n",
    )
        .into_response();
    r.headers_mut()
        .insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
    r
}

fn asset(body: &'static str, kind: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, kind),
            (header::CACHE_CONTROL, "no-cache"),
            (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        ],
        body,
    )
        .into_response()
}

async fn page(State(shared): State<Arc<Shared>>, Query(q): Query<TokenQuery>, headers: HeaderMap) -> Response {
    if role_of(&shared, &q, &headers).is_none() {
        return unauthorised();
    }
    let mut r = asset(INDEX_HTML, "text/html; charset=utf-8");
    let h = r.headers_mut();
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(
            "default-src 'self'; connect-src 'self'; img-src 'self' data:; frame-ancestors 'none'",
        ),
    );
    h.insert(header::REFERRER_POLICY, HeaderValue::from_static("no-referrer"));
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    r
}

async fn state(State(shared): State<Arc<Shared>>, Query(q): Query<TokenQuery>, headers: HeaderMap) -> Response {
    let Some(role) = role_of(&shared, &q, &headers) else {
        return unauthorised();
    };
    let body = shared.frames.borrow().of(role).to_string();
    (
        [
            (header::CONTENT_TYPE, "application/json"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        body,
    )
        .into_response()
}

async fn ws(
    State(shared): State<Arc<Shared>>,
    Query(q): Query<TokenQuery>,
    ConnectInfo(peer): ConnectInfo<SocketAddr>,
    headers: HeaderMap,
    upgrade: WebSocketUpgrade,
) -> Response {
    let Some(role) = role_of(&shared, &q, &headers) else {
        shared.event(format!("refused a connection from {peer}: no valid token"));
        return unauthorised();
    };
    if !shared.admit(peer.ip()) {
        shared.event(format!("refused a connection from {peer}: too many connections"));
        return (
            StatusCode::TOO_MANY_REQUESTS,
            "429: too many connections from this address\n",
        )
            .into_response();
    }
    upgrade
        .max_message_size(FRAME_MAX_BYTES)
        .max_frame_size(FRAME_MAX_BYTES)
        .on_upgrade(move |socket| connection(socket, shared, role, peer))
}

/// A fault of the catalogue the console offers.
fn fault_catalogue() -> serde_json::Value {
    FaultKind::ALL
        .iter()
        .map(|k| {
            serde_json::json!({
                "kind": k.name(),
                "needs_axis": k.needs_axis(),
                "rate_unit": k.rate_unit(),
                "needs_station_keeping": k.needs_station_keeping(),
            })
        })
        .collect()
}

fn hello(role: Role, id: u64, history: Vec<PlotPoint>) -> String {
    serde_json::json!({
        "type": "hello",
        "role": role,
        "id": id,
        "history": crate::output::trace::json::to_value_ten_digits(&history).unwrap_or_default(),
        "faults": fault_catalogue(),
        "frame_hz": FRAME_HZ,
    })
    .to_string()
}

/// A token bucket: `MESSAGES_PER_S` a second, bursts of `MESSAGE_BURST`.
pub(super) struct Bucket {
    pub(super) tokens: f64,
    pub(super) at: Instant,
}

impl Bucket {
    pub(super) fn take(&mut self) -> bool {
        let now = Instant::now();
        self.tokens =
            (self.tokens + now.duration_since(self.at).as_secs_f64() * MESSAGES_PER_S as f64).min(MESSAGE_BURST);
        self.at = now;
        if self.tokens >= 1.0 {
            self.tokens -= 1.0;
            true
        } else {
            false
        }
    }
}

async fn connection(mut socket: WebSocket, shared: Arc<Shared>, role: Role, peer: SocketAddr) {
    let id = shared.next_id.fetch_add(1, Ordering::Relaxed);
    lock(&shared.clients).push((
        Client {
            id,
            role,
            address: peer.to_string(),
            connected_s: 0.0,
        },
        Instant::now(),
        peer.ip(),
    ));
    shared.event(format!("{role} #{id} connected from {peer}"));
    let history = lock(&shared.history).points();
    let mut frames = shared.frames.subscribe();
    let mut bucket = Bucket {
        tokens: MESSAGE_BURST,
        at: Instant::now(),
    };
    let mut open = socket
        .send(Message::Text(hello(role, id, history).into()))
        .await
        .is_ok();
    while open {
        tokio::select! {
            changed = frames.changed() => {
                if changed.is_err() {
                    break;
                }
                // the latest frame only: a slow console skips the ones it missed
                let text = frames.borrow_and_update().of(role).to_string();
                open = socket.send(Message::Text(text.into())).await.is_ok();
            }
            incoming = socket.recv() => {
                let reply = match incoming {
                    Some(Ok(Message::Text(t))) => Some(handle(&shared, role, id, peer, t.as_str(), &mut bucket)),
                    Some(Ok(Message::Binary(b))) => Some(refusal(&shared, role, id, peer, Refused::Schema(format!("a binary message of {} bytes (the console sends JSON text)", b.len())))),
                    Some(Ok(Message::Close(_))) | None | Some(Err(_)) => { open = false; None }
                    Some(Ok(_)) => None,
                };
                if let Some(r) = reply {
                    open = socket.send(Message::Text(r.into())).await.is_ok();
                }
            }
        }
    }
    lock(&shared.clients).retain(|(c, _, _)| c.id != id);
    shared.event(format!("{role} #{id} from {peer} left"));
}

pub(super) fn refusal(shared: &Shared, role: Role, id: u64, peer: SocketAddr, why: Refused) -> String {
    shared.event(format!("refused a message of {role} #{id} ({peer}): {why}"));
    serde_json::json!({"type": "refused", "reason": why.to_string()}).to_string()
}

/// One message: checked, then sent to the session as a command.
pub(super) fn handle(
    shared: &Shared,
    role: Role,
    id: u64,
    peer: SocketAddr,
    text: &str,
    bucket: &mut Bucket,
) -> String {
    if !bucket.take() {
        return refusal(shared, role, id, peer, Refused::Rate(MESSAGES_PER_S));
    }
    let msg = match protocol::parse(text, role) {
        Ok(m) => m,
        Err(why) => return refusal(shared, role, id, peer, why),
    };
    let (command, what) = match msg {
        ClientMessage::Action(a) => {
            let what = protocol::action_name(&a);
            (Command::Session(a), what)
        }
        ClientMessage::Control(SessionControl::Pause) => (Command::Pause(true), "pause".to_string()),
        ClientMessage::Control(SessionControl::Resume) => {
            let missing = seats_missing(shared);
            if !missing.is_empty() {
                let why = format!("the exercise waits for its seats: {} not connected", missing.join(", "));
                return refusal(shared, role, id, peer, Refused::Range(why));
            }
            (Command::Pause(false), "resume".to_string())
        }
        ClientMessage::Control(SessionControl::End) => (Command::EndExercise, "end".to_string()),
        ClientMessage::Control(SessionControl::Restart) => {
            let p = shared.link.published();
            let cmd = Command::Reset {
                scenario: p.status.scenario.clone(),
                vessel: p.status.vessel,
            };
            (cmd, "restart".to_string())
        }
    };
    if shared.link.commands.send(command).is_err() {
        return refusal(shared, role, id, peer, Refused::Range("the session has ended".into()));
    }
    if role == Role::Instructor || what != "joystick" {
        shared.event(format!("{role} #{id}: {what}"));
    }
    serde_json::json!({"type": "ok", "what": what}).to_string()
}
