//! What the OpenAPI document says beyond the routes' own declarations: that the API is
//! public, each operation's summary and description, the schema of an NDJSON line, and the
//! rules between fields that the validators apply and JSON Schema can state (so that a
//! client, or a generator of test requests, knows them before it sends).

use accel_model::build::SIX;
use accel_model::rules;
use serde_json::{json, Value};

/// What the document states beyond the routes: the API is public (no operation needs
/// credentials: `security: []`, once for all), an NDJSON body names its lines' schema, and
/// every operation has a short summary and
/// a description (after the routes are merged: a handler's doc comment whose first paragraph is all it has gives both:
/// the description is that paragraph, the summary its first clause).
pub struct Public;

impl utoipa::Modify for Public {
    fn modify(&self, openapi: &mut utoipa::openapi::OpenApi) {
        openapi.security = Some(Vec::new());
        for item in openapi.paths.paths.values_mut() {
            for op in [
                &mut item.get,
                &mut item.post,
                &mut item.put,
                &mut item.delete,
                &mut item.patch,
            ]
            .into_iter()
            .flatten()
            {
                // NDJSON: each line's schema, as OpenAPI 3.2's `itemSchema` will say it.
                if let Some(body) = op.request_body.as_mut() {
                    item_schema(
                        body.content.get_mut(NDJSON),
                        serde_json::json!({ "$ref": "#/components/schemas/BatchItem" }),
                    );
                }
                for r in op.responses.responses.values_mut() {
                    if let utoipa::openapi::RefOr::T(r) = r {
                        // Inline: a component referred to from an extension only counts as unused.
                        let line = <super::endpoints::batch::BatchAnswerLine as utoipa::PartialSchema>::schema();
                        item_schema(
                            r.content.get_mut(NDJSON),
                            serde_json::to_value(line).unwrap_or_default(),
                        );
                    }
                }
                if op.description.as_deref().is_none_or(str::is_empty) {
                    let text = op.summary.clone().unwrap_or_default();
                    op.summary = Some(first_clause(&text).replace('\n', " "));
                    op.description = Some(text);
                }
            }
        }
    }
}

const NDJSON: &str = "application/x-ndjson";

/// `x-item-schema` on an `application/x-ndjson` entry: the schema of one line.
fn item_schema(content: Option<&mut utoipa::openapi::content::Content>, line: serde_json::Value) {
    if let Some(c) = content {
        c.extensions
            .get_or_insert_with(Default::default)
            .insert("x-item-schema".into(), line);
    }
}

/// `text` up to its first `. `, `: ` or `; ` outside parentheses and code (all of it if
/// there is none, or if that is longer than 100 characters).
fn first_clause(text: &str) -> &str {
    let (mut depth, mut code) = (0i32, false);
    let bytes = text.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'`' => code = !code,
            b'(' if !code => depth += 1,
            b')' if !code => depth -= 1,
            b'.' | b':' | b';'
                if !code && depth == 0 && bytes.get(i + 1).is_none_or(u8::is_ascii_whitespace) =>
            {
                let head = &text[..i];
                return if head.chars().count() <= 100 {
                    head
                } else {
                    text
                };
            }
            _ => {}
        }
    }
    text
}

/// The document as text: the typed document with the rules between fields written into its
/// schemas and parameters.
pub fn finish(doc: utoipa::openapi::OpenApi) -> String {
    let mut v = serde_json::to_value(&doc).expect("the OpenAPI document serialises");
    cross_field_rules(&mut v);
    super::bounds::write(&mut v);
    serde_json::to_string_pretty(&v).expect("the OpenAPI document serialises")
}

/// The fields are all given (a `null` is as good as absent to the validators).
fn given(names: &[&str]) -> Value {
    let not_null = json!({ "not": { "type": "null" } });
    json!({
        "required": names,
        "properties": names.iter().map(|n| (n.to_string(), not_null.clone())).collect::<serde_json::Map<_, _>>()
    })
}

fn not_both(a: &str, b: &str) -> Value {
    json!({ "not": given(&[a, b]) })
}

fn none_of(names: &[&str]) -> Value {
    match names {
        [one] => json!({ "not": given(&[one]) }),
        _ => json!({ "not": { "anyOf": names.iter().map(|n| given(&[n])).collect::<Vec<_>>() } }),
    }
}

/// Adds `rules` to the schema's `allOf`.
fn add(schemas: &mut Value, name: &str, rules: Vec<Value>) {
    let s = &mut schemas[name];
    debug_assert!(s.is_object(), "no schema {name}");
    let all = s
        .as_object_mut()
        .map(|o| o.entry("allOf").or_insert_with(|| json!([])));
    if let Some(Value::Array(all)) = all {
        all.extend(rules);
    }
}

