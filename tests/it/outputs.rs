//! Car following, batches, summary views and Arrow answers through `app()`.

use crate::support::*;
use accel_profiles::catalogue::Catalogue;
use accel_profiles::http::{app, AppState, Settings};
use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use http_body_util::BodyExt;
use serde_json::{json, Value};
use tower::ServiceExt;

#[tokio::test]
async fn platoon_behind_a_far_leader_is_the_trajectory_and_queue_discharge_per_grade() {
    // A follower 10 km behind a fast leader, with a desired speed above its top speed: its
    // columns are /v1/trajectories' for the same vehicle and road (the cap binds throughout).
    let p = post(
        "/v1/platoons",
        &json!({"leader": {"kind": "speed_profile", "t_s": [0], "speed_kmh": [400]},
            "followers": [{"vehicle": {"id": "geo-metro-1996"}, "initial_spacing_m": 10000,
                "car_following": {"desired_speed_kmh": 360}}],
            "road": {"grade": {"kind": "constant", "grade_percent": 2}}, "duration_s": 40}),
    )
    .await;
    assert_eq!(
        p.status,
        StatusCode::OK,
        "{}",
        String::from_utf8_lossy(&p.body)
    );
    let p = p.json();
    let t = post(
        "/v1/trajectories",
        &json!({"vehicle": {"id": "geo-metro-1996"}, "road": {"grade": {"kind": "constant", "grade_percent": 2}},
            "simulation": {"until": {"time_s": 40}}}),
    )
    .await
    .json();
    let me = &p["vehicles"][1];
    assert_eq!(p["t_s"], t["t_s"]);
    assert_eq!(me["speed_kmh"], t["speed_kmh"]);
    assert_eq!(me["accel_mps2"], t["accel_mps2"]);
    // x from the follower's start at −10 000 m.
    let shifted: Vec<f64> = me["x_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap() + 10_000.0)
        .collect();
    for (a, b) in shifted.iter().zip(t["x_m"].as_array().unwrap()) {
        assert!((a - b.as_f64().unwrap()).abs() < 1e-9);
    }
    assert_eq!(me["steps_by_constraint"]["dynamics"], 401);

    let q = post(
        "/v1/queue-discharge",
        &json!({"vehicle": {"id": "honda-accord-1998"}, "count": 12, "grades_percent": [0, 6]}),
    )
    .await;
    assert_eq!(
        q.status,
        StatusCode::OK,
        "{}",
        String::from_utf8_lossy(&q.body)
    );
    let q = q.json();
    let r = q["results"].as_array().unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(r[0]["headways_s"].as_array().unwrap().len(), 12);
    let h = r[0]["saturation_headway_s"].as_f64().unwrap();
    assert!((3600.0 / h - r[0]["saturation_flow_veh_per_h"].as_f64().unwrap()).abs() < 1e-9);
    assert_eq!(r[1]["hcm_grade_factor"], 0.97);
    assert!(r[1]["flow_ratio"].as_f64().unwrap() < 1.0);
}

#[tokio::test]
async fn the_summary_operation_and_the_summary_view_answer_the_same_bytes() {
    let body =
        json!({"vehicle": {"id": "bmw-740i-1995"}, "road": {"grade": {"kind": "smart_road"}}});
    for (query, status) in [
        ("?speeds_kmh=50,100&decimals=3", StatusCode::OK),
        ("", StatusCode::OK),
        ("?speeds_kmh=401", StatusCode::UNPROCESSABLE_ENTITY),
        ("?decimals=13", StatusCode::UNPROCESSABLE_ENTITY),
    ] {
        let own = post(&format!("/v1/trajectories/summary{query}"), &body).await;
        let sep = if query.is_empty() { "?" } else { "&" };
        let view = post(
            &format!("/v1/trajectories{query}{sep}view=summary").replace("?&", "?"),
            &body,
        )
        .await;
        assert_eq!(own.status, status, "{query}");
        assert_eq!(own.body, view.body, "{query}");
    }
    // `view` is not the operation's: a typo'd option is named, not ignored.
    let r = post("/v1/trajectories/summary?view=summary", &body).await;
    assert_eq!(r.status, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(String::from_utf8_lossy(&r.body).contains("view"));
}

#[tokio::test]
async fn a_summary_view_is_the_full_runs_summary_without_columns() {
    let body = json!({"vehicle": {"id": "honda-accord-1998"}});
    let full = post("/v1/trajectories", &body).await.json();
    let s = post("/v1/trajectories?view=summary&speeds_kmh=100,60,300", &body).await;
    assert!(s.body.len() < 1000, "{} bytes", s.body.len());
    let s = s.json();
    assert_eq!(s["summary"], full["summary"]);
    assert!(s.get("t_s").is_none());
    // The first time at 100 and 60 km/h are the summary's 0–100 and 0–60 (one definition).
    assert_eq!(
        s["to_speeds"][0]["time_s"],
        full["summary"]["time_to_100_kmh_s"]
    );
    assert_eq!(
        s["to_speeds"][1]["distance_m"],
        full["summary"]["distance_to_60_kmh_m"]
    );
    assert!(
        s["to_speeds"][2]["time_s"].is_null(),
        "300 km/h is beyond its top speed"
    );
}

async fn batch(content_type: &str, body: String) -> Vec<Value> {
    let r = send(body_request("/v1/batch", content_type, body)).await;
    assert_eq!(
        r.status,
        StatusCode::OK,
        "{}",
        String::from_utf8_lossy(&r.body)
    );
    assert_eq!(r.content_type, "application/x-ndjson");
    String::from_utf8(r.body)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[tokio::test]
async fn a_batch_answers_each_item_as_its_endpoint_does_in_order() {
    let eq = json!({"vehicle": {"id": "geo-metro-1996", "mass_kg": 900}});
    let single = post("/v1/equilibrium", &eq).await.json();
    let items = json!({"requests": [
        {"id": "a", "method": "POST", "url": "/v1/equilibrium", "body": eq},
        {"id": "b", "url": "/v1/equilibrium", "body": {"vehicle": {"id": "geo-metro-1996", "mass_kg": -1}}},
        {"url": "/v1/vehicles/geo-metro-1996", "method": "GET"},
        {"id": "d", "url": "/v1/batch", "body": {}},
        {"id": "e", "method": "DELETE", "url": "/v1/vehicles"},
    ]});
    let lines = batch("application/json", items.to_string()).await;
    assert_eq!(lines.len(), 5);
    assert_eq!(lines[0]["id"], "a");
    assert_eq!(lines[0]["body"], single, "the endpoint's own answer");
    assert_eq!(lines[1]["status"], 422);
    assert_eq!(lines[1]["body"]["errors"][0]["pointer"], "/vehicle/mass_kg");
    assert_eq!(lines[2]["id"], "3", "the position when no id is given");
    assert_eq!(lines[2]["body"]["id"], "geo-metro-1996");
    assert_eq!(lines[3]["status"], 422, "no batch in a batch");
    assert_eq!(lines[4]["body"]["errors"][0]["pointer"], "/method");

    // NDJSON: a bad line is its own error, the others answered, in order.
    let ndjson = format!(
        "{}\nnot json\n\n{}\n",
        json!({"id": "x", "url": "/v1/equilibrium", "body": eq}),
        json!({"id": "z", "url": "/nope"})
    );
    let lines = batch("application/x-ndjson", ndjson).await;
    let got: Vec<(&str, i64)> = lines
        .iter()
        .map(|l| (l["id"].as_str().unwrap(), l["status"].as_i64().unwrap()))
        .collect();
    assert_eq!(got, [("x", 200), ("2", 400), ("z", 404)]);
}

#[tokio::test]
async fn a_batch_over_its_item_limit_says_so_and_reads_no_further() {
    let state = AppState::new(
        Catalogue::builtin(),
        Settings {
            batch_max_items: 3,
            ..Settings::default()
        },
    );
    let line = json!({"url": "/v1/vehicles"}).to_string();
    let body = format!("{line}\n").repeat(5);
    let res = app(state)
        .oneshot(body_request("/v1/batch", "application/x-ndjson", body))
        .await
        .unwrap();
    let text =
        String::from_utf8(res.into_body().collect().await.unwrap().to_bytes().to_vec()).unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4, "three answers and the limit");
    assert_eq!(lines[3]["status"], 422);
    assert!(lines[3]["body"]["detail"]
        .as_str()
        .unwrap()
        .contains("ACCEL_BATCH_MAX_ITEMS"));
    let json_form = json!({"requests": vec![json!({"url": "/v1/vehicles"}); 4]}).to_string();
    let state = AppState::new(
        Catalogue::builtin(),
        Settings {
            batch_max_items: 3,
            ..Settings::default()
        },
    );
    let res = app(state)
        .oneshot(body_request("/v1/batch", "application/json", json_form))
        .await
        .unwrap();
    assert_eq!(res.status(), StatusCode::UNPROCESSABLE_ENTITY);
}

#[tokio::test]
async fn an_arrow_answer_holds_the_json_answers_numbers_bit_for_bit() {
    use arrow_array::{Array, Float64Array, StringArray};
    for q in ["", "?decimals=3"] {
        let body = json!({"vehicle": {"id": "honda-accord-1998"}, "road": {"grade": {"kind": "smart_road"}}});
        let j = post(&format!("/v1/trajectories{q}"), &body).await.json();
        let r = send(
            Request::post(format!("/v1/trajectories{q}"))
                .header(header::CONTENT_TYPE, "application/json")
                .header(header::ACCEPT, "application/vnd.apache.arrow.stream")
                .body(Body::from(body.to_string()))
                .unwrap(),
        )
        .await;
        assert_eq!(r.content_type, "application/vnd.apache.arrow.stream");
        let mut reader =
            arrow_ipc::reader::StreamReader::try_new(std::io::Cursor::new(r.body), None).unwrap();
        let meta = reader.schema().metadata().clone();
        let batch = reader.next().unwrap().unwrap();
        assert!(reader.next().is_none(), "one record batch");
        let summary: Value = serde_json::from_str(&meta["summary"]).unwrap();
        assert_eq!(summary, j["summary"]);
        let units: Value = serde_json::from_str(&meta["units"]).unwrap();
        assert_eq!(units["speed_kmh"], "km/h");
        assert_eq!(batch.num_columns(), 10);
        for (i, field) in batch.schema().fields().iter().enumerate() {
            let name = field.name();
            let expected = j[name].as_array().unwrap();
            let col = batch.column(i);
            assert_eq!(col.len(), expected.len(), "{name}");
            if name == "limit" {
                let s = col.as_any().downcast_ref::<StringArray>().unwrap();
                assert!((0..s.len()).all(|k| expected[k] == s.value(k)), "{name}");
            } else {
                let f = col.as_any().downcast_ref::<Float64Array>().unwrap();
                for (k, e) in expected.iter().enumerate() {
                    assert_eq!(
                        f.value(k).to_bits(),
                        e.as_f64().unwrap().to_bits(),
                        "{name}[{k}] {q}"
                    );
                }
            }
        }
    }
}

/// The Arrow stream of `body` posted to `uri`: its schema's metadata and its one batch.
async fn arrow_of(
    uri: &str,
    body: &Value,
) -> (
    std::collections::HashMap<String, String>,
    arrow_array::RecordBatch,
) {
    let r = send(
        Request::post(uri)
            .header(header::CONTENT_TYPE, "application/json")
            .header(header::ACCEPT, "application/vnd.apache.arrow.stream")
            .body(Body::from(body.to_string()))
            .unwrap(),
    )
    .await;
    assert_eq!(r.status, StatusCode::OK);
    assert_eq!(r.content_type, "application/vnd.apache.arrow.stream");
    let mut reader =
        arrow_ipc::reader::StreamReader::try_new(std::io::Cursor::new(r.body), None).unwrap();
    let meta = reader
        .schema()
        .metadata()
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    let batch = reader.next().unwrap().unwrap();
    assert!(reader.next().is_none(), "one record batch");
    (meta, batch)
}

#[tokio::test]
async fn a_platoon_as_arrow_is_the_json_answer_in_long_form_bit_for_bit() {
    use arrow_array::{Array, Float64Array, StringArray, UInt32Array};
    let body = json!({"leader": {"kind": "stopped", "until_s": 5, "vehicle": {"id": "honda-accord-1998"}},
        "followers": [{"vehicle": {"id": "geo-metro-1996"}}, {"vehicle": {"id": "ford-windstar-1998"}, "initial_spacing_m": 30}],
        "road": {"grade": {"kind": "constant", "grade_percent": 3}}, "duration_s": 30});
    let j = post("/v1/platoons", &body).await.json();
    let (meta, batch) = arrow_of("/v1/platoons", &body).await;
    let t = j["t_s"].as_array().unwrap();
    let vehicles = j["vehicles"].as_array().unwrap();
    assert_eq!(batch.num_rows(), t.len() * 3);
    let column = |name: &str| batch.column_by_name(name).unwrap().clone();
    let index = column("vehicle");
    let index = index.as_any().downcast_ref::<UInt32Array>().unwrap();
    let constraint = column("constraint");
    let constraint = constraint.as_any().downcast_ref::<StringArray>().unwrap();
    let others: Value = serde_json::from_str(&meta["vehicles"]).unwrap();
    for (v, vehicle) in vehicles.iter().enumerate() {
        let rows = v * t.len()..(v + 1) * t.len();
        assert!(rows.clone().all(|r| index.value(r) as usize == v));
        for name in ["x_m", "speed_kmh", "accel_mps2"] {
            let col = column(name);
            let col = col.as_any().downcast_ref::<Float64Array>().unwrap();
            for (k, e) in vehicle[name].as_array().unwrap().iter().enumerate() {
                let got = col.value(rows.start + k);
                assert_eq!(
                    got.to_bits(),
                    e.as_f64().unwrap().to_bits(),
                    "{name}[{v}, {k}]"
                );
            }
        }
        let times = column("t_s");
        let times = times.as_any().downcast_ref::<Float64Array>().unwrap();
        assert!(t
            .iter()
            .enumerate()
            .all(|(k, e)| times.value(rows.start + k) == e.as_f64().unwrap()));
        let names = vehicle["constraint"].as_array().unwrap();
        assert!(names
            .iter()
            .enumerate()
            .all(|(k, e)| constraint.value(rows.start + k) == e));
        // The other fields, as the JSON answer has them.
        let mut rest = vehicle.clone();
        for c in ["x_m", "speed_kmh", "accel_mps2", "constraint"] {
            rest.as_object_mut().unwrap().remove(c);
        }
        assert_eq!(others[v], rest);
    }
    assert_eq!(
        others[2]["steps_by_constraint"],
        vehicles[2]["steps_by_constraint"]
    );
    let units: Value = serde_json::from_str(&meta["units"]).unwrap();
    assert_eq!(
        units,
        json!({"vehicle": "", "t_s": "s", "x_m": "m", "speed_kmh": "km/h", "accel_mps2": "m/s²", "constraint": ""})
    );
}

#[tokio::test]
async fn fleet_predictions_as_arrow_are_the_csv_answer_cell_for_cell() {
    use arrow_array::{Array, Float64Array, StringArray};
    // The development table eight times over: 608 rows, three record batches.
    let table = include_str!("../../vehicles/fleet-dev.csv");
    let (head, rows) = table.split_once('\n').unwrap();
    let body = format!("{head}\n{}", rows.repeat(8));
    let request = |accept: &str| {
        Request::post("/v1/fleet/predictions")
            .header(header::CONTENT_TYPE, "text/csv")
            .header(header::ACCEPT, accept)
            .body(Body::from(body.clone()))
            .unwrap()
    };
    let csv = send(request("text/csv")).await;
    assert_eq!(csv.status, StatusCode::OK);
    let csv = String::from_utf8(csv.body).unwrap();
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let names: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    let records: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 608);

    let r = send(request("application/vnd.apache.arrow.stream")).await;
    assert_eq!(r.status, StatusCode::OK);
    assert_eq!(r.content_type, "application/vnd.apache.arrow.stream");
    let reader =
        arrow_ipc::reader::StreamReader::try_new(std::io::Cursor::new(r.body), None).unwrap();
    let batches: Vec<_> = reader.map(Result::unwrap).collect();
    assert_eq!(batches.len(), 3, "a batch per 256 rows");
    let mut k = 0;
    let mut nulls = 0;
    for batch in &batches {
        let fields: Vec<&str> = batch
            .schema_ref()
            .fields()
            .iter()
            .map(|f| f.name().as_str())
            .collect();
        assert_eq!(fields, names);
        for i in 0..batch.num_rows() {
            for (c, name) in names.iter().enumerate() {
                let cell = &records[k][c];
                let col = batch.column(c);
                if let Some(f) = col.as_any().downcast_ref::<Float64Array>() {
                    if cell.is_empty() {
                        assert!(f.is_null(i), "{name} of row {k}");
                        nulls += 1;
                    } else {
                        assert_eq!(
                            f.value(i).to_bits(),
                            cell.parse::<f64>().unwrap().to_bits(),
                            "{name} of row {k}"
                        );
                    }
                } else {
                    let s = col.as_any().downcast_ref::<StringArray>().unwrap();
                    assert_eq!(
                        if s.is_null(i) { "" } else { s.value(i) },
                        cell,
                        "{name} of row {k}"
                    );
                }
            }
            k += 1;
        }
    }
    assert_eq!(k, 608);
    assert!(
        nulls > 0,
        "cars without a crossover or a 0–100 time: nulls, as the CSV's empty cells"
    );
}
