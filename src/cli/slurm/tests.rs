//! The batch scripts as bash reads them: every word comes back as it was
//! given, paths with spaces and quotes included, and the dry run submits
//! what `--slurm` submits.

use std::path::Path;
use std::process::Command;

use super::*;

/// Words no shell should take apart or change.
const NASTY: [&str; 9] = [
    "plain",
    "with space",
    "it's",
    "\"double\"",
    "$HOME and `date` and $(id)",
    "back\\slash",
    "new\nline\ttab",
    "",
    "ünïcode ✓ *?[a]",
];

/// The words bash makes of `line`, one per NUL.
fn bash_words(line: &str) -> Vec<String> {
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!("printf '%s\\0' {line}"))
        .output()
        .expect("bash");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("utf-8");
    let mut words: Vec<String> = text.split('\0').map(str::to_string).collect();
    words.pop();
    words
}

#[test]
fn quoted_words_come_back_from_bash_as_they_were() {
    let line: Vec<String> = NASTY.iter().map(|w| quote(w)).collect();
    assert_eq!(bash_words(&line.join(" ")), NASTY);
    assert_eq!(quote("crate.mass=0.5kg,1.5kg"), "crate.mass=0.5kg,1.5kg");
    assert_eq!(quote("it's"), r"'it'\''s'");
    assert!(!quote("new\nline").contains('\n'));
}

/// A sweep whose every path has a space and a quote in it.
fn awkward(program: &str) -> Sweep {
    Sweep {
        program: program.to_string(),
        script: "/shared/it's a \"task\"/pick and place.task".into(),
        out: "/shared/100% sweep/out $1".into(),
        grid: [
            "--controller",
            "vss,pd",
            "--set",
            "crate.mass=0.5kg,1.5kg",
            "--set",
            "crate.friction=0.4, 0.6",
            "--seeds",
            "2",
        ]
        .map(String::from)
        .to_vec(),
        slices: 4,
    }
}

/// A program that writes its arguments, one per NUL, into `log`.
fn recorder(dir: &Path, name: &str, log: &Path) -> String {
    let path = dir.join(name);
    std::fs::write(
        &path,
        format!("#!/bin/bash\nprintf '%s\\0' \"$@\" > '{}'\n", log.display()),
    )
    .expect("write the recorder");
    make_executable(&path);
    path.to_str().expect("utf-8").to_string()
}

fn make_executable(path: &Path) {
    use std::os::unix::fs::PermissionsExt as _;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).expect("chmod");
}

fn nul_words(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).expect("the recorded words");
    let mut words: Vec<String> = text.split('\0').map(str::to_string).collect();
    words.pop();
    words
}

