//! The rule table walked through every form: each bound of `accel_model::rules`, at each end
//! and just past it (and just inside an open end), sent as every form that takes it — the
//! JSON field at its place in the document, the GET forms' query parameter, the fleet table's
//! column — must be refused naming that input exactly when the bound says so; and the
//! document must state the same bound at that place.

use accel_model::rules::{self, Bound};
use accel_profiles::http::bounds::{PARAMETERS, PROPERTIES, QUERY, QUERY_PATHS};
use accel_profiles::table::COLUMNS;
use serde_json::{json, Value};

use crate::support::{body_request, get, post, send};

mod forms;
use forms::json_form;

/// The values to try near a bound, each with whether the bound holds it.
fn probes(b: &Bound) -> Vec<(f64, bool)> {
    let step = |x: f64| 1e-6 * x.abs().max(1.0);
    let mut v = vec![
        (b.low, !b.low_open),
        (b.low - step(b.low), false),
        (b.high, !b.high_open),
        (b.high + step(b.high), false),
    ];
    if b.low_open {
        v.push((b.low + step(b.low), true));
    }
    if b.high_open {
        v.push((b.high - step(b.high), true));
    }
    for &(x, holds) in &v {
        assert_eq!(b.holds(x), holds, "{} at {x}", b.name);
    }
    v
}

/// Whether a reply refuses the input at `pointer` as invalid.
fn refuses(status: u16, body: &Value, pointer: &str) -> bool {
    status == 422
        && body["type"] == "/problems/invalid-input"
        && body["errors"]
            .as_array()
            .is_some_and(|e| e.iter().any(|e| e["pointer"] == pointer))
}

/// The bound the document states at `place` (a JSON pointer into it).
fn stated(doc: &Value, place: &str) -> (f64, bool, f64, bool) {
    let s = doc
        .pointer(place)
        .unwrap_or_else(|| panic!("no {place} in the document"));
    let num = |k: &str| s.get(k).and_then(Value::as_f64);
    let (low, low_open) = match (num("minimum"), num("exclusiveMinimum")) {
        (Some(x), None) => (x, false),
        (None, Some(x)) => (x, true),
        other => panic!("{place}: minimum {other:?}"),
    };
    let (high, high_open) = match (num("maximum"), num("exclusiveMaximum")) {
        (Some(x), None) => (x, false),
        (None, Some(x)) => (x, true),
        other => panic!("{place}: maximum {other:?}"),
    };
    (low, low_open, high, high_open)
}

fn same_bound(doc: &Value, place: &str, b: &Bound) {
    let table = (b.low, b.low_open, b.high, b.high_open);
    assert_eq!(
        stated(doc, place),
        table,
        "the document at {place} against the rule table's {}",
        b.name
    );
    // Where the description writes the interval too (`in (0, 1.5]`), it is the same one.
    let text = doc
        .pointer(&format!("{place}/description"))
        .and_then(Value::as_str)
        .unwrap_or_default();
    for written in intervals_in(text) {
        assert_eq!(written, table, "the description at {place}: {text}");
    }
}

/// The intervals written in a text: `[a, b]`, `(a, b]`, … with `a` and `b` numbers (`1e6`,
/// `−50`).
fn intervals_in(text: &str) -> Vec<(f64, bool, f64, bool)> {
    let text = text.replace('−', "-");
    let mut found = Vec::new();
    for (i, open) in text.char_indices().filter(|(_, c)| *c == '[' || *c == '(') {
        let rest = &text[i + 1..];
        let Some(end) = rest.find([']', ')']) else {
            continue;
        };
        let Some((a, b)) = rest[..end].split_once(", ") else {
            continue;
        };
        if let (Ok(a), Ok(b)) = (a.trim().parse::<f64>(), b.trim().parse::<f64>()) {
            let close = rest[end..].starts_with(')');
            found.push((a, open == '(', b, close));
        }
    }
    found
}

