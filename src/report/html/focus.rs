//! Where a page opens and what its replay marks: a failed run at the
//! instant it failed; an infeasible plan at its first error's instant, with
//! the links and the obstacle the finding names drawn red and its message
//! beside the replay.

use serde::Serialize;

use crate::plan::error::{Body, Obstacle, PlanError};
use crate::report::finding::{Error, Finding};
use crate::robot::{ArmSide, LinkId, LinkIndex};

/// What the replay opens at and marks.
#[derive(Debug, Default, Serialize, PartialEq)]
pub struct Focus {
    /// The instant to open at, s.
    pub time: f64,
    /// The finding's code and message, shown beside the replay.
    pub message: Option<String>,
    /// The links to draw red, as (arm, link) with 0 the left arm and 0
    /// the first link.
    pub links: Vec<(usize, usize)>,
    /// The fixtures (by their index in the script) and the objects to
    /// outline red.
    pub fixtures: Vec<usize>,
    pub objects: Vec<usize>,
}

fn link(l: LinkId) -> (usize, usize) {
    (l.arm as usize, l.index.position())
}

fn arm(side: ArmSide) -> Vec<(usize, usize)> {
    LinkIndex::ALL
        .into_iter()
        .map(|i| link(LinkId::new(side, i)))
        .collect()
}

impl Focus {
    /// A run that failed at `time` s.
    pub fn at(time: f64) -> Focus {
        Focus {
            time,
            ..Focus::default()
        }
    }

    /// The focus of a plan's finding, if it happens at an instant.
    pub fn of_plan_error(e: &PlanError) -> Option<Focus> {
        let mut f = Focus::default();
        match *e {
            PlanError::Collision {
                body,
                obstacle,
                time,
                ..
            } => {
                f.time = time;
                match body {
                    Body::Link(l) => f.links.push(link(l)),
                    Body::Pad(side) => f.links.push(link(LinkId::new(side, LinkIndex::LAST))),
                    Body::Object(o) => f.objects.push(o),
                }
                match obstacle {
                    Obstacle::Fixture(i) => f.fixtures.push(i),
                    Obstacle::Object(o) => f.objects.push(o),
                    Obstacle::Link(l) => f.links.push(link(l)),
                }
            }
            PlanError::JointLimit {
                arm: side,
                joint,
                time,
                ..
            }
            | PlanError::TorqueLimit {
                arm: side,
                joint,
                time,
                ..
            } => {
                f.time = time;
                f.links.push(link(LinkId::new(side, joint)));
            }
            PlanError::Unreachable {
                arm: side, time, ..
            }
            | PlanError::NearSingular {
                arm: side, time, ..
            }
            | PlanError::TipTooFast {
                arm: side, time, ..
            }
            | PlanError::GripSlips {
                arm: side, time, ..
            }
            | PlanError::NotFinite {
                arm: side, time, ..
            } => {
                f.time = time;
                f.links = arm(side);
            }
            _ => return None,
        }
        Some(f)
    }

    /// The first (in time) of `findings`' errors that happens at an
    /// instant, with its message.
    pub fn of_findings(findings: &[Finding]) -> Option<Focus> {
        findings
            .iter()
            .filter(|f| f.is_error())
            .filter_map(|f| match &f.error {
                Error::Plan(e) => Focus::of_plan_error(e).map(|mut focus| {
                    focus.message = Some(format!(
                        "{}: {}",
                        f.error.code(),
                        crate::report::present::describe(&f.error).message
                    ));
                    focus
                }),
                _ => None,
            })
            .min_by(|a, b| a.time.total_cmp(&b.time))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_collision_marks_its_body_and_its_obstacle_at_its_deepest() {
        let e = PlanError::Collision {
            body: Body::Pad(ArmSide::Right),
            obstacle: Obstacle::Fixture(2),
            body_name: String::new(),
            obstacle_name: String::new(),
            rise: 0.01,
            start: 1.0,
            time: 1.5,
            depth: 0.004,
        };
        let f = Focus::of_plan_error(&e).unwrap();
        assert_eq!(f.time, 1.5);
        assert_eq!(f.links, [(1, 2)]);
        assert_eq!(f.fixtures, [2]);
        assert!(f.objects.is_empty());
        let limit = PlanError::TorqueLimit {
            arm: ArmSide::Left,
            joint: LinkIndex::SECOND,
            time: 0.25,
            torque: 9.0,
            limit: 8.0,
        };
        assert_eq!(Focus::of_plan_error(&limit).unwrap().links, [(0, 1)]);
    }
}
