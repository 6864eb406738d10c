//! # creature-studio
//!
//! The creature studio: a local web server (axum on tokio) and the single-page app it serves,
//! to design, breed and export creatures in the browser. `creature studio` starts it.
//!
//! The HTTP API (request bodies at most [`BODY_LIMIT`] bytes; a bad genome is a `400` whose
//! body is the one-line error the CLI prints):
//!
//! | route | in | out |
//! | --- | --- | --- |
//! | `GET /api/ranges/{kind}` | | the kind's range table ([`creature::range_table`]), JSON |
//! | `POST /api/ranges` | genome JSON | that genome's range table ([`creature::Genome::ranges`]) |
//! | `GET /api/random?kind=K&seed=S` | | a sampled genome (seed random when omitted) |
//! | `POST /api/build` | genome JSON | the `.glb` with its clips |
//! | `POST /api/audit` | genome JSON | the audit's checks and the creature's figures, JSON |
//! | `POST /api/breed` | `{"a", "b", "count", "seed", "rate"?}` | `{"children": [genome…]}` |
//! | `POST /api/mutate` | `{"genome", "count", "seed", "rate"}` | `{"children": [genome…]}` |
//! | `POST /api/footfall?speed=V` | genome JSON | the walker's footfall diagram, SVG |
//! | `GET /api/terrain` | | the height field the pose stream walks on, JSON |
//! | `GET /api/stream` | WebSocket | the pose stream ([`stream`]) |
//!
//! `GET /` serves the page, built from `web/` by `build.rs` when Node.js is present and
//! embedded in the binary; without it the page answers with what is missing.

pub mod gait_svg;
pub mod stream;

use std::net::SocketAddr;
use std::sync::Arc;

use axum::Router;
use axum::body::Bytes;
use axum::extract::{DefaultBodyLimit, Path, Query, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use creature::{Genome, HeightField, Kind};
use serde::Serialize;

include!(concat!(env!("OUT_DIR"), "/assets.rs"));

/// Largest request body, in bytes (a genome is a few KB).
pub const BODY_LIMIT: usize = 256 * 1024;

/// Most children one breed or mutate request gives.
pub const MAX_CHILDREN: u64 = 32;

/// Longest error line, in characters (as the CLI's).
const MAX_ERROR_CHARS: usize = 300;

/// What every request shares.
#[derive(Debug)]
pub struct Studio {
    /// The ground of the pose stream, and of the page's terrain mesh.
    pub terrain: HeightField,
}

impl Default for Studio {
    fn default() -> Self {
        Studio { terrain: terrain() }
    }
}

/// The studio's terrain: rolling ground 60 m square, half-metre cells, bumps up to 0.35 m.
#[must_use]
pub fn terrain() -> HeightField {
    HeightField::rolling(60.0, 0.5, 0.35)
}

/// Whether the page was built into this binary; `Err` says why not.
pub fn page_built() -> Result<(), &'static str> {
    if ASSETS.is_empty() { Err(MISSING) } else { Ok(()) }
}

/// The studio's router, every route above.
pub fn router(studio: Arc<Studio>) -> Router {
    Router::new()
        .route("/", get(index))
        .route("/assets/{name}", get(asset))
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .route("/api/ranges/{kind}", get(kind_ranges))
        .route("/api/ranges", post(genome_ranges))
        .route("/api/random", get(random))
        .route("/api/build", post(build))
        .route("/api/audit", post(audit))
        .route("/api/breed", post(breed))
        .route("/api/mutate", post(mutate))
        .route("/api/footfall", post(footfall))
        .route("/api/terrain", get(terrain_json))
        .route("/api/stream", get(stream::upgrade))
        .layer(DefaultBodyLimit::max(BODY_LIMIT))
        .with_state(studio)
}

/// Serves the studio on `listener` until the process ends.
pub async fn serve(listener: tokio::net::TcpListener) -> std::io::Result<()> {
    axum::serve(listener, router(Arc::new(Studio::default()))).await
}

/// Starts the studio on `addr` and serves until the process ends (`creature studio`): prints
/// the page's address (and why the page is missing, if it is), and with `open` asks the
/// desktop to open it in a browser. An error is one line (the address is taken, say).
pub fn run(addr: SocketAddr, open: bool) -> Result<(), String> {
    let rt = tokio::runtime::Runtime::new().map_err(|e| format!("cannot start the server's runtime: {e}"))?;
    rt.block_on(async {
        let (listener, local) = bind(addr).await?;
        let url = format!("http://{local}/");
        println!("creature studio on {url} (Ctrl-C stops it)");
        if let Err(why) = page_built() {
            println!("note: {why}");
        }
        if open {
            let opener = if cfg!(target_os = "macos") { "open" } else { "xdg-open" };
            if let Err(e) = std::process::Command::new(opener).arg(&url).spawn() {
                println!("note: could not open a browser ({opener}: {e}); open {url} yourself");
            }
        }
        serve(listener).await.map_err(|e| format!("the server stopped: {e}"))
    })
}

