//! The studio's HTTP API through its router (tower's `oneshot`), and the pose stream over a
//! real socket on 127.0.0.1: answers agree with the library, bad input is a one-line 400,
//! and no request makes a handler panic.

use std::sync::Arc;

use axum::Router;
use axum::body::Body;
use axum::http::{Request, StatusCode};
use creature::{Genome, Kind, quality};
use creature_studio::{BODY_LIMIT, Studio, router};
use futures_util::{SinkExt, StreamExt};
use proptest::prelude::*;
use tokio_tungstenite::tungstenite::Message;
use tower::ServiceExt;

fn app() -> Router {
    router(Arc::new(Studio::default()))
}

fn rt() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap()
}

/// Status and body of one request.
async fn call(app: Router, method: &str, uri: &str, body: impl Into<Body>) -> (StatusCode, Vec<u8>) {
    let req = Request::builder().method(method).uri(uri).body(body.into()).unwrap();
    let res = app.oneshot(req).await.unwrap();
    let status = res.status();
    let bytes = axum::body::to_bytes(res.into_body(), usize::MAX).await.unwrap();
    (status, bytes.to_vec())
}

fn request(method: &str, uri: &str, body: impl Into<Body>) -> (StatusCode, Vec<u8>) {
    rt().block_on(call(app(), method, uri, body))
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn json(b: &[u8]) -> serde_json::Value {
    serde_json::from_slice(b).unwrap_or_else(|e| panic!("{e}: {}", text(b)))
}

/// A 400 whose body is one line.
fn assert_bad(r: &(StatusCode, Vec<u8>), needle: &str) {
    assert_eq!(r.0, StatusCode::BAD_REQUEST, "{}", text(&r.1));
    let t = text(&r.1);
    assert!(!t.contains('\n') && t.len() <= 400 && t.contains(needle), "{t:?} should mention {needle:?}");
}

#[test]
fn ranges_are_the_library_range_table() {
    for kind in Kind::ALL {
        let (status, body) = request("GET", &format!("/api/ranges/{kind}"), Body::empty());
        assert_eq!(status, StatusCode::OK);
        assert_eq!(text(&body), serde_json::to_string(&creature::range_table(kind)).unwrap());
        let g = Genome::sample(kind, 8);
        let (status, body) = request("POST", "/api/ranges", g.to_json());
        assert_eq!(status, StatusCode::OK);
        assert_eq!(text(&body), serde_json::to_string(&g.ranges()).unwrap());
    }
    assert_bad(&request("GET", "/api/ranges/crawling", Body::empty()), "unknown kind `crawling`");
}

#[test]
fn build_gives_the_glb_and_bad_genomes_the_cli_error() {
    let g = Genome::sample(Kind::Flying, 12);
    let (status, body) = request("POST", "/api/build", g.to_json());
    assert_eq!(status, StatusCode::OK);
    assert_eq!(body, creature_gltf::to_glb(&creature::build(&g)));
    // The error line is the library's, as the CLI prints it after "genome file F: ".
    let bad = g.to_json().replace("\"scale\": ", "\"scale\": 7.5, \"scael\": ");
    let want = Genome::from_json(&bad).unwrap_err().to_string();
    let r = request("POST", "/api/build", bad);
    assert_bad(&r, "scael");
    assert_eq!(text(&r.1), want);
    let mut out = g.clone();
    out.ffd_y[4] = 7.5;
    assert_bad(
        &request("POST", "/api/build", out.to_json()),
        "genome field `ffd_y[4]` is 7.5, allowed range is [0.3, 2]",
    );
    assert_bad(&request("POST", "/api/build", vec![0xff, 0xfe]), "not UTF-8");
    assert_bad(&request("POST", "/api/build", "{"), "genome JSON is invalid");
}

#[test]
fn random_samples_the_kind_and_seed() {
    let (status, body) = request("GET", "/api/random?kind=swimming&seed=5", Body::empty());
    assert_eq!(status, StatusCode::OK);
    assert_eq!(Genome::from_json(&text(&body)).unwrap(), Genome::sample(Kind::Swimming, 5));
    let (_, body) = request("GET", "/api/random?kind=flying", Body::empty());
    assert_eq!(Genome::from_json(&text(&body)).unwrap().kind, Kind::Flying);
    assert_bad(&request("GET", "/api/random?kind=walking&seed=-1", Body::empty()), "seed must be a whole number");
    assert_bad(&request("GET", "/api/random?kind=rolling", Body::empty()), "unknown kind");
}

#[test]
fn breed_and_mutate_give_the_library_children() {
    let (a, b) = (Genome::sample(Kind::Walking, 1), Genome::sample(Kind::Walking, 2));
    let req = serde_json::json!({ "a": a, "b": b, "count": 3, "seed": 10 });
    let (status, body) = request("POST", "/api/breed", req.to_string());
    assert_eq!(status, StatusCode::OK, "{}", text(&body));
    let children: Vec<Genome> = serde_json::from_value(json(&body)["children"].clone()).unwrap();
    let want: Vec<Genome> = (10..13).map(|s| Genome::cross(&a, &b, s).unwrap()).collect();
    assert_eq!(children, want);

    let req = serde_json::json!({ "a": a, "b": b, "count": 2, "seed": 10, "rate": 0.5 });
    let children: Vec<Genome> =
        serde_json::from_value(json(&request("POST", "/api/breed", req.to_string()).1)["children"].clone()).unwrap();
    assert_eq!(children[1], Genome::cross(&a, &b, 11).unwrap().mutate(0.5, 11).unwrap());

    let req = serde_json::json!({ "genome": a, "count": 2, "seed": 4, "rate": 0.3 });
    let children: Vec<Genome> =
        serde_json::from_value(json(&request("POST", "/api/mutate", req.to_string()).1)["children"].clone()).unwrap();
    assert_eq!(children, vec![a.mutate(0.3, 4).unwrap(), a.mutate(0.3, 5).unwrap()]);

    let f = Genome::sample(Kind::Flying, 2);
    assert_bad(
        &request("POST", "/api/breed", serde_json::json!({ "a": a, "b": f }).to_string()),
        "cannot cross a walking",
    );
    assert_bad(
        &request("POST", "/api/breed", serde_json::json!({ "a": a, "b": b, "count": 33 }).to_string()),
        "`count`",
    );
    assert_bad(&request("POST", "/api/breed", serde_json::json!({ "a": a }).to_string()), "`b` is missing");
    let mut bad = serde_json::to_value(&b).unwrap();
    bad["scale"] = 9.into();
    assert_bad(
        &request("POST", "/api/breed", serde_json::json!({ "a": a, "b": bad }).to_string()),
        "b: genome field `scale`",
    );
    assert_bad(&request("POST", "/api/mutate", serde_json::json!({ "genome": a }).to_string()), "`rate` is missing");
    assert_bad(&request("POST", "/api/mutate", serde_json::json!({ "genome": a, "rate": 2 }).to_string()), "`rate`");
}

#[test]
fn audit_lists_every_check_of_the_library() {
    let g = Genome::sample(Kind::Walking, 30);
    let (status, body) = request("POST", "/api/audit", g.to_json());
    assert_eq!(status, StatusCode::OK);
    let v = json(&body);
    let c = creature::build(&g);
    let want = quality::audit(&c);
    let got = v["checks"].as_array().unwrap();
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert_eq!(g["name"], w.name);
        // A check that does not apply has an infinite margin: JSON null.
        assert_eq!(g["margin"].as_f64().map(|m| m as f32), w.margin.is_finite().then_some(w.margin));
        assert_eq!(g["passed"], w.passed());
    }
    assert_eq!(v["figures"]["joints"], c.skeleton.len());
}

