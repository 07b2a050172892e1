//! Where each bound of the model's rule table ([`accel_model::rules`]) stands in the HTTP
//! forms: the JSON body's properties (by their place in the OpenAPI document) and the GET
//! forms' query parameters (the fleet table's columns are [`crate::table::COLUMNS`]). The
//! document's `minimum`/`maximum` (or their exclusive forms) are written from here, and the
//! test of every form at every bound walks this table; the checks themselves are the model's.

use accel_model::rules::{self, Bound};
use serde_json::{json, Value};

/// A JSON body's bounded properties: the schema's place in the document, and the bound.
pub const PROPERTIES: &[(&str, Bound)] = &[
    (
        "/components/schemas/SpecsRequest/properties/power_kw",
        rules::POWER_KW,
    ),
    (
        "/components/schemas/SpecsRequest/properties/empty_mass_kg",
        rules::EMPTY_MASS_KG,
    ),
    (
        "/components/schemas/SpecsRequest/properties/width_m",
        rules::WIDTH_M,
    ),
    (
        "/components/schemas/SpecsRequest/properties/height_m",
        rules::HEIGHT_M,
    ),
    (
        "/components/schemas/SpecsRequest/properties/max_torque_nm",
        rules::MAX_TORQUE_NM,
    ),
    (
        "/components/schemas/SpecsRequest/properties/motors",
        rules::MOTORS,
    ),
    (
        "/components/schemas/SpecsRequest/properties/reduction_ratio",
        rules::REDUCTION_RATIO,
    ),
    (
        "/components/schemas/SpecsRequest/properties/battery_power_kw",
        rules::BATTERY_POWER_KW,
    ),
    (
        "/components/schemas/SpecsRequest/properties/front_axle_share",
        rules::FRONT_AXLE_SHARE,
    ),
    (
        "/components/schemas/VehicleRequest/properties/power_kw",
        rules::POWER_KW,
    ),
    (
        "/components/schemas/VehicleRequest/properties/efficiency",
        rules::EFFICIENCY,
    ),
    (
        "/components/schemas/VehicleRequest/properties/mass_kg",
        rules::MASS_KG,
    ),
    (
        "/components/schemas/VehicleRequest/properties/tractive_axle_fraction",
        rules::TRACTIVE_AXLE_FRACTION,
    ),
    (
        "/components/schemas/VehicleRequest/properties/frontal_area_m2",
        rules::FRONTAL_AREA_M2,
    ),
    (
        "/components/schemas/VehicleRequest/properties/drag_coefficient",
        rules::DRAG_COEFFICIENT,
    ),
    (
        "/components/schemas/GearingRequest/properties/gear_ratios/items",
        rules::GEAR_RATIO,
    ),
    (
        "/components/schemas/GearingRequest/properties/final_drive",
        rules::FINAL_DRIVE,
    ),
    (
        "/components/schemas/GearingRequest/properties/wheel_radius_m",
        rules::WHEEL_RADIUS_M,
    ),
    (
        "/components/schemas/GearingRequest/properties/rated_rpm",
        rules::RATED_RPM,
    ),
    (
        "/components/schemas/GearingRequest/properties/max_torque_nm",
        rules::MAX_TORQUE_NM,
    ),
    (
        "/components/schemas/GearingRequest/properties/boost_torque_ratio",
        rules::BOOST_TORQUE_RATIO,
    ),
    (
        "/components/schemas/MotorRequest/properties/max_torque_nm",
        rules::MAX_TORQUE_NM,
    ),
    (
        "/components/schemas/MotorRequest/properties/reduction_ratio",
        rules::REDUCTION_RATIO,
    ),
    (
        "/components/schemas/MotorRequest/properties/wheel_radius_m",
        rules::WHEEL_RADIUS_M,
    ),
    (
        "/components/schemas/MotorRequest/properties/motors",
        rules::MOTORS,
    ),
    (
        "/components/schemas/MotorRequest/properties/battery_power_kw",
        rules::BATTERY_POWER_KW,
    ),
    (
        "/components/schemas/MotorRequest/properties/front_axle_share",
        rules::FRONT_AXLE_SHARE,
    ),
    (
        "/components/schemas/VehicleRequest/properties/top_speed_limit_kmh",
        rules::TOP_SPEED_LIMIT_KMH,
    ),
    (
        "/components/schemas/PhysicsRequest/properties/cg_height_to_wheelbase",
        rules::CG_HEIGHT_TO_WHEELBASE,
    ),
    (
        "/components/schemas/PhysicsRequest/properties/mass_factor",
        rules::MASS_FACTOR,
    ),
    (
        "/components/schemas/PhysicsRequest/properties/mass_factor_per_ratio2",
        rules::MASS_FACTOR_PER_RATIO2,
    ),
    (
        "/components/schemas/PhysicsRequest/properties/shift_time_s",
        rules::SHIFT_TIME_S,
    ),
    (
        "/components/schemas/GradeRequest/oneOf/0/properties/grade_percent",
        rules::GRADE_PERCENT,
    ),
    (
        "/components/schemas/RoadRequest/properties/altitude_m",
        rules::ALTITUDE_M,
    ),
    (
        "/components/schemas/RoadRequest/properties/altitude_coefficient",
        rules::ALTITUDE_COEFFICIENT,
    ),
    (
        "/components/schemas/RoadRequest/properties/friction_coefficient",
        rules::FRICTION_COEFFICIENT,
    ),
    (
        "/components/schemas/DriverRequest/properties/acceleration_factor",
        rules::ACCELERATION_FACTOR,
    ),
    (
        "/components/schemas/DriverRequest/properties/smoothing_alpha",
        rules::SMOOTHING_ALPHA,
    ),
    (
        "/components/schemas/SimulationRequest/properties/dt_s",
        rules::DT_S,
    ),
    (
        "/components/schemas/SimulationRequest/properties/initial_speed_kmh",
        rules::INITIAL_SPEED_KMH,
    ),
    (
        "/components/schemas/UntilRequest/oneOf/0/properties/time_s",
        rules::UNTIL_TIME_S,
    ),
    (
        "/components/schemas/UntilRequest/oneOf/1/properties/distance_m",
        rules::UNTIL_DISTANCE_M,
    ),
    (
        "/components/schemas/UntilRequest/oneOf/2/properties/speed_kmh",
        rules::UNTIL_SPEED_KMH,
    ),
    (
        "/components/schemas/CarFollowingRequest/properties/reaction_time_s",
        rules::REACTION_TIME_S,
    ),
    (
        "/components/schemas/CarFollowingRequest/properties/braking_mps2",
        rules::BRAKING_MPS2,
    ),
    (
        "/components/schemas/PowerFactorRequest/oneOf/0/properties/beta",
        rules::POWER_FACTOR_BETA,
    ),
    (
        "/components/schemas/PowerFactorRequest/oneOf/1/properties/max_power_speed_kmh",
        rules::MAX_POWER_SPEED_KMH,
    ),
    (
        "/components/schemas/RoadRequest/properties/rolling_cr",
        rules::ROLLING_CR,
    ),
    (
        "/components/schemas/RoadRequest/properties/rolling_c2",
        rules::ROLLING_C2,
    ),
    (
        "/components/schemas/RoadRequest/properties/rolling_c3",
        rules::ROLLING_C3,
    ),
    (
        "/components/schemas/GradeRequest/oneOf/2/properties/max_distance_m",
        rules::MAX_DISTANCE_M,
    ),
    (
        "/components/schemas/CriterionRequest/properties/accel_below_mps2",
        rules::ACCEL_BELOW_MPS2,
    ),
    (
        "/components/schemas/CriterionRequest/properties/within_kmh",
        rules::WITHIN_KMH,
    ),
    (
        "/components/schemas/CriterionRequest/properties/fraction",
        rules::FRACTION,
    ),
    (
        "/components/schemas/PolynomialRequest/properties/uf_kmh",
        rules::UF_KMH,
    ),
    (
        "/components/schemas/PolynomialRequest/properties/xf_m",
        rules::XF_M,
    ),
    (
        "/components/schemas/PolynomialRequest/properties/tf_s",
        rules::TF_S,
    ),
    (
        "/components/schemas/PolynomialRequest/properties/u0_kmh",
        rules::U0_KMH,
    ),
    (
        "/components/schemas/PolynomialRequest/properties/dt_s",
        rules::CURVE_DT_S,
    ),
    (
        "/components/schemas/SumoRequest/properties/speed_step_mps",
        rules::SPEED_STEP_MPS,
    ),
    (
        "/components/schemas/CarFollowingRequest/properties/desired_speed_kmh",
        rules::DESIRED_SPEED_KMH,
    ),
    (
        "/components/schemas/CarFollowingRequest/properties/jam_spacing_m",
        rules::JAM_SPACING_M,
    ),
    (
        "/components/schemas/CarFollowingRequest/properties/time_gap_s",
        rules::TIME_GAP_S,
    ),
    (
        "/components/schemas/CarFollowingRequest/properties/jam_density_veh_per_km",
        rules::JAM_DENSITY_VEH_PER_KM,
    ),
    (
        "/components/schemas/CarFollowingRequest/properties/capacity_veh_per_h",
        rules::CAPACITY_VEH_PER_H,
    ),
    (
        "/components/schemas/FollowerRequest/properties/initial_spacing_m",
        rules::INITIAL_SPACING_M,
    ),
    (
        "/components/schemas/FollowerRequest/properties/initial_speed_kmh",
        rules::INITIAL_SPEED_KMH,
    ),
    (
        "/components/schemas/PlatoonRequest/properties/dt_s",
        rules::FOLLOWING_DT_S,
    ),
    (
        "/components/schemas/PlatoonRequest/properties/duration_s",
        rules::DURATION_S,
    ),
    (
        "/components/schemas/LeaderRequest/oneOf/0/properties/desired_speed_kmh",
        rules::LEADER_DESIRED_SPEED_KMH,
    ),
    (
        "/components/schemas/LeaderRequest/oneOf/1/properties/desired_speed_kmh",
        rules::LEADER_DESIRED_SPEED_KMH,
    ),
    (
        "/components/schemas/LeaderRequest/oneOf/1/properties/until_s",
        rules::LEADER_UNTIL_S,
    ),
    (
        "/components/schemas/LeaderRequest/oneOf/2/properties/speed_kmh/items",
        rules::PROFILE_SPEED_KMH,
    ),
    (
        "/components/schemas/QueueDischargeRequest/properties/setback_m",
        rules::SETBACK_M,
    ),
    (
        "/components/schemas/QueueDischargeRequest/properties/dt_s",
        rules::FOLLOWING_DT_S,
    ),
    (
        "/components/schemas/QueueDischargeRequest/properties/grades_percent/items",
        rules::QUEUE_GRADE_PERCENT,
    ),
];