/// Runs `script` with bash, with `env` set and SLURM_CPUS_PER_TASK unset
/// unless given.
fn run_script(script: &str, env: &[(&str, &str)]) {
    let mut command = Command::new("bash");
    command
        .arg("-c")
        .arg(script)
        .env_remove("SLURM_CPUS_PER_TASK");
    for (k, v) in env {
        command.env(k, v);
    }
    let out = command.output().expect("bash");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_slice_runs_the_grid_of_its_task_with_the_cpus_it_was_given() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("argv");
    let program = recorder(dir.path(), "du'et \"bin\"", &log);
    let sweep = awkward(&program);
    let (array, merge) = jobs(&sweep);
    let expected = |task: &str, cpus: &str| -> Vec<String> {
        let mut words = vec!["compare".to_string(), sweep.script.clone()];
        words.extend(sweep.grid.iter().cloned());
        words.extend(
            [
                "--shard",
                &format!("{task}/4"),
                "--out",
                "/shared/100% sweep/out $1/shards",
                "--jobs",
                cpus,
                "--quiet",
            ]
            .map(String::from),
        );
        words
    };
    run_script(&array.script, &[("SLURM_ARRAY_TASK_ID", "3")]);
    assert_eq!(nul_words(&log), expected("3", "1"));
    run_script(
        &array.script,
        &[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_CPUS_PER_TASK", "8")],
    );
    assert_eq!(nul_words(&log), expected("1", "8"));

    run_script(&merge.script, &[]);
    assert_eq!(
        nul_words(&log),
        [
            "compare",
            &sweep.script,
            "--merge",
            "/shared/100% sweep/out $1/shards",
            "--out",
            &sweep.out
        ]
    );
    assert!(array.options.contains(&"--array=1-4".to_string()));
    // sbatch reads `%` in a log's name as a pattern.
    assert!(
        array
            .options
            .contains(&"--output=/shared/100%% sweep/out $1/logs/slice-%A_%a.out".to_string()),
        "{:?}",
        array.options
    );
    assert!(
        merge
            .options
            .contains(&"--output=/shared/100%% sweep/out $1/logs/merge-%j.out".to_string())
    );
}

#[test]
fn the_dry_run_submits_what_slurm_submits() {
    let dir = tempfile::tempdir().unwrap();
    let bin = dir.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    // An sbatch that keeps its arguments and its script, and gives ids.
    let calls = dir.path().join("calls");
    std::fs::create_dir(&calls).unwrap();
    let sbatch = bin.join("sbatch");
    std::fs::write(
        &sbatch,
        format!(
            "#!/bin/bash\nn=$(find '{c}' -name '*.args' | wc -l)\nprintf '%s\\0' \"$@\" > '{c}'/$n.args\n\
             cat > '{c}'/$n.script\necho \"$((41 + n));cluster\"\n",
            c = calls.display()
        ),
    )
    .unwrap();
    make_executable(&sbatch);
    let out = dir.path().join("it's out");
    let sweep = Sweep {
        out: out.to_str().unwrap().to_string(),
        ..awkward("/shared/duet")
    };
    let (array, merge) = jobs(&sweep);
    let extra = vec!["--partition=short q".to_string(), "--hold".to_string()];
    let text = dry_run(&sweep, &array, &merge, &extra);
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    run_script(&text, &[("PATH", &path)]);

    assert!(out.join("shards").is_dir() && out.join("logs").is_dir());
    let mut first = vec!["--parsable".to_string()];
    first.extend(array.options.iter().cloned());
    first.extend(extra.iter().cloned());
    assert_eq!(nul_words(&calls.join("0.args")), first);
    assert_eq!(
        std::fs::read_to_string(calls.join("0.script")).unwrap(),
        array.script
    );
    let mut second = vec!["--parsable".to_string()];
    second.extend(merge.options.iter().cloned());
    second.extend(extra.iter().cloned());
    second.push("--dependency=afterok:41".into());
    assert_eq!(nul_words(&calls.join("1.args")), second);
    assert_eq!(
        std::fs::read_to_string(calls.join("1.script")).unwrap(),
        merge.script
    );

    // And the same calls from duet itself.
    std::fs::remove_dir_all(&calls).unwrap();
    std::fs::create_dir(&calls).unwrap();
    let a = sbatch_job(&sbatch, &array, &extra, None).unwrap_or_else(|f| panic!("{}", f.message));
    let m =
        sbatch_job(&sbatch, &merge, &extra, Some(&a)).unwrap_or_else(|f| panic!("{}", f.message));
    assert_eq!((a.as_str(), m.as_str()), ("41", "42"));
    assert_eq!(nul_words(&calls.join("0.args")), first);
    assert_eq!(nul_words(&calls.join("1.args")), second);
    assert_eq!(
        std::fs::read_to_string(calls.join("0.script")).unwrap(),
        array.script
    );
}

const MOUNTS: &str = "\
/dev/vda / ext4 rw,relatime 0 0
tmpfs /dev/shm tmpfs rw 0 0
nfs:/home /home nfs4 rw 0 0
tmpfs /home/me/ram\\040disk tmpfs rw 0 0
ramfs /scratch/ram ramfs rw 0 0
";

#[test]
fn node_local_folders_and_memory_file_systems_are_found() {
    let local =
        |p: &str, tmpdir: Option<&str>| node_local(Path::new(p), MOUNTS, tmpdir.map(Path::new));
    assert_eq!(local("/tmp/sweep", None), Some(Local::Under("/tmp".into())));
    assert_eq!(local("/tmp", None), Some(Local::Under("/tmp".into())));
    assert_eq!(
        local("/dev/shm/x", None),
        Some(Local::Under("/dev/shm".into()))
    );
    assert_eq!(
        local("/var/tmp/x", None),
        Some(Local::Under("/var/tmp".into()))
    );
    assert_eq!(
        local("/local/job/x", Some("/local/job")),
        Some(Local::Under("/local/job".into()))
    );
    assert_eq!(
        local("/home/me/ram disk/out", None),
        Some(Local::Memory {
            mount: "/home/me/ram disk".into(),
            kind: "tmpfs".into()
        })
    );
    assert_eq!(
        local("/scratch/ram/out", None),
        Some(Local::Memory {
            mount: "/scratch/ram".into(),
            kind: "ramfs".into()
        })
    );
    // Shared or on disk, and names that merely begin like a local folder.
    assert_eq!(local("/home/me/sweep", None), None);
    assert_eq!(local("/home/me/ram diskette", None), None);
    assert_eq!(local("/tmpfiles/sweep", None), None);
    assert_eq!(local("/work/sweep", Some("/")), None);
    assert_eq!(local("/work/sweep", Some("relative")), None);
}

#[test]
fn the_array_and_the_dependency_are_set_by_duet() {
    for arg in [
        "--array=1-3",
        "-a",
        "-a1-3",
        "--dependency=afterany:1",
        "-d",
        "--dependency",
    ] {
        assert!(reserved(arg), "{arg}");
    }
    for arg in [
        "--account=x",
        "--partition=a",
        "-A",
        "-p",
        "--time=1",
        "--hold",
        "-c",
        "4",
    ] {
        assert!(!reserved(arg), "{arg}");
    }
}
