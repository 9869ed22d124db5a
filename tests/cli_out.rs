//! `--out DIR` through the binary: a planted link is replaced, never
//! written through; one duet writes a folder at a time; a signal leaves no
//! temporary file; a folder that cannot be written is a command-line error
//! before the run; a write that fails after a failed run keeps the run's
//! exit code and diagnostics; CSV numbers are shortest-round-trip; and
//! `wall_time_s` counts the writing.

mod support;

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

use support::{SHORT, duet, path_str};

/// A folder holding `short.task`; its path.
fn scratch() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("temp dir");
    let script = dir.path().join("short.task");
    std::fs::write(&script, SHORT).expect("write script");
    (dir, script)
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Plants `dir/name` as a link to a file outside `dir` holding `keep`;
/// returns the file.
fn plant(dir: &Path, outside: &Path, name: &str) -> PathBuf {
    let folder = dir.file_name().expect("name").to_string_lossy();
    let victim = outside.join(format!("victim-{folder}-{name}"));
    std::fs::write(&victim, "keep").expect("victim");
    std::os::unix::fs::symlink(&victim, dir.join(name)).expect("symlink");
    victim
}

/// Every name an output could be written through: the file's and the
/// temporary names a writer might pick beside it.
fn plant_all(dir: &Path, outside: &Path, outputs: &[&str]) -> Vec<PathBuf> {
    std::fs::create_dir_all(dir).expect("out");
    let mut names: Vec<String> = Vec::new();
    for name in outputs {
        let stem = name.rsplit_once('.').map_or(*name, |(s, _)| s);
        names.extend([name.to_string(), format!("{stem}.tmp")]);
    }
    names.sort();
    names.dedup();
    names.iter().map(|n| plant(dir, outside, n)).collect()
}

fn assert_untouched(planted: &[PathBuf], dir: &Path, outputs: &[&str]) {
    for victim in planted {
        let text = std::fs::read_to_string(victim).expect("victim");
        assert_eq!(
            text,
            "keep",
            "{} was written through a link",
            victim.display()
        );
    }
    for name in outputs {
        let meta = std::fs::symlink_metadata(dir.join(name)).expect("output");
        assert!(meta.is_file(), "{name} is still a link");
    }
}

