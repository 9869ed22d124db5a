//! What a script declares it does not know of the real plant, `uncertainty
//! { crate.mass 0.25 kg to 3 kg ... }`: a box of closed ranges, one per
//! setting of the real plant (the names of `sim { actual }`), and
//! `links.mass`, a factor drawn for each link on its own. The planner
//! bounds the interaction over the whole box ([`Uncertainty::extremes`]);
//! a Monte Carlo run draws plants from it ([`Uncertainty::sample`]), each
//! handed to the run as `--set` values are. Without a block a script has
//! [`Uncertainty::default_set`].

use super::Program;
use super::actual::{Actual, Given, Origin, RealPlant, Setting};
use super::random::Rng;
use crate::robot::{LinkId, Links, Robot};
use crate::span::Span;

/// What one range is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Parameter {
    /// A setting of the real plant, one value for the whole plant (in SI
    /// units; a time for `sensor.force.dropout`).
    Setting(Setting),
    /// `links.mass`: every link's mass and inertia times a factor of its
    /// own, the six drawn independently, times the robot file's.
    EachLinkMass,
}

/// One closed range `lo ≤ v ≤ hi` of the set, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub parameter: Parameter,
    pub lo: f64,
    pub hi: f64,
    /// `at T` after the range, s: a step setting (a disturbance, a torque
    /// limit share) takes its value from T on in every plant of the set.
    /// `None`: from the start.
    pub at: Option<f64>,
    /// The line of the block (`Span::default()` in the default set).
    pub span: Span,
}

/// Where a set comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Declared {
    /// The script's `uncertainty` block, at this span.
    Script(Span),
    /// No block: [`Uncertainty::default_set`].
    Default,
}

/// The set of real plants a script declares (or the default set).
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    /// In the order written; at most one range per parameter.
    pub ranges: Vec<Range>,
    pub declared: Declared,
}

/// A closed interval, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    pub fn point(v: f64) -> Interval {
        Interval { lo: v, hi: v }
    }

    /// Whether `v` lies in the interval, to a part in 10⁹ of its ends (a
    /// value written in other units, `1500 g` for `1.5 kg`, may differ in
    /// its last bits).
    pub fn contains(&self, v: f64) -> bool {
        let tolerance = 1e-9 * (self.lo.abs() + self.hi.abs()) + f64::MIN_POSITIVE;
        v >= self.lo - tolerance && v <= self.hi + tolerance
    }

    fn times(self, other: Interval) -> Interval {
        // Factors are positive (the language bounds them).
        Interval {
            lo: self.lo * other.lo,
            hi: self.hi * other.hi,
        }
    }
}

/// One setting's extremes over the set, in SI units: the box's corners are
/// every choice of `lo` or `hi` for each extreme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extreme {
    /// A link's mass is given as [`Setting::LinkMass`] for each of the six
    /// links (in kg), whatever ranges make it.
    pub setting: Setting,
    pub lo: f64,
    pub hi: f64,
    /// What the script believes ([`Setting::believed`]).
    pub nominal: Option<f64>,
    /// The time of a step, s.
    pub at: Option<f64>,
}

/// A value of the real plant outside the declared set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outside {
    /// The value that puts the plant outside the set, and where it was
    /// given.
    pub given: Given,
    /// The setting that is out: [`Setting::LinkMass`] of the link whose
    /// mass is out, for a link's own mass or the scale.
    pub setting: Setting,
    /// Its real value (a link's mass in kg).
    pub value: f64,
    /// The set's interval of it; `None` when the set holds no number of it
    /// (a force sensor that never stops).
    pub interval: Option<Interval>,
}

fn file_mass(robot: &Robot, link: LinkId) -> f64 {
    robot.arm(link.arm).links[link.index].mass
}

impl Range {
    /// Whether the range makes a link's mass.
    fn of_links(&self) -> bool {
        matches!(
            self.parameter,
            Parameter::EachLinkMass
                | Parameter::Setting(Setting::LinkMassScale | Setting::LinkMass { .. })
        )
    }

