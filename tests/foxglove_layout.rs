//! `docs/foxglove-layout.json` against what a session publishes (issue 19): no display runs
//! Foxglove here, so the layout is checked the way Foxglove resolves it. The split tree names
//! exactly the configured panels, each a built-in panel type; every plot path
//! `/topic.field.field` is a published topic whose JSON Schema has those fields and ends at a
//! number; every topic and frame the 3D panel names is published (`/scene`, the frame tree's
//! links and `imu`).

use std::collections::BTreeSet;

use cuebench::foxglove::frame_tree::FrameTree;
use cuebench::foxglove::TOPICS;
use cuebench::scenario::resolve;
use cuebench::session::SessionParts;
use serde_json::Value;

fn layout() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/foxglove-layout.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Panel ids at the leaves of Foxglove's split tree (`{first, second, direction}` or an id).
fn leaves(node: &Value, out: &mut Vec<String>) {
    match node {
        Value::String(id) => out.push(id.clone()),
        Value::Object(m) => {
            for k in ["first", "second"] {
                leaves(&m[k], out);
            }
        }
        other => panic!("not a layout node: {other}"),
    }
}

/// The schema node `path` (field names) leads to in `schema`, following local `$ref`s.
fn resolve_fields<'a>(schema: &'a Value, mut node: &'a Value, path: &[&str]) -> Option<&'a Value> {
    for field in path {
        if let Some(r) = node.get("$ref").and_then(Value::as_str) {
            node = schema.pointer(r.strip_prefix('#')?)?;
        }
        node = node.get("properties")?.get(field)?;
    }
    if let Some(r) = node.get("$ref").and_then(Value::as_str) {
        node = schema.pointer(r.strip_prefix('#')?)?;
    }
    Some(node)
}

fn is_number(node: &Value) -> bool {
    match &node["type"] {
        Value::String(t) => t == "number" || t == "integer",
        Value::Array(ts) => ts.iter().any(|t| t == "number" || t == "integer"),
        _ => false,
    }
}

#[test]
fn the_layout_names_only_published_topics_fields_and_frames() {
    let layout = layout();
    let configs = layout["configById"].as_object().unwrap();
    let mut panels = Vec::new();
    leaves(&layout["layout"], &mut panels);
    let configured: BTreeSet<&str> = configs.keys().map(String::as_str).collect();
    let placed: BTreeSet<&str> = panels.iter().map(String::as_str).collect();
    assert_eq!(placed, configured, "every panel placed once, none unplaced");
    assert_eq!(placed.len(), panels.len(), "no panel placed twice");
    // Foxglove's built-in panel types (the id's part before `!`).
    for id in &panels {
        let kind = id.split('!').next().unwrap();
        assert!(
            ["3D", "Plot", "RosOut", "StateTransitions", "RawMessages"].contains(&kind),
            "{id}: not a built-in panel type"
        );
    }

    // Plot paths: `/topic.field...` with every field in the topic's schema, ending at a number.
    let mut paths = 0;
    for (id, config) in configs.iter().filter(|(id, _)| id.starts_with("Plot!")) {
        for p in config["paths"].as_array().unwrap() {
            let value = p["value"].as_str().unwrap();
            let mut parts = value.split('.');
            let topic = parts.next().unwrap();
            let fields: Vec<&str> = parts.collect();
            let def = TOPICS
                .iter()
                .find(|t| t.name == topic)
                .unwrap_or_else(|| panic!("{id}: {value}: no topic {topic}"));
            let schema: Value = serde_json::from_str(def.schema).unwrap();
            let node = resolve_fields(&schema, &schema, &fields)
                .unwrap_or_else(|| panic!("{id}: {value}: not in {}", def.schema_name));
            assert!(is_number(node), "{id}: {value} is not a number: {node}");
            paths += 1;
        }
    }
    // f and ω: reference, expected, measured per channel (18), and the solver's time.
    assert_eq!(paths, 19);

    // The 3D panel: its topics are published and its frames are in the tree.
    let scenario = resolve("default").unwrap();
    let parts = SessionParts::from_scenario(&scenario).unwrap();
    let tree = FrameTree::new(parts.cms.clone(), parts.plant.imu.offset_h);
    let q = models::cms::AxisVector::from(models::cms::NEUTRAL_POSE);
    let mut frames = BTreeSet::new();
    for msg in [tree.fixed(0), tree.moving(&q, 0)] {
        for t in msg["transforms"].as_array().unwrap() {
            for k in ["parent_frame_id", "child_frame_id"] {
                frames.insert(t[k].as_str().unwrap().to_string());
            }
        }
    }
    let three_d = &configs["3D!cms"];
    for (topic, _) in three_d["topics"].as_object().unwrap() {
        assert!(
            TOPICS.iter().any(|t| t.name == topic),
            "3D: no topic {topic}"
        );
    }
    let follow = three_d["followTf"].as_str().unwrap();
    assert!(
        frames.contains(follow),
        "3D follows {follow}, not published"
    );
    let mut named = 0;
    for key in three_d["transforms"].as_object().unwrap().keys() {
        let frame = key.strip_prefix("frame:").unwrap();
        assert!(
            frames.contains(frame),
            "3D shows frame {frame}, not published"
        );
        named += 1;
    }
    assert!(named >= 3, "head, imu and cabin frames shown");
    assert!(frames.contains("imu") && frames.contains("world"));
}
