//! `duet compare --slurm N`: what it refuses and why, what it hands to
//! `sbatch` (a stand-in `sbatch` records it), and on a live cluster the
//! whole sweep: a job array of slices and a merge that gives the unsharded
//! table byte for byte, and a cancelled slice that leaves the merge
//! unstarted and the hand-run merge naming the missing cases. The live
//! tests skip with a message when no cluster answers, unless `DUET_SLURM`
//! is set (.ci/run starts one with tools/slurm-local.sh), which makes them
//! required.

mod support;

use std::ffi::OsString;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use support::{SHORT, path_str};

/// 3 controllers × 2 masses × 2 seeds: 12 cases.
const GRID: [&str; 6] = [
    "--controller",
    "vss,pd,computed_torque",
    "--set",
    "crate.mass=0.5kg,1.5kg",
    "--seeds",
    "2",
];

/// An empty folder for one test under the target folder: duet refuses
/// `/tmp` for a sweep, which other nodes would not see.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("slurm")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// SHORT in a folder whose name needs quoting in a shell.
fn script_in(dir: &Path) -> PathBuf {
    let folder = dir.join("it's a \"task\"");
    std::fs::create_dir_all(&folder).unwrap();
    let script = folder.join("short one.task");
    std::fs::write(&script, SHORT).unwrap();
    script
}

