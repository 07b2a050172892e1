//! The server's configuration: flags, each also an environment variable.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use clap::{Parser, ValueEnum};

use crate::http::Settings;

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
    /// Bytes of computed responses kept in the cache.
    #[arg(long, env = "ACCEL_CACHE_BYTES", default_value_t = 48 * 1024 * 1024)]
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
    #[arg(long, env = "ACCEL_MAX_STEPS", default_value_t = 100_000)]
    pub max_steps: usize,
    /// Origins allowed by CORS, comma-separated (`*` for any; default none).
    #[arg(long, env = "ACCEL_CORS_ORIGINS", value_delimiter = ',')]
    pub cors_origins: Vec<String>,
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

impl Config {
    /// The HTTP layer's settings.
    pub fn settings(&self) -> Settings {
        Settings {
            cache_bytes: self.cache_bytes,
            request_timeout: Duration::from_millis(self.request_timeout_ms.max(1)),
            body_limit: self.body_limit,
            concurrency_limit: self.concurrency_limit.max(1),
            cors_origins: self.cors_origins.clone(),
            max_steps: self.max_steps.clamp(1, 10_000_000),
        }
    }
}
