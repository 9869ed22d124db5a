//! The run as an MCAP file (`run.mcap`), which Foxglove and PlotJuggler
//! open as it is: JSON messages, one per tick on each per-tick topic, with
//! simulation time (ns) as their log and publish time, and the run's
//! events as `foxglove.Log`. Every number is read from the recorded trace
//! (the plan's samples for what was planned: a run's tick `k` is the plan's
//! sample `k`), never worked out again; the scene is sent once, its boxes
//! locked to the frames of `/tf`. The topics and what they hold:
//! docs/report.md.

use std::collections::BTreeMap;
use std::io::{self, Write};

use mcap::records::{MessageHeader, Metadata};
use serde_json::{Map, Value, json};

use super::SourceFile;
use super::summary::Summary;
use crate::lang::diag::Severity;
use crate::model::ArmModel;
use crate::plan::Plan;
use crate::program::Program;
use crate::program::actual::RealPlant;
use crate::robot::{ArmSide, LinkId, LinkIndex, Robot};
use crate::run::Trace;
use crate::run::trace::LinkRow;

/// The file's name in an output folder.
pub const FILE: &str = "run.mcap";

/// What the file is written from.
pub struct Recording<'a> {
    pub file: &'a SourceFile,
    pub program: &'a Program,
    pub robot: &'a Robot,
    pub plan: &'a Plan,
    /// The coordinator's and the controllers' set-up as the run used it,
    /// recorded in its debug form (the report room sits beside Level III
    /// and does not read it).
    pub config: &'a dyn std::fmt::Debug,
    /// How the simulated plant differs from the script (the sizes of the
    /// scene's fixtures and objects).
    pub real: &'a RealPlant,
}

/// A channel of the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Topic {
    Links,
    Tips,
    Object,
    Tf,
    Scene,
    Events,
}

impl Topic {
    pub const ALL: [Topic; 6] = [
        Topic::Links,
        Topic::Tips,
        Topic::Object,
        Topic::Tf,
        Topic::Scene,
        Topic::Events,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Topic::Links => "/links",
            Topic::Tips => "/tips",
            Topic::Object => "/object",
            Topic::Tf => "/tf",
            Topic::Scene => "/scene",
            Topic::Events => "/events",
        }
    }

    /// The name of the channel's schema.
    pub fn schema(self) -> &'static str {
        match self {
            Topic::Links => "duet.Links",
            Topic::Tips => "duet.Tips",
            Topic::Object => "duet.Object",
            Topic::Tf => "foxglove.FrameTransforms",
            Topic::Scene => "foxglove.SceneUpdate",
            Topic::Events => "foxglove.Log",
        }
    }

    /// The channel's JSON Schema: Foxglove's published ones verbatim, and
    /// duet's own for its topics.
    fn schema_text(self) -> String {
        match self {
            Topic::Links => links_schema().to_string(),
            Topic::Tips => tips_schema().to_string(),
            Topic::Object => object_schema().to_string(),
            Topic::Tf => include_str!("foxglove/FrameTransforms.json").to_string(),
            Topic::Scene => include_str!("foxglove/SceneUpdate.json").to_string(),
            Topic::Events => include_str!("foxglove/Log.json").to_string(),
        }
    }
}

/// The run as the file records it: the setting, the trace, and the
/// summary (its events, the controller, the seed, the settings the command
/// line changed and the simulated plant's differences).
struct Run<'a> {
    rec: &'a Recording<'a>,
    trace: &'a Trace,
    summary: &'a Summary,
}

/// Writes the run of `trace` and `summary` as MCAP into `out`.
pub fn write(
    rec: &Recording,
    trace: &Trace,
    summary: &Summary,
    out: &mut dyn Write,
) -> io::Result<()> {
    let run = Run {
        rec,
        trace,
        summary,
    };
    encode(&run, out).map_err(|e| match e {
        mcap::McapError::Io(e) => e,
        e => io::Error::other(e),
    })
}