/// The GET forms that take the flat scenario of a query string.
pub const QUERY_PATHS: &[&str] = &[
    "/v1/vehicles/{id}/trajectory",
    "/v1/vehicles/{id}/sumo-vtype",
];

/// Their bounded parameters: the name, and the bound.
pub const QUERY: &[(&str, Bound)] = &[
    ("grade_percent", rules::GRADE_PERCENT),
    ("altitude_m", rules::ALTITUDE_M),
    ("altitude_coefficient", rules::ALTITUDE_COEFFICIENT),
    ("friction_coefficient", rules::FRICTION_COEFFICIENT),
    ("power_kw", rules::POWER_KW),
    ("efficiency", rules::EFFICIENCY),
    ("mass_kg", rules::MASS_KG),
    ("tractive_axle_fraction", rules::TRACTIVE_AXLE_FRACTION),
    ("frontal_area_m2", rules::FRONTAL_AREA_M2),
    ("drag_coefficient", rules::DRAG_COEFFICIENT),
    ("top_speed_limit_kmh", rules::TOP_SPEED_LIMIT_KMH),
    ("acceleration_factor", rules::ACCELERATION_FACTOR),
    ("smoothing_alpha", rules::SMOOTHING_ALPHA),
    ("dt_s", rules::DT_S),
    ("initial_speed_kmh", rules::INITIAL_SPEED_KMH),
    ("until_time_s", rules::UNTIL_TIME_S),
    ("until_distance_m", rules::UNTIL_DISTANCE_M),
    ("until_speed_kmh", rules::UNTIL_SPEED_KMH),
    ("speed_step_mps", rules::SPEED_STEP_MPS),
];

