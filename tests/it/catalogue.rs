//! The catalogue of today's cars: the development tables' cars beside Table 1, each with its
//! published figures, source, licence and powertrain; the list's filters, pages and ETag; a
//! table car in a scenario is the fleet table's row.

use crate::support::{body_request, catalogue_with_tables, send_with_tables, Reply};
use accel_profiles::catalogue::Catalogue;
use accel_profiles::table::catalogue::{with_tables, TABLES};
use axum::body::Body;
use axum::http::{header, Request};
use serde_json::{json, Value};

async fn get(uri: &str) -> Reply {
    send_with_tables(Request::get(uri).body(Body::empty()).unwrap()).await
}

fn ids(v: &Value) -> Vec<String> {
    v["vehicles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["id"].as_str().unwrap().to_owned())
        .collect()
}

#[tokio::test]
async fn every_row_of_both_tables_joins_table_1_with_its_source_and_licence() {
    let all = get("/v1/vehicles").await.json();
    // 13 of Table 1, 76 combustion and 114 electric cars (vehicles/README.md).
    assert_eq!(all["count"], 13 + 76 + 114);
    assert!(all.get("next_cursor").is_none());
    let v = all["vehicles"].as_array().unwrap();
    assert_eq!(v[0]["id"], "geo-metro-1996");
    assert_eq!(v[0]["license"], "MIT OR Apache-2.0");
    assert_eq!(v[0]["physics"], "paper");
    let count = |f: &dyn Fn(&Value) -> bool| v.iter().filter(|x| f(x)).count();
    assert_eq!(count(&|x| x["license"] == "EUPL-1.1"), 76);
    assert_eq!(count(&|x| x["license"] == "CDLA-Permissive-2.0"), 114);
    assert_eq!(count(&|x| x["powertrain"] == "bev"), 114);
    assert_eq!(count(&|x| x["physics"] == "extended"), 190);
    assert_eq!(count(&|x| x["published_t0_100_s"].is_number()), 190);
    // A combustion row has no make or model: named by segment, body, year and power.
    let jrc = v.iter().find(|x| x["id"] == "jrc-35135").unwrap();
    assert_eq!(jrc["name"], "A-segment hatchback 2015, 59 kW");
    let ev = get("/v1/vehicles/audi-q4-e-tron-2025-40-rear").await.json();
    assert_eq!(ev["name"], "2025 Audi Q4 e-tron 40");
    assert_eq!(ev["source"], "https://www.audi.com");
    assert_eq!(ev["published_t0_100_s"], 9.0);
    // Its top speed is its published limit.
    assert_eq!(ev["flat_road_equilibrium_speed_kmh"], 160.0);
}

#[tokio::test]
async fn the_list_filters_by_powertrain_drive_body_and_words() {
    let bev = get("/v1/vehicles?powertrain=bev&wheel_drive=all")
        .await
        .json();
    assert_eq!(bev["count"], 56, "the all-wheel-drive electric cars");
    let q = get("/v1/vehicles?q=AUDI%20q4%20quattro").await.json();
    // Every word in the make, model or name, whatever the case.
    assert_eq!(ids(&q), ["audi-q4-e-tron-2025-quattro-frontrear"]);
    assert_eq!(get("/v1/vehicles?q=q4").await.json()["count"], 6);
    let body = get("/v1/vehicles?body=mpv&powertrain=ice").await.json();
    assert!(body["vehicles"]
        .as_array()
        .unwrap()
        .iter()
        .all(|v| v["body"] == "mpv" && v["powertrain"] == "ice"));
    // A body is read through the vocabulary, as a fleet row's `carbody` (the tables write
    // `suv/crossover`): every spelling finds the same cars.
    let suv = get("/v1/vehicles?body=suv_crossover").await.json();
    assert!(suv["count"].as_u64().unwrap() > 50, "{}", suv["count"]);
    assert!(suv["vehicles"]
        .as_array()
        .unwrap()
        .iter()
        .all(|v| v["body"] == "suv/crossover"));
    for word in ["suv", "crossover", "suv/crossover", "SUV"] {
        let same = get(&format!("/v1/vehicles?body={}", word.replace('/', "%2F")))
            .await
            .json();
        assert_eq!(ids(&same), ids(&suv), "{word}");
    }
    let estate = get("/v1/vehicles?body=estate").await.json();
    assert_eq!(
        ids(&estate),
        ids(&get("/v1/vehicles?body=stationwagon").await.json())
    );
    assert!(estate["count"].as_u64().unwrap() > 0);
    let none = get("/v1/vehicles?q=no%20such%20car").await.json();
    assert_eq!((none["count"].as_u64(), ids(&none).len()), (Some(0), 0));
}

#[tokio::test]
async fn pages_follow_next_cursor_to_the_end_and_cover_the_list_once() {
    let all = ids(&get("/v1/vehicles").await.json());
    let mut seen = Vec::new();
    let mut uri = "/v1/vehicles?limit=50".to_owned();
    loop {
        let page = get(&uri).await.json();
        assert_eq!(page["count"], 203);
        seen.extend(ids(&page));
        match page["next_cursor"].as_str() {
            Some(c) => uri = format!("/v1/vehicles?limit=50&cursor={c}"),
            None => break,
        }
    }
    assert_eq!(seen, all);
}

#[tokio::test]
async fn a_bad_page_or_filter_is_named() {
    for (q, pointer) in [
        ("limit=0", "/limit"),
        ("limit=1001", "/limit"),
        ("cursor=abc", "/cursor"),
        ("cursor=0", "/cursor"),
        ("cursor=203", "/cursor"),
        ("powertrain=diesel", "/powertrain"),
        ("wheel_drive=left", "/wheel_drive"),
        ("colour=red", "/colour"),
        ("body=xyz", "/body"),
        ("limit=-1", "/limit"),
        ("limit=2&limit=3", "/limit"),
    ] {
        let r = get(&format!("/v1/vehicles?{q}")).await;
        let p = r.problem(422, "invalid-input");
        assert_eq!(p["errors"][0]["pointer"], pointer, "{q}");
    }
    // Each refusal in the service's words: the rule and the value given.
    for (q, detail) in [
        (
            "body=xyz",
            "must be hatchback, sedan, stationwagon, suv_crossover, mpv, cabriolet or coupe",
        ),
        ("limit=-1", "must be a whole number, 0 or more (got \"-1\")"),
        (
            "limit=2&limit=3",
            "is given twice: give each parameter once",
        ),
    ] {
        let p = get(&format!("/v1/vehicles?{q}"))
            .await
            .problem(422, "invalid-input");
        let said = p["errors"][0]["detail"].as_str().unwrap();
        assert!(said.starts_with(detail), "{q}: {said}");
    }
    let long = "x".repeat(101);
    let r = get(&format!("/v1/vehicles?q={long}")).await;
    assert_eq!(
        r.problem(422, "invalid-input")["errors"][0]["pointer"],
        "/q"
    );
}

#[tokio::test]
async fn the_list_has_an_etag_that_answers_304() {
    let r = get("/v1/vehicles?powertrain=bev").await;
    let etag = r.headers[header::ETAG].to_str().unwrap().to_owned();
    let again = send_with_tables(
        Request::get("/v1/vehicles?powertrain=bev")
            .header(header::IF_NONE_MATCH, &etag)
            .body(Body::empty())
            .unwrap(),
    )
    .await;
    assert_eq!(again.status, 304);
    assert!(again.body.is_empty());
    // Another page is another answer.
    let other = get("/v1/vehicles?powertrain=ice").await;
    assert_ne!(other.headers[header::ETAG], etag.as_str());
}

#[tokio::test]
async fn a_table_car_by_its_id_is_its_fleet_row() {
    // Its row posted with the published top speed as its limit, as the catalogue reads it.
    let table = std::fs::read_to_string("vehicles/ev-dev.csv").unwrap();
    let mut lines = table.lines();
    let header = lines.next().unwrap();
    let row = lines
        .find(|l| l.starts_with("audi-q4-e-tron-2025-40-rear,"))
        .unwrap();
    let vmax = row.split(',').nth(19).unwrap();
    let csv = format!("{header},top_speed_limit_kmh\n{row},{vmax}\n");
    let fleet = send_with_tables(body_request("/v1/fleet/predictions", "text/csv", csv)).await;
    let text = String::from_utf8(fleet.body).unwrap();
    let cells: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    let summary = send_with_tables(body_request(
        "/v1/trajectories?view=summary",
        "application/json",
        json!({"vehicle": {"id": "audi-q4-e-tron-2025-40-rear"}}).to_string(),
    ))
    .await
    .json();
    let s = &summary["summary"];
    let four = |v: &Value| (v.as_f64().unwrap() * 1e4).round() / 1e4;
    assert_eq!(four(&s["time_to_100_kmh_s"]).to_string(), cells[1]);
    assert_eq!(four(&s["time_to_100_kmh_s_low"]).to_string(), cells[6]);
    assert_eq!(summary["vehicle"]["physics"], "extended");
    // And its SUMO vType is the electric one.
    let xml = get("/v1/vehicles/audi-q4-e-tron-2025-40-rear/sumo-vtype").await;
    assert!(String::from_utf8(xml.body)
        .unwrap()
        .contains("emissionClass=\"MMPEVEM\""));
}

#[test]
fn a_table_without_its_licence_stops_the_start() {
    let dir = std::env::temp_dir().join(format!("accel-tables-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for t in &TABLES {
        std::fs::copy(format!("vehicles/{}", t.file), dir.join(t.file)).unwrap();
    }
    let e = with_tables(Catalogue::builtin(), &dir).unwrap_err();
    assert!(e.message.contains("licence"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(catalogue_with_tables().entries().len(), 203);
}

#[tokio::test]
async fn a_table_car_takes_overrides_of_its_six_inputs_only() {
    let run = |vehicle: Value| {
        send_with_tables(body_request(
            "/v1/trajectories?view=summary",
            "application/json",
            json!({"vehicle": vehicle}).to_string(),
        ))
    };
    let id = "audi-q4-e-tron-2025-40-rear";
    let base = run(json!({"id": id})).await.json();
    // 10 % more mass: slower, still its electric drive (held at its 160 km/h limit).
    let heavy = run(json!({"id": id, "mass_kg": 2266})).await.json();
    let t = |v: &Value| v["summary"]["time_to_100_kmh_s"].as_f64().unwrap();
    assert!(t(&heavy) > t(&base));
    assert_eq!(heavy["summary"]["equilibrium_speed_kmh"], 160.0);
    // Its drive is its specs': a gearbox is refused, named, and the message says why.
    let r = run(json!({"id": id, "transmission": "manual"})).await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/vehicle/transmission");
    assert!(p["errors"][0]["detail"]
        .as_str()
        .unwrap()
        .contains("development table"));
}