/// The rules between fields, each as the validator named beside it states it.
fn cross_field_rules(doc: &mut Value) {
    let schemas = &mut doc["components"]["schemas"];
    // scenario/resolve.rs: the altitude once, μ once.
    add(
        schemas,
        "RoadRequest",
        vec![
            not_both("altitude_m", "altitude_coefficient"),
            not_both("friction_coefficient", "surface"),
        ],
    );
    // scenario/resolve.rs: at most one equilibrium criterion.
    schemas["CriterionRequest"]["maxProperties"] = json!(1);
    // scenario/resolve.rs: a catalogue id, published specs, or the six parameters; the
    // extended physics' fields only with it.
    let paper_only = json!({
        "allOf": [
            none_of(&rules::EXTENDED_ONLY),
            { "properties": { "physics": {
                "properties": rules::EXTENDED_PHYSICS.iter().map(|b| (b.name.to_owned(), json!({ "type": "null" }))).collect::<serde_json::Map<_, _>>()
            } } }
        ]
    });
    add(
        schemas,
        "VehicleRequest",
        vec![
            json!({ "anyOf": [given(&["id"]), given(&["specs"]), given(&SIX)] }),
            not_both("id", "specs"),
            not_both("specs", "driven_wheels"),
            not_both("gearing", "motor"),
            json!({ "anyOf": [
                { "required": ["physics"], "properties": { "physics": { "required": ["variant"], "properties": { "variant": { "const": "extended" } } } } },
                paper_only
            ] }),
        ],
    );
    // endpoints/polynomial.rs: a scenario, or (u_f, x_f, t_f) given directly.
    add(
        schemas,
        "PolynomialRequest",
        vec![json!({ "oneOf": [
            { "allOf": [given(&["vehicle"]), none_of(&["uf_kmh", "xf_m", "tf_s", "u0_kmh"])] },
            { "allOf": [given(&["uf_kmh", "xf_m", "tf_s"]), none_of(&["vehicle", "road", "driver", "simulation"])] }
        ] })],
    );
    // endpoints/queue_discharge.rs: one vehicle and a count, or the vehicles.
    add(
        schemas,
        "QueueDischargeRequest",
        vec![json!({ "oneOf": [
            { "allOf": [given(&["vehicle", "count"]), none_of(&["vehicles"])] },
            { "allOf": [given(&["vehicles"]), none_of(&["vehicle", "count"])] }
        ] })],
    );
    // endpoints/sumo.rs: a speed profile carries no time smoothing.
    add(
        schemas,
        "SumoRequest",
        vec![json!({ "properties": { "driver": none_of(&["smoothing_alpha"]) } })],
    );
    // endpoints/queue_discharge.rs: 1 to 20 grades in [−20, 20] %.
    let grades = &mut schemas["QueueDischargeRequest"]["properties"]["grades_percent"];
    grades["minItems"] = json!(1);
    grades["maxItems"] = json!(20);
    grades["items"]["minimum"] = json!(-20.0);
    grades["items"]["maximum"] = json!(20.0);
    // scenario/resolve.rs: the stop conditions' ranges.
    for (key, range) in [
        ("time_s", json!({ "exclusiveMinimum": 0.0, "maximum": 1e7 })),
        (
            "distance_m",
            json!({ "exclusiveMinimum": 0.0, "maximum": 1e7 }),
        ),
        (
            "speed_kmh",
            json!({ "exclusiveMinimum": 0.0, "maximum": 400.0 }),
        ),
    ] {
        if let Some(Value::Array(variants)) = schemas["UntilRequest"].get_mut("oneOf") {
            for v in variants {
                if let Some(Value::Object(o)) = v["properties"].get_mut(key) {
                    o.extend(range.as_object().cloned().unwrap_or_default());
                }
            }
        }
    }
    // serde's deny_unknown_fields on the tagged enums: each variant takes its own fields only.
    for name in [
        "GradeRequest",
        "PowerFactorRequest",
        "LeaderRequest",
        "UntilRequest",
    ] {
        if let Some(Value::Array(variants)) = schemas[name].get_mut("oneOf") {
            for v in variants {
                if v.get("properties").is_some() {
                    v["additionalProperties"] = json!(false);
                }
            }
        }
    }
    // export/sumo.rs: `is_vtype_id`, and SUMO's car-following models.
    let vtype_id = json!(
        r#"^[^\t\n\u000b\f\r \u0085\u00a0\u1680\u2000-\u200a\u2028\u2029\u202f\u205f\u3000<>&"']{1,64}$"#
    );
    schemas["SumoRequest"]["properties"]["vtype_id"]["pattern"] = vtype_id.clone();
    schemas["SumoRequest"]["properties"]["car_follow_model"]["enum"] = {
        let mut names = json!(crate::export::sumo::CAR_FOLLOW_MODELS);
        if let Value::Array(a) = &mut names {
            a.push(Value::Null);
        }
        names
    };
    // endpoints/calibrations.rs: speeds or distances with the times (or both: the speeds are
    // fitted, the distances join the reference).
    add(
        schemas,
        "RunObservations",
        vec![json!({ "anyOf": [given(&["speed_kmh"]), given(&["distance_m"])] })],
    );
    // endpoints/calibrations.rs: each parameter once.
    schemas["CalibrationRequest"]["properties"]["parameters"]["uniqueItems"] = json!(true);
    // endpoints/sumo.rs, the GET form: 1 to 20 decimal grades (`decimal`), a model SUMO has,
    // an id SUMO can read.
    if let Some(Value::Array(params)) =
        doc.pointer_mut("/paths/~1v1~1vehicles~1{id}~1sumo-vtype/get/parameters")
    {
        for p in params {
            match p["name"].as_str() {
                Some("grades_percent") => {
                    p["schema"]["pattern"] =
                        json!(r"^ *-?[0-9]+(\.[0-9]+)? *(, *-?[0-9]+(\.[0-9]+)? *){0,19}$");
                }
                Some("car_follow_model") => {
                    p["schema"]["enum"] = json!(crate::export::sumo::CAR_FOLLOW_MODELS);
                }
                Some("vtype_id") => p["schema"]["pattern"] = vtype_id.clone(),
                _ => {}
            }
        }
    }
}
