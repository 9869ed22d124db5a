//! `duet check` as a user runs it: exit codes, standard input, JSON output,
//! files that cannot be read.

mod common;

/// `duet ARGS` from the crate root: exit code, standard output, standard error.
fn duet(args: &[&str], stdin: Option<&[u8]>) -> (i32, String, String) {
    let run = common::duet_in(common::root(), args, stdin);
    (run.code, run.stdout, run.stderr)
}

const BAD: &str = "\
object crate {
  size 8 cm x 12 cm
  mass 0.5 kg
  at (0.22 m, -0.70 m)
}
task t {
  grasp crat
  wait 3 kg
}
";

#[test]
fn exit_codes_are_0_clean_1_errors_2_usage() {
    assert_eq!(duet(&["check", "tasks/pick_and_place.task"], None).0, 0);
    assert_eq!(
        duet(&["check", "tests/golden/check/fail/grip_weak.task"], None).0,
        1
    );
    assert_eq!(
        duet(
            &["check", "--format", "xml", "tasks/pick_and_place.task"],
            None
        )
        .0,
        2
    );
    assert_eq!(duet(&["check"], None).0, 2);
    assert_eq!(duet(&["frobnicate"], None).0, 2);
}

#[test]
fn warnings_alone_do_not_fail() {
    let (code, _, err) = duet(
        &[
            "--color",
            "never",
            "check",
            "tests/golden/check/pass/warning_floating.task",
        ],
        None,
    );
    assert_eq!(code, 0);
    assert!(err.contains("4 warnings"), "{err}");
}

#[test]
fn dash_reads_standard_input() {
    let script = std::fs::read("tasks/pin_in_hole.task").expect("read");
    let (code, _, err) = duet(&["check", "-"], Some(&script));
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = duet(&["--color", "never", "check", "-"], Some(BAD.as_bytes()));
    assert_eq!(code, 1);
    assert!(err.contains("<stdin>:7:9"), "{err}");
}

#[test]
fn json_lists_every_diagnostic_with_position_and_help() {
    let (code, out, err) = duet(&["check", "--format", "json", "-"], Some(BAD.as_bytes()));
    assert_eq!(code, 1);
    assert!(err.is_empty(), "JSON mode keeps stderr quiet: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    let ds = v["diagnostics"].as_array().expect("diagnostics");
    assert_eq!(v["errors"], 2);
    assert_eq!(v["warnings"], 1);
    assert_eq!(ds.len(), 3);
    // Sorted by position: the crate floats (no table under it) on line 4.
    assert_eq!(ds[0]["code"], "duet::place::floating");
    assert_eq!(ds[0]["severity"], "warning");
    assert_eq!(ds[0]["line"], 4);
    assert_eq!(ds[1]["code"], "duet::name::unknown");
    assert_eq!(ds[1]["severity"], "error");
    assert_eq!(ds[1]["line"], 7);
    assert_eq!(ds[1]["column"], 9);
    assert_eq!(ds[1]["end_column"], 13);
    assert_eq!(ds[1]["help"], "did you mean `crate`?");
    assert_eq!(ds[2]["code"], "duet::unit::mismatch");
    assert_eq!(ds[2]["line"], 8);
    assert!(
        ds[2]["message"]
            .as_str()
            .is_some_and(|m| m.contains("a mass"))
    );
}

#[test]
fn unreadable_inputs_are_errors_not_panics() {
    let (code, _, err) = duet(&["--color", "never", "check", "no/such.task"], None);
    assert_eq!(code, 1);
    assert!(
        err.contains("cannot read `no/such.task`: no such file"),
        "{err}"
    );
    let (code, _, err) = duet(&["--color", "never", "check", "tasks"], None);
    assert_eq!(code, 1);
    assert!(err.contains("it is a directory"), "{err}");
    let (code, _, err) = duet(
        &["--color", "never", "check", "-"],
        Some(b"\xff\xfe\x00garbage"),
    );
    assert_eq!(code, 1);
    assert!(err.contains("not UTF-8"), "{err}");
    let (code, _, err) = duet(&["--color", "never", "check", "-"], Some(b""));
    assert_eq!(code, 1);
    assert!(err.contains("no task defined"), "{err}");
}

#[test]
fn colour_is_off_unless_asked_for() {
    let (_, _, plain) = duet(&["check", "-"], Some(BAD.as_bytes()));
    assert!(
        !plain.contains('\u{1b}'),
        "no escape codes when stderr is not a terminal"
    );
    let (_, _, coloured) = duet(&["--color", "always", "check", "-"], Some(BAD.as_bytes()));
    assert!(coloured.contains('\u{1b}'));
}

#[test]
fn robot_files_are_read_only_from_inside_the_root() {
    let script = "tests/fixtures/scripts/robot_from_parent.task";
    // Outside the script's folder: refused, and nothing of the file shown.
    let (code, _, err) = duet(&["--color", "never", "check", script], None);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("it is outside"), "{err}");
    assert!(!err.contains("[left]") && !err.contains("mass ="), "{err}");
    // The crate's folder as the root lets it in.
    let (code, _, err) = duet(&["--color", "never", "check", "--root", ".", script], None);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = duet(&["--color", "never", "plan", "--root", ".", script], None);
    assert_eq!(code, 0, "{err}");
    // An absolute path out of the root shows nothing of the file.
    let passwd = b"robot \"/etc/passwd\"\ntask t {\n  wait 1 s\n}\n";
    let (code, _, err) = duet(&["--color", "never", "check", "-"], Some(passwd));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("nothing of it was read"), "{err}");
    assert!(!err.contains("root:"), "{err}");
}

