//! Robot files: the shipped file is the built-in robot, and bad files get
//! diagnostics that point at the offending value.

use duet::robot::{ArmSide, JointLimits, Robot, RobotFileError};

const SHIPPED: &str = include_str!("../robots/dual_planar.toml");

fn parse(src: &str) -> Result<Robot, RobotFileError> {
    duet::model::robot_from_toml(src, "test.toml")
}

fn invalid(src: &str) -> RobotFileError {
    match parse(src) {
        Ok(_) => panic!("the robot file should have been rejected"),
        Err(e) => e,
    }
}

/// The shipped file with one line replaced.
fn edited(from: &str, to: &str) -> String {
    assert!(SHIPPED.contains(from), "{from} not in the shipped file");
    SHIPPED.replacen(from, to, 1)
}

#[test]
fn shipped_file_is_exactly_the_built_in_robot() {
    let robot = parse(SHIPPED).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot, Robot::dual_planar());
    assert_eq!(Robot::default(), Robot::dual_planar());
}

#[test]
fn built_in_robot_has_the_documented_numbers() {
    let r = Robot::dual_planar();
    assert_eq!(r.gravity, 9.81);
    let left = r.arm(ArmSide::Left);
    assert_eq!(left.base.as_slice(), &[0.0, 0.0]);
    assert_eq!(left.links.map(|l| l.length), [0.50, 0.40, 0.20]);
    assert_eq!(left.links.map(|l| l.com), [0.25, 0.20, 0.10]);
    assert_eq!(left.links.map(|l| l.mass), [4.0, 3.0, 1.0]);
    assert_eq!(left.links.map(|l| l.inertia), [0.0833, 0.040, 0.0033]);
    let right = r.arm(ArmSide::Right);
    assert_eq!(right.base.as_slice(), &[0.6, 0.0]);
    assert_eq!(right.links.map(|l| l.length), [0.45, 0.45, 0.15]);
    assert_eq!(right.links.map(|l| l.com), [0.20, 0.22, 0.07]);
    assert_eq!(right.links.map(|l| l.mass), [3.6, 3.2, 0.8]);
    assert_eq!(right.links.map(|l| l.inertia), [0.061, 0.054, 0.0015]);
    for arm in [left, right] {
        assert_eq!(arm.links.map(|l| l.torque_limit), [80.0, 50.0, 20.0]);
        assert_eq!(arm.links.map(|l| l.friction), [0.0; 3]);
        assert!(arm.links.iter().all(|l| l.limits.is_none()));
    }
}

#[test]
fn optional_fields_and_integers_are_accepted() {
    let src = edited("mass = 4.0", "mass = 4\nfriction = 0.2\nlimits = [-1.5, 2]");
    let src = src.replacen("gravity = 9.81", "gravity = 0", 1);
    let robot = parse(&src).unwrap_or_else(|e| panic!("{e}"));
    let link = robot.left.links[0];
    assert_eq!(link.mass, 4.0);
    assert_eq!(link.friction, 0.2);
    assert_eq!(
        link.limits,
        Some(JointLimits {
            min: -1.5,
            max: 2.0
        })
    );
    assert_eq!(robot.gravity, 0.0);
}

#[test]
fn contact_table_may_be_omitted_or_overridden() {
    let start = SHIPPED.find("[contact]").unwrap_or(0);
    let end = SHIPPED.find("[left]").unwrap_or(0);
    let without = format!("{}{}", &SHIPPED[..start], &SHIPPED[end..]);
    assert_eq!(
        parse(&without).map(|r| r.contact).ok(),
        Some(Robot::dual_planar().contact)
    );
    let stiffer = edited("tip_stiffness = 2.0e4", "tip_stiffness = 5e4");
    assert_eq!(
        parse(&stiffer).map(|r| r.contact.tip_stiffness).ok(),
        Some(5e4)
    );
}

#[test]
fn a_negative_mass_is_reported_at_its_line_and_column() {
    let src = edited("mass = 3.0", "mass = -3.0");
    let err = invalid(&src);
    let problems = err.problems();
    assert_eq!(problems.len(), 1);
    let line = SHIPPED.lines().position(|l| l == "mass = 3.0").unwrap_or(0) + 1;
    assert_eq!((problems[0].line, problems[0].column), (line, 8));
    assert_eq!(&src[problems[0].span.clone()], "-3.0");
    assert!(
        problems[0].message.contains("mass must be positive"),
        "{}",
        problems[0].message
    );
}

