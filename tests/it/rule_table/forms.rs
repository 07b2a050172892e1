//! Where each property of the document is sent: a request that gives it a value, the pointer
//! an error about it names, and the operation.

use accel_model::rules;
use serde_json::{json, Value};

const SPECS: &str = r#"{"power_kw":74,"empty_mass_kg":1225,"body":"hatchback","width_m":1.76,"height_m":1.51,"driven_wheels":"front"}"#;
const GEARING: &str = r#"{"gear_ratios":[3.55,1.9,1.31,0.97,0.82],"final_drive":4.06,"wheel_radius_m":0.307,"rated_rpm":6000}"#;

/// A request that gives the property at `place` the value `x`, the pointer an error about it
/// names, and where it is posted.
pub fn json_form(place: &str, x: f64) -> (Value, String, &'static str) {
    let schema = place.split('/').nth(3).unwrap();
    let field = place.rsplit('/').next().unwrap();
    match schema {
        "CarFollowingRequest" | "FollowerRequest" | "PlatoonRequest" | "LeaderRequest" => {
            let (r, pointer) = platoon_form(place, x);
            (r, pointer, "/v1/platoons")
        }
        "QueueDischargeRequest" => {
            let mut r = json!({"vehicle": {"id": "honda-accord-1998"}, "count": 8,
                "grades_percent": [0]});
            if field == "items" {
                r["grades_percent"] = json!([x]);
                return (r, "/grades_percent/0".into(), "/v1/queue-discharge");
            }
            r[field] = json!(x);
            (r, format!("/{field}"), "/v1/queue-discharge")
        }
        "PolynomialRequest" => {
            // The others where every probe of this one can hold: u_f above u_0 by 0.1 km/h
            // at least (u_0's own high end meets that rule, which names u_f).
            let mut r = json!({"uf_kmh": 150, "xf_m": 2000, "tf_s": 60});
            if field == "u0_kmh" {
                r["uf_kmh"] = json!(500);
            }
            r[field] = json!(x);
            (r, format!("/{field}"), "/v1/polynomial/calibration")
        }
        "SumoRequest" => {
            let r = json!({"vehicle": {"id": "geo-metro-1996"}, field: x});
            (r, format!("/{field}"), "/v1/sumo/vtype")
        }
        _ => {
            let (r, pointer) = trajectory_form(place, x);
            (r, pointer, "/v1/trajectories?view=summary")
        }
    }
}

/// The same for a property of a platoon (its own, its leader's, a follower's).
fn platoon_form(place: &str, x: f64) -> (Value, String) {
    let field = place.rsplit('/').next().unwrap();
    let mut r = json!({"leader": {"kind": "speed_profile", "t_s": [0], "speed_kmh": [40]},
        "followers": [{"vehicle": {"id": "honda-accord-1998"}}], "duration_s": 1});
    let pointer = if place.contains("/CarFollowingRequest/") {
        // Van Aerde's capacity and jam density with others that let each reach its ends.
        let c = match field {
            "capacity_veh_per_h" => json!({"rule": "van_aerde", "desired_speed_kmh": 120,
                "speed_at_capacity_kmh": 90, "jam_density_veh_per_km": 500, field: x}),
            "jam_density_veh_per_km" => json!({"rule": "van_aerde", "desired_speed_kmh": 120,
                "speed_at_capacity_kmh": 90, "capacity_veh_per_h": 100, field: x}),
            _ => json!({ field: x }),
        };
        r["followers"][0]["car_following"] = c;
        format!("/followers/0/car_following/{field}")
    } else if place.contains("/FollowerRequest/") {
        // At the table's least spacing, the rule's jam spacing is that too.
        r["followers"][0]["car_following"] = json!({"jam_spacing_m": 2});
        r["followers"][0][field] = json!(x);
        format!("/followers/0/{field}")
    } else if place.contains("/PlatoonRequest/") {
        r[field] = json!(x);
        format!("/{field}")
    } else {
        let variant = place.split('/').nth(5).unwrap();
        r["leader"] = match (variant, field) {
            ("0", _) => json!({"kind": "max_acceleration", "vehicle": {"id": "geo-metro-1996"},
                field: x}),
            ("1", "until_s") => json!({"kind": "stopped", "vehicle": {"id": "geo-metro-1996"},
                "until_s": x}),
            ("1", _) => json!({"kind": "stopped", "vehicle": {"id": "geo-metro-1996"},
                "until_s": 0.5, field: x}),
            _ => {
                r["leader"]["speed_kmh"] = json!([x]);
                return (r, "/leader/speed_kmh/0".into());
            }
        };
        format!("/leader/{field}")
    };
    (r, pointer)
}