/// Streams the file into `out`, a chunk at a time: the output folder's
/// writer does not seek, so the writer is told not to (it keeps each chunk
/// in memory until it is whole, never the whole file).
fn encode(run: &Run, out: &mut dyn Write) -> mcap::McapResult<()> {
    let mut w = mcap::WriteOptions::new()
        .compression(None)
        .disable_seeking(true)
        .library(format!("duet {}", env!("CARGO_PKG_VERSION")))
        .create(mcap::write::NoSeek::new(out))?;
    let mut channels = BTreeMap::new();
    for topic in Topic::ALL {
        let schema = w.add_schema(topic.schema(), "jsonschema", topic.schema_text().as_bytes())?;
        let id = w.add_channel(schema, topic.name(), "json", &BTreeMap::new())?;
        channels.insert(topic.name(), id);
    }
    let mut sequence = 0u32;
    let mut send = |w: &mut mcap::Writer<_>, topic: Topic, time: f64, message: &Value| {
        sequence = sequence.wrapping_add(1);
        let ns = nanoseconds(time);
        let header = MessageHeader {
            channel_id: channels[topic.name()],
            sequence,
            log_time: ns,
            publish_time: ns,
        };
        w.write_to_known_channel(&header, message.to_string().as_bytes())
    };
    let models = ArmSide::BOTH.map(|side| ArmModel::of(run.rec.robot, side));
    let trace = run.trace;
    // Events in time order, each sent before the first tick after it.
    let mut events: Vec<_> = run.summary.events.iter().collect();
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let mut events = events.into_iter().peekable();
    if let Some(start) = trace.time.first() {
        send(&mut w, Topic::Scene, *start, &scene(run.rec, *start))?;
    }
    for k in 0..trace.len() {
        let time = trace.time[k];
        while let Some(e) = events.next_if(|e| e.time_s <= time) {
            send(&mut w, Topic::Events, e.time_s, &log(run, e))?;
        }
        let tick = Tick::new(run, k);
        send(&mut w, Topic::Links, time, &tick.links())?;
        send(&mut w, Topic::Tips, time, &tick.tips())?;
        send(&mut w, Topic::Object, time, &tick.object())?;
        send(&mut w, Topic::Tf, time, &tick.frames(&models))?;
    }
    for e in events {
        send(&mut w, Topic::Events, e.time_s, &log(run, e))?;
    }
    for metadata in metadata(run) {
        w.write_metadata(&metadata)?;
    }
    w.finish()?;
    Ok(())
}

/// Simulation time `t` s in whole nanoseconds.
fn nanoseconds(t: f64) -> u64 {
    // A float to integer cast saturates: a negative or NaN time gives 0.
    (t * 1e9).round() as u64
}

/// Foxglove's `time`: whole seconds and nanoseconds.
fn stamp(t: f64) -> Value {
    let ns = nanoseconds(t);
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

/// One tick of the trace with what the plan has for it.
struct Tick<'a> {
    run: &'a Run<'a>,
    k: usize,
    time: f64,
    phase: &'static str,
    /// The index of the plan's phase.
    phase_index: usize,
}

impl<'a> Tick<'a> {
    fn new(run: &'a Run<'a>, k: usize) -> Tick<'a> {
        let t = run.trace;
        let phase_index = t.phase[k] as usize;
        Tick {
            run,
            k,
            time: t.time[k],
            phase: t.phases.get(phase_index).map_or("", |p| p.name()),
            phase_index,
        }
    }

    /// The fields every per-tick message starts with.
    fn head(&self) -> Map<String, Value> {
        let mut m = Map::new();
        m.insert("timestamp".into(), stamp(self.time));
        m.insert("phase".into(), json!(self.phase));
        m
    }

    fn links(&self) -> Value {
        let mut m = self.head();
        let row = &self.run.trace.rows[self.k];
        for l in LinkId::ALL {
            let values = row.links[l].values();
            let fields: Map<String, Value> = LinkRow::COLUMNS
                .iter()
                .zip(values)
                .map(|(name, v)| (name.to_string(), json!(v)))
                .collect();
            m.insert(l.label().into(), Value::Object(fields));
        }
        Value::Object(m)
    }

    fn tips(&self) -> Value {
        let mut m = self.head();
        let row = &self.run.trace.rows[self.k];
        let samples = &self.run.rec.plan.samples;
        for side in ArmSide::BOTH {
            let measured = row.forces[side];
            let planned = samples.arms[side].contact.get(self.k);
            m.insert(
                side.name().into(),
                json!({
                    "measured": { "x": measured.x, "y": measured.y },
                    "planned": planned.map(|c| json!({ "x": c[0], "y": c[1] })),
                }),
            );
        }
        Value::Object(m)
    }

    /// The phase's object: its name, its pose, the planned pose and the
    /// difference (all null in a phase that moves none).
    fn object(&self) -> Value {
        let mut m = self.head();
        let pose = self.pose();
        let planned =
            super::html::data::planned_object(self.run.rec.plan, self.phase_index, self.k);
        let name = planned
            .and_then(|(id, _)| self.run.rec.program.objects.get(id))
            .map(|o| o.name.as_str());
        let planned = planned.map(|(_, p)| p);
        let as_json = |p: nalgebra::Vector3<f64>| json!({ "x": p.x, "y": p.y, "angle": p.z });
        let error = pose.zip(planned).map(|(p, q)| {
            let d = p - q;
            json!({
                "x": d.x,
                "y": d.y,
                "angle": d.z,
                "distance": d.xy().norm(),
            })
        });
        m.insert("object".into(), json!(name));
        m.insert("pose".into(), json!(pose.map(as_json)));
        m.insert("planned".into(), json!(planned.map(as_json)));
        m.insert("error".into(), json!(error));
        Value::Object(m)
    }

    /// The object's pose at this tick, if the phase has one.
    fn pose(&self) -> Option<nalgebra::Vector3<f64>> {
        self.run.trace.rows[self.k]
            .object
            .filter(|p| p.iter().all(|v| v.is_finite()))
    }

    /// A frame per link, at its joint with its x axis along the link, and
    /// one for the phase's object, all in `world`.
    fn frames(&self, models: &[ArmModel; 2]) -> Value {
        let row = &self.run.trace.rows[self.k];
        let mut transforms = Vec::new();
        for side in ArmSide::BOTH {
            let theta = nalgebra::Vector3::from_fn(|j, _| {
                row.links[LinkId::new(side, LinkIndex::ALL[j])].theta
            });
            let joints = models[side].joint_positions(&theta);
            for index in LinkIndex::ALL {
                let link = LinkId::new(side, index);
                let (joint, _) = index.ends(&joints);
                // A link points along (sin θ, −cos θ): θ − π/2 from x.
                let yaw = row.links[link].theta - std::f64::consts::FRAC_PI_2;
                transforms.push(self.transform(link.label(), joint.x, joint.y, yaw));
            }
        }
        let name = super::html::data::planned_object(self.run.rec.plan, self.phase_index, self.k)
            .and_then(|(id, _)| self.run.rec.program.objects.get(id));
        if let (Some(object), Some(p)) = (name, self.pose()) {
            transforms.push(self.transform(&object.name, p.x, p.y, p.z));
        }
        json!({ "transforms": transforms })
    }

    fn transform(&self, child: &str, x: f64, y: f64, yaw: f64) -> Value {
        json!({
            "timestamp": stamp(self.time),
            "parent_frame_id": "world",
            "child_frame_id": child,
            "translation": { "x": x, "y": y, "z": 0.0 },
            "rotation": { "x": 0.0, "y": 0.0, "z": (yaw / 2.0).sin(), "w": (yaw / 2.0).cos() },
        })
    }
}