#[test]
fn footfall_draws_walkers_and_refuses_others() {
    let (status, body) = request("POST", "/api/footfall", Genome::sample(Kind::Walking, 3).to_json());
    assert_eq!(status, StatusCode::OK);
    let svg = text(&body);
    assert!(svg.starts_with("<svg") && svg.contains("<rect"), "{svg}");
    assert_bad(&request("POST", "/api/footfall", Genome::sample(Kind::Swimming, 3).to_json()), "no walking legs");
    assert_bad(
        &request("POST", "/api/footfall?speed=fast", Genome::sample(Kind::Walking, 3).to_json()),
        "speed must be a number",
    );
    assert_bad(
        &request("POST", "/api/footfall?speed=-1", Genome::sample(Kind::Walking, 3).to_json()),
        "0 or more, got `-1`",
    );
}

#[test]
fn terrain_is_the_stream_height_field() {
    let (status, body) = request("GET", "/api/terrain", Body::empty());
    assert_eq!(status, StatusCode::OK);
    let v = json(&body);
    let t = creature_studio::terrain();
    let heights: Vec<f32> = v["heights"].as_array().unwrap().iter().map(|h| h.as_f64().unwrap() as f32).collect();
    assert_eq!(heights, t.heights);
    assert_eq!((v["nx"].as_u64().unwrap() as usize, v["nz"].as_u64().unwrap() as usize), (t.nx, t.nz));
}

