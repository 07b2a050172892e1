//! The binary: configuration, tracing, bind, serve, graceful shutdown.

use std::process::ExitCode;

use accel_profiles::catalogue::Catalogue;
use accel_profiles::config::{probe, Config, LogFormat};
use accel_profiles::http::{app, openapi, AppState};
use clap::Parser;
use tracing_subscriber::EnvFilter;

#[tokio::main]
async fn main() -> ExitCode {
    limit_allocator_retention();
    let config = Config::parse();
    if config.print_openapi {
        println!(
            "{}",
            openapi().to_pretty_json().expect("the document serialises")
        );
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
    match config.log_format {
        LogFormat::Text => tracing_subscriber::fmt().with_env_filter(filter).init(),
        LogFormat::Json => tracing_subscriber::fmt()
            .json()
            .with_env_filter(filter)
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
    let state = AppState::new(catalogue, config.settings());
    let listener = match tokio::net::TcpListener::bind(config.bind).await {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: cannot listen on {}: {e}", config.bind);
            return ExitCode::FAILURE;
        }
    };
    tracing::info!(address = %config.bind, vehicles = state.catalogue.entries().len(), "listening");
    let shutdown_state = state.clone();
    let served = axum::serve(listener, app(state))
        .with_graceful_shutdown(async move {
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
