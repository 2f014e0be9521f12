//! A Foxglove viewer stand-in: the benchmark client of `--live`.
//!
//!     taskset -c 0 cargo run --release --example live_subscriber -- 127.0.0.1:8765 &
//!     taskset -c 1 target/release/cuebench run --realtime --duration-s 30 --live
//!
//! It connects to ADDR (retrying for up to 60 s, so it can start first), speaks
//! `foxglove.websocket.v1` as Foxglove does (subprotocol, then `subscribe` to every advertised
//! channel), reads until the server closes the connection and prints, per topic, the messages
//! and bytes it received and the largest gap between two messages of the topic (wall time).
//! Compare the session's own figures (`summary.json`: cycle jitter, solver times, deadline
//! misses) with and without `--live` to see what serving a viewer costs the loop.

use std::collections::BTreeMap;
use std::net::TcpStream;
use std::time::{Duration, Instant};

use hil::foxglove::{decode_message_data, SUBPROTOCOL};
use tungstenite::client::IntoClientRequest;
use tungstenite::Message;

#[derive(Default)]
struct PerTopic {
    messages: u64,
    bytes: u64,
    last: Option<Instant>,
    max_gap: Duration,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let address = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "127.0.0.1:8765".into());
    let give_up = Instant::now() + Duration::from_secs(60);
    let stream = loop {
        match TcpStream::connect(&address) {
            Ok(s) => break s,
            Err(_) if Instant::now() < give_up => std::thread::sleep(Duration::from_millis(20)),
            Err(e) => return Err(format!("{address}: no live view within 60 s: {e}").into()),
        }
    };
    let mut request = format!("ws://{address}").into_client_request()?;
    request
        .headers_mut()
        .insert("sec-websocket-protocol", SUBPROTOCOL.parse()?);
    let (mut ws, _) = tungstenite::client(request, stream)
        .map_err(|e| format!("{address}: WebSocket handshake: {e}"))?;
    let mut topic_of: BTreeMap<u64, String> = BTreeMap::new();
    let mut per_topic: BTreeMap<String, PerTopic> = BTreeMap::new();
    let started = Instant::now();
    loop {
        let message = match ws.read() {
            Ok(m) => m,
            Err(tungstenite::Error::ConnectionClosed | tungstenite::Error::AlreadyClosed) => break,
            Err(tungstenite::Error::Io(e)) => {
                eprintln!("{address}: {e}");
                break;
            }
            Err(e) => return Err(format!("{address}: {e}").into()),
        };
        match message {
            Message::Text(t) => {
                let v: serde_json::Value = serde_json::from_str(t.as_str())?;
                if v["op"] != "advertise" {
                    continue;
                }
                let mut subs = Vec::new();
                for c in v["channels"].as_array().into_iter().flatten() {
                    let (Some(id), Some(topic)) = (c["id"].as_u64(), c["topic"].as_str()) else {
                        continue;
                    };
                    topic_of.insert(id, topic.to_string());
                    subs.push(serde_json::json!({"id": id, "channelId": id}));
                }
                let subscribe = serde_json::json!({"op": "subscribe", "subscriptions": subs});
                ws.send(Message::text(subscribe.to_string()))?;
                println!("subscribed to {} channels", topic_of.len());
            }
            Message::Binary(b) => {
                let Some((sub, _, payload)) = decode_message_data(&b) else {
                    continue;
                };
                let topic = topic_of
                    .get(&u64::from(sub))
                    .cloned()
                    .unwrap_or_else(|| format!("subscription {sub}"));
                let now = Instant::now();
                let t = per_topic.entry(topic).or_default();
                t.messages += 1;
                t.bytes += payload.len() as u64;
                if let Some(last) = t.last {
                    t.max_gap = t.max_gap.max(now - last);
                }
                t.last = Some(now);
            }
            Message::Close(_) => break,
            _ => {}
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    println!("connected {seconds:.1} s");
    println!(
        "{:<20}{:>10}{:>12}{:>14}",
        "topic", "messages", "kB", "max gap (ms)"
    );
    for (topic, t) in &per_topic {
        println!(
            "{:<20}{:>10}{:>12.1}{:>14.1}",
            topic,
            t.messages,
            t.bytes as f64 / 1e3,
            t.max_gap.as_secs_f64() * 1e3
        );
    }
    Ok(())
}
