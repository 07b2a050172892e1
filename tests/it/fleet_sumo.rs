//! `POST /v1/fleet/sumo-vtypes` through `app()`: one vTypeDistribution of a vType per row,
//! the weights as probabilities, each profile the row's with the shifts carried on average
//! (its run from rest reaches 100 km/h in the row's predicted time), and every bad cell named.

use crate::support::*;
use accel_model::profile::AccelProfile;

const HEAD: &str = "id,weight,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m,rpm_at_pmax,gear_ratios,final_drive,r_dyn_mm,transmission";
const HATCH: &str = "hatch,3,74,1225,front,hatchback,1.76,1.51,6000,[3.55- 1.9- 1.31- 0.97- 0.82],4.06,306.7,manual";
const SALOON: &str =
    "saloon,,160,1500,rear,sedan,1.8,1.45,6500,[3.9- 2.3- 1.5- 1.2- 1.0- 0.85],3.2,320,automatic";

async fn post_csv(uri: &str, body: String) -> Reply {
    send(
        axum::http::Request::post(uri)
            .header("content-type", "text/csv")
            .body(axum::body::Body::from(body))
            .unwrap(),
    )
    .await
}

/// A vType's profile as the document writes it.
fn profile(v: roxmltree::Node<'_, '_>) -> AccelProfile {
    let list = |name: &str| -> Vec<f64> {
        v.attribute(name)
            .unwrap()
            .split(' ')
            .map(|s| s.parse().unwrap())
            .collect()
    };
    AccelProfile {
        speed_mps: list("speedTable"),
        accel_mps2: list("maxAccelProfile"),
        equilibrium_speed_mps: v.attribute("maxSpeed").unwrap().parse().unwrap(),
        crossover_speed_mps: None,
    }
}

#[tokio::test]
async fn a_fleet_is_one_distribution_whose_types_reach_100_kmh_in_the_predicted_times() {
    let table = format!("{HEAD}\n{HATCH}\n{SALOON}\n");
    let r = post_csv("/v1/fleet/sumo-vtypes?distribution_id=mine", table.clone()).await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    assert!(r.content_type.starts_with("application/xml"));
    let text = String::from_utf8(r.body).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let dist = doc
        .descendants()
        .find(|n| n.has_tag_name("vTypeDistribution"))
        .unwrap();
    assert_eq!(dist.attribute("id"), Some("mine"));
    let types: Vec<_> = dist
        .children()
        .filter(|n| n.has_tag_name("vType"))
        .collect();
    let ids: Vec<_> = types.iter().map(|v| v.attribute("id").unwrap()).collect();
    assert_eq!(ids, ["hatch", "saloon"]);
    // The weight column, 1 where empty.
    let p: Vec<_> = types
        .iter()
        .map(|v| v.attribute("probability").unwrap())
        .collect();
    assert_eq!(p, ["3", "1"]);
    // The predictions of the same rows.
    let r = post_csv("/v1/fleet/predictions", table).await;
    let csv = String::from_utf8(r.body).unwrap();
    let predicted: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    for (v, t) in types.iter().zip(predicted) {
        // Stepped at 0.1 s from rest as SUMO steps it, to the profile's 6 written decimals.
        let got = profile(*v).time_to_speed(100.0 / 3.6, 0.1).unwrap();
        assert!(
            (got - t).abs() < 2e-3 * t,
            "{got} s against the predicted {t} s"
        );
    }
}

#[tokio::test]
async fn every_bad_cell_of_a_fleet_distribution_is_named() {
    let dup = format!("{HEAD}\n{HATCH}\n{HATCH}\n");
    let r = post_csv("/v1/fleet/sumo-vtypes", dup).await;
    let p = r.problem(422, "invalid-input");
    assert_eq!(p["errors"][0]["pointer"], "/lines/3/id");
    let bad = format!("{HEAD}\n{}\n", HATCH.replace("hatch,3,", "a b,-1,"));
    let p = post_csv("/v1/fleet/sumo-vtypes", bad)
        .await
        .problem(422, "invalid-input");
    let pointers: Vec<_> = p["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap().to_owned())
        .collect();
    assert_eq!(pointers, ["/lines/2/weight", "/lines/2/id"]);
    for (query, pointer) in [
        ("grade_percent=31", "/grade_percent"),
        ("distribution_id=a%20b", "/distribution_id"),
        ("sigma=2", "/sigma"),
        ("colour=red", "/colour"),
    ] {
        let r = post_csv(
            &format!("/v1/fleet/sumo-vtypes?{query}"),
            format!("{HEAD}\n{HATCH}\n"),
        )
        .await;
        assert_eq!(
            r.problem(422, "invalid-input")["errors"][0]["pointer"],
            pointer
        );
    }
    // 600 rows of two bad cells each are 600 rows, within the limit: their cells are listed
    // (the first 1 000, then a count of the rest).
    let bad_rows: String = (0..600)
        .map(|_| "a b,-1,74,1225,front,hatchback,1.76,1.51\n")
        .collect();
    let p = post_csv(
        "/v1/fleet/sumo-vtypes",
        format!(
            "id,weight,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m\n{bad_rows}"
        ),
    )
    .await
    .problem(422, "invalid-input");
    let errors = p["errors"].as_array().unwrap();
    assert_eq!(errors.len(), 1001);
    assert_eq!(errors[1000]["detail"], "and 200 more bad cells, not listed");
    // One row over the limit (short rows: the test service takes 64 KiB bodies).
    let many: String = (0..1001)
        .map(|i| format!("h{i},74,1225,front,hatchback,1.76,1.51\n"))
        .collect();
    let head = "id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m";
    let r = post_csv("/v1/fleet/sumo-vtypes", format!("{head}\n{many}")).await;
    assert!(r.problem(422, "invalid-input")["detail"]
        .as_str()
        .unwrap()
        .contains("1000 rows"));
}