    fn interval(&self) -> Interval {
        Interval {
            lo: self.lo,
            hi: self.hi,
        }
    }
}

impl Uncertainty {
    /// The factor range of the default set on each link's mass: the ±50 %
    /// that `controller vss { margin 0.5 }` has always been meant to cover.
    pub const DEFAULT_LINK_MASS: (f64, f64) = (0.5, 1.5);

    /// The set of a script without an `uncertainty` block: every link's
    /// mass (and inertia) independently within ±50 % of the robot file's,
    /// everything else as the script believes.
    pub fn default_set() -> Uncertainty {
        let (lo, hi) = Uncertainty::DEFAULT_LINK_MASS;
        Uncertainty {
            ranges: vec![Range {
                parameter: Parameter::EachLinkMass,
                lo,
                hi,
                at: None,
                span: Span::default(),
            }],
            declared: Declared::Default,
        }
    }

    pub fn is_default(&self) -> bool {
        self.declared == Declared::Default
    }

    /// The range of `parameter`, if the set has one.
    pub fn range(&self, parameter: Parameter) -> Option<&Range> {
        self.ranges.iter().find(|r| r.parameter == parameter)
    }

    /// The factor on `link`'s mass over the set: its
    /// own range over the robot file's mass (`left.m2 2 kg to 4 kg`), else
    /// the product of `links.mass` and `links.mass_scale` (each 1 when not
    /// given), as a link's own mass wins over the scale in the real plant.
    pub fn link_factor(&self, link: LinkId, robot: &Robot) -> Interval {
        let one = Interval::point(1.0);
        if let Some(own) = self.range(Parameter::Setting(Setting::LinkMass { link })) {
            let m = file_mass(robot, link);
            return Interval {
                lo: own.lo / m,
                hi: own.hi / m,
            };
        }
        let each = self
            .range(Parameter::EachLinkMass)
            .map_or(one, Range::interval);
        let scale = self
            .range(Parameter::Setting(Setting::LinkMassScale))
            .map_or(one, Range::interval);
        each.times(scale)
    }

    /// The interval of `setting` over the set, in SI units (a link's mass
    /// in kg): its range if the set has one, else what the script
    /// believes; `None` when the script believes no number and the set has
    /// no range.
    pub fn interval(&self, setting: Setting, program: &Program, robot: &Robot) -> Option<Interval> {
        if let Setting::LinkMass { link } = setting {
            let f = self.link_factor(link, robot);
            let m = file_mass(robot, link);
            return Some(Interval {
                lo: f.lo * m,
                hi: f.hi * m,
            });
        }
        match self.range(Parameter::Setting(setting)) {
            Some(r) => Some(r.interval()),
            None => setting.believed(program, robot).map(Interval::point),
        }
    }

    /// Each setting the set varies, with its extremes: the six links'
    /// masses when any range makes a link's mass, then every other range,
    /// in the order written. Every plant of the set lies in the box of
    /// these extremes (the box of a common scale and per-link factors is
    /// a little larger than the set, never smaller).
    pub fn extremes(&self, program: &Program, robot: &Robot) -> Vec<Extreme> {
        let mut out = Vec::new();
        if self.ranges.iter().any(Range::of_links) {
            for link in LinkId::ALL {
                let setting = Setting::LinkMass { link };
                let f = self.link_factor(link, robot);
                let m = file_mass(robot, link);
                out.push(Extreme {
                    setting,
                    lo: f.lo * m,
                    hi: f.hi * m,
                    nominal: Some(m),
                    at: None,
                });
            }
        }
        for r in self.ranges.iter().filter(|r| !r.of_links()) {
            if let Parameter::Setting(setting) = r.parameter {
                out.push(Extreme {
                    setting,
                    lo: r.lo,
                    hi: r.hi,
                    nominal: setting.believed(program, robot),
                    at: r.at,
                });
            }
        }
        out
    }

