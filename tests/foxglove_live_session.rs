//! A live session seen through a WebSocket client speaking `foxglove.websocket.v1` (issue 19):
//! the view advertises every topic with its schema, and a subscriber receives every cycle's
//! messages, with the numbers of the session's own (aligned) records.

use std::collections::BTreeMap;
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

use cuebench::foxglove::sample::round_significant;
use cuebench::foxglove::{
    session_label, LiveView, PlantMessages, Producer, RecordMessages, Topic, TOPICS,
};
use cuebench::scenario::resolve;
use cuebench::session::{run_session_live, SessionParts};
use hil::foxglove::{decode_message_data, SUBPROTOCOL};
use serde_json::Value;
use tungstenite::client::IntoClientRequest;
use tungstenite::Message;

/// The message's number is `x` rounded to the recording's significant digits, to the bit
/// (null ↔ NaN).
fn same(json: &Value, x: f64) -> bool {
    match json {
        Value::Null => x.is_nan(),
        v => v
            .as_f64()
            .is_some_and(|j| j.to_bits() == round_significant(x).to_bits()),
    }
}

#[test]
fn a_websocket_client_sees_the_advertisement_and_every_cycle() {
    let mut scenario = resolve("default").unwrap();
    scenario.duration = 1.2; // 100 cycles
    let parts = SessionParts::from_scenario(&scenario).unwrap();
    let topics = Topic::of(&[
        Producer::Controller,
        Producer::Plant,
        Producer::Frames,
        Producer::Log,
    ]);
    let view = LiveView::start(
        SocketAddr::from(([127, 0, 0, 1], 0)),
        &topics,
        Some(RecordMessages::new(
            parts.cms.clone(),
            parts.plant.imu.offset_h,
            parts.cycle_s(),
            session_label(&scenario),
        )),
        Some(PlantMessages::new(&parts.cms, None)),
        parts.measurement_lag_cycles(),
    )
    .unwrap();

    let addr = view.local_addr();
    let mut request = format!("ws://{addr}").into_client_request().unwrap();
    request
        .headers_mut()
        .insert("sec-websocket-protocol", SUBPROTOCOL.parse().unwrap());
    let stream = TcpStream::connect(addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(120)))
        .unwrap();
    let (mut ws, response) = tungstenite::client(request, stream).unwrap();
    assert_eq!(response.headers()["sec-websocket-protocol"], SUBPROTOCOL);
    let mut text = || match ws.read().unwrap() {
        Message::Text(t) => serde_json::from_str::<Value>(t.as_str()).unwrap(),
        other => panic!("expected text, got {other:?}"),
    };
    assert_eq!(text()["op"], "serverInfo");
    let adv = text();
    assert_eq!(adv["op"], "advertise");
    let advertised = adv["channels"].as_array().unwrap();
    assert_eq!(advertised.len(), TOPICS.len());
    let mut topic_of: BTreeMap<u64, String> = BTreeMap::new();
    for (c, t) in advertised.iter().zip(&TOPICS) {
        assert_eq!(c["topic"], t.name);
        assert_eq!(c["schemaName"], t.schema_name);
        assert_eq!(c["schema"], t.schema);
        assert_eq!(c["encoding"], "json");
        assert_eq!(c["schemaEncoding"], "jsonschema");
        topic_of.insert(c["id"].as_u64().unwrap(), t.name.to_string());
    }
    // Subscribe to everything (subscription id = channel id + 100), and wait until the
    // server holds the subscriptions before the session starts, so no cycle is missed.
    let subs: Vec<Value> = topic_of
        .keys()
        .map(|id| serde_json::json!({"id": id + 100, "channelId": id}))
        .collect();
    ws.send(Message::text(
        serde_json::json!({"op": "subscribe", "subscriptions": subs}).to_string(),
    ))
    .unwrap();
    let deadline = Instant::now() + Duration::from_secs(10);
    while view.subscriptions() < TOPICS.len() as u64 {
        assert!(Instant::now() < deadline, "subscriptions not taken");
        std::thread::sleep(Duration::from_millis(2));
    }

    let reader = std::thread::spawn(move || {
        let mut got: BTreeMap<String, Vec<(u64, Value)>> = BTreeMap::new();
        loop {
            match ws.read() {
                Ok(Message::Binary(b)) => {
                    let (sub, t, payload) = decode_message_data(&b).expect("message data");
                    let topic = topic_of[&(u64::from(sub) - 100)].clone();
                    got.entry(topic)
                        .or_default()
                        .push((t, serde_json::from_slice(payload).unwrap()));
                }
                Ok(Message::Close(_)) | Err(_) => break,
                Ok(_) => {}
            }
        }
        got
    });
    let result = run_session_live(&scenario, None, Some(view.tap())).unwrap();
    let stats = view.finish();
    let got = reader.join().unwrap();

    let rows = result.records.len();
    assert_eq!(rows, 101);
    assert_eq!(stats.dropped_taps, 0);
    assert_eq!(
        stats.server.dropped_queue_full + stats.server.dropped_slow_client,
        0
    );
    assert_eq!(stats.server.clients, 1);
    let cueing = &got["/cueing"];
    assert_eq!(cueing.len(), rows);
    for (k, (t, v)) in cueing.iter().enumerate() {
        let r = &result.records[k];
        assert_eq!(*t, (r.time * 1e9).round() as u64);
        for (c, name) in ["fx", "fy", "fz", "wx", "wy", "wz"].iter().enumerate() {
            let v = &v[*name];
            assert!(same(&v["reference"], r.reference[c]), "row {k}");
            assert!(same(&v["expected"], r.expected[c]), "row {k}");
            // Aligned live as in the recording (the last `lag` rows have none).
            assert!(
                same(&v["measured"], r.measured[c]),
                "row {k} {name} measured"
            );
            assert!(same(&v["cwa"], r.washout_expected[c]), "row {k}");
        }
    }
    let axes = &got["/axes"];
    assert_eq!(axes.len(), rows);
    assert!(same(
        &axes[40].1["position_setpoint"]["a3"],
        result.records[40].position_setpoint[3]
    ));
    assert!(same(
        &axes[40].1["position_measured"]["rail"],
        result.records[40].position_measured[0]
    ));
    assert_eq!(got["/solver"].len(), rows);
    assert_eq!(got["/tf"].len(), rows - result.measurement_lag_cycles);
    assert_eq!(got["/plant/state"].len(), result.plant_reports.len());
    let v = &got["/plant/state"][10].1["velocity_measured"];
    assert!(same(
        &v["rail"],
        result.plant_reports[10].velocity_measured[0]
    ));
    assert_eq!(got["/scene"].len(), 2); // rows 0 and 83
    assert!(got["/log"].iter().any(|(_, v)| v["name"] == "session"));
    let sent: usize = got.values().map(Vec::len).sum();
    assert_eq!(stats.server.frames_sent, sent as u64);
}
