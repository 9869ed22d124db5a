//! `run.mcap` through the binary, read back with the `mcap` crate's reader:
//! its schemas and channels, one message per tick on each per-tick topic
//! and one per event on `/events`, link angles and object poses equal to
//! trace.csv's to the bit, frames that put each link at its angle, the
//! metadata records, every message in serde_json's canonical form (keys
//! in byte order), and every Foxglove message valid against Foxglove's
//! published JSON Schema.

mod support;

use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

use serde_json::Value;
use support::{duet, path_str};

/// The run's folder: (exit code, trace.csv, summary.json, run.mcap).
fn run(extra: &[&str]) -> (i32, String, Value, Vec<u8>) {
    let task = Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks/pick_and_place.task");
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("out");
    let mut args = vec!["run", path_str(&task), "--quiet", "--out", path_str(&out)];
    args.extend(extra);
    let (code, _, err) = duet(&args);
    assert!(code == 0 || code == 3, "{err}");
    let read = |name: &str| std::fs::read(out.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let summary = serde_json::from_slice(&read("summary.json")).expect("summary.json");
    let trace = String::from_utf8(read("trace.csv")).expect("utf-8");
    (code, trace, summary, read("run.mcap"))
}

/// The per-tick topics and their schemas, then the events'.
const TOPICS: [(&str, &str); 6] = [
    ("/events", "foxglove.Log"),
    ("/links", "duet.Links"),
    ("/object", "duet.Object"),
    ("/scene", "foxglove.SceneUpdate"),
    ("/tf", "foxglove.FrameTransforms"),
    ("/tips", "duet.Tips"),
];

/// The messages of each topic in file order, as (log time, JSON).
fn messages(bytes: &[u8]) -> BTreeMap<String, Vec<(u64, u64, Value)>> {
    let mut by_topic: BTreeMap<String, Vec<(u64, u64, Value)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(bytes).expect("stream") {
        let m = m.expect("message");
        let value: Value = serde_json::from_slice(&m.data).expect("JSON message");
        // Printed as serde_json prints the value read back: keys in byte
        // order, no spaces, numbers shortest-round-trip.
        let again = serde_json::to_vec(&value).expect("JSON");
        assert!(
            again == *m.data,
            "{} message not in canonical form: {}",
            m.channel.topic,
            String::from_utf8_lossy(&m.data)
        );
        by_topic.entry(m.channel.topic.clone()).or_default().push((
            m.log_time,
            m.publish_time,
            value,
        ));
    }
    by_topic
}

/// trace.csv as (header, rows of fields).
fn csv(trace: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = trace.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// A trace.csv field as the number it prints, `None` when empty.
fn number(field: &str) -> Option<f64> {
    (!field.is_empty()).then(|| field.parse().expect("a number"))
}

/// A JSON number or null as an `Option`.
fn json_number(v: &Value) -> Option<f64> {
    match v {
        Value::Null => None,
        v => Some(v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))),
    }
}

fn nanoseconds(time: &str) -> u64 {
    (time.parse::<f64>().expect("time") * 1e9).round() as u64
}