/// Other operations' bounded query parameters: the path, the method, the name, the bound.
pub const PARAMETERS: &[(&str, &str, &str, Bound)] = &[
    (
        "/v1/fleet/sumo-vtypes",
        "post",
        "grade_percent",
        rules::FLEET_GRADE_PERCENT,
    ),
    ("/v1/fleet/sumo-vtypes", "post", "sigma", rules::SIGMA),
];

/// A number as the document writes it: a whole number without a fraction.
fn number(x: f64) -> Value {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        json!(x as i64)
    } else {
        json!(x)
    }
}

/// Writes `bound` into the schema `s`: `minimum`/`maximum`, or their exclusive forms.
pub fn state(s: &mut Value, bound: &Bound) {
    if let Some(o) = s.as_object_mut() {
        for k in ["minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"] {
            o.remove(k);
        }
        let low = if bound.low_open {
            "exclusiveMinimum"
        } else {
            "minimum"
        };
        let high = if bound.high_open {
            "exclusiveMaximum"
        } else {
            "maximum"
        };
        o.insert(low.into(), number(bound.low));
        o.insert(high.into(), number(bound.high));
    }
}

/// Every bound of the table into the document (`v`, the document as JSON).
pub fn write(v: &mut Value) {
    for (pointer, bound) in PROPERTIES {
        if let Some(s) = v.pointer_mut(pointer) {
            state(s, bound);
        }
    }
    let query = QUERY_PATHS.iter().flat_map(|path| {
        QUERY
            .iter()
            .map(move |(name, bound)| (*path, "get", *name, *bound))
    });
    for (path, method, name, bound) in query.chain(PARAMETERS.iter().copied()) {
        let Some(params) = v.pointer_mut(&format!(
            "/paths/{}/{method}/parameters",
            path.replace('/', "~1")
        )) else {
            continue;
        };
        for p in params.as_array_mut().into_iter().flatten() {
            if p["name"] == name {
                state(&mut p["schema"], &bound);
            }
        }
    }
}