#[tokio::test]
async fn every_bound_gets_one_verdict_in_every_form_and_the_document_states_it() {
    let doc: Value = get("/openapi.json").await.json();
    let mut tried = 0;
    for (place, b) in PROPERTIES {
        same_bound(&doc, place, b);
        for (x, holds) in probes(b) {
            let (req, pointer, uri) = json_form(place, x);
            let r = post(uri, &req).await;
            let body: Value = serde_json::from_slice(&r.body).unwrap_or_default();
            assert_eq!(
                refuses(r.status.as_u16(), &body, &pointer),
                !holds,
                "JSON {pointer} = {x}: {body}"
            );
            tried += 1;
        }
    }
    for path in QUERY_PATHS {
        for (name, b) in QUERY {
            let op = format!("/paths/{}/get/parameters", path.replace('/', "~1"));
            let params = doc.pointer(&op).and_then(Value::as_array).unwrap();
            let Some(k) = params.iter().position(|p| p["name"] == *name) else {
                continue;
            };
            same_bound(&doc, &format!("{op}/{k}/schema"), b);
            for (x, holds) in probes(b) {
                let short = path.ends_with("/trajectory") && !name.starts_with("until_");
                let until = if short { "until_time_s=1&" } else { "" };
                // The extended physics' own parameter is taken with it.
                let until = if *name == "top_speed_limit_kmh" {
                    format!("{until}physics=extended&")
                } else {
                    until.to_owned()
                };
                let uri = format!(
                    "{}?{until}{name}={x}",
                    path.replace("{id}", "geo-metro-1996")
                );
                let r = get(&uri).await;
                let body: Value = serde_json::from_slice(&r.body).unwrap_or_default();
                assert_eq!(
                    refuses(r.status.as_u16(), &body, &format!("/{name}")),
                    !holds,
                    "GET {uri}: {body}"
                );
                tried += 1;
            }
        }
    }
    for (path, method, name, b) in PARAMETERS {
        let op = format!("/paths/{}/{method}/parameters", path.replace('/', "~1"));
        let params = doc.pointer(&op).and_then(Value::as_array).unwrap();
        let k = params.iter().position(|p| p["name"] == *name).unwrap();
        same_bound(&doc, &format!("{op}/{k}/schema"), b);
        for (x, holds) in probes(b) {
            let csv = "id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m\na,74,1225,front,hatchback,1.76,1.51\n";
            let uri = format!("{path}?{name}={x}");
            let r = send(body_request(&uri, "text/csv", csv.into())).await;
            let body: Value = serde_json::from_slice(&r.body).unwrap_or_default();
            assert_eq!(
                refuses(r.status.as_u16(), &body, &format!("/{name}")),
                !holds,
                "{method} {uri}: {}",
                String::from_utf8_lossy(&r.body)
            );
            tried += 1;
        }
    }
    for b in COLUMNS {
        for (x, holds) in probes(b) {
            let mut header =
                "id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m".to_owned();
            let mut row = "a,74,1225,front,hatchback,1.76,1.51".to_owned();
            match header.split(',').position(|c| c == b.name) {
                Some(k) => {
                    let mut cells: Vec<String> = row.split(',').map(str::to_owned).collect();
                    cells[k] = format!("{x}");
                    row = cells.join(",");
                }
                None => {
                    header.push_str(&format!(",{}", b.name));
                    row.push_str(&format!(",{x}"));
                }
            }
            // An electric drive's own columns on an electric car's row (its split by axle on
            // an all-wheel one).
            if rules::ELECTRIC_SPECS.iter().any(|e| e.name == b.name) && b.name != "max_torque_nm" {
                header.push_str(",powertrain");
                row.push_str(",bev");
            }
            if b.name == "front_axle_share" {
                row = row.replace(",front,", ",all,");
            }
            let csv = format!("{header}\n{row}\n");
            let r = send(body_request(
                "/v1/fleet/predictions",
                "text/csv",
                csv.clone(),
            ))
            .await;
            let body: Value = serde_json::from_slice(&r.body).unwrap_or_default();
            let pointer = format!("/lines/2/{}", b.name);
            assert_eq!(
                refuses(r.status.as_u16(), &body, &pointer),
                !holds,
                "CSV {csv}: {}",
                String::from_utf8_lossy(&r.body)
            );
            tried += 1;
        }
    }
    assert!(tried > 250, "{tried} probes");
}