#[test]
fn run_mcap_holds_the_trace_tick_by_tick() {
    let (code, trace, summary, bytes) = run(&[]);
    assert_eq!(code, 0);
    let (header, rows) = csv(&trace);
    let column = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    assert!(rows.len() > 1000, "{} ticks", rows.len());

    let info = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("a summary section");
    let mut channels: Vec<(String, String, String)> = info
        .channels
        .values()
        .map(|c| {
            let schema = c.schema.as_ref().expect("a schema");
            assert_eq!(schema.encoding, "jsonschema");
            (
                c.topic.clone(),
                schema.name.clone(),
                c.message_encoding.clone(),
            )
        })
        .collect();
    channels.sort();
    let want: Vec<_> = TOPICS
        .iter()
        .map(|(t, s)| (t.to_string(), s.to_string(), "json".to_string()))
        .collect();
    assert_eq!(channels, want);

    let by_topic = messages(&bytes);
    let events = summary["events"].as_array().expect("events").len();
    for (topic, _) in TOPICS {
        let want = match topic {
            "/events" => events,
            "/scene" => 1,
            _ => rows.len(),
        };
        assert_eq!(by_topic.get(topic).map_or(0, Vec::len), want, "{topic}");
    }
    let stats = info.stats.expect("statistics");
    assert_eq!(stats.message_count as usize, 4 * rows.len() + 1 + events);
    // The scene: a box per link and object in its frame, the table's in
    // the world, all sent at the first tick.
    let (log, _, scene) = &by_topic["/scene"][0];
    assert_eq!(*log, nanoseconds(&rows[0][column("time_s")]));
    let mut placed: Vec<(String, String)> = scene["entities"]
        .as_array()
        .expect("entities")
        .iter()
        .map(|e| {
            assert_eq!(e["cubes"].as_array().map(Vec::len), Some(1));
            let text = |k: &str| e[k].as_str().expect(k).to_string();
            (text("id"), text("frame_id"))
        })
        .collect();
    placed.sort();
    let frame = |id: &str, frame: &str| (id.to_string(), frame.to_string());
    let mut want = vec![frame("crate", "crate"), frame("table 0", "world")];
    want.extend(["l1", "l2", "l3", "r1", "r2", "r3"].map(|l| frame(l, l)));
    want.sort();
    assert_eq!(placed, want);

    let time = column("time_s");
    let mut held = 0;
    for (k, row) in rows.iter().enumerate() {
        let ns = nanoseconds(&row[time]);
        for topic in ["/links", "/tips", "/object", "/tf"] {
            let (log, publish, _) = &by_topic[topic][k];
            assert_eq!((*log, *publish), (ns, ns), "{topic} at tick {k}");
        }
        let links = &by_topic["/links"][k].2;
        assert_eq!(links["phase"], row[column("phase")].as_str());
        // Every link's every figure, as trace.csv prints it.
        let mut compared = 0;
        for (c, name) in header.iter().enumerate() {
            let Some((link, figure)) = name.split_once('_') else {
                continue;
            };
            if !matches!(link, "l1" | "l2" | "l3" | "r1" | "r2" | "r3") {
                continue;
            }
            let value = json_number(&links[link][figure]);
            assert_eq!(value, number(&row[c]), "{name} at tick {k}");
            compared += 1;
        }
        assert_eq!(compared, 48);
        let tips = &by_topic["/tips"][k].2;
        for (side, axis) in [("left", "x"), ("left", "y"), ("right", "x"), ("right", "y")] {
            let measured = json_number(&tips[side]["measured"][axis]);
            assert_eq!(
                measured,
                number(&row[column(&format!("force_{side}_{axis}"))])
            );
            assert!(json_number(&tips[side]["planned"][axis]).is_some());
        }
        let object = &by_topic["/object"][k].2;
        let pose = ["x", "y", "angle"].map(|a| number(&row[column(&format!("object_{a}"))]));
        let sent = ["x", "y", "angle"].map(|a| json_number(&object["pose"][a]));
        assert_eq!(sent, pose, "object pose at tick {k}");
        let frames = by_topic["/tf"][k].2["transforms"]
            .as_array()
            .expect("transforms");
        if let [Some(x), Some(y), Some(angle)] = pose {
            held += 1;
            assert_eq!(object["object"], "crate");
            let planned =
                ["x", "y", "angle"].map(|a| json_number(&object["planned"][a]).expect("planned"));
            let error =
                ["x", "y", "angle"].map(|a| json_number(&object["error"][a]).expect("error"));
            assert_eq!(error, [x - planned[0], y - planned[1], angle - planned[2]]);
            let frame = frames
                .iter()
                .find(|f| f["child_frame_id"] == "crate")
                .expect("crate's frame");
            assert_eq!(json_number(&frame["translation"]["x"]), Some(x));
            assert_eq!(json_number(&frame["translation"]["y"]), Some(y));
            assert_close(yaw(frame), angle, "crate's frame");
        } else {
            assert_eq!(object["error"], Value::Null);
            assert_eq!(frames.len(), 6, "no object frame at tick {k}");
        }
        for link in ["l1", "l2", "l3", "r1", "r2", "r3"] {
            let frame = frames
                .iter()
                .find(|f| f["child_frame_id"] == link)
                .expect("a link's frame");
            assert_eq!(frame["parent_frame_id"], "world");
            let theta = number(&row[column(&format!("{link}_theta"))]).expect("θ");
            assert_close(yaw(frame) + FRAC_PI_2, theta, link);
        }
    }
    assert!(held > rows.len() / 4, "the crate is held at {held} ticks");
    assert_foxglove(&bytes);
}