/// Binds `addr` (an error names the address) and returns the listener and its local address.
pub async fn bind(addr: SocketAddr) -> Result<(tokio::net::TcpListener, SocketAddr), String> {
    let listener = tokio::net::TcpListener::bind(addr).await.map_err(|e| format!("cannot listen on {addr}: {e}"))?;
    let local = listener.local_addr().map_err(|e| e.to_string())?;
    Ok((listener, local))
}

/// A `400` with `msg` as one bounded line of text.
fn bad(msg: impl std::fmt::Display) -> Response {
    let line = creature::text::one_line(&msg.to_string(), MAX_ERROR_CHARS, creature::genome::QUOTE_LIMIT);
    (StatusCode::BAD_REQUEST, [(header::CONTENT_TYPE, "text/plain; charset=utf-8")], line).into_response()
}

fn json<T: Serialize>(value: &T) -> Response {
    match serde_json::to_vec(value) {
        Ok(bytes) => ([(header::CONTENT_TYPE, "application/json")], bytes).into_response(),
        Err(e) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
    }
}

/// A genome from a request body, with [`Genome::from_json`]'s errors.
fn genome_of(body: &[u8]) -> Result<Genome, Response> {
    let text = std::str::from_utf8(body).map_err(|_| bad("genome JSON is not UTF-8 text"))?;
    Genome::from_json(text).map_err(bad)
}

/// The creature a request body's genome describes, or the 400 naming what is wrong.
fn creature_of(body: &[u8]) -> Result<creature::Creature, Response> {
    creature::try_build(&genome_of(body)?).map_err(bad)
}

fn kind_of(name: &str) -> Result<Kind, Response> {
    name.parse::<Kind>().map_err(bad)
}

async fn index() -> Response {
    match ASSETS.iter().find(|(n, ..)| *n == "index.html") {
        Some((_, mime, bytes)) => ([(header::CONTENT_TYPE, *mime)], *bytes).into_response(),
        None => (
            StatusCode::SERVICE_UNAVAILABLE,
            [(header::CONTENT_TYPE, "text/html; charset=utf-8")],
            format!(
                "<!doctype html><title>creature studio</title><h1>The studio page is not built</h1><p>{MISSING}</p>\
                 <p>The HTTP API under /api works without it.</p>"
            ),
        )
            .into_response(),
    }
}

async fn asset(Path(name): Path<String>) -> Response {
    match ASSETS.iter().find(|(n, ..)| *n == name && *n != "index.html") {
        Some((_, mime, bytes)) => ([(header::CONTENT_TYPE, *mime)], *bytes).into_response(),
        None => (StatusCode::NOT_FOUND, "no such asset").into_response(),
    }
}

async fn kind_ranges(Path(kind): Path<String>) -> Response {
    match kind_of(&kind) {
        Ok(k) => json(&creature::range_table(k)),
        Err(r) => r,
    }
}

async fn genome_ranges(body: Bytes) -> Response {
    match genome_of(&body) {
        Ok(g) => json(&g.ranges()),
        Err(r) => r,
    }
}

/// Query parameters as text: a typed extractor would answer bad ones with its own message.
type Params = Query<std::collections::HashMap<String, String>>;

fn seed_param(q: &std::collections::HashMap<String, String>) -> Result<u64, Response> {
    match q.get("seed").map(|s| s.trim()).filter(|s| !s.is_empty()) {
        Some(s) => {
            s.parse::<u64>().map_err(|_| bad(format!("seed must be a whole number from 0 to {}, got `{s}`", u64::MAX)))
        }
        None => Ok(random_seed()),
    }
}

/// A seed from the clock, for "new random" without a seed: nearby times give unrelated seeds
/// (SplitMix64's finaliser), below 10⁹ so that it is short to type. Not deterministic; the CLI
/// uses it too.
#[must_use]
pub fn random_seed() -> u64 {
    let t = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos() as u64);
    let mut z = t.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) % 1_000_000_000
}

async fn random(q: Result<Params, axum::extract::rejection::QueryRejection>) -> Response {
    let Ok(Query(q)) = q else {
        return bad("the query string is not valid: expected kind=walking|flying|swimming&seed=N");
    };
    let kind = match kind_of(q.get("kind").map_or("walking", String::as_str)) {
        Ok(k) => k,
        Err(r) => return r,
    };
    match seed_param(&q) {
        Ok(seed) => json(&Genome::sample(kind, seed)),
        Err(r) => r,
    }
}

async fn build(body: Bytes) -> Response {
    match creature_of(&body) {
        Ok(c) => ([(header::CONTENT_TYPE, "model/gltf-binary")], creature_gltf::to_glb(&c)).into_response(),
        Err(r) => r,
    }
}

/// One audit check, as `POST /api/audit` lists it.
#[derive(Serialize)]
struct CheckRow {
    name: &'static str,
    margin: f32,
    passed: bool,
}

