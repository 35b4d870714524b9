//! The console's records page, for the instructor's token only: the
//! training record's trainees and attempts (`/records`, JSON), and one
//! attempt's debrief report, made from its recording (`/records/report`).

use super::http::{role_of, unauthorised, Shared, TokenQuery};
use super::Role;
use crate::drive::records::{AttemptFilter, AttemptId, Records};
use axum::extract::{Query, State};
use axum::http::{header, HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use std::sync::Arc;

#[derive(serde::Deserialize)]
pub(super) struct ReportQuery {
    token: Option<String>,
    attempt: Option<i64>,
}

fn plain(status: StatusCode, text: String) -> Response {
    (
        status,
        [
            (header::CONTENT_TYPE, "text/plain; charset=utf-8"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        text,
    )
        .into_response()
}

/// The instructor's, or the answer that refuses the request.
fn instructor_only(shared: &Shared, token: Option<String>, headers: &HeaderMap) -> Result<(), Response> {
    match role_of(shared, &TokenQuery { token }, headers) {
        None => Err(unauthorised()),
        Some(Role::Instructor) => Ok(()),
        Some(_) => Err(plain(
            StatusCode::FORBIDDEN,
            "403: the training record is the instructor's\n".into(),
        )),
    }
}

fn open(shared: &Shared) -> Result<Records, Response> {
    let Some(path) = shared.link.records.as_ref() else {
        return Err(plain(
            StatusCode::NOT_FOUND,
            "404: this session keeps no training record\n".into(),
        ));
    };
    Records::open(path).map_err(|e| plain(StatusCode::INTERNAL_SERVER_ERROR, format!("500: {e}\n")))
}

/// `GET /records`: `{"trainees": [...], "attempts": [...]}`.
pub(super) async fn records(
    State(shared): State<Arc<Shared>>,
    Query(q): Query<TokenQuery>,
    headers: HeaderMap,
) -> Response {
    if let Err(r) = instructor_only(&shared, q.token, &headers) {
        return r;
    }
    let read = tokio::task::spawn_blocking(move || {
        let r = open(&shared)?;
        let trainees = r.trainees();
        let attempts = r.attempts(&AttemptFilter::default());
        match (trainees, attempts) {
            (Ok(t), Ok(a)) => Ok(serde_json::json!({ "trainees": t, "attempts": a }).to_string()),
            (Err(e), _) | (_, Err(e)) => Err(plain(StatusCode::INTERNAL_SERVER_ERROR, format!("500: {e}\n"))),
        }
    })
    .await;
    match read {
        Ok(Ok(body)) => (
            [
                (header::CONTENT_TYPE, "application/json"),
                (header::CACHE_CONTROL, "no-store"),
            ],
            body,
        )
            .into_response(),
        Ok(Err(r)) => r,
        Err(e) => plain(StatusCode::INTERNAL_SERVER_ERROR, format!("500: {e}\n")),
    }
}

/// `GET /records/report?attempt=ID`: the attempt's debrief report, made from
/// its recording as `gangway-sim report` makes it.
pub(super) async fn report(
    State(shared): State<Arc<Shared>>,
    Query(q): Query<ReportQuery>,
    headers: HeaderMap,
) -> Response {
    if let Err(r) = instructor_only(&shared, q.token, &headers) {
        return r;
    }
    let Some(id) = q.attempt else {
        return plain(StatusCode::BAD_REQUEST, "400: name the attempt: ?attempt=ID\n".into());
    };
    let made = tokio::task::spawn_blocking(move || {
        let r = open(&shared)?;
        let missing = |why: String| plain(StatusCode::NOT_FOUND, format!("404: attempt {id}: {why}\n"));
        let attempt = r
            .attempt(AttemptId(id))
            .map_err(|e| plain(StatusCode::INTERNAL_SERVER_ERROR, format!("500: {e}\n")))?
            .ok_or_else(|| missing("no such attempt".into()))?;
        let path = attempt
            .recording_path
            .ok_or_else(|| missing("it was not recorded".into()))?;
        let rec =
            crate::drive::record::Recording::read(std::path::Path::new(&path)).map_err(|e| missing(e.to_string()))?;
        let exercise = match &rec.header.exercise {
            Some(name) => Some(crate::drive::exercise::Exercise::load(name).map_err(|e| missing(e.to_string()))?),
            None => None,
        };
        let data = crate::drive::report::collect(&rec, &path, &Default::default(), exercise.as_ref())
            .map_err(|e| missing(e.to_string()))?;
        crate::drive::report::render_html(&data).map_err(|e| missing(e.to_string()))
    })
    .await;
    match made {
        Ok(Ok(html)) => (
            [
                (header::CONTENT_TYPE, "text/html; charset=utf-8"),
                (header::CACHE_CONTROL, "no-store"),
                (
                    header::CONTENT_SECURITY_POLICY,
                    "default-src 'none'; style-src 'unsafe-inline'; img-src data:",
                ),
            ],
            html,
        )
            .into_response(),
        Ok(Err(r)) => r,
        Err(e) => plain(StatusCode::INTERNAL_SERVER_ERROR, format!("500: {e}\n")),
    }
}