#[test]
fn bodies_over_the_limit_are_refused() {
    let big = format!("{{\"pad\": \"{}\"}}", "x".repeat(BODY_LIMIT));
    for path in ["/api/build", "/api/breed", "/api/audit"] {
        let (status, _) = request("POST", path, big.clone());
        assert_eq!(status, StatusCode::PAYLOAD_TOO_LARGE, "{path}");
    }
}

#[test]
fn the_page_or_the_reason_it_is_missing() {
    let (status, body) = request("GET", "/", Body::empty());
    match creature_studio::page_built() {
        Ok(()) => {
            assert_eq!(status, StatusCode::OK);
            assert!(text(&body).contains("/assets/app.js"));
            let (status, js) = request("GET", "/assets/app.js", Body::empty());
            assert_eq!(status, StatusCode::OK);
            assert!(js.len() > 100_000, "three.js is bundled: {} bytes", js.len());
        }
        Err(why) => {
            assert_eq!(status, StatusCode::SERVICE_UNAVAILABLE);
            assert!(text(&body).contains(why));
        }
    }
    assert_eq!(request("GET", "/assets/nothing.js", Body::empty()).0, StatusCode::NOT_FOUND);
}

/// A request body: arbitrary bytes, or a valid request with a piece of it replaced.
fn body() -> impl Strategy<Value = Vec<u8>> {
    let g = Genome::sample(Kind::Walking, 3);
    let valid = [
        g.to_json(),
        serde_json::json!({ "a": g, "b": Genome::sample(Kind::Walking, 4), "count": 2, "seed": 1, "rate": 0.1 })
            .to_string(),
        serde_json::json!({ "genome": g, "count": 2, "seed": 1, "rate": 0.5 }).to_string(),
    ];
    prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..300),
        (proptest::sample::select(valid.to_vec()), any::<prop::sample::Index>(), 0usize..40, ".{0,12}").prop_map(
            |(text, at, len, with)| {
                let bytes = text.into_bytes();
                let i = at.index(bytes.len());
                let j = (i + len).min(bytes.len());
                [&bytes[..i], with.as_bytes(), &bytes[j..]].concat()
            }
        ),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// No body to any route and no query makes a handler panic or fail inside: every answer
    /// is a success or a client error.
    #[test]
    fn no_request_makes_the_server_fail(body in body(), route in 0usize..8, query in "[a-z=&%0-9.-]{0,16}") {
        let (method, path) = [
            ("POST", "/api/build"), ("POST", "/api/audit"), ("POST", "/api/breed"), ("POST", "/api/mutate"),
            ("POST", "/api/ranges"), ("POST", "/api/footfall"), ("GET", "/api/random"), ("GET", "/api/ranges/walking"),
        ][route];
        let (status, reply) = request(method, &format!("{path}?{query}"), body);
        prop_assert!(status.is_success() || status.is_client_error(), "{method} {path}?{query}: {status} {}", text(&reply));
        if status == StatusCode::BAD_REQUEST {
            prop_assert!(!text(&reply).contains('\n'));
        }
    }
}

