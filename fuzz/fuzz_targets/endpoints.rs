//! Structured requests for the endpoints whose bodies random bytes rarely reach: calibrations,
//! platoons, queue discharge, and the same as items of a batch. Each body is well formed, its
//! numbers mostly inside the validators' ranges and often at their edges (0, the smallest
//! positive double, the bounds), so that most reach the model. Through the production
//! router: never a 5xx, a panic, or an error that is not problem+json; in a batch, never an
//! item answered 5xx. (Schemathesis found a panic here: a calibration whose run had one row.)
#![no_main]

use arbitrary::Unstructured;
use axum::body::Body;
use axum::http::Request;
use libfuzzer_sys::fuzz_target;
use serde_json::{json, Value};

#[path = "common.rs"]
mod common;

/// A number for a field in `[lo, hi]`: an edge a fifth of the time, else inside, sometimes
/// any double at all.
fn num(u: &mut Unstructured<'_>, lo: f64, hi: f64) -> arbitrary::Result<f64> {
    Ok(match u.int_in_range(0..=9)? {
        0 => *u.choose(&[lo, hi, 0.0, 5e-324, f64::MIN_POSITIVE, 1.0])?,
        1 => {
            let v: f64 = u.arbitrary()?;
            if v.is_finite() {
                v
            } else {
                lo
            }
        }
        _ => lo + (hi - lo) * f64::from(u.arbitrary::<u16>()?) / f64::from(u16::MAX),
    })
}

const IDS: [&str; 4] = [
    "geo-metro-1996",
    "honda-accord-1998",
    "dodge-intrepid-1995",
    "ford-taurus-1998",
];

fn vehicle(u: &mut Unstructured<'_>) -> arbitrary::Result<Value> {
    let mut v = json!({ "id": *u.choose(&IDS)? });
    if u.ratio(1, 2)? {
        v["mass_kg"] = json!(num(u, 10.0, 100_000.0)?);
    }
    if u.ratio(1, 3)? {
        v["efficiency"] = json!(num(u, 0.0, 1.0)?);
    }
    if u.ratio(1, 4)? {
        v["tractive_axle_fraction"] = json!(num(u, 0.0, 1.0)?);
    }
    if u.ratio(1, 4)? {
        v["physics"] = json!({ "variant": "extended" });
    }
    Ok(v)
}

fn road(u: &mut Unstructured<'_>) -> arbitrary::Result<Value> {
    let mut r = json!({ "grade": { "kind": "constant", "grade_percent": num(u, -50.0, 50.0)? } });
    if u.ratio(1, 2)? {
        r["friction_coefficient"] = json!(num(u, 0.0, 1.5)?);
    }
    Ok(r)
}

fn driver(u: &mut Unstructured<'_>) -> arbitrary::Result<Value> {
    Ok(json!({ "acceleration_factor": num(u, 0.0, 1.0)? }))
}

fn calibration(u: &mut Unstructured<'_>) -> arbitrary::Result<Value> {
    let n = u.int_in_range(1..=12)?;
    let mut t = 0.0;
    let mut ts = Vec::new();
    let mut obs = Vec::new();
    for _ in 0..n {
        ts.push(t);
        obs.push(num(u, 0.0, 200.0)?);
        t += num(u, 0.0, 10.0)?;
    }
    let params = ["efficiency", "friction_coefficient", "acceleration_factor", "mass_factor"];
    let k = u.int_in_range(1..=2)?;
    let chosen: Vec<&str> = (0..k).map(|i| params[(usize::from(u.arbitrary::<u8>().unwrap_or(0)) + i) % 4]).collect();
    let mut body = json!({
        "vehicle": vehicle(u)?, "road": road(u)?, "driver": driver(u)?,
        "observations": { "t_s": ts },
        "parameters": chosen,
    });
    let key = if u.ratio(1, 3)? { "distance_m" } else { "speed_kmh" };
    body["observations"][key] = json!(obs);
    if u.ratio(1, 3)? {
        body["simulation"] = json!({ "dt_s": num(u, 0.001, 1.0)?, "initial_speed_kmh": num(u, 0.0, 100.0)? });
    }
    Ok(body)
}

