//! The server's configuration: flags, each also an environment variable.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use clap::{Parser, ValueEnum};

use crate::http::Settings;
use crate::server::ConnectionLimits;

/// Most integration steps of one run by default: the service's `--max-steps`, and the Python
/// package's for every prediction.
pub const DEFAULT_MAX_STEPS: usize = 100_000;

/// Log line format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LogFormat {
    /// Human-readable lines.
    Text,
    /// One JSON object per line.
    Json,
}

/// accel-profiles: how fast can this vehicle really accelerate, here? (Rakha, Snare & Dion 2004)
#[derive(Debug, Clone, Parser)]
#[command(version, about)]
pub struct Config {
    /// Address to listen on.
    #[arg(long, env = "ACCEL_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,
    /// A folder of vehicle JSON files to serve instead of the built-in catalogue.
    #[arg(long, env = "ACCEL_VEHICLES")]
    pub vehicles: Option<PathBuf>,
    /// The folder of the development tables whose cars join the catalogue (`fleet-dev.csv`,
    /// `ev-dev.csv`, each beside its licence; vehicles/README.md). Default `vehicles`, if it
    /// holds them (else the catalogue is the vehicles alone, with a warning).
    #[arg(long, env = "ACCEL_TABLES")]
    pub tables: Option<PathBuf>,
    /// Bytes of computed responses kept in the cache.
    #[arg(long, env = "ACCEL_CACHE_BYTES", default_value_t = 40 * 1024 * 1024)]
    pub cache_bytes: u64,
    /// Longest a request may take, in milliseconds (then 503 `timeout`).
    #[arg(long, env = "ACCEL_REQUEST_TIMEOUT_MS", default_value_t = 10_000)]
    pub request_timeout_ms: u64,
    /// Largest request body, bytes (larger: 413).
    #[arg(long, env = "ACCEL_BODY_LIMIT", default_value_t = 2 * 1024 * 1024)]
    pub body_limit: usize,
    /// Most requests in flight; more are refused at once with 503 and `Retry-After`.
    #[arg(long, env = "ACCEL_CONCURRENCY_LIMIT", default_value_t = 512)]
    pub concurrency_limit: usize,
    /// Most integration steps of one run (more: 422 `too-many-steps`).
    #[arg(long, env = "ACCEL_MAX_STEPS", default_value_t = DEFAULT_MAX_STEPS)]
    pub max_steps: usize,
    /// Origins allowed by CORS, comma-separated (`*` for any; default none).
    #[arg(long, env = "ACCEL_CORS_ORIGINS", value_delimiter = ',')]
    pub cors_origins: Vec<String>,
    /// Who may embed the pages (the dashboard, `/docs`) in a frame: the Content-Security-Policy
    /// `frame-ancestors` sources, space-separated (`'self'`, `https://planner.example`; default
    /// `'none'`).
    #[arg(long, env = "ACCEL_FRAME_ANCESTORS", default_value = "'none'", value_parser = frame_ancestors)]
    pub frame_ancestors: String,
    /// Time a request head (start line and headers) may take to arrive, in milliseconds;
    /// a slower client is disconnected.
    #[arg(long, env = "ACCEL_HEADER_TIMEOUT_MS", default_value_t = 5_000)]
    pub header_timeout_ms: u64,
    /// Time a request body may take to arrive, in milliseconds (then 408).
    #[arg(long, env = "ACCEL_BODY_TIMEOUT_MS", default_value_t = 5_000)]
    pub body_timeout_ms: u64,
    /// Time a connection may sit with no request being computed and no byte moved either
    /// way, in milliseconds: a client that stopped reading its answer. (Between requests
    /// hyper waits for the next head, so the header timeout closes idle keep-alive
    /// connections first when it is the shorter.)
    #[arg(long, env = "ACCEL_IDLE_TIMEOUT_MS", default_value_t = 10_000)]
    pub idle_timeout_ms: u64,
    /// Largest request head, bytes (start line and headers; larger: 431).
    #[arg(long, env = "ACCEL_MAX_HEADER_BYTES", default_value_t = 16 * 1024)]
    pub max_header_bytes: usize,
    /// Most connections open at once; one more gets a 503 and is closed at once. Keep it
    /// below the process's file descriptor limit (`ulimit -n`).
    #[arg(long, env = "ACCEL_MAX_CONNECTIONS", default_value_t = 10_000)]
    pub max_connections: usize,
    /// Most items in one `/v1/batch` (beyond: an error line, the rest not read).
    #[arg(long, env = "ACCEL_BATCH_MAX_ITEMS", default_value_t = 100_000)]
    pub batch_max_items: usize,
    /// Largest `text/csv` body of `/v1/fleet/predictions`, bytes (100 000 rows of the
    /// development table's columns are about 25 MB).
    #[arg(long, env = "ACCEL_FLEET_MAX_BYTES", default_value_t = 64 * 1024 * 1024)]
    pub fleet_max_bytes: usize,
    /// Most rows of one `/v1/fleet/predictions`.
    #[arg(long, env = "ACCEL_FLEET_MAX_ROWS", default_value_t = 200_000)]
    pub fleet_max_rows: usize,
    /// Bytes that request bodies and spooled batch answers may hold at once, across all
    /// requests; a request past it waits up to `--memory-wait-ms`, then gets 503 with
    /// `Retry-After`. At least `--fleet-max-bytes` (a table must fit).
    #[arg(long, env = "ACCEL_MEMORY_BUDGET_BYTES", default_value_t = 96 * 1024 * 1024)]
    pub memory_budget_bytes: usize,
    /// Longest a request waits for its share of the memory budget, in milliseconds.
    #[arg(long, env = "ACCEL_MEMORY_WAIT_MS", default_value_t = 2_000)]
    pub memory_wait_ms: u64,
    /// Bytes of a batch's answer spooled to a temporary file (in `TMPDIR`) while its client
    /// is still sending; past them the batch stops reading until the client reads.
    #[arg(long, env = "ACCEL_BATCH_SPOOL_BYTES", default_value_t = 256 * 1024 * 1024)]
    pub batch_spool_bytes: u64,
    /// Log format.
    #[arg(long, env = "ACCEL_LOG_FORMAT", value_enum, default_value_t = LogFormat::Text)]
    pub log_format: LogFormat,
    /// Print the OpenAPI document and exit.
    #[arg(long)]
    pub print_openapi: bool,
    /// Probe a running server at `--bind` (GET /healthz) and exit 0 if it answers 200: the
    /// container's health check, with no curl in the image.
    #[arg(long)]
    pub probe: bool,
}