/// The frame's angle about z, rad.
fn yaw(frame: &Value) -> f64 {
    let q = &frame["rotation"];
    let (z, w) = (
        json_number(&q["z"]).expect("z"),
        json_number(&q["w"]).expect("w"),
    );
    assert_eq!((q["x"].as_f64(), q["y"].as_f64()), (Some(0.0), Some(0.0)));
    2.0 * z.atan2(w)
}

/// `a` and `b` are the same angle.
fn assert_close(a: f64, b: f64, what: &str) {
    let d = (a - b).rem_euclid(2.0 * PI);
    assert!(d.min(2.0 * PI - d) < 1e-12, "{what}: {a} against {b}");
}

#[test]
fn run_mcap_logs_each_event_and_records_the_set_up() {
    let (code, _, summary, bytes) = run(&["--set", "crate.mass=3kg"]);
    assert_eq!(code, 3);
    let events = summary["events"].as_array().expect("events");
    assert!(!events.is_empty());
    let logs = &messages(&bytes)["/events"];
    let mut want: Vec<(u64, i64, String, String, u64)> = events
        .iter()
        .map(|e| {
            let level = if e["severity"] == "error" { 4 } else { 3 };
            let ns = (e["time_s"].as_f64().expect("time") * 1e9).round() as u64;
            let text = |k: &str| e[k].as_str().expect(k).to_string();
            (
                ns,
                level,
                text("code"),
                text("message"),
                e["line"].as_u64().expect("line"),
            )
        })
        .collect();
    let mut got: Vec<(u64, i64, String, String, u64)> = logs
        .iter()
        .map(|(log, _, m)| {
            let t = &m["timestamp"];
            let stamp =
                t["sec"].as_u64().expect("sec") * 1_000_000_000 + t["nsec"].as_u64().expect("nsec");
            assert_eq!(stamp, *log);
            assert_eq!(m["file"], summary["script"]);
            let text = |k: &str| m[k].as_str().expect(k).to_string();
            (
                *log,
                m["level"].as_i64().expect("level"),
                text("name"),
                text("message"),
                m["line"].as_u64().expect("line"),
            )
        })
        .collect();
    want.sort();
    got.sort();
    assert_eq!(got, want);
    assert!(got.iter().any(|e| e.1 == 4 && e.4 > 0));

    let info = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("a summary section");
    let mut records = BTreeMap::new();
    for index in &info.metadata_indexes {
        let m = mcap::read::metadata(&bytes, index).expect("metadata");
        records.insert(m.name, m.metadata);
    }
    let names: Vec<&str> = records.keys().map(String::as_str).collect();
    assert_eq!(names, ["controller", "duet", "plant", "robot", "script"]);
    let script = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks/pick_and_place.task"),
    )
    .expect("script");
    assert_eq!(records["script"]["text"], script);
    assert_eq!(records["robot"]["file"], "built-in");
    assert_eq!(records["duet"]["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(
        Some(records["controller"]["controller"].as_str()),
        summary["controller"].as_str()
    );
    let plant: Value = serde_json::from_str(&records["plant"]["actual"]).expect("JSON");
    assert_eq!(plant, summary["plant"]);
    assert!(plant.to_string().contains("crate.mass"));
    assert_foxglove(&bytes);
}

