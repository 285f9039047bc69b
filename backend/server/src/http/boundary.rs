//! The studio's boundary against other web pages and other names for it.
//!
//! - **Host.** A request must name the studio by a name it answers to:
//!   `localhost`, a loopback address, the address it is bound to (any IP
//!   literal when bound to all interfaces), or the host of `--public-url`.
//!   Anything else is refused with 421, which is what a DNS-rebinding page
//!   (its own name pointed at 127.0.0.1) gets.
//! - **Origin.** A request that changes state (any method but GET, HEAD,
//!   OPTIONS, TRACE) and comes from a browser must come from the studio's
//!   own origin: `Sec-Fetch-Site` other than `same-origin`/`none` and an
//!   `Origin` whose host is not the request's own `Host` (or the public URL)
//!   are refused with 403. Browsers send `Origin` on every cross-origin POST,
//!   text/plain forms included; programs that send neither (curl, the CLI)
//!   are not browsers and pass. A WebSocket upgrade is held to the same
//!   rule: it is a GET, but the socket then acts.

use crate::http::error::ApiError;
use crate::state::AppState;
use axum::extract::{Request, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::net::{IpAddr, SocketAddr};

/// Checks Host, and Origin on state-changing requests.
pub async fn guard(State(app): State<AppState>, request: Request, next: Next) -> Response {
    let public = app.config.public_url.as_deref().and_then(authority_of);
    let host = request_host(&request);
    if let Some(host) = &host
        && !host_allowed(host, app.config.bound_addr, public.as_deref())
    {
        return ApiError::new(
            StatusCode::MISDIRECTED_REQUEST,
            "misdirected-request",
            format!(
                "this studio does not answer to the name {host:?}; use localhost or its address, \
                 or start it with --public-url naming this host"
            ),
        )
        .into_response();
    }
    let public_origin = app.config.public_url.as_deref().map(origin_of);
    // A WebSocket is opened by a GET but then acts: it must come from our pages too.
    let websocket = request
        .headers()
        .get(header::UPGRADE)
        .is_some_and(|v| v.as_bytes().eq_ignore_ascii_case(b"websocket"));
    if (!request.method().is_safe() || websocket)
        && let Err(why) = same_origin(request.headers(), host.as_deref(), public_origin.as_deref())
    {
        return ApiError::new(StatusCode::FORBIDDEN, "forbidden", why).into_response();
    }
    next.run(request).await
}

/// The request's `Host` (or, over HTTP/2, its URI's authority).
fn request_host(request: &Request) -> Option<String> {
    request
        .headers()
        .get(header::HOST)
        .and_then(|v| v.to_str().ok())
        .map(str::to_string)
        .or_else(|| request.uri().authority().map(|a| a.to_string()))
}

/// `host:port` of a URL such as `https://studio.lab.example:8443/`.
fn authority_of(url: &str) -> Option<String> {
    let rest = url.split_once("://").map_or(url, |(_, r)| r);
    let authority = rest.split(['/', '?', '#']).next()?;
    (!authority.is_empty()).then(|| authority.to_ascii_lowercase())
}

/// `scheme://authority` of a URL, lower case: what a browser sends as its `Origin`.
fn origin_of(url: &str) -> String {
    let (scheme, _) = url.split_once("://").unwrap_or(("http", url));
    format!(
        "{}://{}",
        scheme.to_ascii_lowercase(),
        authority_of(url).unwrap_or_default()
    )
}

/// The name part of `host[:port]` (IPv6 literals keep no brackets).
fn host_name(authority: &str) -> &str {
    if let Some(rest) = authority.strip_prefix('[') {
        return rest.split(']').next().unwrap_or(rest);
    }
    authority.rsplit_once(':').map_or(authority, |(h, _)| h)
}

fn host_allowed(host: &str, bound: Option<SocketAddr>, public: Option<&str>) -> bool {
    let name = host_name(host);
    if name.eq_ignore_ascii_case("localhost") {
        return true;
    }
    if let Some(public) = public
        && host_name(public).eq_ignore_ascii_case(name)
    {
        return true;
    }
    match name.parse::<IpAddr>() {
        Ok(ip) if ip.is_loopback() => true,
        Ok(ip) => bound.is_some_and(|b| b.ip().is_unspecified() || b.ip() == ip),
        Err(_) => false,
    }
}

/// `public` is the public URL's whole origin (`https://studio.example`), so
/// its scheme counts too.
fn same_origin(
    headers: &HeaderMap,
    host: Option<&str>,
    public: Option<&str>,
) -> Result<(), String> {
    let value = |name: &str| headers.get(name).and_then(|v| v.to_str().ok());
    if let Some(site) = value("sec-fetch-site")
        && !matches!(site, "same-origin" | "none")
    {
        return Err(format!(
            "a {site} request may not change the studio: changes come from the studio's own pages"
        ));
    }
    let Some(origin) = value("origin") else {
        return Ok(());
    };
    let from = authority_of(origin);
    let public_authority = public.and_then(authority_of);
    let ours = |a: &str| {
        // Behind the public URL, the scheme must be the public one too.
        match &public_authority {
            Some(p) if p == a => public == Some(origin_of(origin).as_str()),
            _ => host.is_some_and(|h| h.eq_ignore_ascii_case(a)),
        }
    };
    match from {
        Some(a) if ours(&a) => Ok(()),
        _ => Err(format!(
            "a request from {origin:?} may not change the studio: changes come from the studio's own pages"
        )),
    }
}

/// Adds the answers given before any handler runs to every operation of the
/// API document: 421 everywhere, 401 everywhere but the sign-in (with
/// accounts on), 403 on the operations that change state.
pub fn document(doc: &mut utoipa::openapi::OpenApi) {
    let problem = crate::openapi::problem_response;
    for (path, item) in doc.paths.paths.iter_mut() {
        let public = path == "/api/v1/auth/login";
        for (operation, changes) in crate::openapi::operations_mut(item) {
            let responses = &mut operation.responses.responses;
            responses.entry("421".into()).or_insert_with(|| {
                problem("The Host header names a host this studio does not answer to").into()
            });
            if !public {
                responses.entry("401".into()).or_insert_with(|| {
                    problem("The studio has accounts and the request has no valid session or token")
                        .into()
                });
            }
            if changes {
                responses.entry("403".into()).or_insert_with(|| {
                    problem("A browser request from another origin, refused").into()
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_studio_answers_to() {
        let loopback: SocketAddr = "127.0.0.1:8080".parse().unwrap();
        for ok in [
            "localhost:8080",
            "127.0.0.1:8080",
            "[::1]:8080",
            "LOCALHOST",
            "127.0.0.2",
        ] {
            assert!(host_allowed(ok, Some(loopback), None), "{ok}");
        }
        for bad in [
            "evil.example:8080",
            "192.168.1.5:8080",
            "localhost.evil.example",
        ] {
            assert!(!host_allowed(bad, Some(loopback), None), "{bad}");
        }
        let all: SocketAddr = "0.0.0.0:8080".parse().unwrap();
        assert!(host_allowed("192.168.1.5:8080", Some(all), None));
        assert!(!host_allowed("evil.example", Some(all), None));
        assert!(host_allowed(
            "studio.lab.example",
            Some(all),
            Some("studio.lab.example:443")
        ));
        assert_eq!(
            authority_of("https://Studio.Lab.example:8443/x").as_deref(),
            Some("studio.lab.example:8443")
        );
    }

    #[test]
    fn only_the_studios_own_pages_change_it() {
        let headers = |pairs: &[(&'static str, &'static str)]| {
            let mut h = HeaderMap::new();
            for (k, v) in pairs {
                h.insert(*k, v.parse().unwrap());
            }
            h
        };
        let host = Some("127.0.0.1:8080");
        assert!(
            same_origin(&headers(&[]), host, None).is_ok(),
            "not a browser"
        );
        let public = Some("https://studio.lab.example");
        let behind = Some("studio.lab.example");
        let from = |o: &'static str| headers(&[("origin", o)]);
        assert!(same_origin(&from("https://studio.lab.example"), behind, public).is_ok());
        assert!(same_origin(&from("http://studio.lab.example"), behind, public).is_err());
        assert_eq!(
            origin_of("HTTPS://Studio.Lab.example/x"),
            "https://studio.lab.example"
        );
        assert!(same_origin(&headers(&[("origin", "http://127.0.0.1:8080")]), host, None).is_ok());
        assert!(same_origin(&headers(&[("sec-fetch-site", "same-origin")]), host, None).is_ok());
        for bad in [
            &[("origin", "http://evil.example")][..],
            &[("origin", "null")],
            &[("origin", "http://127.0.0.1:9999")],
            &[("sec-fetch-site", "cross-site")],
            &[
                ("sec-fetch-site", "same-site"),
                ("origin", "http://127.0.0.1:8080"),
            ],
        ] {
            assert!(same_origin(&headers(bad), host, None).is_err(), "{bad:?}");
        }
    }
}