/// `duet ARGS` with PATH set to `path` when given: (exit code, stdout,
/// stderr).
fn duet_with(args: &[&str], path: Option<OsString>) -> (i32, String, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_duet"));
    command
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .env("NO_COLOR", "1");
    if let Some(path) = path {
        command.env("PATH", path);
    }
    let out = command.output().expect("spawn duet");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `duet compare SCRIPT GRID --out OUT EXTRA...`.
fn compare(
    script: &Path,
    out: &Path,
    extra: &[&str],
    path: Option<OsString>,
) -> (i32, String, String) {
    let mut args = vec!["compare", path_str(script)];
    args.extend(GRID);
    args.extend(["--out", path_str(out)]);
    args.extend(extra);
    duet_with(&args, path)
}

/// A stand-in `sbatch` in `dir/bin` running `body`; returns the PATH that
/// finds it first.
fn fake_sbatch(dir: &Path, body: &str) -> OsString {
    use std::os::unix::fs::PermissionsExt as _;
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let sbatch = bin.join("sbatch");
    std::fs::write(&sbatch, format!("#!/bin/bash\n{body}\n")).unwrap();
    std::fs::set_permissions(&sbatch, std::fs::Permissions::from_mode(0o755)).unwrap();
    let mut path = OsString::from(bin);
    path.push(":");
    path.push(std::env::var_os("PATH").unwrap_or_default());
    path
}

#[test]
fn bad_command_lines_are_usage_errors() {
    let dir = scratch("usage");
    let script = script_in(&dir);
    let out = dir.join("out");
    for (extra, says) in [
        (&["--slurm", "0"][..], "at least one task"),
        (&["--slurm", "2", "--shard", "1/2"], "--shard"),
        (&["--slurm", "2", "--jobs", "2"], "--jobs"),
        (&["--slurm-dry-run"], "--slurm"),
        (&["--slurm-arg=--hold"], "--slurm"),
    ] {
        let (code, _, err) = compare(&script, &out, extra, None);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(err.contains(says), "{extra:?}: {err}");
    }
    let (code, _, err) = duet_with(
        &["compare", path_str(&script), "--slurm", "2", "--merge", "x"],
        None,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--merge"), "{err}");
    let (code, _, err) = duet_with(&["compare", path_str(&script), "--slurm", "2"], None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--out"), "{err}");
    assert!(!out.exists());
}

#[test]
fn more_slices_than_cases_are_refused() {
    let dir = scratch("too-many");
    let script = script_in(&dir);
    let out = dir.join("out");
    let (code, _, err) = compare(&script, &out, &["--slurm", "13", "--slurm-dry-run"], None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("a grid of 12 cases"), "{err}");
    assert!(err.contains("at most `--slurm 12`"), "{err}");
    let (code, _, err) = compare(&script, &out, &["--slurm", "12", "--slurm-dry-run"], None);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn places_the_nodes_cannot_see_are_refused() {
    let dir = scratch("local");
    let script = script_in(&dir);
    let tmp = tempfile::tempdir().unwrap();
    for out in [
        tmp.path().join("sweep"),
        PathBuf::from("/dev/shm/duet-sweep"),
    ] {
        let (code, _, err) = compare(&script, &out, &["--slurm", "4", "--slurm-dry-run"], None);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("`--out`"), "{err}");
        assert!(err.contains("shared file system"), "{err}");
        assert!(!out.exists());
    }
    // The script too.
    let local = tmp.path().join("short.task");
    std::fs::write(&local, SHORT).unwrap();
    let (code, _, err) = compare(
        &local,
        &dir.join("out"),
        &["--slurm", "4", "--slurm-dry-run"],
        None,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("the script"), "{err}");
    // And standard input.
    let mut child = Command::new(env!("CARGO_BIN_EXE_duet"))
        .args(["compare", "-"])
        .args(GRID)
        .args(["--out", path_str(&dir), "--slurm", "2", "--slurm-dry-run"])
        .stdin(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn duet");
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(SHORT.as_bytes()).unwrap();
    drop(stdin);
    let run = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert!(err.contains("not standard input"), "{err}");
}

#[test]
fn without_sbatch_nothing_is_submitted() {
    let dir = scratch("no-sbatch");
    let script = script_in(&dir);
    let empty = dir.join("empty");
    std::fs::create_dir(&empty).unwrap();
    let out = dir.join("out");
    let (code, _, err) = compare(&script, &out, &["--slurm", "4"], Some(empty.into()));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no `sbatch` on PATH"), "{err}");
    assert!(!out.exists());
}

#[test]
fn the_dry_run_prints_both_jobs_and_makes_nothing() {
    let dir = scratch("dry-run");
    let script = script_in(&dir);
    let out = dir.join("sweep out");
    let (code, text, err) = compare(
        &script,
        &out,
        &[
            "--slurm",
            "4",
            "--slurm-arg=--partition=short",
            "--slurm-dry-run",
        ],
        None,
    );
    assert_eq!(code, 0, "{err}");
    assert!(!out.exists());
    let program = Path::new(env!("CARGO_BIN_EXE_duet"))
        .canonicalize()
        .unwrap();
    let out_text = path_str(&out);
    for wanted in [
        "array=$(sbatch --parsable --job-name=duet-slices --array=1-4 ",
        "--partition=short <<'DUET_SLICES'",
        "--dependency=afterok:\"${array%%;*}\"",
        &format!("exec {} compare ", path_str(&program)),
        "--set crate.mass=0.5kg,1.5kg",
        &format!("--shard \"$SLURM_ARRAY_TASK_ID/4\" --out '{out_text}/shards'"),
        &format!("--merge '{out_text}/shards' --out '{out_text}'"),
    ] {
        assert!(text.contains(wanted), "no {wanted:?} in:\n{text}");
    }
    assert_eq!(text.matches("--partition=short").count(), 2, "{text}");
}

#[test]
fn a_submission_hands_sbatch_both_jobs_and_prints_their_ids() {
    let dir = scratch("fake");
    let script = script_in(&dir);
    let calls = dir.join("calls");
    std::fs::create_dir(&calls).unwrap();
    let path = fake_sbatch(
        &dir,
        &format!(
            "n=$(find '{c}' -name '*.args' | wc -l)\nprintf '%s\\n' \"$@\" > '{c}'/$n.args\n\
             cat > '{c}'/$n.script\necho $((41 + n))",
            c = path_str(&calls)
        ),
    );
    let out = dir.join("out");
    let (code, text, err) = compare(
        &script,
        &out,
        &[
            "--slurm",
            "3",
            "--slurm-arg=--time=00:05:00",
            "--slurm-arg",
            "--account=lab",
            "--format",
            "json",
        ],
        Some(path),
    );
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|_| panic!("{text}"));
    assert_eq!(json["array_job"], "41", "{text}");
    assert_eq!(json["merge_job"], "42", "{text}");
    assert_eq!(json["slices"], 3, "{text}");
    assert_eq!(json["cases"], 12, "{text}");
    assert!(out.join("logs").is_dir() && out.join("shards").is_dir());
    let args = |n: usize| std::fs::read_to_string(calls.join(format!("{n}.args"))).unwrap();
    let (first, second) = (args(0), args(1));
    for a in [&first, &second] {
        assert!(a.starts_with("--parsable\n"), "{a}");
        assert!(a.contains("\n--time=00:05:00\n--account=lab\n"), "{a}");
    }
    assert!(
        first.contains("\n--array=1-3\n") && !first.contains("dependency"),
        "{first}"
    );
    assert!(second.ends_with("\n--dependency=afterok:41\n"), "{second}");
    let slices = std::fs::read_to_string(calls.join("0.script")).unwrap();
    assert!(
        slices.contains("--shard \"$SLURM_ARRAY_TASK_ID/3\""),
        "{slices}"
    );
    let merge = std::fs::read_to_string(calls.join("1.script")).unwrap();
    assert!(merge.contains(" --merge "), "{merge}");

    // A second sweep into the same folder would mix its shards with these.
    std::fs::write(out.join("shards/shard-1-of-3.jsonl"), "").unwrap();
    let (code, _, err) = compare(&script, &out, &["--slurm", "3"], None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("earlier sweep"), "{err}");
}

#[test]
fn a_refusing_sbatch_is_shown() {
    let dir = scratch("refused");
    let script = script_in(&dir);
    let message = "sbatch: error: Batch job submission failed: Invalid partition name specified";
    let path = fake_sbatch(
        &dir,
        &format!("cat >/dev/null\necho '{message}' >&2\nexit 1"),
    );
    let (code, _, err) = compare(&script, &dir.join("out"), &["--slurm", "2"], Some(path));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("sbatch refused the job array"), "{err}");
    assert!(err.contains(message), "{err}");

    // The array went in and the merge did not: say how to cancel it.
    let dir = scratch("refused-merge");
    let calls = dir.join("calls");
    std::fs::create_dir(&calls).unwrap();
    let path = fake_sbatch(
        &dir,
        &format!(
            "cat >/dev/null\nif [ -e '{c}/one' ]; then echo '{message}' >&2; exit 1; fi\n\
             touch '{c}/one'\necho 77",
            c = path_str(&calls)
        ),
    );
    let (code, _, err) = compare(&script, &dir.join("out"), &["--slurm", "2"], Some(path));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("sbatch refused the merge job"), "{err}");
    assert!(err.contains("`scancel 77`"), "{err}");
}

// ---- On a live cluster ----

/// Whether a Slurm cluster answers here. Without one the live tests skip,
/// unless `DUET_SLURM` is set: then they must run.
fn cluster() -> bool {
    let answers = Command::new("sinfo")
        .args(["-h", "-o", "%T"])
        .output()
        .is_ok_and(|o| o.status.success() && !o.stdout.is_empty());
    if !answers {
        assert!(
            std::env::var_os("DUET_SLURM").is_none(),
            "DUET_SLURM is set but no Slurm cluster answers `sinfo` (start one with tools/slurm-local.sh)"
        );
        eprintln!(
            "skipped: no Slurm cluster answers `sinfo` here (tools/slurm-local.sh starts one; DUET_SLURM=1 makes this test required)"
        );
    }
    answers
}

/// Runs a Slurm command, failing the test if it fails.
fn slurm(program: &str, args: &[&str]) -> String {
    let out = Command::new(program)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{program}: {e}"));
    assert!(
        out.status.success(),
        "{program} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// (JobState, Reason) of each job `scontrol` knows under `id` (an array:
/// one per task); none when it has forgotten the job.
fn states(id: &str) -> Vec<(String, String)> {
    let Ok(out) = Command::new("scontrol")
        .args(["-o", "show", "job", id])
        .output()
    else {
        return Vec::new();
    };
    let field = |line: &str, name: &str| {
        line.split_whitespace()
            .find_map(|w| w.strip_prefix(name))
            .unwrap_or("")
            .to_string()
    };
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| (field(l, "JobState="), field(l, "Reason=")))
        .collect()
}

fn over(state: &str) -> bool {
    !matches!(
        state,
        "PENDING" | "RUNNING" | "CONFIGURING" | "COMPLETING" | "SUSPENDED" | "REQUEUED"
    )
}

/// Waits until `done` holds, failing after `limit` with `what`.
fn wait(what: &str, limit: Duration, mut done: impl FnMut() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < limit, "{what} after {limit:?}");
        std::thread::sleep(Duration::from_millis(300));
    }
}