#[test]
fn a_planted_link_is_replaced_never_written_through() {
    let (tmp, script) = scratch();
    let script = path_str(&script);
    let outside = tmp.path();

    let run = tmp.path().join("run");
    let outputs = [
        "trace.csv",
        "run.mcap",
        "summary.json",
        "report.html",
        "joints.svg",
    ];
    let planted = plant_all(&run, outside, &outputs);
    let (code, _, err) = duet(&["run", script, "--out", path_str(&run), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert_untouched(&planted, &run, &outputs);

    let plan = tmp.path().join("plan");
    let outputs = ["plan.html", "workspace.svg"];
    let planted = plant_all(&plan, outside, &outputs);
    let (code, _, err) = duet(&["plan", script, "--out", path_str(&plan)]);
    assert_eq!(code, 0, "{err}");
    assert_untouched(&planted, &plan, &outputs);

    let compare = tmp.path().join("compare");
    let outputs = ["compare.csv", "compare.json", "compare.svg"];
    let planted = plant_all(&compare, outside, &outputs);
    let args = ["compare", script, "--out", path_str(&compare), "--quiet"];
    let (code, _, err) = duet(&args);
    assert_eq!(code, 0, "{err}");
    assert_untouched(&planted, &compare, &outputs);

    let shards = tmp.path().join("shards");
    let outputs = ["shard-1-of-2.jsonl"];
    let planted = plant_all(&shards, outside, &outputs);
    let args = [
        "compare",
        script,
        "--shard",
        "1/2",
        "--out",
        path_str(&shards),
    ];
    let (code, _, err) = duet(&args);
    assert_eq!(code, 0, "{err}");
    assert_untouched(&planted, &shards, &outputs);
}

#[test]
fn a_planted_lock_file_link_is_not_followed() {
    let (tmp, script) = scratch();
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).expect("out");
    let absent = tmp.path().join("made-through-the-link");
    std::os::unix::fs::symlink(&absent, out.join(".duet.lock")).expect("symlink");
    let (code, _, err) = duet(&["run", path_str(&script), "--out", path_str(&out)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(path_str(&out)), "{err}");
    assert!(!absent.exists(), "the lock was made through a link");
}

/// Opens `dir`'s lock file as another duet would.
fn lock_file(dir: &Path) -> File {
    std::fs::create_dir_all(dir).expect("out");
    std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(dir.join(".duet.lock"))
        .expect("lock file")
}

#[test]
fn a_second_writer_of_a_folder_fails_at_once_and_touches_nothing() {
    let (tmp, script) = scratch();
    let script = path_str(&script);
    let out = tmp.path().join("out");
    let lock = lock_file(&out);
    lock.lock().expect("lock");
    let before = names(&out);
    for args in [
        vec!["run", script, "--out", path_str(&out)],
        vec!["plan", script, "--out", path_str(&out)],
        vec!["compare", script, "--out", path_str(&out), "--quiet"],
        vec!["compare", script, "--shard", "1/2", "--out", path_str(&out)],
    ] {
        let started = Instant::now();
        let (code, stdout, err) = duet(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("another duet is writing into"), "{err}");
        assert!(err.contains(path_str(&out)), "{err}");
        assert!(stdout.is_empty(), "{stdout}");
        assert_eq!(names(&out), before, "{args:?} touched the folder");
        // It does not wait for the lock (the run alone takes longer).
        assert!(started.elapsed() < Duration::from_secs(20));
    }
    lock.unlock().expect("unlock");
    let (code, _, err) = duet(&["run", script, "--out", path_str(&out), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.join("summary.json").is_file());
}

#[test]
fn the_shards_of_a_sweep_share_their_folder_but_not_with_a_whole_sweep() {
    let (tmp, script) = scratch();
    let script = path_str(&script);
    let out = tmp.path().join("shards");
    // Another shard of the sweep writing meanwhile.
    let lock = lock_file(&out);
    lock.lock_shared().expect("shared lock");
    let args = ["compare", script, "--shard", "2/2", "--out", path_str(&out)];
    let (code, _, err) = duet(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.join("shard-2-of-2.jsonl").is_file());
    let (code, _, err) = duet(&["compare", script, "--out", path_str(&out), "--quiet"]);
    assert_eq!(code, 2, "{err}");
    assert!(!out.join("compare.csv").exists());
}

/// A script that runs a few seconds and writes a trace of tens of MB.
const LONG: &str = "task t {\n  wait 60 s\n}\n";

/// Starts `duet run LONG --out DIR` in the background.
fn start_long(dir: &Path) -> (std::process::Child, PathBuf) {
    let script = dir.join("long.task");
    std::fs::write(&script, LONG).expect("write script");
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_duet"))
        .args(["run", path_str(&script), "--out", path_str(&out), "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn duet");
    (child, out)
}

/// Waits until `ready` holds, a minute at most.
fn wait_for(what: &str, ready: impl Fn() -> bool) {
    let started = Instant::now();
    while !ready() {
        assert!(started.elapsed() < Duration::from_secs(60), "never {what}");
        std::thread::sleep(Duration::from_millis(2));
    }
}

fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".tmp"))
                .collect()
        })
        .unwrap_or_default()
}

fn signal(child: &std::process::Child, name: &str) {
    let sent = Command::new("kill")
        .args([&format!("-{name}"), &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(sent.success());
}

#[test]
fn sigint_while_writing_removes_the_temporary_file_and_exits_130() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (mut child, out) = start_long(tmp.path());
    // The check of the folder before the run makes an empty one too.
    let writing = || {
        temporaries(&out)
            .iter()
            .any(|n| std::fs::metadata(out.join(n)).is_ok_and(|m| m.len() > 0))
    };
    wait_for("began writing", writing);
    signal(&child, "INT");
    let status = child.wait().expect("wait");
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert_eq!(temporaries(&out), Vec::<String>::new());
    // What was written before the signal is whole: no trace at all, or the
    // whole one.
    if let Ok(trace) = std::fs::read_to_string(out.join("trace.csv")) {
        assert_eq!(trace.lines().count(), 60_002, "a part of the trace");
    }
}

#[test]
fn sigterm_during_the_run_leaves_no_file_and_exits_143() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let (mut child, out) = start_long(tmp.path());
    wait_for("took the folder", || out.join(".duet.lock").exists());
    signal(&child, "TERM");
    let status = child.wait().expect("wait");
    assert_eq!(status.code(), Some(143), "{status:?}");
    assert_eq!(names(&out), vec![".duet.lock".to_string()]);
}