    /// Plant `index` of the Monte Carlo draw of `seed`: every range drawn
    /// uniformly and independently, in the order written (`links.mass` as
    /// six draws, left 1–3 then right 1–3), from a generator made from
    /// (`seed`, `index`) alone, so that a plant is the same whichever
    /// other plants are drawn, in whatever order, on however many threads.
    /// The plant is given as `--set` values are (origin
    /// [`Origin::Sample`]): each setting once; with `links.mass`, the six
    /// links' masses in kg (times the drawn scale, when `links.mass_scale`
    /// has a range too), at the place of the first range that makes a
    /// link's mass.
    pub fn sample(&self, seed: u64, index: u64, robot: &Robot) -> Vec<Given> {
        let mut rng = Rng::stream(seed, index);
        let origin = Origin::Sample(index);
        let given = |setting, value, at| Given {
            actual: Actual { setting, value, at },
            origin,
        };
        let mut out = Vec::new();
        let mut links_at = None;
        let mut each: Option<Links<f64>> = None;
        let mut scale = None;
        let mut own: Vec<(LinkId, f64)> = Vec::new();
        for r in &self.ranges {
            if r.of_links() && links_at.is_none() {
                links_at = Some(out.len());
            }
            match r.parameter {
                Parameter::EachLinkMass => {
                    each = Some(Links::from_fn(|_| rng.between(r.lo, r.hi)));
                }
                Parameter::Setting(Setting::LinkMassScale) => {
                    scale = Some(rng.between(r.lo, r.hi));
                }
                Parameter::Setting(Setting::LinkMass { link }) => {
                    own.push((link, rng.between(r.lo, r.hi)));
                }
                Parameter::Setting(setting) => {
                    out.push(given(setting, rng.between(r.lo, r.hi), r.at));
                }
            }
        }
        let mut links = Vec::new();
        match each {
            Some(factors) => {
                for link in LinkId::ALL {
                    let mass = match own.iter().find(|(l, _)| *l == link) {
                        Some(&(_, mass)) => mass,
                        None => file_mass(robot, link) * factors[link] * scale.unwrap_or(1.0),
                    };
                    links.push(given(Setting::LinkMass { link }, mass, None));
                }
            }
            None => {
                if let Some(scale) = scale {
                    links.push(given(Setting::LinkMassScale, scale, None));
                }
                for (link, mass) in own {
                    links.push(given(Setting::LinkMass { link }, mass, None));
                }
            }
        }
        let at = links_at.unwrap_or(out.len());
        out.splice(at..at, links);
        out
    }

    /// The values of `real` that lie outside the set: a link whose mass is
    /// out of its factor's range (reported at the value that made it: the
    /// link's own mass, else the scale; once per value), and every other
    /// setting out of its interval. A setting the set has no range for is
    /// out whenever it differs from what the script believes.
    pub fn outside(&self, real: &RealPlant, program: &Program, robot: &Robot) -> Vec<Outside> {
        let mut out: Vec<Outside> = Vec::new();
        for link in LinkId::ALL {
            let m = file_mass(robot, link);
            let own = Setting::LinkMass { link };
            let Some(given) = real
                .given()
                .iter()
                .find(|g| g.actual.setting == own)
                .or_else(|| {
                    let scale = Setting::LinkMassScale;
                    real.given().iter().find(|g| g.actual.setting == scale)
                })
            else {
                continue;
            };
            let mass = real.link_mass(link, m);
            let interval = self.interval(own, program, robot);
            let inside = interval.is_some_and(|i| i.contains(mass));
            if !inside && !out.iter().any(|o| o.given == *given) {
                out.push(Outside {
                    given: *given,
                    setting: own,
                    value: mass,
                    interval,
                });
            }
        }
        for g in real.given() {
            let setting = g.actual.setting;
            if matches!(setting, Setting::LinkMass { .. } | Setting::LinkMassScale) {
                continue;
            }
            let interval = self.interval(setting, program, robot);
            if !interval.is_some_and(|i| i.contains(g.actual.value)) {
                out.push(Outside {
                    given: *g,
                    setting,
                    value: g.actual.value,
                    interval,
                });
            }
        }
        out.sort_by_key(|o| {
            real.given()
                .iter()
                .position(|g| *g == o.given)
                .unwrap_or(usize::MAX)
        });
        out
    }