/// The scene as `foxglove.SceneUpdate`, sent once: each link a box in its
/// own frame of `/tf` and each object a box in its frame (so the 3D panel
/// moves them with the frames), the fixtures boxes in `world`.
fn scene(rec: &Recording, time: f64) -> Value {
    let thickness = 0.02;
    let mut entities = Vec::new();
    for side in ArmSide::BOTH {
        for (index, link) in LinkIndex::ALL.iter().zip(&rec.robot.arm(side).links) {
            let label = LinkId::new(side, *index).label();
            let size = [link.length, thickness, thickness];
            let cube = cube([link.length / 2.0, 0.0], size, [0.3, 0.5, 0.8]);
            entities.push(entity(time, label, label, cube));
        }
    }
    let sizes = crate::run::scene::object_sizes(rec.program, rec.real);
    for (object, size) in rec.program.objects.iter().zip(sizes) {
        let cube = cube([0.0, 0.0], [size.x, size.y, thickness], [0.9, 0.6, 0.2]);
        entities.push(entity(time, &object.name, &object.name, cube));
    }
    let boxes = crate::run::scene::named_fixture_boxes(rec.program, rec.real);
    for (i, (name, b)) in boxes.iter().enumerate() {
        let centre = (b.min + b.max) / 2.0;
        let size = b.max - b.min;
        let cube = cube(
            [centre.x, centre.y],
            [size.x, size.y, thickness],
            [0.5, 0.5, 0.5],
        );
        entities.push(entity(time, "world", &format!("{name} {i}"), cube));
    }
    json!({ "deletions": [], "entities": entities })
}

/// A box centred at `at` in its frame, unturned, of `size` and `rgb`.
fn cube(at: [f64; 2], size: [f64; 3], rgb: [f64; 3]) -> Value {
    json!({
        "pose": {
            "position": { "x": at[0], "y": at[1], "z": 0.0 },
            "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 },
        },
        "size": { "x": size[0], "y": size[1], "z": size[2] },
        "color": { "r": rgb[0], "g": rgb[1], "b": rgb[2], "a": 1.0 },
    })
}

/// An entity of one box, for as long as the file lasts (lifetime 0).
fn entity(time: f64, frame: &str, id: &str, cube: Value) -> Value {
    json!({
        "timestamp": stamp(time),
        "frame_id": frame,
        "id": id,
        "lifetime": { "sec": 0, "nsec": 0 },
        "frame_locked": true,
        "metadata": [],
        "arrows": [],
        "cubes": [cube],
        "spheres": [],
        "cylinders": [],
        "lines": [],
        "triangles": [],
        "texts": [],
        "models": [],
    })
}

