//! Load test of the pose stream (not run in CI): N WebSocket clients, each driving its own
//! creature at 60 Hz for S seconds against a studio server in this process.
//!   cargo run --release -p creature-studio --example load -- [CLIENTS] [SECONDS]
//! Defaults: 50 clients, 60 s. Prints dropped connections, frames per client, and the
//! control-to-pose latency (from sending a control to the first frame that echoes its stamp:
//! up to one 60 Hz tick of waiting is part of it) as p50, p99 and max.

use std::time::{Duration, Instant};

use creature::{Genome, Kind};
use futures_util::{SinkExt, StreamExt};
use tokio_tungstenite::tungstenite::Message;

/// What one client saw.
struct Report {
    frames: u64,
    latencies_ms: Vec<f64>,
    dropped: Option<String>,
}

async fn client(addr: std::net::SocketAddr, id: u64, seconds: f64, epoch: Instant) -> Report {
    let mut report = Report { frames: 0, latencies_ms: Vec::new(), dropped: None };
    let (ws, _) = match tokio_tungstenite::connect_async(format!("ws://{addr}/api/stream")).await {
        Ok(c) => c,
        Err(e) => {
            report.dropped = Some(format!("connect: {e}"));
            return report;
        }
    };
    let (mut tx, mut rx) = ws.split();
    let genome = Genome::sample(Kind::ALL[(id % 3) as usize], id);
    let speed = creature::build(&genome).speed;
    if let Err(e) = tx.send(Message::text(serde_json::json!({ "genome": genome }).to_string())).await {
        report.dropped = Some(format!("send genome: {e}"));
        return report;
    }
    let end = Instant::now() + Duration::from_secs_f64(seconds);
    let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / 60.0));
    let mut last_stamp = -1.0f64;
    let mut n = 0u64;
    loop {
        tokio::select! {
            _ = tick.tick() => {
                if Instant::now() >= end {
                    let _ = tx.send(Message::Close(None)).await;
                    return report;
                }
                n += 1;
                let stamp = epoch.elapsed().as_secs_f64() * 1e3;
                let t = n as f32 / 60.0;
                let control = serde_json::json!({
                    "forward": speed * (1.0 + 0.5 * (0.3 * t).sin()),
                    "turn": 0.6 * (0.2 * t + id as f32).sin(),
                    "stamp": stamp,
                });
                if let Err(e) = tx.send(Message::text(control.to_string())).await {
                    report.dropped = Some(format!("send: {e}"));
                    return report;
                }
            }
            msg = rx.next() => match msg {
                Some(Ok(Message::Binary(b))) if b.len() >= 16 => {
                    report.frames += 1;
                    let stamp = f64::from_le_bytes(b[8..16].try_into().unwrap_or([0; 8]));
                    if stamp > last_stamp && stamp > 0.0 {
                        last_stamp = stamp;
                        report.latencies_ms.push(epoch.elapsed().as_secs_f64() * 1e3 - stamp);
                    }
                }
                Some(Ok(Message::Text(t))) if t.contains("error") => {
                    report.dropped = Some(format!("server error: {t}"));
                    return report;
                }
                Some(Ok(_)) => {}
                Some(Err(e)) => {
                    report.dropped = Some(format!("receive: {e}"));
                    return report;
                }
                None => {
                    report.dropped = Some("closed by the server".into());
                    return report;
                }
            }
        }
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((p * (sorted.len() - 1) as f64).round() as usize).min(sorted.len() - 1)]
}

#[tokio::main]
async fn main() {
    let mut args = std::env::args().skip(1);
    let clients: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(50);
    let seconds: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(60.0);
    let (listener, addr) = creature_studio::bind("127.0.0.1:0".parse().unwrap()).await.unwrap();
    tokio::spawn(creature_studio::serve(listener));
    println!(
        "{clients} clients, {seconds} s each, server on {addr}, {} cores",
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
    let epoch = Instant::now();
    let tasks: Vec<_> = (0..clients).map(|id| tokio::spawn(client(addr, id, seconds, epoch))).collect();
    let mut reports = Vec::new();
    for t in tasks {
        reports.push(t.await.expect("a client task ran"));
    }
    let dropped: Vec<(usize, &String)> =
        reports.iter().enumerate().filter_map(|(i, r)| r.dropped.as_ref().map(|d| (i, d))).collect();
    let mut lat: Vec<f64> = reports.iter().flat_map(|r| r.latencies_ms.iter().copied()).collect();
    lat.sort_by(f64::total_cmp);
    let frames: Vec<u64> = reports.iter().map(|r| r.frames).collect();
    let expected = (seconds * 60.0) as u64;
    println!("dropped connections: {}", dropped.len());
    for (i, d) in &dropped {
        println!("  client {i}: {d}");
    }
    println!(
        "frames per client: min {} median {} max {} (60 Hz for {seconds} s is {expected})",
        frames.iter().min().unwrap_or(&0),
        {
            let mut f = frames.clone();
            f.sort();
            f.get(f.len() / 2).copied().unwrap_or(0)
        },
        frames.iter().max().unwrap_or(&0)
    );
    println!(
        "control-to-pose latency over {} samples: p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        lat.len(),
        percentile(&lat, 0.5),
        percentile(&lat, 0.99),
        lat.last().copied().unwrap_or(f64::NAN)
    );
    if !dropped.is_empty() {
        std::process::exit(1);
    }
}