fn platoon(u: &mut Unstructured<'_>) -> arbitrary::Result<Value> {
    let leader = match u.int_in_range(0..=2)? {
        0 => json!({ "kind": "max_acceleration", "vehicle": vehicle(u)?, "desired_speed_kmh": num(u, 1.0, 400.0)? }),
        1 => json!({ "kind": "stopped", "until_s": num(u, 0.0, 3600.0)?, "vehicle": vehicle(u)? }),
        _ => {
            let n = u.int_in_range(1..=6)?;
            let mut t = 0.0;
            let (mut ts, mut vs) = (Vec::new(), Vec::new());
            for _ in 0..n {
                ts.push(t);
                vs.push(num(u, 0.0, 400.0)?);
                t += num(u, 0.0, 20.0)?;
            }
            json!({ "kind": "speed_profile", "t_s": ts, "speed_kmh": vs })
        }
    };
    let followers: Vec<Value> = (0..u.int_in_range(1..=4)?)
        .map(|_| -> arbitrary::Result<Value> {
            let mut f = json!({ "vehicle": vehicle(u)?, "driver": driver(u)? });
            if u.ratio(1, 2)? {
                f["car_following"] = json!({
                    "rule": *u.choose(&["pipes", "van_aerde"])?,
                    "reaction_time_s": num(u, 0.0, 3.0)?,
                });
            }
            if u.ratio(1, 3)? {
                f["initial_spacing_m"] = json!(num(u, 0.0, 1000.0)?);
                f["initial_speed_kmh"] = json!(num(u, 0.0, 400.0)?);
            }
            Ok(f)
        })
        .collect::<Result<_, _>>()?;
    Ok(json!({
        "leader": leader, "followers": followers, "road": road(u)?,
        "duration_s": num(u, 1e-9, 120.0)?, "dt_s": num(u, 0.01, 1.0)?,
    }))
}

fn queue(u: &mut Unstructured<'_>) -> arbitrary::Result<Value> {
    let grades: Vec<f64> = (0..u.int_in_range(1..=3)?)
        .map(|_| num(u, -20.0, 20.0))
        .collect::<Result<_, _>>()?;
    let mut body = json!({
        "grades_percent": grades,
        "setback_m": num(u, 0.0, 10.0)?,
        "dt_s": num(u, 0.01, 1.0)?,
        "driver": driver(u)?,
    });
    if u.ratio(1, 2)? {
        body["vehicle"] = vehicle(u)?;
        body["count"] = json!(u.int_in_range(6..=24)?);
    } else {
        body["vehicles"] = json!((0..u.int_in_range(6..=10)?).map(|_| vehicle(u)).collect::<Result<Vec<_>, _>>()?);
    }
    Ok(body)
}

fn call(u: &mut Unstructured<'_>) -> arbitrary::Result<(&'static str, Value)> {
    Ok(match u.int_in_range(0..=2)? {
        0 => ("/v1/calibrations", calibration(u)?),
        1 => ("/v1/platoons", platoon(u)?),
        _ => ("/v1/queue-discharge", queue(u)?),
    })
}

fn post(path: &str, ctype: &str, body: Vec<u8>) {
    let req = Request::post(path)
        .header("content-type", ctype)
        .body(Body::from(body))
        .unwrap();
    common::check(req);
}

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok(as_batch) = u.int_in_range(0u8..=3) else {
        return;
    };
    match as_batch {
        // One call.
        0 | 1 => {
            if let Ok((path, body)) = call(&mut u) {
                post(path, "application/json", serde_json::to_vec(&body).unwrap());
            }
        }
        // The same as items of a batch, NDJSON or JSON.
        _ => {
            let mut items = Vec::new();
            for i in 0..u.int_in_range(1..=4).unwrap_or(1) {
                let Ok((path, body)) = call(&mut u) else { break };
                items.push(json!({ "id": i.to_string(), "url": path, "body": body }));
            }
            if as_batch == 2 {
                let lines: String = items.iter().map(|i| format!("{i}\n")).collect();
                post("/v1/batch", "application/x-ndjson", lines.into_bytes());
            } else {
                post("/v1/batch", "application/json", serde_json::to_vec(&json!({ "requests": items })).unwrap());
            }
        }
    }
});
