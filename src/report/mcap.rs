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
use serde::Serialize;
use serde::ser::SerializeMap;
use serde_json::{Map, Value, json};

use super::SourceFile;
use super::summary::{EventJson, Summary};
use crate::lang::diag::Severity;
use crate::model::ArmModel;
use crate::plan::Plan;
use crate::program::Program;
use crate::program::actual::RealPlant;
use crate::robot::{ArmSide, LinkId, LinkIndex, Robot};
use crate::run::Event;
use crate::run::trace::{LinkRow, Row};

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

type Sink<W> = mcap::Writer<mcap::write::NoSeek<W>>;

/// run.mcap written as the run goes: [`Stream::row`] takes each tick's
/// trace row as the run makes it, [`Stream::finish`] the summary at the
/// end. The writer is told not to seek (the output folder's writer does
/// not), so it keeps each chunk in memory until it is whole, never the
/// whole file. A tick's messages are sent when the next tick comes (or at
/// the end), after every event at or before its time: the run reports an
/// event after the tick's row, at the tick's time or later.
pub struct Stream<'a, W: Write> {
    rec: &'a Recording<'a>,
    w: Sink<W>,
    channels: BTreeMap<&'static str, u16>,
    sequence: u32,
    models: [ArmModel; 2],
    /// The last tick (its index, time, phase and row), not sent yet.
    pending: Option<(usize, f64, u32, Row)>,
    ticks: usize,
    /// The events reported and not sent, in the order they came, and how
    /// many of the run's have come.
    waiting: Vec<EventJson>,
    seen: usize,
    /// The message being sent (kept to reuse its room).
    buffer: Vec<u8>,
}

impl<'a, W: Write> Stream<'a, W> {
    /// Starts the file in `out`: its header, schemas and channels.
    pub fn new(rec: &'a Recording<'a>, out: W) -> io::Result<Stream<'a, W>> {
        let mut w = mcap::WriteOptions::new()
            .compression(None)
            .disable_seeking(true)
            .library(format!("duet {}", env!("CARGO_PKG_VERSION")))
            .create(mcap::write::NoSeek::new(out))
            .map_err(io_error)?;
        let mut channels = BTreeMap::new();
        for topic in Topic::ALL {
            let text = topic.schema_text();
            let schema = w
                .add_schema(topic.schema(), "jsonschema", text.as_bytes())
                .map_err(io_error)?;
            let id = w
                .add_channel(schema, topic.name(), "json", &BTreeMap::new())
                .map_err(io_error)?;
            channels.insert(topic.name(), id);
        }
        Ok(Stream {
            rec,
            w,
            channels,
            sequence: 0,
            models: ArmSide::BOTH.map(|side| ArmModel::of(rec.robot, side)),
            pending: None,
            ticks: 0,
            waiting: Vec::new(),
            seen: 0,
            buffer: Vec::new(),
        })
    }

    /// Takes the next tick's row (at `time` s, in the plan's phase `phase`)
    /// and every event reported so far; sends the tick before it.
    pub fn row(&mut self, time: f64, phase: u32, row: &Row, events: &[Event]) -> io::Result<()> {
        if self.ticks == 0 {
            self.send(Topic::Scene, time, &scene(self.rec, time))?;
        }
        self.take(events);
        if let Some(last) = self.pending.take() {
            self.tick(last)?;
        }
        self.pending = Some((self.ticks, time, phase, *row));
        self.ticks += 1;
        Ok(())
    }

    /// Sends the last tick, the events after it and the metadata of
    /// `summary` (the run's: `events` are all its events), and hands back
    /// the writer.
    pub fn finish(mut self, events: &[Event], summary: &Summary) -> io::Result<W> {
        self.take(events);
        if let Some(last) = self.pending.take() {
            self.tick(last)?;
        }
        self.events_until(f64::INFINITY, true)?;
        for metadata in metadata(self.rec, summary) {
            self.w.write_metadata(&metadata).map_err(io_error)?;
        }
        self.w.finish().map_err(io_error)?;
        Ok(self.w.into_inner().into_inner())
    }

    /// Keeps the events of `events` not seen before.
    fn take(&mut self, events: &[Event]) {
        let (file, plan) = (self.rec.file, self.rec.plan);
        let new = events.get(self.seen..).unwrap_or_default();
        self.waiting
            .extend(new.iter().map(|e| EventJson::of(file, plan, e)));
        self.seen = self.seen.max(events.len());
    }

    /// Sends the waiting events in time order up to the first after
    /// `time` (all of them when `all`).
    fn events_until(&mut self, time: f64, all: bool) -> io::Result<()> {
        self.waiting.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let due = if all {
            self.waiting.len()
        } else {
            self.waiting.partition_point(|e| e.time_s <= time)
        };
        let due: Vec<EventJson> = self.waiting.drain(..due).collect();
        for e in &due {
            self.send(Topic::Events, e.time_s, &log(self.rec, e))?;
        }
        Ok(())
    }

    /// Sends tick `k`'s messages, after the events due by then.
    fn tick(&mut self, (k, time, phase, row): (usize, f64, u32, Row)) -> io::Result<()> {
        self.events_until(time, false)?;
        let phase_index = phase as usize;
        let plan = self.rec.plan;
        let tick = Tick {
            rec: self.rec,
            row: &row,
            k,
            time,
            phase: plan.phases.get(phase_index).map_or("", |p| p.kind.name()),
            phase_index,
        };
        self.send(Topic::Links, time, &tick.links())?;
        self.send(Topic::Tips, time, &tick.tips())?;
        self.send(Topic::Object, time, &tick.object())?;
        let mut transforms = Vec::with_capacity(LinkId::ALL.len() + 1);
        tick.frames(&self.models, &mut transforms);
        self.send(
            Topic::Tf,
            time,
            &FramesMessage {
                transforms: &transforms,
            },
        )
    }

    /// Writes `message` as JSON into the reused buffer and sends it.
    fn send<T: Serialize>(&mut self, topic: Topic, time: f64, message: &T) -> io::Result<()> {
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, message).map_err(io::Error::other)?;
        self.sequence = self.sequence.wrapping_add(1);
        let ns = nanoseconds(time);
        let header = MessageHeader {
            channel_id: self.channels[topic.name()],
            sequence: self.sequence,
            log_time: ns,
            publish_time: ns,
        };
        self.w
            .write_to_known_channel(&header, &self.buffer)
            .map_err(io_error)
    }
}