    /// The set with every range's half-width scaled by `factor` about the
    /// nominal point (what the script believes; 1 for a factor on the
    /// link masses): `lo' = n + factor·(lo − n)`, the same for `hi`. A
    /// range of a setting the script believes no number of is kept. For
    /// the planner's search for the largest set that fits the torque
    /// limits.
    pub fn scaled(&self, factor: f64, program: &Program, robot: &Robot) -> Uncertainty {
        let ranges = self
            .ranges
            .iter()
            .map(|r| {
                let nominal = match r.parameter {
                    Parameter::EachLinkMass => Some(1.0),
                    Parameter::Setting(s) => s.believed(program, robot),
                };
                match nominal {
                    Some(n) => Range {
                        lo: n + factor * (r.lo - n),
                        hi: n + factor * (r.hi - n),
                        ..*r
                    },
                    None => *r,
                }
            })
            .collect();
        Uncertainty {
            ranges,
            declared: self.declared,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::program::{Object, Pose, Settings};
    use crate::robot::{ArmSide, LinkIndex};

    fn program() -> Program {
        let mut settings = Settings::blank();
        settings.force.noise = 0.0;
        settings.force.rate = 1000.0;
        Program {
            robot: None,
            objects: vec![Object {
                name: "crate".into(),
                span: Span::default(),
                width: 0.08,
                height: 0.12,
                mass: 0.5,
                friction: None,
                pose: Pose::new(0.2, -0.7, 0.0),
                at_span: Span::default(),
            }],
            fixtures: Vec::new(),
            settings,
            actual: Vec::new(),
            uncertainty: Uncertainty::default_set(),
            controller: None,
            tasks: Vec::new(),
        }
    }

    fn range(parameter: Parameter, lo: f64, hi: f64) -> Range {
        Range {
            parameter,
            lo,
            hi,
            at: None,
            span: Span::default(),
        }
    }

    const CRATE_MASS: Setting = Setting::ObjectMass { object: 0 };
    const DISTURBANCE: Setting = Setting::JointDisturbance {
        joint: LinkId::new(ArmSide::Right, LinkIndex::LAST),
    };

    /// The block, and a disturbance that steps at 2 s.
    fn declared() -> Uncertainty {
        let mut step = range(Parameter::Setting(DISTURBANCE), -1.0, 1.0);
        step.at = Some(2.0);
        Uncertainty {
            ranges: vec![
                range(Parameter::EachLinkMass, 0.4, 1.6),
                range(Parameter::Setting(CRATE_MASS), 0.25, 3.0),
                range(Parameter::Setting(Setting::ForceNoise), 0.0, 0.5),
                step,
            ],
            declared: Declared::Script(Span::new(1, 2)),
        }
    }

    #[test]
    fn a_plant_depends_on_its_seed_and_index_alone() {
        let set = declared();
        let robot = Robot::dual_planar();
        let forward: Vec<Vec<Given>> = (0..20).map(|i| set.sample(7, i, &robot)).collect();
        let backward: Vec<Vec<Given>> = (0..20).rev().map(|i| set.sample(7, i, &robot)).collect();
        for (i, plant) in forward.iter().enumerate() {
            assert_eq!(*plant, backward[19 - i], "plant {i}");
            assert_eq!(plant[0].origin, Origin::Sample(i as u64));
        }
        // Another index or another seed draws other values.
        let values = |p: &[Given]| p.iter().map(|g| g.actual.value).collect::<Vec<f64>>();
        assert_ne!(values(&forward[0]), values(&forward[1]));
        assert_ne!(values(&set.sample(8, 0, &robot)), values(&forward[0]));
        // Six link masses, then the other settings, in the order written.
        let settings: Vec<Setting> = forward[0].iter().map(|g| g.actual.setting).collect();
        let mut expected: Vec<Setting> = LinkId::ALL
            .iter()
            .map(|&link| Setting::LinkMass { link })
            .collect();
        expected.extend([CRATE_MASS, Setting::ForceNoise, DISTURBANCE]);
        assert_eq!(settings, expected);
        let step = forward[0].last().expect("a step");
        assert_eq!(step.actual.at, Some(2.0));
    }

    #[test]
    fn every_draw_lies_in_its_range_and_the_draws_are_uniform_and_independent() {
        let set = declared();
        let robot = Robot::dual_planar();
        let n = 4000;
        let mut crate_masses = Vec::new();
        let mut first_links = Vec::new();
        for i in 0..n {
            let plant = set.sample(1, i, &robot);
            for g in &plant {
                let v = g.actual.value;
                let interval = set
                    .interval(g.actual.setting, &program(), &robot)
                    .expect("an interval");
                assert!(interval.contains(v), "{g:?} outside {interval:?}");
            }
            first_links.push(plant[0].actual.value / 4.0);
            crate_masses.push(plant[6].actual.value);
        }
        let mean = |xs: &[f64]| xs.iter().sum::<f64>() / xs.len() as f64;
        let (mc, ml) = (mean(&crate_masses), mean(&first_links));
        // Uniform: the mean of U(a, b) is (a + b)/2, its standard error
        // (b − a)/√(12 n).
        let se = |a: f64, b: f64| (b - a) / (12.0 * n as f64).sqrt();
        assert!((mc - 1.625).abs() < 4.0 * se(0.25, 3.0), "{mc}");
        assert!((ml - 1.0).abs() < 4.0 * se(0.4, 1.6), "{ml}");
        // Independent: their correlation is within 4/√n of 0.
        let cov = crate_masses
            .iter()
            .zip(&first_links)
            .map(|(a, b)| (a - mc) * (b - ml))
            .sum::<f64>()
            / n as f64;
        let sd = |xs: &[f64], m: f64| {
            (xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n as f64).sqrt()
        };
        let r = cov / (sd(&crate_masses, mc) * sd(&first_links, ml));
        assert!(r.abs() < 4.0 / (n as f64).sqrt(), "{r}");
    }

    #[test]
    fn the_default_set_is_each_link_within_half_its_mass_and_nothing_else() {
        let set = Uncertainty::default_set();
        let robot = Robot::dual_planar();
        assert!(set.is_default());
        assert_eq!(set.ranges.len(), 1);
        for link in LinkId::ALL {
            assert_eq!(set.link_factor(link, &robot), Interval { lo: 0.5, hi: 1.5 });
        }
        let extremes = set.extremes(&program(), &robot);
        assert_eq!(extremes.len(), 6);
        assert_eq!((extremes[0].lo, extremes[0].hi), (2.0, 6.0));
        assert_eq!(extremes[0].nominal, Some(4.0));
        // Everything else is as the script believes.
        let p = program();
        assert_eq!(
            set.interval(CRATE_MASS, &p, &robot),
            Some(Interval::point(0.5))
        );
        assert_eq!(set.interval(Setting::ForceDropout, &p, &robot), None);
        let plant = set.sample(0, 0, &robot);
        assert_eq!(plant.len(), 6);
    }

    #[test]
    fn a_links_own_range_wins_over_the_factors_which_compose() {
        let left_2 = Setting::LinkMass {
            link: LinkId::new(ArmSide::Left, LinkIndex::SECOND),
        };
        let set = Uncertainty {
            ranges: vec![
                range(Parameter::Setting(Setting::LinkMassScale), 0.5, 2.0),
                range(Parameter::EachLinkMass, 0.8, 1.2),
                range(Parameter::Setting(left_2), 2.0, 4.0),
            ],
            declared: Declared::Default,
        };
        let robot = Robot::dual_planar();
        let f = set.link_factor(LinkId::new(ArmSide::Right, LinkIndex::FIRST), &robot);
        assert!(
            (f.lo - 0.4).abs() < 1e-15 && (f.hi - 2.4).abs() < 1e-15,
            "{f:?}"
        );
        // Left link 2 is 3 kg in the robot file.
        let own = set.link_factor(LinkId::new(ArmSide::Left, LinkIndex::SECOND), &robot);
        assert_eq!((own.lo, own.hi), (2.0 / 3.0, 4.0 / 3.0));
        for i in 0..200 {
            let plant = set.sample(3, i, &robot);
            assert_eq!(plant.len(), 6, "{plant:?}");
            let left = plant
                .iter()
                .find(|g| g.actual.setting == left_2)
                .expect("left.m2");
            assert!((2.0..=4.0).contains(&left.actual.value));
        }
        // Without `links.mass`, the scale and the own mass are given as
        // they are.
        let set = Uncertainty {
            ranges: vec![
                range(Parameter::Setting(left_2), 2.0, 4.0),
                range(Parameter::Setting(Setting::LinkMassScale), 0.5, 2.0),
            ],
            declared: Declared::Default,
        };
        let plant: Vec<Setting> = set
            .sample(3, 0, &robot)
            .iter()
            .map(|g| g.actual.setting)
            .collect();
        assert_eq!(plant, [Setting::LinkMassScale, left_2]);
    }

    #[test]
    fn a_real_plant_outside_the_set_is_found_at_the_value_that_puts_it_there() {
        let set = declared();
        let robot = Robot::dual_planar();
        let given = |setting, value, i| Given {
            actual: Actual {
                setting,
                value,
                at: None,
            },
            origin: Origin::CommandLine(i),
        };
        let inside = [
            given(CRATE_MASS, 3.0, 0),
            given(Setting::LinkMassScale, 1.6, 1),
        ];
        let real = RealPlant::resolve(&inside);
        assert_eq!(set.outside(&real, &program(), &robot), vec![]);
        // A scale of 1.7 puts all six links out: one finding, at the scale.
        let out = [
            given(Setting::LinkMassScale, 1.7, 0),
            given(CRATE_MASS, 3.5, 1),
            given(Setting::ForceDropout, 4.0, 2),
        ];
        let real = RealPlant::resolve(&out);
        let found = set.outside(&real, &program(), &robot);
        let at: Vec<Origin> = found.iter().map(|o| o.given.origin).collect();
        assert_eq!(at, [0, 1, 2].map(Origin::CommandLine));
        assert!((found[0].value - 4.0 * 1.7).abs() < 1e-12);
        assert_eq!(found[2].interval, None);
    }

    #[test]
    fn a_scaled_set_shrinks_toward_what_the_script_believes() {
        let set = declared();
        let robot = Robot::dual_planar();
        let p = program();
        let none = set.scaled(0.0, &p, &robot);
        assert_eq!((none.ranges[0].lo, none.ranges[0].hi), (1.0, 1.0));
        assert_eq!((none.ranges[1].lo, none.ranges[1].hi), (0.5, 0.5));
        let half = set.scaled(0.5, &p, &robot);
        let (lo, hi) = (half.ranges[0].lo, half.ranges[0].hi);
        assert!(
            (lo - 0.7).abs() < 1e-15 && (hi - 1.3).abs() < 1e-15,
            "{lo} {hi}"
        );
        assert_eq!(set.scaled(1.0, &p, &robot), set);
    }
}
