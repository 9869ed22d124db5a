//! The run's watchdog: at every tick it compares the plant with the plan
//! and the tolerances, and turns what it sees into [`Event`]s — a held
//! object slipping or falling, a tip losing its contact, an actuator held at
//! its limit, a joint out of range, a tip off its path, an insertion that
//! stops short, a link inside a fixture or an object.

use nalgebra::Vector2;

use super::cycle::Cycle;
use super::event::{Event, EventKind, Tolerances};
use crate::coord::Tick;
use crate::model::ArmModel;
use crate::plan::phases::Phase;
use crate::plan::{Chain, PhaseKind, Plan};
use crate::plant::Plant;
use crate::program::geometry::FixtureBox;
use crate::robot::{ArmSide, LinkId, LinkIndex, Links, Robot};

/// The held object's place in the frame of the two tips: its centre, and
/// the direction from tip to tip with the object's angle (the turn is worked
/// out only when the object slips, to word it).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Relative {
    along: f64,
    across: f64,
    axis: Vector2<f64>,
    angle: f64,
}

impl Relative {
    fn turn(&self) -> f64 {
        self.angle - self.axis.y.atan2(self.axis.x)
    }
}

fn relative(plant: &Plant, object: usize, tips: &[Vector2<f64>; 2]) -> Option<Relative> {
    let body = plant.object(object)?;
    let mid = (tips[0] + tips[1]) / 2.0;
    let axis = tips[1] - tips[0];
    let len = axis.norm();
    if len <= 0.0 {
        return None;
    }
    let u = axis / len;
    let d = body.position - mid;
    Some(Relative {
        along: d.dot(&u),
        across: u.x * d.y - u.y * d.x,
        axis: u,
        angle: body.angle,
    })
}

/// What the watchdog remembers between ticks.
#[derive(Debug, Clone)]
pub struct Watch<'a> {
    plan: &'a Plan,
    robot: &'a Robot,
    models: [ArmModel; 2],
    tolerances: Tolerances,
    fixtures: Vec<(String, FixtureBox)>,
    /// Half extents of every object.
    halves: Vec<Vector2<f64>>,
    hold: Option<Relative>,
    off_contact: [f64; 2],
    /// How long each actuator has been at its limit, s.
    saturated_for: Links<f64>,
    /// Each actuator's hits of its limit.
    cycles: Links<Cycle>,
    /// Per arm, how far its links may still move before the collision
    /// check needs another look, m.
    clear_for: [f64; 2],
    events: Vec<Event>,
}

/// How far a segment is from a box (negative inside, by its deepest point),
/// or less: far from it, the gap between the two's bounding boxes, which is
/// all the check needs there and costs nothing.
fn gap_to_box(a: Vector2<f64>, b: Vector2<f64>, min: Vector2<f64>, max: Vector2<f64>) -> f64 {
    let gap = (min.x - a.x.max(b.x))
        .max(a.x.min(b.x) - max.x)
        .max(min.y - a.y.max(b.y))
        .max(a.y.min(b.y) - max.y);
    if gap > 0.0 {
        gap
    } else {
        crate::plan::shape::segment_box(a, b, min, max)
    }
}

/// How far the watchdog looks around each link for the clearance that lets
/// it skip ticks, m.
const LOOK: f64 = 0.05;