/// The writer's error as an I/O error.
fn io_error(e: mcap::McapError) -> io::Error {
    match e {
        mcap::McapError::Io(e) => e,
        e => io::Error::other(e),
    }
}

/// Simulation time `t` s in whole nanoseconds.
fn nanoseconds(t: f64) -> u64 {
    // A float to integer cast saturates: a negative or NaN time gives 0.
    (t * 1e9).round() as u64
}

/// Foxglove's `time` as a JSON value.
fn stamp(t: f64) -> Value {
    json!(Stamp::at(t))
}

/// One tick of the trace with what the plan has for it.
struct Tick<'a> {
    rec: &'a Recording<'a>,
    row: &'a Row,
    /// The tick's index: the plan's sample.
    k: usize,
    time: f64,
    phase: &'static str,
    /// The index of the plan's phase.
    phase_index: usize,
}

// The per-tick messages are typed and serialized straight into the
// stream's buffer: building a `serde_json::Value` for each cost more than
// the whole run. serde_json's `Map` sorts its keys, and the files keep the
// bytes they had when the messages were `Value`s, so every field below is
// declared, and every map written, in the byte order of its keys.

/// Foxglove's `time`: whole seconds and nanoseconds.
#[derive(Serialize, Clone, Copy)]
struct Stamp {
    nsec: u64,
    sec: u64,
}

impl Stamp {
    fn at(t: f64) -> Stamp {
        let ns = nanoseconds(t);
        Stamp {
            nsec: ns % 1_000_000_000,
            sec: ns / 1_000_000_000,
        }
    }
}

#[derive(Serialize)]
struct Xy {
    x: f64,
    y: f64,
}

#[derive(Serialize)]
struct Pose {
    angle: f64,
    x: f64,
    y: f64,
}

impl Pose {
    fn of(p: nalgebra::Vector3<f64>) -> Pose {
        Pose {
            angle: p.z,
            x: p.x,
            y: p.y,
        }
    }
}

#[derive(Serialize)]
struct PoseError {
    angle: f64,
    distance: f64,
    x: f64,
    y: f64,
}

/// `/links`: `l1`–`l3`, `phase`, `r1`–`r3`, `timestamp`.
struct LinksMessage<'a> {
    tick: &'a Tick<'a>,
}

impl Serialize for LinksMessage<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let tick = self.tick;
        let mut m = s.serialize_map(Some(LinkId::ALL.len() + 2))?;
        for side in ArmSide::BOTH {
            if side == ArmSide::Right {
                m.serialize_entry("phase", tick.phase)?;
            }
            for index in LinkIndex::ALL {
                let l = LinkId::new(side, index);
                m.serialize_entry(l.label(), &LinkFields(&tick.row.links[l]))?;
            }
        }
        m.serialize_entry("timestamp", &Stamp::at(tick.time))?;
        m.end()
    }
}

/// A link's columns, by name in byte order.
struct LinkFields<'a>(&'a LinkRow);

impl Serialize for LinkFields<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let values = self.0.values();
        let mut m = s.serialize_map(Some(values.len()))?;
        for i in LinkRow::SORTED {
            m.serialize_entry(LinkRow::COLUMNS[i], &values[i])?;
        }
        m.end()
    }
}