async fn audit(body: Bytes) -> Response {
    let c = match creature_of(&body) {
        Ok(c) => c,
        Err(r) => return r,
    };
    let checks: Vec<CheckRow> = creature::quality::audit(&c)
        .iter()
        .map(|k| CheckRow { name: k.name, margin: k.margin, passed: k.passed() })
        .collect();
    json(&serde_json::json!({
        "all_passed": checks.iter().all(|c| c.passed),
        "checks": checks,
        "figures": {
            "kind": c.kind().name(),
            "triangles": c.mesh.triangles.len(),
            "joints": c.skeleton.len(),
            "scale": c.scale,
            "body_length": c.body_length,
            "ride_height": c.ride_height,
            "speed": c.speed,
            "top_speed": c.motion.top_speed,
        },
    }))
}

/// Reads `field` of a breed or mutate request as a genome, naming the field in the error.
fn genome_field(v: &serde_json::Value, field: &str) -> Result<Genome, Response> {
    let g = v.get(field).ok_or_else(|| bad(format!("request field `{field}` is missing")))?;
    Genome::from_json_value(g).map_err(|e| bad(format!("{field}: {e}")))
}

/// `count`, `seed` and `rate` of a breed or mutate request.
fn breeding_numbers(v: &serde_json::Value, rate_required: bool) -> Result<(u64, u64, Option<f32>), Response> {
    let count = match v.get("count") {
        None => 4,
        Some(n) => n
            .as_u64()
            .filter(|n| (1..=MAX_CHILDREN).contains(n))
            .ok_or_else(|| bad(format!("request field `count` must be a whole number from 1 to {MAX_CHILDREN}")))?,
    };
    let seed = match v.get("seed") {
        None => random_seed(),
        Some(s) => s
            .as_u64()
            .ok_or_else(|| bad(format!("request field `seed` must be a whole number from 0 to {}", u64::MAX)))?,
    };
    let rate = match v.get("rate") {
        None | Some(serde_json::Value::Null) if rate_required => return Err(bad("request field `rate` is missing")),
        None | Some(serde_json::Value::Null) => None,
        Some(r) => Some(
            r.as_f64()
                .filter(|r| (0.0..=1.0).contains(r))
                .ok_or_else(|| bad("request field `rate` must be a number from 0 to 1"))? as f32,
        ),
    };
    Ok((count, seed, rate))
}

fn request_value(body: &[u8]) -> Result<serde_json::Value, Response> {
    let v: serde_json::Value =
        serde_json::from_slice(body).map_err(|e| bad(format!("request JSON is invalid: {e}")))?;
    if v.is_object() { Ok(v) } else { Err(bad("request JSON must be an object")) }
}

async fn breed(body: Bytes) -> Response {
    let run = || -> Result<Vec<Genome>, Response> {
        let v = request_value(&body)?;
        let (a, b) = (genome_field(&v, "a")?, genome_field(&v, "b")?);
        let (count, seed, rate) = breeding_numbers(&v, false)?;
        (0..count)
            .map(|i| {
                let s = seed.wrapping_add(i);
                let child = Genome::cross(&a, &b, s).map_err(bad)?;
                match rate {
                    Some(r) => child.mutate(r, s).map_err(bad),
                    None => Ok(child),
                }
            })
            .collect()
    };
    match run() {
        Ok(children) => json(&serde_json::json!({ "children": children })),
        Err(r) => r,
    }
}

async fn mutate(body: Bytes) -> Response {
    let run = || -> Result<Vec<Genome>, Response> {
        let v = request_value(&body)?;
        let g = genome_field(&v, "genome")?;
        let (count, seed, rate) = breeding_numbers(&v, true)?;
        let rate = rate.unwrap_or(0.0);
        (0..count).map(|i| g.mutate(rate, seed.wrapping_add(i)).map_err(bad)).collect()
    };
    match run() {
        Ok(children) => json(&serde_json::json!({ "children": children })),
        Err(r) => r,
    }
}

async fn footfall(q: Result<Params, axum::extract::rejection::QueryRejection>, body: Bytes) -> Response {
    let Ok(Query(q)) = q else {
        return bad("the query string is not valid: expected speed=V");
    };
    let c = match creature_of(&body) {
        Ok(c) => c,
        Err(r) => return r,
    };
    let speed = match q.get("speed") {
        Some(s) => match s.parse::<f32>() {
            Ok(v) if v.is_finite() && v >= 0.0 => v,
            _ => return bad(format!("speed must be a number of metres per second, 0 or more, got `{s}`")),
        },
        None => c.speed,
    };
    // The diagram runs the animator for seconds: off the async threads.
    let drawn = tokio::task::spawn_blocking(move || {
        gait_svg::measure(&c, speed).map(|f| {
            let title = format!("{}: {}", c.kind(), f.gait);
            gait_svg::svg(&f, &title)
        })
    })
    .await;
    match drawn {
        Ok(Ok(svg)) => ([(header::CONTENT_TYPE, "image/svg+xml")], svg).into_response(),
        Ok(Err(e)) => bad(e),
        Err(e) => (StatusCode::INTERNAL_SERVER_ERROR, format!("the footfall diagram failed: {e}")).into_response(),
    }
}

async fn terrain_json(State(studio): State<Arc<Studio>>) -> Response {
    let t = &studio.terrain;
    json(&serde_json::json!({
        "origin": [t.origin.0, t.origin.1],
        "cell": t.cell,
        "nx": t.nx,
        "nz": t.nz,
        "heights": t.heights,
    }))
}