/// Each Foxglove topic's schema is the published one, and each of its
/// messages is valid against it.
fn assert_foxglove(bytes: &[u8]) {
    let info = mcap::Summary::read(bytes)
        .expect("summary")
        .expect("a summary section");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/report/foxglove");
    let by_topic = messages(bytes);
    let schemas = [
        ("/tf", "FrameTransforms.json"),
        ("/scene", "SceneUpdate.json"),
        ("/events", "Log.json"),
    ];
    for (topic, file) in schemas {
        let text = std::fs::read_to_string(root.join(file)).expect("schema");
        let channel = info
            .channels
            .values()
            .find(|c| c.topic == topic)
            .expect("channel");
        let schema = channel.schema.as_ref().expect("schema");
        assert_eq!(
            schema.data.as_ref(),
            text.as_bytes(),
            "{topic}'s schema verbatim"
        );
        let schema: Value = serde_json::from_str(&text).expect("JSON schema");
        let sent = by_topic.get(topic).map_or(&[][..], Vec::as_slice);
        assert!(!sent.is_empty() || topic == "/events", "{topic}");
        for (_, _, m) in sent {
            let errors = validate(&schema, m, topic);
            assert!(errors.is_empty(), "{errors:?}");
        }
    }
    // The validator itself rejects what it should.
    let log: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("Log.json")).expect("schema"))
            .expect("JSON");
    for bad in [
        serde_json::json!({ "level": 7 }),
        serde_json::json!({ "level": 4, "line": -1 }),
        serde_json::json!({ "timestamp": { "sec": 1, "nsec": 1_000_000_000 } }),
        serde_json::json!({ "message": 3 }),
        serde_json::json!({ "code": "x" }),
    ] {
        assert!(!validate(&log, &bad, "bad").is_empty(), "{bad}");
    }
}

/// What is wrong with `v` against the subset of JSON Schema that Foxglove's
/// schemas use (`type`, `properties`, `items`, `oneOf` of `const`s,
/// `minimum`, `maximum`), keys the schema does not name included.
fn validate(schema: &Value, v: &Value, at: &str) -> Vec<String> {
    let mut errors = Vec::new();
    if let Some(kind) = schema["type"].as_str() {
        let fits = match kind {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "string" => v.is_string(),
            "number" => v.is_number(),
            "integer" => v.is_i64() || v.is_u64(),
            "boolean" => v.is_boolean(),
            _ => false,
        };
        if !fits {
            errors.push(format!("{at}: {v} is not of type {kind}"));
            return errors;
        }
    }
    if let Some(options) = schema["oneOf"].as_array()
        && !options.iter().any(|o| o["const"] == *v)
    {
        errors.push(format!("{at}: {v} is none of the allowed values"));
    }
    if let (Some(min), Some(x)) = (schema["minimum"].as_f64(), v.as_f64())
        && x < min
    {
        errors.push(format!("{at}: {x} < {min}"));
    }
    if let (Some(max), Some(x)) = (schema["maximum"].as_f64(), v.as_f64())
        && x > max
    {
        errors.push(format!("{at}: {x} > {max}"));
    }
    if let (Some(properties), Some(fields)) = (schema["properties"].as_object(), v.as_object()) {
        for (key, value) in fields {
            match properties.get(key) {
                Some(s) => errors.extend(validate(s, value, &format!("{at}.{key}"))),
                None => errors.push(format!("{at}: `{key}` is not in the schema")),
            }
        }
    }
    if let (Some(items), Some(list)) = (schema.get("items"), v.as_array()) {
        for (i, item) in list.iter().enumerate() {
            errors.extend(validate(items, item, &format!("{at}[{i}]")));
        }
    }
    errors
}