/// A run event as `foxglove.Log`: its level, its wording, its code as the
/// name, and the script's line of the step that was running.
fn log(run: &Run, e: &super::summary::EventJson) -> Value {
    let level = match e.severity {
        Severity::Error => 4,
        Severity::Warning => 3,
    };
    json!({
        "timestamp": stamp(e.time_s),
        "level": level,
        "message": e.message,
        "name": e.code,
        "file": run.rec.file.name,
        "line": e.line,
    })
}

/// The metadata records: the script, the robot, the controller, the
/// simulated plant and duet.
fn metadata(run: &Run) -> Vec<Metadata> {
    let record = |name: &str, pairs: Vec<(&str, String)>| Metadata {
        name: name.into(),
        metadata: pairs.into_iter().map(|(k, v)| (k.into(), v)).collect(),
    };
    let (rec, s) = (run.rec, run.summary);
    let robot = rec
        .program
        .robot
        .as_ref()
        .map_or("built-in", |(p, _)| p.as_str());
    vec![
        record(
            "script",
            vec![
                ("name", rec.file.name.clone()),
                ("text", rec.file.text.clone()),
            ],
        ),
        record(
            "robot",
            vec![
                ("file", robot.to_string()),
                ("parameters", format!("{:#?}", rec.robot)),
            ],
        ),
        record(
            "controller",
            vec![
                (
                    "controller",
                    json_text(&s.controller).trim_matches('"').to_string(),
                ),
                ("seed", s.seed.to_string()),
                ("settings", json_text(&s.settings)),
                ("config", format!("{:#?}", rec.config)),
            ],
        ),
        record("plant", vec![("actual", json_text(&s.plant))]),
        record(
            "duet",
            vec![("version", env!("CARGO_PKG_VERSION").to_string())],
        ),
    ]
}

/// `v` as JSON text (`null` for a value that cannot be).
fn json_text<T: serde::Serialize + ?Sized>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_else(|_| "null".into())
}

/// duet's topics' schemas: `timestamp` and `phase` then the topic's own.
fn schema(title: &str, properties: Map<String, Value>) -> Value {
    let mut all = Map::new();
    all.insert(
        "timestamp".into(),
        json!({
            "type": "object",
            "properties": {
                "sec": { "type": "integer", "minimum": 0 },
                "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
            },
            "description": "Simulation time"
        }),
    );
    all.insert(
        "phase".into(),
        json!({ "type": "string", "description": "The plan phase running" }),
    );
    all.extend(properties);
    json!({ "title": title, "type": "object", "properties": all })
}

fn number(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

fn links_schema() -> Value {
    let units = [
        "θ, rad",
        "θ̇, rad/s",
        "x̂, the reference model's state, rad",
        "r, the reference input, rad",
        "σ, the sliding surface, rad/s",
        "φ, the boundary layer's width, rad/s",
        "u, the link input, N·m",
        "the applied joint torque, N·m",
    ];
    let link: Map<String, Value> = LinkRow::COLUMNS
        .iter()
        .zip(units)
        .map(|(name, d)| (name.to_string(), number(d)))
        .collect();
    let properties = LinkId::ALL
        .iter()
        .map(|l| {
            let value = json!({ "type": "object", "properties": link });
            (l.label().to_string(), value)
        })
        .collect();
    schema("duet.Links", properties)
}

fn tips_schema() -> Value {
    let force = |d: &str| {
        json!({ "type": ["object", "null"], "description": d,
            "properties": { "x": number("N"), "y": number("N") } })
    };
    let tip = json!({ "type": "object", "properties": {
        "measured": force("the measured force on the tip"),
        "planned": force("the planned contact force on the tip"),
    }});
    let properties = ArmSide::BOTH
        .iter()
        .map(|s| (s.name().to_string(), tip.clone()))
        .collect();
    schema("duet.Tips", properties)
}

fn object_schema() -> Value {
    let pose = |d: &str| {
        json!({ "type": ["object", "null"], "description": d, "properties": {
            "x": number("m"), "y": number("m"), "angle": number("rad") } })
    };
    let mut error = pose("pose − planned");
    error["properties"]["distance"] = number("distance from the planned position, m");
    let properties = [
        (
            "object",
            json!({ "type": ["string", "null"], "description": "the phase's object" }),
        ),
        ("pose", pose("the object's pose")),
        ("planned", pose("the planned pose")),
        ("error", error),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    schema("duet.Object", properties)
}