#[test]
fn an_unwritable_folder_is_a_command_line_error_before_the_run() {
    let (tmp, script) = scratch();
    let script = path_str(&script);
    // A folder inside a file cannot be made, even by root.
    let file = tmp.path().join("a-file");
    std::fs::write(&file, "").expect("file");
    let out = file.join("out");
    for args in [
        vec!["run", script, "--out", path_str(&out)],
        vec!["plan", script, "--out", path_str(&out)],
        vec!["compare", script, "--out", path_str(&out), "--quiet"],
    ] {
        let (code, stdout, err) = duet(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains(&format!("cannot write into `{}`", out.display())),
            "{err}"
        );
        assert!(err.contains("Not a directory"), "the OS error: {err}");
        // Nothing ran: no table, no findings of a run.
        assert!(stdout.is_empty(), "{stdout}");
    }
    // An output's name taken by a folder is found before the run too.
    let out = tmp.path().join("out");
    std::fs::create_dir_all(out.join("trace.csv")).expect("folder");
    let (code, stdout, err) = duet(&["run", script, "--out", path_str(&out)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("a folder has that name"), "{err}");
    assert!(stdout.is_empty(), "{stdout}");
}

#[test]
fn a_write_that_fails_after_a_failed_run_keeps_exit_3_and_its_diagnostics() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let task = root.join("tasks/pick_and_place.task");
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = tmp.path().join("out");
    // A figure's name taken by a folder: found only when the page is written.
    std::fs::create_dir_all(out.join("joints.svg")).expect("folder");
    let args = [
        "run",
        path_str(&task),
        "--set",
        "crate.mass=3kg",
        "--out",
        path_str(&out),
    ];
    let (code, stdout, err) = duet(&args);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("duet::run::"), "the run's diagnostics: {err}");
    assert!(err.contains("cannot write into"), "{err}");
    assert!(stdout.contains(": failed"), "the table: {stdout}");
    // What was written before is whole.
    assert!(out.join("trace.csv").is_file());
    assert_eq!(temporaries(&out), Vec::<String>::new());
}

/// Each field of `line` that is a number: its text is the shortest that
/// reads back as the same value, plain or in exponent form.
fn assert_shortest(line: &str) -> usize {
    let mut exponents = 0;
    for field in line.split(',') {
        let Ok(v) = field.parse::<f64>() else {
            continue;
        };
        let shortest = format!("{v}").len().min(format!("{v:e}").len());
        assert_eq!(field.len(), shortest, "`{field}` in {line}");
        exponents += usize::from(field.contains('e'));
    }
    exponents
}

#[test]
fn csv_numbers_are_shortest_round_trip_in_exponent_form_when_shorter() {
    let (tmp, script) = scratch();
    let script = path_str(&script);
    let out = tmp.path().join("run");
    let (code, _, err) = duet(&["run", script, "--out", path_str(&out), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let trace = std::fs::read_to_string(out.join("trace.csv")).expect("trace.csv");
    let exponents: usize = trace.lines().skip(1).map(assert_shortest).sum();
    assert!(exponents > 0, "no number in exponent form");
    // The first tick after 0 is 1 ms: `1e-3`, not `0.001`.
    let second = trace.lines().nth(2).expect("two rows");
    assert!(second.starts_with("1e-3,"), "{second}");

    let out = tmp.path().join("compare");
    let args = [
        "compare",
        script,
        "--set",
        "crate.mass=0.0005kg,1000kg",
        "--out",
        path_str(&out),
        "--quiet",
    ];
    let (code, _, err) = duet(&args);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out.join("compare.csv")).expect("compare.csv");
    for line in csv.lines().skip(1) {
        assert_shortest(line);
    }
    assert!(csv.contains(",5e-4,") && csv.contains(",1e3,"), "{csv}");
}

/// The top-level number `name` of pretty-printed JSON.
fn number(json: &str, name: &str) -> f64 {
    let value: serde_json::Value = serde_json::from_str(json).expect("json");
    value[name]
        .as_f64()
        .unwrap_or_else(|| panic!("no {name} in {json}"))
}

fn since(start: SystemTime, path: &Path) -> f64 {
    let modified = std::fs::metadata(path).and_then(|m| m.modified());
    modified
        .expect("mtime")
        .duration_since(start)
        .expect("after the start")
        .as_secs_f64()
}

#[test]
fn wall_time_counts_the_writing() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let script = tmp.path().join("long.task");
    std::fs::write(&script, LONG).expect("write script");
    let out = tmp.path().join("out");
    let start = SystemTime::now();
    let args = [
        "run",
        path_str(&script),
        "--out",
        path_str(&out),
        "--format",
        "json",
    ];
    let (code, stdout, err) = duet(&args);
    let elapsed = start.elapsed().expect("clock").as_secs_f64();
    assert_eq!(code, 0, "{err}");
    let written = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    let in_file = number(&written, "wall_time_s");
    let printed = number(&stdout, "wall_time_s");
    // summary.json is written last, after trace.csv and report.html: its
    // time covers them (less the moments before duet started its clock).
    let slack = 0.2;
    assert!(
        in_file + slack >= since(start, &out.join("trace.csv")),
        "{in_file}"
    );
    assert!(
        in_file + slack >= since(start, &out.join("report.html")),
        "{in_file}"
    );
    assert!(
        printed >= in_file && printed <= elapsed,
        "{printed} {in_file} {elapsed}"
    );
}