#[tokio::test]
async fn a_json_vehicle_and_a_fleet_row_with_the_same_words_and_values_get_the_same_verdict() {
    // The disagreements the forms had (a power of 1 kW, an empty mass of 10–99 kg, the body
    // and drive words of either form), and refusals: one input at a time, the same verdict
    // naming the same input.
    for (power, mass, body, drive, refused) in [
        ("1", "1225", "hatchback", "front", None),
        ("74", "10", "suv_crossover", "front+rear", None),
        ("74", "99", "suv/crossover", "all", None),
        ("74", "99000", "estate", "awd", None),
        ("74", "1225", "Coupé", "FWD", None),
        ("74", "1225", "crossover", "4wd", None),
        ("0", "1225", "sedan", "rear", Some("power_kw")),
        ("74", "9.9", "sedan", "rear", Some("empty_mass_kg")),
        ("74", "1225", "boat", "rear", Some("body")),
        ("74", "1225", "sedan", "both", Some("driven_wheels")),
    ] {
        let specs: Value = json!({"power_kw": power.parse::<f64>().unwrap(),
            "empty_mass_kg": mass.parse::<f64>().unwrap(), "body": body, "width_m": 1.76,
            "height_m": 1.51, "driven_wheels": drive});
        let r = post(
            "/v1/trajectories?view=summary",
            &json!({"vehicle": {"specs": specs}, "simulation": {"until": {"time_s": 1}}}),
        )
        .await;
        let as_json = (r.status == 422).then(|| crate::support::pointers(&r.json()));
        let csv = format!(
            "id,power_kw,empty_mass_kg,carbody,width_m,height_m,wheel_drive\na,{power},{mass},{body},1.76,1.51,{drive}\n"
        );
        let r = send(body_request("/v1/fleet/predictions", "text/csv", csv)).await;
        let as_csv = (r.status == 422).then(|| crate::support::pointers(&r.json()));
        let column = |f: &str| {
            match f {
                "body" => "carbody",
                "driven_wheels" => "wheel_drive",
                other => other,
            }
            .to_owned()
        };
        assert_eq!(
            as_json,
            refused.map(|f| vec![format!("/vehicle/specs/{f}")]),
            "JSON: {power} kW, {mass} kg, {body}, {drive}"
        );
        assert_eq!(
            as_csv,
            refused.map(|f| vec![format!("/lines/2/{}", column(f))]),
            "CSV: {power} kW, {mass} kg, {body}, {drive}"
        );
    }
}

#[tokio::test]
async fn every_operation_refuses_an_unknown_query_parameter_naming_it() {
    let doc: Value = get("/openapi.json").await.json();
    let mut tried = 0;
    for (path, item) in doc["paths"].as_object().unwrap() {
        // The dashboard's page: its query string is the page's form, read by its script.
        if path == "/" {
            continue;
        }
        for method in item.as_object().unwrap().keys() {
            let uri = format!("{}?limitx=5", path.replace("{id}", "geo-metro-1996"));
            let req = axum::http::Request::builder()
                .method(method.to_uppercase().as_str())
                .uri(&uri)
                .header("content-type", "application/json")
                .body(axum::body::Body::from("{}"))
                .unwrap();
            let r = send(req).await;
            let p = r.problem(422, "invalid-input");
            assert_eq!(crate::support::pointers(&p), ["/limitx"], "{method} {uri}");
            tried += 1;
        }
    }
    assert!(tried >= 19, "{tried} operations");
}

#[test]
fn every_bound_of_the_table_stands_in_some_form() {
    // The rule table and the map of where its bounds stand cannot drift apart: a bound no form
    // takes is a bound no test walks.
    let mapped = |b: &Bound| {
        PROPERTIES.iter().any(|(_, p)| p == b)
            || QUERY.iter().any(|(_, q)| q == b)
            || PARAMETERS.iter().any(|(_, _, _, q)| q == b)
            || COLUMNS.iter().any(|c| c == b)
    };
    for b in accel_model::rules::ALL {
        assert!(mapped(b), "{} is in the rule table but in no form", b.name);
    }
}

#[tokio::test]
async fn an_input_only_the_extended_physics_reads_is_refused_under_the_papers() {
    let mut tried = 0;
    for (place, b) in PROPERTIES {
        if b.reads != accel_model::rules::Reads::Extended {
            continue;
        }
        // A value the bound holds, sent with the paper's physics: refused at the input or at
        // what holds it (the whole `gearing`), never ignored.
        let x = if b.low_open {
            (b.low + b.high) / 2.0
        } else {
            b.low
        };
        let (mut req, pointer, uri) = json_form(place, x);
        req["vehicle"]["physics"]["variant"] = json!("paper");
        let r = post(uri, &req).await;
        let body: Value = serde_json::from_slice(&r.body).unwrap_or_default();
        let named = body["errors"].as_array().is_some_and(|e| {
            e.iter()
                .filter_map(|e| e["pointer"].as_str())
                .any(|p| !p.is_empty() && pointer.starts_with(p))
        });
        assert!(
            r.status == 422 && named,
            "{pointer} = {x} under the paper's physics: {body}"
        );
        tried += 1;
    }
    assert!(tried >= 10, "{tried} extended-only inputs");
}

#[test]
fn an_interval_written_in_a_description_is_read_as_written() {
    assert_eq!(
        intervals_in("Tyre–pavement friction μ, in (0, 1.5] (default 0.6)."),
        [(0.0, true, 1.5, false)]
    );
    assert_eq!(
        intervals_in("Grade in [−50, 50] %; a range of (0, 1e6]."),
        [(-50.0, false, 50.0, false), (0.0, true, 1.0e6, false)]
    );
}
