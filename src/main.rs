//! The binary: configuration, tracing, bind, serve, graceful shutdown.

use std::path::Path;
use std::process::ExitCode;

use accel_profiles::catalogue::Catalogue;
use accel_profiles::config::{probe, Config, LogFormat};
use accel_profiles::http::{app, openapi_json, AppState};
use accel_profiles::server;
use accel_profiles::table::catalogue::{with_tables, DEFAULT_TABLES, TABLES};
use clap::Parser;
use tracing_subscriber::EnvFilter;

#[tokio::main]
async fn main() -> ExitCode {
    limit_allocator_retention();
    let config = Config::parse();
    if config.print_openapi {
        println!("{}", openapi_json());
        return ExitCode::SUCCESS;
    }
    if config.probe {
        return if probe(config.bind) {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        };
    }
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info"));
    // One line per request at info, written by a thread of its own: a request never waits
    // for stdout (measured: 36 k req/s on /healthz with the synchronous writer against 53 k
    // with the log off). Lines beyond its queue (128 000) are dropped rather than block the
    // request; `_log` flushes the rest at exit.
    let (writer, _log) = tracing_appender::non_blocking::NonBlockingBuilder::default()
        .lossy(true)
        .finish(std::io::stdout());
    match config.log_format {
        // Colours only for a terminal (and not under NO_COLOR): a log file or a collector gets
        // plain text.
        LogFormat::Text => tracing_subscriber::fmt()
            .with_env_filter(filter)
            .with_ansi(
                std::io::IsTerminal::is_terminal(&std::io::stdout())
                    && std::env::var_os("NO_COLOR").is_none(),
            )
            .with_writer(writer)
            .init(),
        LogFormat::Json => tracing_subscriber::fmt()
            .json()
            .with_env_filter(filter)
            .with_writer(writer)
            .init(),
    }
    let catalogue = match &config.vehicles {
        None => Catalogue::builtin(),
        Some(dir) => match Catalogue::load_dir(dir) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("error: vehicle catalogue: {e}");
                return ExitCode::FAILURE;
            }
        },
    };
    // The development tables' cars: from the folder given, or from `vehicles/` if it is there.
    let catalogue = match &config.tables {
        Some(dir) => with_tables(catalogue, dir),
        None if Path::new(DEFAULT_TABLES).join(TABLES[0].file).is_file() => {
            with_tables(catalogue, Path::new(DEFAULT_TABLES))
        }
        None => {
            tracing::warn!(
                "no {DEFAULT_TABLES}/{} here: the catalogue holds no development-table cars (--tables DIR)",
                TABLES[0].file
            );
            Ok(catalogue)
        }
    };
    let catalogue = match catalogue {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: vehicle catalogue: {e}");
            return ExitCode::FAILURE;
        }
    };
    let state = AppState::new(catalogue, config.settings());
    let mut limits = config.server_limits();
    // Descriptors beyond connections: the listener, stdio, the runtime's own; 64 spare.
    if let Some(files) = raise_fd_limit() {
        let room = usize::try_from(files.saturating_sub(64)).unwrap_or(usize::MAX);
        if room < limits.max_connections {
            tracing::warn!(
                max_connections = room,
                "open-file limit {files}: connection cap lowered from {}",
                limits.max_connections
            );
            limits.max_connections = room.max(1);
        }
    }
    let listener = match listen(config.bind) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: cannot listen on {}: {e}", config.bind);
            return ExitCode::FAILURE;
        }
    };
    tracing::info!(address = %config.bind, vehicles = state.catalogue.entries().len(), "listening");
    let shutdown_state = state.clone();
    let served = server::serve(listener, app(state), limits, async move {
        shutdown_signal().await;
        shutdown_state.begin_shutdown();
        tracing::info!("shutting down: finishing requests in flight");
    })
    .await;
    match served {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The listening socket, with a backlog of 4096 (the kernel caps it at `somaxconn`): with
/// std's 128, a burst of connections overflows the accept queue and the kernel drops SYNs
/// that clients then retry only after 1, 3, 7 s (measured: 3 000 connections took 12 s to
/// open, against 0.1 s with 4096).
fn listen(addr: std::net::SocketAddr) -> std::io::Result<tokio::net::TcpListener> {
    let socket = if addr.is_ipv4() {
        tokio::net::TcpSocket::new_v4()?
    } else {
        tokio::net::TcpSocket::new_v6()?
    };
    socket.set_reuseaddr(true)?;
    socket.bind(addr)?;
    socket.listen(4096)
}

async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! { () = ctrl_c => {}, () = term => {} }
}

/// glibc raises its mmap threshold each time a large block is freed, after which the
/// blocking pool's 100–300 kB bodies come from per-thread arenas that keep the memory: the
/// peak resident memory of benches/load.sh was 152 MB with the defaults, 138 MB with two
/// arenas, 96 MB with two arenas and large blocks always mapped and unmapped (the cost:
/// page faults on each new body, a few per cent of uncached throughput).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[expect(
    unsafe_code,
    reason = "mallopt is the only way to set glibc's allocator policy"
)]
fn limit_allocator_retention() {
    // SAFETY: mallopt only changes allocator parameters; called before any other thread.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 128 * 1024);
        libc::mallopt(libc::M_ARENA_MAX, 2);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn limit_allocator_retention() {}

/// Raises the soft limit on open files to the hard one (as Go's runtime does) and returns
/// it: each connection is a descriptor, and the default soft limit (often 1024) is below
/// the connection cap.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[expect(
    unsafe_code,
    reason = "getrlimit/setrlimit have no safe wrapper in std"
)]
fn raise_fd_limit() -> Option<u64> {
    let mut lim = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: `lim` is a valid rlimit for the call to fill and then to read.
    unsafe {
        if libc::getrlimit(libc::RLIMIT_NOFILE, &mut lim) != 0 {
            return None;
        }
        if lim.rlim_cur < lim.rlim_max {
            let raised = libc::rlimit {
                rlim_cur: lim.rlim_max,
                rlim_max: lim.rlim_max,
            };
            if libc::setrlimit(libc::RLIMIT_NOFILE, &raised) == 0 {
                lim.rlim_cur = lim.rlim_max;
            }
        }
    }
    Some(lim.rlim_cur)
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn raise_fd_limit() -> Option<u64> {
    None
}