/// The two jobs of a submitted sweep, cancelled when the test ends.
struct Jobs {
    array: String,
    merge: String,
}

impl Drop for Jobs {
    fn drop(&mut self) {
        let _ = Command::new("scancel")
            .args([&self.array, &self.merge])
            .status();
    }
}

fn submit(script: &Path, out: &Path, extra: &[&str]) -> Jobs {
    let mut args = vec!["--slurm", "4", "--format", "json"];
    args.extend(extra);
    let (code, text, err) = compare(script, out, &args, None);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|_| panic!("{text}"));
    let id = |k: &str| {
        json[k]
            .as_str()
            .unwrap_or_else(|| panic!("{text}"))
            .to_string()
    };
    Jobs {
        array: id("array_job"),
        merge: id("merge_job"),
    }
}

/// Every log of the sweep, to see why a job did not do what it should.
fn logs(out: &Path) -> String {
    let mut text = String::new();
    for entry in std::fs::read_dir(out.join("logs"))
        .into_iter()
        .flatten()
        .flatten()
    {
        let body = std::fs::read_to_string(entry.path()).unwrap_or_default();
        text.push_str(&format!("--- {}\n{body}", entry.path().display()));
    }
    text
}

#[test]
fn a_sweep_on_slurm_gives_the_unsharded_table() {
    if !cluster() {
        return;
    }
    let dir = scratch("live-sweep");
    let script = script_in(&dir);
    let out = dir.join("sweep out");
    let jobs = submit(&script, &out, &[]);
    // Until the merge has run, or a failed slice means it never will.
    wait(
        "the merge has not finished",
        Duration::from_secs(300),
        || {
            states(&jobs.merge)
                .iter()
                .all(|(s, r)| over(s) || r == "DependencyNeverSatisfied")
        },
    );
    let merge = states(&jobs.merge);
    assert!(
        merge.iter().all(|(s, _)| s == "COMPLETED"),
        "{merge:?}\n{}",
        logs(&out)
    );
    let local = dir.join("local");
    let (code, _, err) = compare(&script, &local, &["--quiet"], None);
    assert_eq!(code, 0, "{err}");
    let csv = |d: &Path| std::fs::read(d.join("compare.csv")).expect("compare.csv");
    assert_eq!(csv(&out), csv(&local), "{}", logs(&out));
    for k in 1..=4 {
        let log = format!("logs/slice-{}_{k}.out", jobs.array);
        assert!(out.join(&log).is_file(), "no {log}");
    }
    assert!(out.join(format!("logs/merge-{}.out", jobs.merge)).is_file());
}