#[derive(Serialize)]
struct TipsMessage<'a> {
    left: Tip,
    phase: &'a str,
    right: Tip,
    timestamp: Stamp,
}

#[derive(Serialize)]
struct Tip {
    measured: Xy,
    planned: Option<Xy>,
}

#[derive(Serialize)]
struct ObjectMessage<'a> {
    error: Option<PoseError>,
    object: Option<&'a str>,
    phase: &'a str,
    planned: Option<Pose>,
    pose: Option<Pose>,
    timestamp: Stamp,
}

#[derive(Serialize)]
struct FramesMessage<'a> {
    transforms: &'a [Transform<'a>],
}

#[derive(Serialize)]
struct Transform<'a> {
    child_frame_id: &'a str,
    parent_frame_id: &'static str,
    rotation: Quaternion,
    timestamp: Stamp,
    translation: Translation,
}

#[derive(Serialize)]
struct Quaternion {
    w: f64,
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Serialize)]
struct Translation {
    x: f64,
    y: f64,
    z: f64,
}

impl<'a> Tick<'a> {
    fn links(&'a self) -> LinksMessage<'a> {
        LinksMessage { tick: self }
    }

    fn tips(&self) -> TipsMessage<'a> {
        let samples = &self.rec.plan.samples;
        let tip = |side: ArmSide| {
            let measured = self.row.forces[side];
            let planned = samples.arms[side].contact.get(self.k);
            Tip {
                measured: Xy {
                    x: measured.x,
                    y: measured.y,
                },
                planned: planned.map(|c| Xy { x: c[0], y: c[1] }),
            }
        };
        TipsMessage {
            left: tip(ArmSide::Left),
            phase: self.phase,
            right: tip(ArmSide::Right),
            timestamp: Stamp::at(self.time),
        }
    }

    /// The phase's object: its name, its pose, the planned pose and the
    /// difference (all null in a phase that moves none).
    fn object(&self) -> ObjectMessage<'a> {
        let pose = self.pose();
        let planned = super::html::data::planned_object(self.rec.plan, self.phase_index, self.k);
        let name = planned
            .and_then(|(id, _)| self.rec.program.objects.get(id))
            .map(|o| o.name.as_str());
        let planned = planned.map(|(_, p)| p);
        let error = pose.zip(planned).map(|(p, q)| {
            let d = p - q;
            PoseError {
                angle: d.z,
                distance: d.xy().norm(),
                x: d.x,
                y: d.y,
            }
        });
        ObjectMessage {
            error,
            object: name,
            phase: self.phase,
            planned: planned.map(Pose::of),
            pose: pose.map(Pose::of),
            timestamp: Stamp::at(self.time),
        }
    }

    /// The object's pose at this tick, if the phase has one.
    fn pose(&self) -> Option<nalgebra::Vector3<f64>> {
        self.row.object.filter(|p| p.iter().all(|v| v.is_finite()))
    }

    /// A frame per link, at its joint with its x axis along the link, and
    /// one for the phase's object, all in `world`, into `transforms`.
    fn frames(&self, models: &[ArmModel; 2], transforms: &mut Vec<Transform<'a>>) {
        let row = self.row;
        transforms.clear();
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
        let name = super::html::data::planned_object(self.rec.plan, self.phase_index, self.k)
            .and_then(|(id, _)| self.rec.program.objects.get(id));
        if let (Some(object), Some(p)) = (name, self.pose()) {
            transforms.push(self.transform(&object.name, p.x, p.y, p.z));
        }
    }

    fn transform(&self, child: &'a str, x: f64, y: f64, yaw: f64) -> Transform<'a> {
        Transform {
            child_frame_id: child,
            parent_frame_id: "world",
            rotation: Quaternion {
                w: (yaw / 2.0).cos(),
                x: 0.0,
                y: 0.0,
                z: (yaw / 2.0).sin(),
            },
            timestamp: Stamp::at(self.time),
            translation: Translation { x, y, z: 0.0 },
        }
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
fn log(rec: &Recording, e: &EventJson) -> Value {
    let level = match e.severity {
        Severity::Error => 4,
        Severity::Warning => 3,
    };
    json!({
        "timestamp": stamp(e.time_s),
        "level": level,
        "message": e.message,
        "name": e.code,
        "file": rec.file.name,
        "line": e.line,
    })
}

/// The metadata records: the script, the robot, the controller, the
/// simulated plant and duet.
fn metadata(rec: &Recording, s: &Summary) -> Vec<Metadata> {
    let record = |name: &str, pairs: Vec<(&str, String)>| Metadata {
        name: name.into(),
        metadata: pairs.into_iter().map(|(k, v)| (k.into(), v)).collect(),
    };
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
