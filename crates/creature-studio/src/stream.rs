//! The pose stream, `GET /api/stream` (WebSocket): the server runs the core
//! [`creature::Animator`] for the client's creature at 60 Hz on the studio's terrain.
//!
//! The client sends text messages, JSON objects:
//! - `{"genome": {…}, "keep": bool}` (re)loads the creature; the server answers
//!   `{"ready": {"joints": [names…], "speed": m/s, "top_speed": m/s}}` or `{"error": "line"}`,
//!   and starts the creature at rest at the origin, or with `"keep": true` where and facing
//!   the way the previous one was (an edited gene);
//! - `{"forward": m/s, "turn": rad/s, "stamp": number}` sets the control (forward clamped to
//!   `[0, 2 × top speed]`, turn to `[-π, π]`, anything not a finite number read as 0); `stamp`
//!   is echoed back in every frame from then on, so the client can time control to pose.
//!
//! While a creature is loaded the server sends one binary message per tick, little-endian:
//! `u32` tick, `u32` joint count `n`, `f64` the last control's stamp, `f32 × 3` the root's
//! world position, `f32` its heading (yaw about `+y`), then `n` joints of `f32 × 7`: local
//! translation `xyz` and rotation quaternion `xyzw`, in the skeleton's order (the order of
//! the `.glb`'s joints; joint 0 is `root`, whose local transform is its world transform).
//! That is `32 + 28 n` bytes: 732 bytes for a 25-joint walker, where the same numbers as
//! JSON text take 3,339 (4.6 times as much; [`frame_bytes`]'s test measures both).

use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::extract::State;
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::response::Response;
use creature::{Animator, Control, Creature, Genome, Pose};

use crate::Studio;

/// Ticks per second of the stream.
pub const RATE_HZ: f64 = 60.0;

/// Largest message a client may send, in bytes.
pub const MESSAGE_LIMIT: usize = crate::BODY_LIMIT;

/// Bytes before the joints in a frame.
pub const HEADER_BYTES: usize = 32;

/// The upgrade handler.
pub async fn upgrade(State(studio): State<Arc<Studio>>, ws: WebSocketUpgrade) -> Response {
    ws.max_message_size(MESSAGE_LIMIT).max_frame_size(MESSAGE_LIMIT).on_upgrade(move |socket| session(socket, studio))
}

/// One client's creature and its animator.
struct Live {
    creature: Creature,
    animator: Animator,
    pose: Pose,
}