#[test]
fn a_cancelled_slice_leaves_the_merge_unstarted() {
    if !cluster() {
        return;
    }
    let dir = scratch("live-cancel");
    let script = script_in(&dir);
    let out = dir.join("sweep out");
    // Held, so that slice 2 is cancelled before it can run.
    let jobs = submit(&script, &out, &["--slurm-arg=--hold"]);
    let task = |k: usize| format!("{}_{k}", jobs.array);
    slurm("scancel", &[&task(2)]);
    slurm("scontrol", &["release", &task(1), &task(3), &task(4)]);
    slurm("scontrol", &["release", &jobs.merge]);
    wait(
        "the slices have not finished",
        Duration::from_secs(300),
        || {
            let s = states(&jobs.array);
            !s.is_empty() && s.iter().all(|(s, _)| over(s))
        },
    );
    // Until Slurm marks the merge as never to run, or it leaves the queue.
    wait(
        "the merge is still waiting on its dependency",
        Duration::from_secs(300),
        || {
            states(&jobs.merge)
                .iter()
                .any(|(s, r)| s != "PENDING" || r == "DependencyNeverSatisfied")
        },
    );
    let merge = states(&jobs.merge);
    assert_eq!(
        merge,
        [(
            "PENDING".to_string(),
            "DependencyNeverSatisfied".to_string()
        )],
        "{}",
        logs(&out)
    );
    assert!(!out.join(format!("logs/merge-{}.out", jobs.merge)).exists());
    assert!(!out.join("compare.csv").exists());
    slurm("scancel", &[&jobs.merge]);

    // Slice 2 of 4 holds cases 2, 6 and 10.
    let (code, _, err) = duet_with(
        &[
            "compare",
            path_str(&script),
            "--merge",
            path_str(&out.join("shards")),
        ],
        None,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("the shards hold 9 of 12 cases"), "{err}");
    assert!(err.contains("missing cases 2, 6, 10"), "{err}");
}