/// The same for a property of a trajectory's scenario.
fn trajectory_form(place: &str, x: f64) -> (Value, String) {
    let schema = place.split('/').nth(3).unwrap();
    let field = place.rsplit('/').next().unwrap();
    let mut r =
        json!({"vehicle": {"id": "geo-metro-1996"}, "simulation": {"until": {"time_s": 1}}});
    let pointer = match schema {
        "SpecsRequest" => {
            r["vehicle"] = json!({"specs": serde_json::from_str::<Value>(SPECS).unwrap()});
            r["vehicle"]["specs"][field] = json!(x);
            if rules::ELECTRIC_SPECS.iter().any(|b| b.name == field) {
                r["vehicle"]["specs"]["powertrain"] = json!("bev");
                r["vehicle"]["physics"] = json!({"variant": "extended"});
            }
            if field == "front_axle_share" {
                r["vehicle"]["specs"]["driven_wheels"] = json!("all");
            }
            format!("/vehicle/specs/{field}")
        }
        "VehicleRequest" => {
            r["vehicle"][field] = json!(x);
            if field == "top_speed_limit_kmh" {
                r["vehicle"]["physics"] = json!({"variant": "extended"});
            }
            format!("/vehicle/{field}")
        }
        "MotorRequest" => {
            let mut m =
                json!({"max_torque_nm": 310, "reduction_ratio": 11.5, "wheel_radius_m": 0.35});
            m[field] = json!(x);
            r["vehicle"]["motor"] = m;
            r["vehicle"]["physics"] = json!({"variant": "extended"});
            if field == "front_axle_share" {
                r["vehicle"]["driven_wheels"] = json!("all");
            }
            format!("/vehicle/motor/{field}")
        }
        "PowerFactorRequest" => {
            let mode = if field == "beta" {
                "constant"
            } else {
                "variable"
            };
            r["vehicle"]["power_factor"] = json!({"mode": mode, field: x});
            format!("/vehicle/power_factor/{field}")
        }
        "GearingRequest" => {
            let mut g: Value = serde_json::from_str(GEARING).unwrap();
            r["vehicle"] = json!({"specs": serde_json::from_str::<Value>(SPECS).unwrap(),
                                  "physics": {"variant": "extended"}});
            if field == "items" {
                g["gear_ratios"][0] = json!(x);
                r["vehicle"]["gearing"] = g;
                return (r, "/vehicle/gearing/gear_ratios/0".into());
            }
            g[field] = json!(x);
            r["vehicle"]["gearing"] = g;
            format!("/vehicle/gearing/{field}")
        }
        "PhysicsRequest" => {
            r["vehicle"] = json!({"specs": serde_json::from_str::<Value>(SPECS).unwrap(),
                                  "gearing": serde_json::from_str::<Value>(GEARING).unwrap(),
                                  "physics": {"variant": "extended", field: x}});
            format!("/vehicle/physics/{field}")
        }
        "GradeRequest" if field == "max_distance_m" => {
            r["road"] = json!({"grade": {"kind": "polynomial", "coefficients": [0.01], field: x}});
            "/road/grade/max_distance_m".into()
        }
        "GradeRequest" => {
            r["road"] = json!({"grade": {"kind": "constant", "grade_percent": x}});
            "/road/grade/grade_percent".into()
        }
        "CriterionRequest" => {
            r["simulation"]["until"] = json!({"equilibrium": { field: x }});
            format!("/simulation/until/equilibrium/{field}")
        }
        "RoadRequest" => {
            r["road"] = json!({ field: x });
            format!("/road/{field}")
        }
        "DriverRequest" => {
            r["driver"] = json!({ field: x });
            format!("/driver/{field}")
        }
        "SimulationRequest" => {
            r["simulation"][field] = json!(x);
            format!("/simulation/{field}")
        }
        "UntilRequest" => {
            r["simulation"]["until"] = json!({ field: x });
            format!("/simulation/until/{field}")
        }
        other => panic!("no JSON form for {other}"),
    };
    (r, pointer)
}