/// A frame: tick, stamp, root and local joint transforms (layout in the module docs).
#[must_use]
pub fn frame_bytes(tick: u64, stamp: f64, animator: &Animator, pose: &Pose) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER_BYTES + 28 * pose.local.len());
    out.extend_from_slice(&(tick as u32).to_le_bytes());
    out.extend_from_slice(&(pose.local.len() as u32).to_le_bytes());
    out.extend_from_slice(&stamp.to_le_bytes());
    for v in [animator.position.x, animator.position.y, animator.position.z, animator.yaw] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for t in &pose.local {
        for v in t.translation.to_array().into_iter().chain(t.rotation.to_array()) {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    out
}

fn finite(v: Option<&serde_json::Value>) -> f32 {
    v.and_then(serde_json::Value::as_f64).map(|x| x as f32).filter(|x| x.is_finite()).unwrap_or(0.0)
}

fn error_text(msg: impl std::fmt::Display) -> Message {
    let line = creature::text::one_line(&msg.to_string(), 300, creature::genome::QUOTE_LIMIT);
    Message::Text(serde_json::json!({ "error": line }).to_string().into())
}

/// Handles one text message; returns a reply to send, if any.
fn handle(
    text: &str,
    studio: &Studio,
    live: &mut Option<Live>,
    control: &mut Control,
    stamp: &mut f64,
) -> Option<Message> {
    let v: serde_json::Value = match serde_json::from_str(text) {
        Ok(v @ serde_json::Value::Object(_)) => v,
        Ok(_) => return Some(error_text("a stream message must be a JSON object")),
        Err(e) => return Some(error_text(format!("stream message JSON is invalid: {e}"))),
    };
    if let Some(g) = v.get("genome") {
        let built = Genome::from_json_value(g)
            .map_err(|e| e.to_string())
            .and_then(|g| creature::try_build(&g).map_err(|e| e.to_string()));
        return Some(match built {
            Ok(c) => {
                let mut animator = Animator::new(&c, &studio.terrain);
                if v.get("keep").and_then(serde_json::Value::as_bool) == Some(true)
                    && let Some(old) = live.as_ref()
                {
                    animator.position = old.animator.position;
                    animator.yaw = old.animator.yaw;
                    animator.reset(&c, &studio.terrain);
                }
                let pose = Pose::rest(&c);
                let ready = serde_json::json!({ "ready": {
                    "joints": c.skeleton.names,
                    "speed": c.speed,
                    "top_speed": c.motion.top_speed,
                }});
                *live = Some(Live { creature: c, animator, pose });
                if v.get("keep").and_then(serde_json::Value::as_bool) != Some(true) {
                    *control = Control::default();
                }
                Message::Text(ready.to_string().into())
            }
            Err(e) => error_text(e),
        });
    }
    if v.get("forward").is_some() || v.get("turn").is_some() {
        let top = live.as_ref().map_or(0.0, |l| l.creature.motion.top_speed.max(l.creature.speed));
        control.forward = finite(v.get("forward")).clamp(0.0, 2.0 * top);
        control.turn = finite(v.get("turn")).clamp(-std::f32::consts::PI, std::f32::consts::PI);
        if let Some(s) = v.get("stamp").and_then(serde_json::Value::as_f64) {
            *stamp = s;
        }
        return None;
    }
    Some(error_text("a stream message needs `genome`, or `forward` and `turn`"))
}

async fn session(mut socket: WebSocket, studio: Arc<Studio>) {
    let mut live: Option<Live> = None;
    let mut control = Control::default();
    let mut stamp = 0.0f64;
    let mut tick: u64 = 0;
    let mut interval = tokio::time::interval(Duration::from_secs_f64(1.0 / RATE_HZ));
    interval.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut last = Instant::now();
    loop {
        tokio::select! {
            msg = socket.recv() => {
                let reply = match msg {
                    Some(Ok(Message::Text(t))) => handle(t.as_str(), &studio, &mut live, &mut control, &mut stamp),
                    Some(Ok(Message::Binary(_))) => Some(error_text("send text JSON messages, not binary")),
                    Some(Ok(Message::Close(_))) | None | Some(Err(_)) => return,
                    Some(Ok(_)) => None,
                };
                if let Some(r) = reply
                    && socket.send(r).await.is_err()
                {
                    return;
                }
            }
            _ = interval.tick() => {
                let now = Instant::now();
                let dt = now.duration_since(last).as_secs_f32().min(0.25);
                last = now;
                if let Some(l) = &mut live {
                    l.animator.advance(&l.creature, &studio.terrain, control, dt, &mut l.pose);
                    tick += 1;
                    let frame = frame_bytes(tick, stamp, &l.animator, &l.pose);
                    if socket.send(Message::Binary(frame.into())).await.is_err() {
                        return;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use creature::Kind;

    /// The frame's layout, and what the same numbers would cost as JSON text.
    #[test]
    fn binary_frames_are_compact_and_laid_out_as_documented() {
        let c = creature::build(&Genome::sample(Kind::Walking, 2));
        let ground = crate::terrain();
        let mut a = Animator::new(&c, &ground);
        let mut pose = Pose::rest(&c);
        for _ in 0..90 {
            a.tick(&c, &ground, Control { forward: c.speed, turn: 0.3 }, &mut pose);
        }
        let frame = frame_bytes(90, 12.5, &a, &pose);
        let n = pose.local.len();
        assert_eq!(frame.len(), HEADER_BYTES + 28 * n);
        let f = |o: usize| f32::from_le_bytes(frame[o..o + 4].try_into().unwrap());
        assert_eq!(u32::from_le_bytes(frame[0..4].try_into().unwrap()), 90);
        assert_eq!(f64::from_le_bytes(frame[8..16].try_into().unwrap()), 12.5);
        assert_eq!([f(16), f(20), f(24), f(28)], [a.position.x, a.position.y, a.position.z, a.yaw]);
        let last = &pose.local[n - 1];
        let o = HEADER_BYTES + 28 * (n - 1);
        assert_eq!([f(o), f(o + 24)], [last.translation.x, last.rotation.w]);
        let as_json = serde_json::json!({
            "tick": 90, "stamp": 12.5,
            "root": [a.position.x, a.position.y, a.position.z, a.yaw],
            "joints": pose.local.iter().map(|t| [t.translation.x, t.translation.y, t.translation.z,
                t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w]).collect::<Vec<_>>(),
        })
        .to_string();
        let ratio = as_json.len() as f64 / frame.len() as f64;
        println!("{n} joints: binary {} bytes, JSON {} bytes ({ratio:.1}x)", frame.len(), as_json.len());
        assert!(ratio > 2.5, "JSON {} vs binary {}", as_json.len(), frame.len());
    }
}
