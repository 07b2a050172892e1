//! The calls of a batch that an endpoint's own code answers without the router (the same
//! checks, the same bytes: a test holds them equal): `POST /v1/equilibrium`, stepped side by
//! side with the chunk's others, and a trajectory's summary (`POST /v1/trajectories/summary`,
//! or its older form `?view=summary`).

use axum::http::{Method, Uri};

use super::lines::Call;
use crate::http::endpoints::{equilibrium, trajectories};
use crate::http::error::ApiError;
use crate::http::extract::from_value;
use crate::http::scenario::ScenarioRequest;
use crate::http::state::AppState;
use accel_model::cancel::Cancel;

/// Which endpoint's own code answers a call, from its query.
enum Kind {
    /// `POST /v1/equilibrium` (no query).
    Equilibrium,
    /// `POST /v1/trajectories/summary` (or `POST /v1/trajectories?view=summary…`): the speeds
    /// and decimals of its query.
    Summary(Vec<f64>, Option<u8>),
}

/// Whether a call's query (none, or its text) is one that an endpoint's own code answers.
type ReadQuery = fn(Option<&str>) -> Option<Kind>;

/// The endpoints whose own code answers a batch's calls without the router: the path, and
/// the reading of its query that says whether this call is one (none: through the router).
const DIRECT: [(&str, ReadQuery); 3] = [
    (equilibrium::PATH, |query| {
        query.is_none().then_some(Kind::Equilibrium)
    }),
    (trajectories::PATH, |query| {
        let (speeds, decimals) = trajectories::summary_query(query?)?;
        Some(Kind::Summary(speeds, decimals))
    }),
    (trajectories::SUMMARY_PATH, |query| {
        let (speeds, decimals) = trajectories::summary_operation_query(query)?;
        Some(Kind::Summary(speeds, decimals))
    }),
];

/// A call answered by its endpoint's own code, without the router.
pub(crate) enum Direct {
    /// `POST /v1/equilibrium`.
    Equilibrium(ScenarioRequest),
    /// A trajectory's summary: the speeds and decimals of the query.
    Summary(ScenarioRequest, Vec<f64>, Option<u8>),
}

impl Direct {
    /// The call as the router would take it, if it is one of these: a body within `limit`
    /// bytes that reads as a scenario, a query that the endpoint accepts. Anything else goes
    /// through the router.
    pub(crate) fn of(call: &Call, limit: usize) -> Option<Self> {
        struct Count(usize);
        impl std::io::Write for Count {
            fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
                self.0 += b.len();
                Ok(b.len())
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        if call.method != Method::POST {
            return None;
        }
        let uri: Uri = call.url.parse().ok()?;
        let (_, kind) = DIRECT.iter().find(|(path, _)| *path == uri.path())?;
        let kind = kind(uri.query())?;
        let body = call.body.as_ref()?;
        // The router is sent the body written compactly: no longer than 24 bytes for each
        // byte of the text it was read from (a number token of n ≥ 1 bytes is written in at
        // most 24, `-2.2250738585072014e-308`; strings, keys and punctuation in no more than
        // they were read from; spaces not at all), so a short line needs no count.
        if call.sent.is_none_or(|n| n.saturating_mul(24) > limit) {
            let mut size = Count(0);
            serde_json::to_writer(&mut size, body).ok()?;
            if size.0 > limit {
                return None;
            }
        }
        // Its arrays were checked with the item's (`parse_item`, or the batch's `parse_json`).
        let req = from_value(body).ok()?;
        Some(match kind {
            Kind::Equilibrium => Self::Equilibrium(req),
            Kind::Summary(speeds, decimals) => Self::Summary(req, speeds, decimals),
        })
    }

    /// The summary view's body, as its handler computes it on a miss: a short run here, a
    /// long one stops at its first check (and the call is routed, to the blocking pool).
    pub(crate) fn summary(
        state: &AppState,
        req: &ScenarioRequest,
        speeds: &[f64],
        decimals: Option<u8>,
    ) -> Result<(Vec<u8>, &'static str), ApiError> {
        let state = state.with_cancel(Cancel::at_first_check());
        trajectories::summary_answer(&state, req, speeds, decimals)
    }
}
