//! What the router checks of every request before any handler: the size of its head, and the
//! client's `x-request-id`, which is echoed and logged and so must be harmless; and the
//! headers every answer carries for a browser's sake.

use axum::extract::Request;
use axum::http::{header, HeaderValue};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::error::ApiError;

/// The pages' Content-Security-Policy before its `frame-ancestors`: the service's own scripts,
/// styles, images (and the data URIs of the documentation's icons) and requests; no inline
/// script, no `eval`, no plugins. The one inline style allowed, by its hash, is the `<style>`
/// that the bundled Swagger UI (`/docs`) adds to the page itself; the browser test sees no
/// violation on `/docs` with it (a new Swagger UI with another style would show one).
const PAGE_POLICY: &str = "default-src 'none'; script-src 'self'; style-src 'self' 'sha256-RL3ie0nH+Lzz2YNqQN83mnU0J1ot4QL7b99vMdIX99w='; img-src 'self' data:; font-src 'self'; connect-src 'self'; base-uri 'none'; form-action 'self'; frame-ancestors";

/// Whether `s` is a `frame-ancestors` source list this service writes as given: `'none'`
/// alone, or sources of `'self'`, schemes (`https:`) and hosts (`https://planner.example`,
/// `*.example.org:8443`), space-separated, at most 1 000 characters.
pub fn is_frame_ancestors(s: &str) -> bool {
    let sources: Vec<&str> = s.split(' ').collect();
    let source = |t: &str| {
        t == "'self'"
            || (!t.is_empty()
                && !t.starts_with('\'')
                && t.bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b"-._:/*".contains(&b)))
    };
    s.len() <= 1000 && (s == "'none'" || sources.iter().all(|t| source(t)))
}

/// Every answer: `X-Content-Type-Options: nosniff` and `Referrer-Policy: no-referrer`; an
/// HTML page also its Content-Security-Policy, `frame-ancestors` as configured.
pub async fn security_headers(
    frame_ancestors: std::sync::Arc<HeaderValue>,
    req: Request,
    next: Next,
) -> Response {
    let mut res = next.run(req).await;
    let headers = res.headers_mut();
    headers.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    headers.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    let html = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|t| t.starts_with("text/html"));
    if html {
        headers.insert(header::CONTENT_SECURITY_POLICY, (*frame_ancestors).clone());
    }
    res
}

/// The pages' whole policy with these `frame-ancestors` (checked by [`is_frame_ancestors`]).
pub fn page_policy(frame_ancestors: &str) -> HeaderValue {
    HeaderValue::from_str(&format!("{PAGE_POLICY} {frame_ancestors}"))
        .unwrap_or_else(|_| HeaderValue::from_static("default-src 'none'; frame-ancestors 'none'"))
}

/// The longest `x-request-id` kept from a client.
pub const MAX_REQUEST_ID: usize = 128;

/// A client's request id is kept when it is 1 to [`MAX_REQUEST_ID`] characters of
/// `A–Z a–z 0–9 - _ . : / + = @`: enough for UUIDs, ULIDs, W3C trace ids and most tracers'
/// formats, and nothing that could break a log line, a header or a JSON string.
pub fn is_safe_request_id(v: &[u8]) -> bool {
    (1..=MAX_REQUEST_ID).contains(&v.len())
        && v.iter()
            .all(|b| b.is_ascii_alphanumeric() || b"-_.:/+=@".contains(b))
}

/// Drops a client's `x-request-id` that is not [`is_safe_request_id`] (or not the only
/// one), so that the layer after this one gives the request a fresh UUID instead.
pub async fn sanitize_request_id(mut req: Request, next: Next) -> Response {
    let ids = req.headers().get_all("x-request-id");
    let mut iter = ids.iter();
    let keep = match (iter.next(), iter.next()) {
        (Some(v), None) => is_safe_request_id(v.as_bytes()),
        (None, _) => true,
        _ => false,
    };
    if !keep {
        req.headers_mut().remove("x-request-id");
        metrics::counter!("request_ids_replaced_total").increment(1);
    }
    next.run(req).await
}

/// The bytes of a request head as sent: start line and each header line.
pub fn head_bytes(req: &Request) -> usize {
    // The request target as sent: origin form, or absolute form with scheme and authority.
    let uri = req.uri();
    let target = uri.path_and_query().map_or(1, |p| p.as_str().len())
        + uri.scheme_str().map_or(0, |s| s.len() + 3)
        + uri.authority().map_or(0, |a| a.as_str().len());
    let start = req.method().as_str().len() + target + 11;
    req.headers()
        .iter()
        .map(|(k, v)| k.as_str().len() + v.len() + 4)
        .sum::<usize>()
        + start
}

/// 431 problem+json for a head over `limit` bytes. (Heads over twice the limit never reach
/// the router: hyper answers those with a bare 431, see `server`.)
pub async fn limit_head(limit: usize, req: Request, next: Next) -> Response {
    if head_bytes(&req) > limit {
        return ApiError::HeadersTooLarge(limit).into_response();
    }
    next.run(req).await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn request_ids_that_are_kept_and_dropped() {
        for ok in [
            "3d911684-f247-4552-9a83-b76572b8a52e",
            "01HZY5C8M3K9",
            "00-4bf92f3577b34da6a3ce929d0e0e4736-00f067aa0ba902b7-01",
            "job:42/step=3@host",
        ] {
            assert!(is_safe_request_id(ok.as_bytes()), "{ok}");
        }
        let long = "a".repeat(MAX_REQUEST_ID + 1);
        for bad in [
            "",
            long.as_str(),
            "a b",
            "a\"b",
            "a\\nb",
            "x\r\ninjected: 1",
            "<script>",
            "id\u{7f}",
            "é",
            "{\"json\":1}",
        ] {
            assert!(!is_safe_request_id(bad.as_bytes()), "{bad:?}");
        }
    }
}