/// The JSON report of a golden script.
fn json_of(script: &str) -> serde_json::Value {
    let (code, out, err) = duet(&["check", "--format", "json", script], None);
    assert_eq!(code, 1, "{err}");
    serde_json::from_str(&out).expect("valid JSON")
}

#[test]
fn json_counts_the_robot_files_findings_and_has_no_line_0() {
    // Two bad values in the robot file, and the script's `robot` line.
    let v = json_of("tests/golden/check/fail/robot_bad.task");
    let ds = v["diagnostics"].as_array().expect("diagnostics");
    let errors = ds.iter().filter(|d| d["severity"] == "error").count();
    assert_eq!(ds.len(), 3, "{v}");
    assert_eq!(v["errors"], errors, "{v}");
    assert_eq!(v["warnings"], ds.len() - errors, "{v}");
    for d in ds {
        assert!(d["line"].as_u64().is_some_and(|l| l >= 1), "{d}");
        assert!(d["column"].as_u64().is_some_and(|c| c >= 1), "{d}");
    }
    // A robot file that cannot be read is one error, on the script's line.
    let v = json_of("tests/golden/check/fail/robot_missing.task");
    let ds = v["diagnostics"].as_array().expect("diagnostics");
    assert_eq!((ds.len(), &v["errors"]), (1, &1.into()), "{v}");
    assert_eq!(ds[0]["code"], "duet::robot::file", "{v}");
    assert_eq!((&ds[0]["line"], &ds[0]["column"]), (&2.into(), &7.into()));
}

#[test]
fn a_folder_given_as_the_robot_file_is_one_error_in_both_reports() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::create_dir(dir.path().join("robots.toml")).expect("folder");
    let script = dir.path().join("x.task");
    std::fs::write(&script, "robot \"robots.toml\"\n").expect("script");
    let path = script.to_string_lossy();
    let v = json_of(&path);
    let ds = v["diagnostics"].as_array().expect("diagnostics");
    let codes: Vec<&str> = ds.iter().filter_map(|d| d["code"].as_str()).collect();
    assert_eq!(
        codes
            .iter()
            .filter(|c| c.starts_with("duet::robot"))
            .count(),
        1,
        "{v}"
    );
    let errors = v["errors"].as_u64().expect("errors");
    let (code, _, err) = duet(&["--color", "never", "check", &path], None);
    assert_eq!(code, 1);
    assert_eq!(err.matches("duet::robot::").count(), 1, "{err}");
    let count = format!("has {errors} error");
    assert!(err.contains(&count), "{err} lacks {count}");
}

#[test]
fn report_and_json_count_columns_in_characters_alike() {
    let script = "tests/golden/check/fail/columns_non_ascii.task";
    let v = json_of(script);
    let d = &v["diagnostics"][0];
    let (line, column) = (d["line"].as_u64(), d["column"].as_u64());
    let (_, _, err) = duet(&["--color", "never", "check", script], None);
    let header = format!(
        "columns_non_ascii.task:{}:{}]",
        line.unwrap_or(0),
        column.unwrap_or(0)
    );
    assert!(err.contains(&header), "{header} in\n{err}");
    // `  lift cräte by 5 kg`: the value is the 17th character, the 18th byte.
    assert_eq!((line, column), (Some(15), Some(17)));
}
