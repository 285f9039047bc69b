//! The API document's account of jobs, from the registry of kinds: a
//! `JobRequest` is one variant per kind (what it must run on, its settings)
//! and a `Job` carries its kind's settings and, once it succeeded, its
//! kind's result (`{}` before, and after a failure or a cancel).

use super::kinds::{self, RunsOn};
use utoipa::openapi::schema::{
    AllOfBuilder, AnyOfBuilder, Object, ObjectBuilder, OneOfBuilder, Schema, Type,
};
use utoipa::openapi::{OpenApi, Ref, RefOr};

/// Replaces the generic `Job` and `JobRequest` schemas with their per-kind forms.
pub fn document(doc: &mut OpenApi) {
    let Some(components) = doc.components.as_mut() else {
        return;
    };
    let object = |name: &str| match components.schemas.get(name) {
        Some(RefOr::T(Schema::Object(o))) => Some(o.clone()),
        _ => None,
    };
    let (Some(job), Some(request)) = (object("Job"), object("JobRequest")) else {
        return;
    };
    let mut schemas = Vec::new();
    let mut jobs = OneOfBuilder::new();
    let mut requests = OneOfBuilder::new().description(request.description.clone());
    for kind in kinds::all() {
        let config = Ref::from_schema_name((kind.config)(&mut schemas));
        let result = Ref::from_schema_name((kind.result)(&mut schemas));
        let name = || {
            ObjectBuilder::new()
                .schema_type(Type::String)
                .enum_values(Some([kind.name]))
                .description(Some(kind.about))
        };
        let nothing_yet = ObjectBuilder::new()
            .schema_type(Type::Object)
            .max_properties(Some(0));
        jobs = jobs.item(
            ObjectBuilder::new()
                .property("kind", name())
                .property("config", config.clone())
                .property("result", AnyOfBuilder::new().item(result).item(nothing_yet))
                .required("kind")
                .required("config")
                .required("result"),
        );
        requests = requests.item(request_variant(&request, kind, name().build(), config));
    }
    for (name, schema) in schemas {
        components.schemas.entry(name).or_insert(schema);
    }
    let mut base = job;
    for key in ["kind", "config", "result"] {
        base.properties.remove(key);
        base.required.retain(|r| r != key);
    }
    let job = AllOfBuilder::new()
        .description(base.description.clone())
        .item(base)
        .item(jobs);
    components.schemas.insert("Job".into(), job.into());
    components
        .schemas
        .insert("JobRequest".into(), requests.into());
}

/// `JobRequest` for one kind: its name, the row it runs on, its settings.
fn request_variant(request: &Object, kind: &kinds::JobKind, name: Object, config: Ref) -> Object {
    let mut variant = request.clone();
    variant.description = None;
    variant.properties.insert("kind".into(), name.into());
    let no_config = ObjectBuilder::new().schema_type(Type::Null);
    variant.properties.insert(
        "config".into(),
        OneOfBuilder::new()
            .item(config)
            .item(no_config)
            .description(Some("Absent or null is `{}`."))
            .into(),
    );
    let needs = match kind.runs_on {
        RunsOn::Project => Some("project_id"),
        RunsOn::Demonstration => Some("demonstration_id"),
        RunsOn::ProjectOrDemonstration => None,
    };
    if let Some(field) = needs {
        variant.properties.insert(
            field.into(),
            ObjectBuilder::new().schema_type(Type::String).into(),
        );
        variant.required.push(field.into());
    }
    variant
}

#[cfg(test)]
mod tests {
    use super::kinds;
    use serde_json::{Value, json};

    /// A setting's documented bounds, as the document states them.
    fn bounds(property: &Value) -> Option<(f64, f64, bool)> {
        let lo = property.get("minimum")?.as_f64()?;
        let hi = property.get("maximum")?.as_f64()?;
        let integer = match &property["type"] {
            Value::Array(types) => types.contains(&json!("integer")),
            t => t == "integer",
        };
        Some((lo, hi, integer))
    }

    #[test]
    fn each_kinds_documented_ranges_are_the_ones_its_check_enforces() {
        let mut checked = 0;
        for kind in kinds::all() {
            let mut schemas = Vec::new();
            let name = (kind.config)(&mut schemas);
            let (_, schema) = schemas.iter().find(|(n, _)| *n == name).unwrap();
            let schema = serde_json::to_value(schema).unwrap();
            // Required settings (a model to use) get a value; the check does not look it up.
            let mut base = serde_json::Map::new();
            for field in schema["required"].as_array().into_iter().flatten() {
                base.insert(field.as_str().unwrap().into(), json!("m1"));
            }
            let with = |field: &str, v: f64, integer: bool| {
                let mut config = base.clone();
                let v = if integer { json!(v as i64) } else { json!(v) };
                config.insert(field.into(), v);
                (kind.check)(&Value::Object(config))
            };
            let properties = schema["properties"]
                .as_object()
                .cloned()
                .unwrap_or_default();
            for (field, property) in &properties {
                let Some((lo, hi, integer)) = bounds(property) else {
                    continue;
                };
                let step = if integer {
                    1.0
                } else {
                    1e-3 * hi.abs().max(1.0)
                };
                for inside in [lo, hi] {
                    let r = with(field, inside, integer);
                    assert!(
                        r.is_ok(),
                        "{}: {field} = {inside} is documented as allowed: {r:?}",
                        kind.name
                    );
                }
                for outside in [lo - step, hi + step] {
                    // An unsigned setting below 0 is refused as a type error, which is a refusal too.
                    let e = with(field, outside, integer).unwrap_err();
                    assert!(e.contains(field), "{}: {e}", kind.name);
                }
                checked += 1;
            }
        }
        assert!(checked >= 20, "only {checked} ranges documented");
    }
}
