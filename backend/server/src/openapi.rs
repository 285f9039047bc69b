//! The OpenAPI 3.1 document, generated from the handlers' `#[utoipa::path]`
//! attributes and the domain types' schemas; served at `/api/v1/openapi.json`
//! and kept as a snapshot in `web/src/api/openapi.json`, from which the web
//! client's types are generated.

use serde::Serialize;
use taskstudio_storage::{
    Alignment, Demonstration, Event, Label, ModelSummary, Project, Utterance,
};
use utoipa::{OpenApi, ToSchema};

#[derive(Debug, OpenApi)]
#[openapi(
    info(
        title = "taskstudio API",
        description = "A teaching studio for robots: projects, demonstrations with media and numeric \
            streams, utterances, alignments, labels and their history. Lists are cursor-paginated \
            (`{items, next_cursor}`); versioned resources carry an ETag that PATCH and DELETE must \
            send back as If-Match; errors are application/problem+json.",
        license(name = "MIT")
    ),
    components(schemas(crate::http::error::Problem, StreamData)),
    tags(
        (name = "projects"), (name = "demonstrations"), (name = "media"), (name = "streams"),
        (name = "utterances"), (name = "alignments"), (name = "labels"), (name = "history"),
        (name = "export")
    )
)]
pub struct ApiDoc;

/// A stream's samples as JSON: `values[i]` holds the `dim` values at `t_ms[i]`.
#[derive(Debug, Serialize, ToSchema)]
pub struct StreamData {
    pub name: String,
    pub kind: String,
    pub dim: i64,
    pub schema: Option<Vec<String>>,
    pub t_ms: Vec<i64>,
    pub values: Vec<Vec<f32>>,
}

macro_rules! page_schema {
    ($($page:ident of $item:ty),* $(,)?) => {$(
        /// One page of a list; pass `next_cursor` as `cursor` for the next (null on the last page).
        #[derive(Debug, ToSchema)]
        #[allow(dead_code)] // a schema only: handlers return the generic storage Page
        pub struct $page {
            pub items: Vec<$item>,
            pub next_cursor: Option<String>,
        }
    )*};
}

page_schema!(
    ProjectPage of Project,
    DemonstrationPage of Demonstration,
    UtterancePage of Utterance,
    AlignmentPage of Alignment,
    LabelPage of Label,
    EventPage of Event,
    ModelPage of ModelSummary,
);

/// A path's operations, each with whether its method changes state.
pub fn operations_mut(
    item: &mut utoipa::openapi::PathItem,
) -> impl Iterator<Item = (&mut utoipa::openapi::path::Operation, bool)> {
    [
        (&mut item.get, false),
        (&mut item.head, false),
        (&mut item.options, false),
        (&mut item.trace, false),
        (&mut item.put, true),
        (&mut item.post, true),
        (&mut item.patch, true),
        (&mut item.delete, true),
    ]
    .into_iter()
    .filter_map(|(operation, changes)| operation.as_mut().map(|o| (o, changes)))
}

/// A response whose body is a [`crate::http::error::Problem`], as served.
pub fn problem_response(description: &str) -> utoipa::openapi::Response {
    use utoipa::openapi::{ContentBuilder, Ref, ResponseBuilder};
    ResponseBuilder::new()
        .description(description)
        .content(
            "application/problem+json",
            ContentBuilder::new()
                .schema(Some(Ref::from_schema_name("Problem")))
                .build(),
        )
        .build()
}

/// A string schema taking one of `names`: for a parameter's `schema_with`,
/// where the handler reads a plain string but takes only these.
pub fn one_of(names: &[&str]) -> utoipa::openapi::schema::Object {
    use utoipa::openapi::schema::{ObjectBuilder, Type};
    ObjectBuilder::new()
        .schema_type(Type::String)
        .enum_values(Some(names.iter().copied()))
        .build()
}

/// An ETag as the API hands it out (`"3"`, or weak `W/"3"`): the form
/// `If-Match` must take; anything else is 400.
pub const ETAG_PATTERN: &str = r#"^(W/)?"[0-9]{1,18}"$"#;

/// Adds the answers every operation can give before its own logic runs:
/// 400 for a parameter, header or body it cannot read; 404 where the path
/// names a resource; 413 and 415 where it takes a body (over the size
/// limit, or of a type it does not take). `If-Match` headers are given the
/// form of an ETag.
pub fn document_request_errors(doc: &mut utoipa::openapi::OpenApi) {
    use utoipa::openapi::path::ParameterIn;
    use utoipa::openapi::schema::{ObjectBuilder, Type};
    for (path, item) in doc.paths.paths.iter_mut() {
        let names_a_resource = path.contains('{');
        for (operation, _) in operations_mut(item) {
            let takes_body = operation.request_body.is_some();
            let responses = &mut operation.responses.responses;
            responses.entry("400".into()).or_insert_with(|| {
                problem_response("A parameter, header or body the operation cannot read").into()
            });
            if names_a_resource {
                responses
                    .entry("404".into())
                    .or_insert_with(|| problem_response("No such resource").into());
            }
            if takes_body {
                responses.entry("413".into()).or_insert_with(|| {
                    problem_response("The body is larger than the server takes").into()
                });
                responses.entry("415".into()).or_insert_with(|| {
                    problem_response("The body's Content-Type is not one the operation takes")
                        .into()
                });
            }
            for parameter in operation.parameters.iter_mut().flatten() {
                if parameter.parameter_in == ParameterIn::Header
                    && parameter.name.eq_ignore_ascii_case("If-Match")
                {
                    parameter.schema = Some(
                        ObjectBuilder::new()
                            .schema_type(Type::String)
                            .pattern(Some(ETAG_PATTERN))
                            .into(),
                    );
                }
            }
        }
    }
}

/// Errors are served as `application/problem+json` (RFC 9457): say so for
/// every response whose body is a [`crate::http::error::Problem`].
pub fn problems_as_problem_json(doc: &mut utoipa::openapi::OpenApi) {
    use utoipa::openapi::RefOr;
    for item in doc.paths.paths.values_mut() {
        for (operation, _) in operations_mut(item) {
            for response in operation.responses.responses.values_mut() {
                let RefOr::T(response) = response else {
                    continue;
                };
                let is_problem = response.content.get("application/json").is_some_and(|c| {
                    matches!(&c.schema, Some(RefOr::Ref(r)) if r.ref_location.ends_with("/Problem"))
                });
                if is_problem
                    && let Some(content) = response.content.shift_remove("application/json")
                {
                    response
                        .content
                        .insert("application/problem+json".to_string(), content);
                }
            }
        }
    }
}

/// The document as pretty JSON, the form the snapshot is kept in.
pub fn document_json(doc: &utoipa::openapi::OpenApi) -> String {
    let mut s = doc.to_pretty_json().unwrap_or_default();
    s.push('\n');
    s
}
