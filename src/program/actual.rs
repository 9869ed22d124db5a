//! How the simulated plant really is, where it differs from what the script
//! believes: `sim { actual crate.mass 1.5 kg }` in a script, `--set
//! crate.mass=1.5kg` on the command line (also a part made off size,
//! `actual peg.width 5.1 cm`). The planner and the controllers never see
//! these; only the plant a run drives does.
//!
//! [`RealPlant::resolve`] is the one place where the two are combined: the
//! script's lines first, then the command line's in order, a later value of
//! a setting replacing the earlier one (never compounding it). The names,
//! units and bounds of the settings are the language's
//! (`lang::actual::PLANT`).

use super::{FixtureId, FixtureShape, ObjectId, Program};
use crate::robot::{ArmSide, LinkId, Robot};
use crate::span::Span;

/// One property of the real plant that can differ from the believed one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Setting {
    /// An object's mass, kg.
    ObjectMass { object: ObjectId },
    /// The tip–object friction coefficient of an object.
    ObjectFriction { object: ObjectId },
    /// An object's width (along its own x axis), m: a part made off size.
    ObjectWidth { object: ObjectId },
    /// A hole's opening, m: a socket made off size.
    HoleWidth { fixture: FixtureId },
    /// A link's mass, kg; its inertia scales with it. It is the link's
    /// mass whatever [`Setting::LinkMassScale`] says.
    LinkMass { link: LinkId },
    /// Every link's mass and inertia times a factor, except a link whose
    /// own mass is given.
    LinkMassScale,
}

/// What a setting belongs to: the first part of its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Owner {
    Object(ObjectId),
    Fixture(FixtureId),
    Arm(ArmSide),
    /// Every link of both arms.
    Links,
}

impl Owner {
    /// The first part of a setting's name, as a script writes it.
    pub fn name(self, program: &Program) -> &str {
        match self {
            Owner::Object(i) => program.objects.get(i).map_or("?", |o| o.name.as_str()),
            Owner::Fixture(i) => program.fixtures.get(i).map_or("?", |f| f.name.as_str()),
            Owner::Arm(side) => side.name(),
            Owner::Links => "links",
        }
    }
}

impl Setting {
    pub fn owner(self) -> Owner {
        match self {
            Setting::ObjectMass { object }
            | Setting::ObjectFriction { object }
            | Setting::ObjectWidth { object } => Owner::Object(object),
            Setting::HoleWidth { fixture } => Owner::Fixture(fixture),
            Setting::LinkMass { link } => Owner::Arm(link.arm),
            Setting::LinkMassScale => Owner::Links,
        }
    }

    /// What the script (and the planner and the controllers with it)
    /// believes, in SI units; `None` for a friction the object does not
    /// declare (each grasp then has its own).
    pub fn believed(self, program: &Program, robot: &Robot) -> Option<f64> {
        match self {
            Setting::ObjectMass { object } => program.objects.get(object).map(|o| o.mass),
            Setting::ObjectFriction { object } => program.objects.get(object)?.friction,
            Setting::ObjectWidth { object } => program.objects.get(object).map(|o| o.width),
            Setting::HoleWidth { fixture } => match program.fixtures.get(fixture)?.shape {
                FixtureShape::Hole { width, .. } => Some(width),
                FixtureShape::Box { .. } => None,
            },
            Setting::LinkMass { link } => Some(robot.arm(link.arm).links[link.index].mass),
            Setting::LinkMassScale => Some(1.0),
        }
    }
}

/// One value a script line or a `--set` gives a setting, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actual {
    pub setting: Setting,
    pub value: f64,
}

/// Where a value of the real plant was given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// A script's `actual` line: the span of the line.
    Script(Span),
    /// The command's `--set` of this index (0-based, in the order given).
    CommandLine(usize),
}

/// A value with where it was given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Given {
    pub actual: Actual,
    pub origin: Origin,
}

/// The real plant: at most one value for each setting, with where it came
/// from. Settings without a value are as the script believes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RealPlant {
    given: Vec<Given>,
}

/// A setting whose value makes the real plant differ from the believed one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Difference {
    pub given: Given,
    /// What the script believes (see [`Setting::believed`]).
    pub believed: Option<f64>,
}