/// The pose stream, over a real socket.
#[test]
fn the_pose_stream_walks_the_creature_it_was_sent() {
    rt().block_on(async {
        let (listener, addr) = creature_studio::bind("127.0.0.1:0".parse().unwrap()).await.unwrap();
        tokio::spawn(creature_studio::serve(listener));
        let (mut ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}/api/stream")).await.unwrap();

        // A bad genome is an error message; the connection stays open.
        ws.send(Message::text(r#"{"genome": {"kind": "walking"}}"#)).await.unwrap();
        let reply = next_text(&mut ws).await;
        assert!(reply["error"].as_str().unwrap().contains("is missing"), "{reply}");
        ws.send(Message::text("not json")).await.unwrap();
        assert!(next_text(&mut ws).await["error"].as_str().unwrap().contains("invalid"));

        let g = Genome::sample(Kind::Walking, 6);
        let c = creature::build(&g);
        ws.send(Message::text(serde_json::json!({ "genome": g }).to_string())).await.unwrap();
        let ready = next_text(&mut ws).await;
        let names: Vec<String> = serde_json::from_value(ready["ready"]["joints"].clone()).unwrap();
        assert_eq!(names, c.skeleton.names);
        let n = names.len();

        ws.send(Message::text(serde_json::json!({ "forward": c.speed, "turn": 0.0, "stamp": 77.5 }).to_string()))
            .await
            .unwrap();
        let start = std::time::Instant::now();
        let mut frames = Vec::new();
        while frames.len() < 60 {
            if let Message::Binary(b) = ws.next().await.unwrap().unwrap() {
                frames.push(b.to_vec());
            }
        }
        let secs = start.elapsed().as_secs_f64();
        assert!((0.7..2.0).contains(&secs), "60 frames took {secs} s at 60 Hz");
        let f32_at = |b: &[u8], o: usize| f32::from_le_bytes(b[o..o + 4].try_into().unwrap());
        for w in frames.windows(2) {
            assert_eq!(w[0].len(), 32 + 28 * n);
            let tick = |b: &[u8]| u32::from_le_bytes(b[0..4].try_into().unwrap());
            assert_eq!(tick(&w[1]), tick(&w[0]) + 1);
        }
        let last = frames.last().unwrap();
        assert_eq!(u32::from_le_bytes(last[4..8].try_into().unwrap()) as usize, n);
        assert_eq!(f64::from_le_bytes(last[8..16].try_into().unwrap()), 77.5, "the control's stamp comes back");
        // Walking forward with heading 0 moves the root along +z, on the terrain.
        let z0 = f32_at(&frames[5], 24);
        let z1 = f32_at(last, 24);
        assert!(z1 > z0 + 0.1 * c.speed, "root z {z0} -> {z1}");
        let (x, y, z) = (f32_at(last, 16), f32_at(last, 20), f32_at(last, 24));
        let ground = creature_studio::terrain().sample(x, z).0;
        assert!((y - ground).abs() < 0.5, "root height {y} over ground {ground}");
        // Joint 0 is the root: its local transform is where the header says it is.
        assert!((f32_at(last, 32) - x).abs() < 1e-4 && (f32_at(last, 40) - z).abs() < 1e-4);
        // Every number of the frame is finite.
        assert!((16..last.len()).step_by(4).all(|o| f32_at(last, o).is_finite()));

        // An edited genome with "keep" goes on from where the creature is; without, from the origin.
        let mut edited = g.clone();
        edited.scale = (g.scale * 1.2).min(2.0);
        for (keep, near) in [(true, z1), (false, 0.0)] {
            ws.send(Message::text(serde_json::json!({ "genome": edited, "keep": keep }).to_string())).await.unwrap();
            assert!(next_text(&mut ws).await.get("ready").is_some());
            let frame = loop {
                if let Message::Binary(b) = ws.next().await.unwrap().unwrap() {
                    break b.to_vec();
                }
            };
            let z = f32_at(&frame, 24);
            assert!((z - near).abs() < 0.2, "keep {keep}: z {z}, expected near {near}");
        }
        ws.close(None).await.unwrap();
    });
}

async fn next_text<S>(ws: &mut S) -> serde_json::Value
where
    S: futures_util::Stream<Item = Result<Message, tokio_tungstenite::tungstenite::Error>> + Unpin,
{
    loop {
        if let Message::Text(t) = ws.next().await.unwrap().unwrap() {
            return serde_json::from_str(t.as_str()).unwrap();
        }
    }
}

/// Random messages to the pose stream: each gets an error or nothing, the connection stays up,
/// and the frames stay finite whatever control numbers come in.
#[test]
fn random_stream_messages_leave_the_stream_working() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    rt().block_on(async {
        let (listener, addr) = creature_studio::bind("127.0.0.1:0".parse().unwrap()).await.unwrap();
        tokio::spawn(creature_studio::serve(listener));
        let (mut ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}/api/stream")).await.unwrap();
        let g = Genome::sample(Kind::Swimming, 9);
        ws.send(Message::text(serde_json::json!({ "genome": g }).to_string())).await.unwrap();
        assert!(next_text(&mut ws).await.get("ready").is_some());
        let numbers =
            ["1e308", "-1e308", "0", "3", "-7", "1e-40", "123456789012345678901234567890", "\"fast\"", "null", "[]"];
        let message = (
            ".{0,40}",
            proptest::sample::select(numbers.to_vec()),
            proptest::sample::select(numbers.to_vec()),
            0usize..4,
        )
            .prop_map(|(junk, f, t, shape)| match shape {
                0 => junk,
                1 => format!(r#"{{"forward": {f}, "turn": {t}, "stamp": {f}}}"#),
                2 => format!(r#"{{"genome": {{"kind": {f}}}, "forward": {t}}}"#),
                _ => format!(r#"{{"turn": {t}}}"#),
            });
        let mut runner = TestRunner::deterministic();
        for _ in 0..300 {
            let m = message.new_tree(&mut runner).unwrap().current();
            ws.send(Message::text(m)).await.unwrap();
        }
        ws.send(Message::binary(vec![1, 2, 3])).await.unwrap();
        // Still streaming, finite, and still taking a genome.
        let mut seen = 0;
        while seen < 30 {
            if let Message::Binary(b) = ws.next().await.unwrap().unwrap() {
                assert!(
                    (16..b.len()).step_by(4).all(|o| f32::from_le_bytes(b[o..o + 4].try_into().unwrap()).is_finite())
                );
                seen += 1;
            }
        }
        ws.send(Message::text(serde_json::json!({ "genome": Genome::sample(Kind::Flying, 2) }).to_string()))
            .await
            .unwrap();
        assert!(next_text_ready(&mut ws).await);
    });
}

/// Skips error replies still in flight, then whether a `ready` came.
async fn next_text_ready<S>(ws: &mut S) -> bool
where
    S: futures_util::Stream<Item = Result<Message, tokio_tungstenite::tungstenite::Error>> + Unpin,
{
    for _ in 0..1000 {
        let v = next_text(ws).await;
        if v.get("ready").is_some() {
            return true;
        }
    }
    false
}