#[test]
fn every_invalid_value_is_reported_in_file_order() {
    let src = edited("inertia = 0.0033", "inertia = nan");
    let src = src.replacen("length = 0.50", "length = 0", 1);
    let src = src.replacen("torque_limit = 50.0", "torque_limit = -inf", 1);
    let src = src.replacen("slip_velocity = 1.0e-3", "slip_velocity = 0.0", 1);
    let err = invalid(&src);
    let messages: Vec<&str> = err.problems().iter().map(|p| p.message.as_str()).collect();
    assert_eq!(messages.len(), 4, "{messages:?}");
    assert!(messages[0].starts_with("slip_velocity must be positive"));
    assert!(messages[1].starts_with("length must be positive"));
    assert!(messages[2].starts_with("torque_limit must be a finite number"));
    assert!(messages[3].starts_with("inertia must be a finite number"));
    assert!(
        err.problems()
            .windows(2)
            .all(|w| w[0].span.start < w[1].span.start)
    );
}

#[test]
fn geometry_rules_are_checked() {
    let err = invalid(&edited("com = 0.10", "com = 0.3"));
    assert!(
        err.problems()[0]
            .message
            .contains("com must lie on the link")
    );
    let err = invalid(&edited("mass = 1.0", "mass = 1.0\nlimits = [1.0, -1.0]"));
    assert!(err.problems()[0].message.contains("min < max"));
    let err = invalid(&SHIPPED.replacen("gravity = 9.81", "gravity = -9.81", 1));
    assert!(
        err.problems()[0]
            .message
            .contains("gravity must not be negative")
    );
}

#[test]
fn an_arm_needs_exactly_three_links() {
    let cut = SHIPPED.rfind("[[right.links]]").unwrap_or(0);
    let err = invalid(&SHIPPED[..cut]);
    assert_eq!(err.problems().len(), 1);
    assert!(
        err.problems()[0]
            .message
            .contains("exactly 3 links, found 2")
    );
}

#[test]
fn syntax_errors_say_where_and_what_was_expected() {
    let src = edited("com = 0.25", "com = \"a\"");
    let line = SHIPPED.lines().position(|l| l == "com = 0.25").unwrap_or(0) + 1;
    match invalid(&src) {
        RobotFileError::Syntax {
            line: l,
            column,
            message,
            ..
        } => {
            assert_eq!((l, column), (line, 7));
            assert!(message.contains("expected a number"), "{message}");
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
    match invalid(&edited("inertia = 0.040", "inertia = 0.040\nmas = 2")) {
        RobotFileError::Syntax { message, .. } => {
            assert!(message.contains("unknown field `mas`"), "{message}")
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
    match invalid("gravity = [") {
        RobotFileError::Syntax { line, .. } => assert_eq!(line, 1),
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

#[test]
fn a_missing_file_is_an_io_error() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let err = duet::model::load_robot(&dir.path().join("none.toml"));
    assert!(matches!(err, Err(RobotFileError::Io { .. })));
    let path = dir.path().join("robot.toml");
    std::fs::write(&path, SHIPPED).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        duet::model::load_robot(&path).ok(),
        Some(Robot::dual_planar())
    );
}

#[test]
fn the_report_shows_the_file_and_the_label() {
    let err = invalid(&edited("mass = 3.0", "mass = -3.0"));
    let text = duet::report::render(&err, duet::report::Style::PLAIN);
    assert!(text.contains("test.toml"), "{text}");
    assert!(text.contains("mass must be positive, found -3"), "{text}");
    assert!(text.contains("duet::robot::invalid"), "{text}");
}

#[test]
fn the_example_in_docs_robot_md_loads() {
    let doc = include_str!("../docs/robot.md");
    let start = doc.find("```toml\n").map(|i| i + 8).unwrap_or(0);
    let end = doc[start..].find("```").map_or(start, |i| start + i);
    let robot = parse(&doc[start..end]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot.gravity, 0.0);
    assert_eq!(robot.contact.grip_friction, 0.8);
    assert_eq!(robot.left.links[1].friction, 0.2);
    assert_eq!(robot.right, Robot::dual_planar().right);
}

#[test]
fn pairs_must_have_exactly_two_numbers() {
    let err = invalid(&edited("base = [0.0, 0.0]", "base = [0.0, 0.0, 1.0]"));
    assert_eq!(err.problems().len(), 1);
    assert!(
        err.problems()[0]
            .message
            .contains("base must be two numbers [x, y], found 3")
    );
    let err = invalid(&edited("mass = 1.0", "mass = 1.0\nlimits = [1.0]"));
    assert!(
        err.problems()[0]
            .message
            .contains("limits must be two numbers [min, max], found 1")
    );
}

/// A "robot file" that never ends is refused after its first 64 KiB.
#[test]
fn an_endless_robot_file_is_refused_quickly() {
    let e = duet::model::load_robot(std::path::Path::new("/dev/zero")).unwrap_err();
    assert!(matches!(e, duet::robot::RobotFileError::Io { .. }), "{e:?}");
    assert!(format!("{e:?}").contains("larger than"));
}