impl RealPlant {
    /// The real plant of `given` in the order given (a script's lines, then
    /// `--set` in order): a later value of a setting replaces the earlier
    /// one, and keeps its place in the list.
    pub fn resolve<'a>(given: impl IntoIterator<Item = &'a Given>) -> RealPlant {
        let mut out: Vec<Given> = Vec::new();
        for g in given {
            match out
                .iter_mut()
                .find(|o| o.actual.setting == g.actual.setting)
            {
                Some(earlier) => *earlier = *g,
                None => out.push(*g),
            }
        }
        RealPlant { given: out }
    }

    /// The real plant as the script alone says it is.
    pub fn of_script(program: &Program) -> RealPlant {
        RealPlant::resolve(&program.actual)
    }

    /// Each setting that has a value, once.
    pub fn given(&self) -> &[Given] {
        &self.given
    }

    /// The value of `setting`, if it has one.
    pub fn value(&self, setting: Setting) -> Option<f64> {
        self.given
            .iter()
            .find(|g| g.actual.setting == setting)
            .map(|g| g.actual.value)
    }

    /// The real mass of `link`, whose robot file says `believed`: the
    /// link's own value if it has one, else `believed` times the scale on
    /// every link.
    pub fn link_mass(&self, link: LinkId, believed: f64) -> f64 {
        match self.value(Setting::LinkMass { link }) {
            Some(mass) => mass,
            None => match self.value(Setting::LinkMassScale) {
                Some(scale) => believed * scale,
                None => believed,
            },
        }
    }

    /// The settings whose value changes the plant from what the script
    /// believes, in the order of [`RealPlant::given`]. A link's own mass
    /// counts when it differs from the robot file's or from what the scale
    /// would make it (it keeps that link from the scale).
    pub fn differences(&self, program: &Program, robot: &Robot) -> Vec<Difference> {
        let scale = self.value(Setting::LinkMassScale).unwrap_or(1.0);
        self.given
            .iter()
            .filter_map(|g| {
                let believed = g.actual.setting.believed(program, robot);
                let without = match g.actual.setting {
                    Setting::LinkMass { .. } => believed.map(|b| b * scale),
                    _ => believed,
                };
                let value = Some(g.actual.value);
                (believed != value || without != value).then_some(Difference {
                    given: *g,
                    believed,
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::LinkIndex;

    fn given(setting: Setting, value: f64, origin: Origin) -> Given {
        Given {
            actual: Actual { setting, value },
            origin,
        }
    }

    const SCALE: Setting = Setting::LinkMassScale;
    const fn link(arm: ArmSide, index: LinkIndex) -> LinkId {
        LinkId::new(arm, index)
    }
    const LEFT_2: Setting = Setting::LinkMass {
        link: link(ArmSide::Left, LinkIndex::SECOND),
    };

    #[test]
    fn a_later_value_replaces_an_earlier_one_and_never_compounds() {
        let script = given(SCALE, 2.0, Origin::Script(Span::new(4, 30)));
        let undo = given(SCALE, 1.0, Origin::CommandLine(0));
        let real = RealPlant::resolve(&[script, undo]);
        assert_eq!(real.value(SCALE), Some(1.0));
        assert_eq!(real.given(), &[undo]);
        let right_1 = link(ArmSide::Right, LinkIndex::FIRST);
        assert_eq!(real.link_mass(right_1, 3.6), 3.6);
        // Two values on the command line: the last one counts.
        let a = given(SCALE, 1.3, Origin::CommandLine(0));
        let b = given(SCALE, 0.8, Origin::CommandLine(1));
        let real = RealPlant::resolve(&[script, a, b]);
        assert_eq!(real.value(SCALE), Some(0.8));
        assert_eq!(real.given()[0].origin, Origin::CommandLine(1));
    }

    #[test]
    fn a_links_own_mass_is_its_mass_whatever_the_scale_and_in_any_order() {
        let own = given(LEFT_2, 3.6, Origin::CommandLine(0));
        let scale = given(SCALE, 2.0, Origin::CommandLine(1));
        for real in [
            RealPlant::resolve(&[own, scale]),
            RealPlant::resolve(&[scale, own]),
        ] {
            let mass = |arm, index, believed| real.link_mass(link(arm, index), believed);
            assert_eq!(mass(ArmSide::Left, LinkIndex::SECOND, 3.0), 3.6);
            assert_eq!(mass(ArmSide::Left, LinkIndex::FIRST, 4.0), 8.0);
            assert_eq!(mass(ArmSide::Right, LinkIndex::SECOND, 3.2), 6.4);
        }
    }
}
