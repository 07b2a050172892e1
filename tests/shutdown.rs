//! The real binary on a real socket: SIGTERM while requests are in flight loses none of them,
//! and the process exits 0.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_lets_requests_in_flight_finish() {
    let port = free_port();
    let base = format!("http://127.0.0.1:{port}");
    let mut child = Command::new(env!("CARGO_BIN_EXE_accel-profiles"))
        .args(["--bind", &format!("127.0.0.1:{port}")])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let client = reqwest::Client::new();
    let deadline = Instant::now() + Duration::from_secs(20);
    while client.get(format!("{base}/readyz")).send().await.is_err() {
        assert!(Instant::now() < deadline, "the server did not start");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    // Slow requests: 60 000 steps each, with distinct masses so that none is a cache hit.
    let mut in_flight = Vec::new();
    for i in 0..6 {
        let client = client.clone();
        let url = format!("{base}/v1/trajectories");
        in_flight.push(tokio::spawn(async move {
            let body = serde_json::json!({"vehicle": {"id": "dodge-intrepid-1995", "mass_kg": 2000 + i},
                "simulation": {"dt_s": 0.001, "until": {"time_s": 60}}});
            let res = client.post(url).json(&body).send().await?;
            let status = res.status();
            let json: serde_json::Value = res.json().await?;
            Ok::<_, reqwest::Error>((status, json["t_s"].as_array().map_or(0, Vec::len)))
        }));
    }
    tokio::time::sleep(Duration::from_millis(150)).await;
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    for h in in_flight {
        let (status, rows) = h.await.unwrap().expect("a request in flight was lost");
        assert_eq!(status, 200);
        assert_eq!(rows, 60_001);
    }
    let deadline = Instant::now() + Duration::from_secs(20);
    let code = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(
            Instant::now() < deadline,
            "the server did not exit after SIGTERM"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(code.success(), "exit status {code:?}");
    // Gone: new connections are refused.
    assert!(client.get(format!("{base}/healthz")).send().await.is_err());
    // Its log, to a pipe: one line per request, no terminal colour codes.
    let mut log = String::new();
    std::io::Read::read_to_string(&mut child.stdout.take().unwrap(), &mut log).unwrap();
    let requests = log
        .lines()
        .filter(|l| l.contains("route=/v1/trajectories") && l.contains("status=200"))
        .count();
    assert_eq!(requests, 6, "{log}");
    assert!(
        !log.contains('\u{1b}'),
        "escape codes in a log that is not a terminal: {log:?}"
    );
}

#[test]
fn a_bad_vehicle_file_stops_the_start_naming_the_file_and_the_field() {
    let dir = std::env::temp_dir().join(format!("accel-profiles-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let geo = accel_profiles::catalogue::Catalogue::builtin();
    let good = serde_json::to_string_pretty(&geo.vehicle("geo-metro-1996").unwrap().file).unwrap();
    std::fs::write(
        dir.join("geo.json"),
        good.replace("\"efficiency\": 0.65", "\"efficiency\": 1.65"),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_accel-profiles"))
        .args([
            "--bind",
            &format!("127.0.0.1:{}", free_port()),
            "--vehicles",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("geo.json") && err.contains("efficiency"),
        "{err}"
    );
}