impl<'a> Watch<'a> {
    pub fn new(
        plan: &'a Plan,
        robot: &'a Robot,
        fixtures: Vec<(String, FixtureBox)>,
        halves: Vec<Vector2<f64>>,
        tolerances: Tolerances,
    ) -> Watch<'a> {
        Watch {
            plan,
            robot,
            models: ArmSide::BOTH.map(|s| ArmModel::of(robot, s)),
            tolerances,
            fixtures,
            halves,
            hold: None,
            off_contact: [0.0; 2],
            saturated_for: Links::default(),
            cycles: Links::default(),
            clear_for: [0.0; 2],
            events: Vec::new(),
        }
    }

    fn push(&mut self, phase: usize, time: f64, kind: EventKind) {
        self.report(Event { phase, time, kind });
    }

    /// Records an event the watchdog did not see itself (the plant's
    /// failures).
    pub fn report(&mut self, event: Event) {
        self.events.push(event);
    }

    /// Whether an event so far fails the run.
    pub fn failed(&self) -> bool {
        self.events.iter().any(|e| e.kind.is_failure())
    }

    /// The events so far, in the order they happened.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Every event, in the order they happened.
    pub fn into_events(self) -> Vec<Event> {
        self.events
    }

    /// Looks at the plant after tick `k` set its torques; `joints` are both
    /// arms' joint and tip positions now, and `tip_error` each tip's
    /// distance from its planned position, m.
    pub fn check(
        &mut self,
        k: usize,
        plant: &Plant,
        tick: &Tick,
        joints: &[[Vector2<f64>; 4]; 2],
        tip_error: &[f64; 2],
    ) {
        let s = &self.plan.samples;
        let (t, dt) = (s.time[k], s.dt);
        let index = s.phase[k] as usize;
        let phase = &self.plan.phases[index];
        let mut tips = [Vector2::zeros(); 2];
        for side in ArmSide::BOTH {
            let arm = plant.arm(side);
            let limits = self.models[side].check_limits(&arm.theta);
            let joints = joints[side];
            tips[side] = joints[3];
            let error = tip_error[side];
            if error.is_nan() || error > self.tolerances.tracking {
                let tolerance = self.tolerances.tracking;
                self.push(
                    index,
                    t,
                    EventKind::TrackingLost {
                        side,
                        error,
                        tolerance,
                    },
                );
            }
            if let Err(e) = limits {
                let (joint, angle, min, max) = (e.joint, e.angle, e.min, e.max);
                self.push(
                    index,
                    t,
                    EventKind::JointLimit {
                        side,
                        joint,
                        angle,
                        min,
                        max,
                    },
                );
            }
            self.saturation(index, t, dt, side, plant);
            self.collisions(index, t, side, &joints, plant, phase);
        }
        // An object launched by an unstable step is no slip of the grip.
        if !self.runaway(index, t, plant) {
            self.grip(k, plant, tick, &tips);
        }
    }

    /// Whether an object moves faster than anything in the cell can move
    /// it, or is higher than any arm can lift it (by more than its own
    /// size), which only an unstable integration does.
    fn runaway(&mut self, index: usize, t: f64, plant: &Plant) -> bool {
        let limit = self.tolerances.runaway_speed;
        let reach = self
            .models
            .iter()
            .map(|m| m.base().y + m.lengths().iter().sum::<f64>())
            .fold(f64::NEG_INFINITY, f64::max);
        let away = (0..plant.object_count()).find_map(|o| {
            let body = plant.object(o)?;
            let speed = body.velocity.norm();
            let size = self.halves.get(o).map_or(0.0, |h| 2.0 * h.norm());
            let above = body.position.y - (reach + size);
            (speed.is_nan() || speed > limit || above > 0.0).then_some((o, speed, above))
        });
        let Some((o, speed, above)) = away else {
            return false;
        };
        let object = plant.object_name(o).unwrap_or("").to_string();
        let kind = EventKind::Runaway {
            object,
            speed,
            limit,
            above: above.max(0.0),
        };
        self.push(index, t, kind);
        true
    }

    fn saturation(&mut self, index: usize, t: f64, dt: f64, side: ArmSide, plant: &Plant) {
        // The limits as they are now (an actuator may have weakened).
        let limits = plant.torque_limits(side);
        let flags = plant.saturated(side);
        let applied = plant.applied_torques(side);
        for joint in LinkIndex::ALL {
            let link = LinkId::new(side, joint);
            let tolerance = self.tolerances.limit_cycle;
            let cycle = &mut self.cycles[link];
            if let Some(found) = cycle.look(t, applied[joint], flags[joint], tolerance) {
                let kind = EventKind::LimitCycle {
                    side,
                    joint,
                    duration: found.duration,
                    hits: found.hits,
                    limit: limits[joint],
                };
                self.push(index, t, kind);
            }
            // A hit of a cycle is the cycle's, not a warning of its own.
            let cycling = self.cycles[link].cycling();
            let before = self.saturated_for[link];
            if flags[joint] {
                self.saturated_for[link] += dt;
                let now = self.saturated_for[link];
                if before <= self.tolerances.saturation && now > self.tolerances.saturation {
                    let kind = EventKind::Saturated {
                        side,
                        joint,
                        duration: now,
                        limit: limits[joint],
                        failed: true,
                    };
                    self.push(index, t, kind);
                }
            } else {
                if before > 0.0 && before <= self.tolerances.saturation && !cycling {
                    let kind = EventKind::Saturated {
                        side,
                        joint,
                        duration: before,
                        limit: limits[joint],
                        failed: false,
                    };
                    self.push(index, t, kind);
                }
                self.saturated_for[link] = 0.0;
            }
        }
    }

    fn collisions(
        &mut self,
        index: usize,
        t: f64,
        side: ArmSide,
        joints: &[Vector2<f64>; 4],
        plant: &Plant,
        phase: &Phase,
    ) {
        // Conservative advancement: no point of the arm moves more than
        // Σ L_i·|θ̇_i| per second, nor a point of an object more than |v| +
        // r·|ω| (half again for what the velocities may gain within a tick);
        // while all that cannot close the clearance of the last look, no
        // link can be in anything.
        let omega = plant.arm(side).omega;
        let lengths = self.models[side].lengths();
        let mut speed: f64 = LinkIndex::ALL
            .iter()
            .map(|&i| lengths[i] * omega[i].abs())
            .sum();
        for (o, half) in self.halves.iter().enumerate() {
            if let Some(body) = plant.object(o) {
                speed += body.velocity.norm() + half.norm() * body.omega.abs();
            }
        }
        let moved = 1.5 * speed * self.plan.samples.dt;
        if self.clear_for[side] > moved {
            self.clear_for[side] -= moved;
            return;
        }
        let pad = self.robot.contact.pad_radius;
        let held = phase.object.map(|o| o.object);
        let mut clearance = LOOK;
        for link in LinkIndex::ALL {
            let (p, mut q) = link.ends(joints);
            if link == LinkIndex::LAST {
                // The pad at the tip touches things on purpose.
                let d = q - p;
                let len = d.norm();
                if len > 2.0 * pad {
                    q -= d * (2.0 * pad / len);
                }
            }
            let tolerance = self.tolerances.collision;
            let mut hit: Option<(String, f64)> = None;
            let mut seen = |name: &str, gap: f64| {
                clearance = clearance.min(gap);
                let depth = -gap;
                if depth > tolerance && hit.as_ref().is_none_or(|h| depth > h.1) {
                    hit = Some((name.to_string(), depth));
                }
            };
            for (name, f) in &self.fixtures {
                seen(name, gap_to_box(p, q, f.min, f.max));
            }
            for o in 0..plant.object_count() {
                let (Some(body), Some(name)) = (plant.object(o), plant.object_name(o)) else {
                    continue;
                };
                if held == Some(o) && link == LinkIndex::LAST {
                    continue;
                }
                let half = self.halves.get(o).copied().unwrap_or_default();
                let (s, c) = crate::model::sin_cos(body.angle);
                let local = |v: Vector2<f64>| {
                    let d = v - body.position;
                    Vector2::new(c * d.x + s * d.y, -s * d.x + c * d.y)
                };
                seen(name, gap_to_box(local(p), local(q), -half, half));
            }
            if let Some((obstacle, depth)) = hit {
                let kind = EventKind::Collision {
                    side,
                    link,
                    obstacle,
                    depth,
                };
                self.push(index, t, kind);
            }
        }
        // Skipped ticks could not reach past the tolerance.
        self.clear_for[side] = clearance + self.tolerances.collision - moved;
    }

    /// The held object at tick `k`: slipping, dropped, jammed, or a tip off
    /// it for too long.
    fn grip(&mut self, k: usize, plant: &Plant, tick: &Tick, tips: &[Vector2<f64>; 2]) {
        let s = &self.plan.samples;
        let (t, dt, index) = (s.time[k], s.dt, s.phase[k] as usize);
        let phase = &self.plan.phases[index];
        let Some(motion) = phase.object.filter(|_| phase.chain == Chain::Closed) else {
            self.hold = None;
            self.off_contact = [0.0; 2];
            return;
        };
        let object = motion.object;
        // The grip is made in `squeeze` and given up in `unsqueeze`; in an
        // insertion an object held back is a jam, not a slip.
        let inserting = match phase.kind {
            PhaseKind::Squeeze => return,
            PhaseKind::Unsqueeze => {
                self.hold = None;
                return;
            }
            PhaseKind::Insert => true,
            PhaseKind::Approach
            | PhaseKind::Close
            | PhaseKind::Lift
            | PhaseKind::Move
            | PhaseKind::Rotate
            | PhaseKind::Place
            | PhaseKind::Align
            | PhaseKind::Open
            | PhaseKind::Retreat
            | PhaseKind::Wait => false,
        };
        let name = || plant.object_name(object).unwrap_or("").to_string();
        let now = relative(plant, object, tips);
        match (self.hold, now) {
            (None, Some(r)) => self.hold = Some(r),
            (Some(r0), Some(r)) => {
                let slip = ((r.along - r0.along).powi(2) + (r.across - r0.across).powi(2)).sqrt();
                if !inserting && (slip.is_nan() || slip > self.tolerances.slip) {
                    let turn = r.turn() - r0.turn();
                    let tolerance = self.tolerances.slip;
                    let kind = EventKind::Slipped {
                        object: name(),
                        slip,
                        turn,
                        tolerance,
                    };
                    self.push(index, t, kind);
                }
            }
            _ => {}
        }
        let mut lost = 0;
        for side in ArmSide::BOTH {
            if tick.sensed[side].object == Some(object) {
                self.off_contact[side] = 0.0;
            } else {
                self.off_contact[side] += dt;
                if self.off_contact[side] > self.tolerances.contact_loss {
                    lost += 1;
                }
            }
        }
        // Where the plan has the object now, as it keeps it.
        let planned = s.objects.get(object).and_then(|poses| poses.get(k));
        if let (Some(pose), Some(body)) = (planned, plant.object(object)) {
            let below = pose[1] - body.position.y;
            if lost == 2 && below > 0.01 {
                self.push(
                    index,
                    t,
                    EventKind::Dropped {
                        object: name(),
                        below,
                    },
                );
                return;
            }
            if inserting {
                let behind = (Vector2::new(pose[0], pose[1]) - body.position).norm();
                if behind > self.tolerances.jam {
                    let force = tick.squeeze;
                    self.push(
                        index,
                        t,
                        EventKind::Jammed {
                            object: name(),
                            behind,
                            force,
                        },
                    );
                }
            }
        }
        for side in ArmSide::BOTH {
            if self.off_contact[side] > self.tolerances.contact_loss
                && self.off_contact[side] - dt <= self.tolerances.contact_loss
            {
                let duration = self.off_contact[side];
                let kind = EventKind::ContactLost {
                    side,
                    object: name(),
                    duration,
                };
                self.push(index, t, kind);
            }
        }
    }
}