/// GET /healthz on the server at `bind` (an unspecified address means loopback); true on 200.
pub fn probe(bind: SocketAddr) -> bool {
    use std::io::{Read, Write};
    let mut addr = bind;
    if addr.ip().is_unspecified() {
        addr.set_ip(if addr.is_ipv4() {
            std::net::Ipv4Addr::LOCALHOST.into()
        } else {
            std::net::Ipv6Addr::LOCALHOST.into()
        });
    }
    let Ok(mut s) = std::net::TcpStream::connect_timeout(&addr, Duration::from_secs(2)) else {
        return false;
    };
    let _ = s.set_read_timeout(Some(Duration::from_secs(2)));
    if s.write_all(b"GET /healthz HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n")
        .is_err()
    {
        return false;
    }
    let mut head = [0u8; 12];
    s.read_exact(&mut head).is_ok() && &head[9..12] == b"200"
}

/// `--frame-ancestors`: a source list the policy can carry as it is.
fn frame_ancestors(s: &str) -> Result<String, String> {
    if crate::http::guard::is_frame_ancestors(s) {
        Ok(s.to_owned())
    } else {
        Err("must be CSP sources separated by spaces: 'none', 'self', or schemes and hosts (https://planner.example, *.example.org)".into())
    }
}

impl Config {
    /// The HTTP layer's settings.
    pub fn settings(&self) -> Settings {
        Settings {
            cache_bytes: self.cache_bytes,
            request_timeout: Duration::from_millis(self.request_timeout_ms.max(1)),
            body_limit: self.body_limit,
            concurrency_limit: self.concurrency_limit.max(1),
            cors_origins: self.cors_origins.clone(),
            frame_ancestors: self.frame_ancestors.clone(),
            max_steps: self.max_steps.clamp(1, 10_000_000),
            body_timeout: Duration::from_millis(self.body_timeout_ms.max(1)),
            max_header_bytes: self.max_header_bytes.max(1024),
            batch_max_items: self.batch_max_items.clamp(1, 10_000_000),
            fleet_max_bytes: self.fleet_max_bytes.max(1024),
            fleet_max_rows: self.fleet_max_rows.clamp(1, 10_000_000),
            memory_budget_bytes: self
                .memory_budget_bytes
                .max(self.fleet_max_bytes.max(1024))
                .max(self.body_limit),
            memory_wait: Duration::from_millis(self.memory_wait_ms),
            batch_spool_bytes: self.batch_spool_bytes,
        }
    }

    /// The connection layer's limits. hyper reads heads up to twice `max_header_bytes` (at
    /// least 8 KiB) and refuses larger ones with a bare 431; the router refuses those above
    /// `max_header_bytes` with a 431 problem+json.
    pub fn server_limits(&self) -> ConnectionLimits {
        ConnectionLimits {
            header_timeout: Duration::from_millis(self.header_timeout_ms.max(1)),
            idle_timeout: Duration::from_millis(self.idle_timeout_ms.max(1)),
            max_header_bytes: (2 * self.max_header_bytes).max(8192),
            max_connections: self.max_connections.max(1),
        }
    }
}
