//! `duet compare ... --slurm N`: the sweep as a Slurm job array of N
//! `--shard K/N` slices and a merge job that waits for all of them
//! (`--dependency=afterok`), submitted with `sbatch`. The batch scripts are
//! built here from the parsed command line, with absolute paths, so a node
//! runs exactly what the submit host would; `--slurm-dry-run` prints them.
//! See docs/compare.md.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use super::{ExitStatus, Format};

#[derive(Debug, clap::Args)]
pub struct SlurmArgs {
    /// Submit the sweep to Slurm as a job array of N slices and a merge
    /// job that writes compare.csv into `--out` once every slice succeeded.
    #[arg(
        long,
        value_name = "N",
        value_parser = slices,
        requires = "out",
        conflicts_with_all = ["shard", "merge", "jobs"]
    )]
    pub slurm: Option<usize>,
    /// An option for both `sbatch` calls, e.g. `--slurm-arg=--partition=short`
    /// or `--slurm-arg=--cpus-per-task=8` (repeatable).
    #[arg(
        long = "slurm-arg",
        value_name = "ARG",
        allow_hyphen_values = true,
        requires = "slurm"
    )]
    pub slurm_arg: Vec<String>,
    /// Print what `--slurm` would submit, and submit nothing.
    #[arg(long, requires = "slurm")]
    pub slurm_dry_run: bool,
}

/// `--slurm N`: at least one slice.
fn slices(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(0) => Err("a job array needs at least one task: give N ≥ 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!(
            "`{text}` is not a number of slices, e.g. `--slurm 8`"
        )),
    }
}

/// What to submit, as `duet compare` read its command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Submission {
    /// The script (`-` for standard input, which is refused).
    pub file: PathBuf,
    /// `--out`.
    pub out: PathBuf,
    /// The options that make the grid, as words of a command line, which
    /// every slice is given the same.
    pub grid: Vec<String>,
    /// `--slurm N`.
    pub slices: usize,
    /// `--slurm-arg`, for both `sbatch` calls.
    pub extra: Vec<String>,
    /// `--slurm-dry-run`.
    pub dry_run: bool,
    pub format: Format,
}

/// The places the two jobs run from: absolute, and the same on every node.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// duet itself.
    pub program: String,
    pub script: String,
    /// `--out`: compare.csv lands here, the slices in `shards/`, the logs
    /// in `logs/`.
    pub out: String,
    /// The options that make the grid, as words of a command line.
    pub grid: Vec<String>,
    pub slices: usize,
}

impl Sweep {
    /// Where the slices write their JSON lines.
    fn shards(&self) -> PathBuf {
        Path::new(&self.out).join("shards")
    }

    /// Where every job writes its output.
    fn logs(&self) -> PathBuf {
        Path::new(&self.out).join("logs")
    }
}

/// `n thing` or `n things`.
fn count(n: usize, thing: &str) -> String {
    format!("{n} {thing}{}", if n == 1 { "" } else { "s" })
}

/// One `sbatch` call: its options and the batch script it reads.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    pub options: Vec<String>,
    pub script: String,
}

/// Why the sweep was not submitted.
#[derive(Debug)]
enum Refusal {
    Stdin,
    TooManySlices {
        slices: usize,
        cases: usize,
    },
    NotUtf8(PathBuf),
    Unresolved {
        what: Place,
        path: PathBuf,
        error: std::io::Error,
    },
    NodeLocal {
        what: Place,
        path: String,
        why: Local,
    },
    Reserved(String),
    EarlierShards(String),
    NoSbatch,
    Refused {
        job: Role,
        status: String,
        message: String,
        /// The array already submitted, when the merge was refused.
        array: Option<String>,
    },
    Write {
        path: String,
        error: std::io::Error,
    },
}

/// What a path names.
#[derive(Debug, Clone, Copy)]
enum Place {
    Program,
    Script,
    Out,
}

impl Place {
    fn name(self) -> &'static str {
        match self {
            Place::Program => "duet itself",
            Place::Script => "the script",
            Place::Out => "`--out`",
        }
    }
}

/// The two jobs.
#[derive(Debug, Clone, Copy)]
enum Role {
    Slices,
    Merge,
}

impl Role {
    fn name(self) -> &'static str {
        match self {
            Role::Slices => "the job array of the slices",
            Role::Merge => "the merge job",
        }
    }
}

/// Why a path is taken to be on a file system of this machine alone.
#[derive(Debug, Clone, PartialEq)]
pub enum Local {
    /// Under a folder that is each machine's own (`/tmp`, `$TMPDIR`, ...).
    Under(String),
    /// On a file system in memory (`tmpfs`, `ramfs`) mounted there.
    Memory { mount: String, kind: String },
}

impl Refusal {
    fn status(&self) -> ExitStatus {
        match self {
            Refusal::Write { .. } => ExitStatus::Failure,
            _ => ExitStatus::Usage,
        }
    }

    fn message(&self) -> String {
        match self {
            Refusal::Stdin => {
                "`--slurm` needs the script as a file the nodes can read, not standard input".into()
            }
            Refusal::TooManySlices { slices, cases } => format!(
                "`--slurm {slices}` asks for {} of a grid of {}",
                count(*slices, "slice"),
                count(*cases, "case")
            ),
            Refusal::NotUtf8(path) => format!(
                "`{}` is not valid UTF-8: it cannot be written into a batch script",
                path.display()
            ),
            Refusal::Unresolved { what, path, error } => format!(
                "cannot find where {} (`{}`) is: {error}",
                what.name(),
                path.display()
            ),
            Refusal::NodeLocal { what, path, why } => {
                let why = match why {
                    Local::Under(dir) => format!("under `{dir}`"),
                    Local::Memory { mount, kind } => format!("on {kind} at `{mount}`"),
                };
                format!(
                    "{} (`{path}`) is {why}, which each node has to itself: \
                     the jobs on other nodes would not see it",
                    what.name()
                )
            }
            Refusal::Reserved(arg) => {
                format!("`--slurm-arg={arg}`: duet sets the job array and the dependency itself")
            }
            Refusal::EarlierShards(dir) => {
                format!("`{dir}` already holds the shards of an earlier sweep")
            }
            Refusal::NoSbatch => "there is no `sbatch` on PATH to submit the sweep with".into(),
            Refusal::Refused {
                job,
                status,
                message,
                ..
            } => {
                let message = message.trim();
                format!(
                    "sbatch refused {} ({status}){}{message}",
                    job.name(),
                    if message.is_empty() { "" } else { ":\n" }
                )
            }
            Refusal::Write { path, error } => format!("cannot make `{path}`: {error}"),
        }
    }

    fn help(&self) -> Option<String> {
        Some(match self {
            Refusal::Stdin => "save the script to a file on a shared file system".into(),
            Refusal::TooManySlices { cases, .. } => {
                format!("give at most `--slurm {cases}`: one slice per case")
            }
            Refusal::NodeLocal { .. } => "the script, `--out` and duet must be on a shared file \
                 system that every node mounts at the same place (a home or project folder)"
                .into(),
            Refusal::Reserved(_) => "the array is `--array=1-N` of `--slurm N` and the merge \
                 waits for it (`afterok`); to run fewer slices at once, use `scontrol update \
                 JobId=ARRAY ArrayTaskThrottle=K` after submitting"
                .into(),
            Refusal::EarlierShards(_) => {
                "choose another `--out`, or merge those shards first and remove them".into()
            }
            Refusal::NoSbatch => "run duet on a Slurm submit host, or see what would be \
                 submitted with `--slurm-dry-run`"
                .into(),
            Refusal::Refused {
                array: Some(array), ..
            } => format!(
                "the slices were submitted as job {array}: cancel them with `scancel {array}`"
            ),
            Refusal::Refused { array: None, .. } => "the `--slurm-arg`s go to sbatch as given: \
                 check them against `sinfo` and the cluster's rules (partition, account, time)"
                .into(),
            _ => return None,
        })
    }
}

/// Submits the sweep of `cases` cases that `what` describes, or prints
/// it with `--slurm-dry-run`.
pub fn submit(what: &Submission, cases: usize) -> ExitStatus {
    match submit_or_refuse(what, cases) {
        Ok(status) => status,
        Err(refusal) => {
            eprintln!("error: {}", refusal.message());
            if let Some(help) = refusal.help() {
                eprintln!("  help: {help}");
            }
            refusal.status()
        }
    }
}

fn submit_or_refuse(what: &Submission, cases: usize) -> Result<ExitStatus, Refusal> {
    let slices = what.slices;
    if slices > cases {
        return Err(Refusal::TooManySlices { slices, cases });
    }
    if let Some(arg) = what.extra.iter().find(|a| reserved(a)) {
        return Err(Refusal::Reserved(arg.clone()));
    }
    let sweep = sweep(what)?;
    let (array, merge) = jobs(&sweep);
    if what.dry_run {
        print!("{}", dry_run(&sweep, &array, &merge, &what.extra));
        return Ok(ExitStatus::Success);
    }
    let sbatch = on_path("sbatch").ok_or(Refusal::NoSbatch)?;
    if has_shards(&sweep.shards()) {
        return Err(Refusal::EarlierShards(sweep.shards().display().to_string()));
    }
    for dir in [sweep.shards(), sweep.logs()] {
        std::fs::create_dir_all(&dir).map_err(|error| Refusal::Write {
            path: dir.display().to_string(),
            error,
        })?;
    }
    let extra = &what.extra;
    let array_id =
        sbatch_job(&sbatch, &array, extra, None).map_err(|e| e.of(Role::Slices, None))?;
    let merge_id = sbatch_job(&sbatch, &merge, extra, Some(&array_id))
        .map_err(|e| e.of(Role::Merge, Some(array_id.clone())))?;
    let logs = sweep.logs();
    match what.format {
        Format::Json => {
            let json = serde_json::json!({
                "array_job": array_id,
                "merge_job": merge_id,
                "slices": slices,
                "cases": cases,
                "out": sweep.out,
                "logs": logs,
            });
            println!("{json:#}");
        }
        Format::Human => {
            println!(
                "submitted {} of {} as job array {array_id}",
                count(slices, "slice"),
                count(cases, "case")
            );
            println!(
                "submitted their merge as job {merge_id}: it starts once every slice has \
                 succeeded and writes {}",
                Path::new(&sweep.out).join("compare.csv").display()
            );
            println!("logs: {}", logs.display());
        }
    }
    Ok(ExitStatus::Success)
}

/// An option of sbatch that would undo the sweep's shape.
fn reserved(arg: &str) -> bool {
    ["--array", "--dependency", "-a", "-d"]
        .iter()
        .any(|o| arg.starts_with(o))
}

/// Whether `dir` holds any `.jsonl` file.
fn has_shards(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries
            .filter_map(Result::ok)
            .any(|e| e.path().extension().is_some_and(|x| x == "jsonl"))
    })
}

/// The sweep's places, resolved and checked against node-local folders.
fn sweep(what: &Submission) -> Result<Sweep, Refusal> {
    let file = what.file.as_path();
    if file.as_os_str() == "-" {
        return Err(Refusal::Stdin);
    }
    let program = std::env::current_exe().map_err(|error| Refusal::Unresolved {
        what: Place::Program,
        path: PathBuf::from("duet"),
        error,
    })?;
    let out = what.out.as_path();
    let mounts = std::fs::read_to_string("/proc/mounts").unwrap_or_default();
    let tmpdir = std::env::var_os("TMPDIR").map(PathBuf::from);
    let place = |what: Place, path: &Path| -> Result<String, Refusal> {
        let resolved = resolve(path).map_err(|error| Refusal::Unresolved {
            what,
            path: path.to_path_buf(),
            error,
        })?;
        let text = resolved
            .to_str()
            .ok_or_else(|| Refusal::NotUtf8(resolved.clone()))?
            .to_string();
        match node_local(&resolved, &mounts, tmpdir.as_deref()) {
            Some(why) => Err(Refusal::NodeLocal {
                what,
                path: text,
                why,
            }),
            None => Ok(text),
        }
    };
    Ok(Sweep {
        program: place(Place::Program, &program)?,
        script: place(Place::Script, file)?,
        out: place(Place::Out, out)?,
        grid: what.grid.clone(),
        slices: what.slices,
    })
}

/// `path` made absolute with every link resolved; the part that does not
/// exist yet (an `--out` to be made) is appended as given.
fn resolve(path: &Path) -> std::io::Result<PathBuf> {
    let absolute = std::path::absolute(path)?;
    let mut existing = absolute.as_path();
    let mut rest = Vec::new();
    loop {
        match existing.canonicalize() {
            Ok(found) => {
                let mut found = found;
                for part in rest.iter().rev() {
                    found.push(part);
                }
                return Ok(found);
            }
            Err(e) => {
                let (Some(parent), Some(name)) = (existing.parent(), existing.file_name()) else {
                    return Err(e);
                };
                rest.push(name.to_os_string());
                existing = parent;
            }
        }
    }
}

/// Folders each machine has to itself, whatever file system holds them.
const LOCAL_FOLDERS: [&str; 5] = ["/tmp", "/var/tmp", "/dev/shm", "/run", "/var/run"];

/// Whether `path` (absolute, resolved) is likely on this machine alone:
/// under `/tmp`, `/var/tmp`, `/dev/shm`, `/run` or `$TMPDIR`, or on a
/// file system in memory (by `mounts`, the text of /proc/mounts). A
/// heuristic: a local disk mounted elsewhere is not caught.
pub fn node_local(path: &Path, mounts: &str, tmpdir: Option<&Path>) -> Option<Local> {
    let tmpdir = tmpdir.filter(|t| t.is_absolute() && t.parent().is_some());
    for dir in LOCAL_FOLDERS.iter().map(Path::new).chain(tmpdir) {
        if path.starts_with(dir) {
            return Some(Local::Under(dir.display().to_string()));
        }
    }
    // The mount that holds `path` is the longest mount point it is under.
    let holder = mounts
        .lines()
        .filter_map(|line| {
            let mut fields = line.split_whitespace();
            let (_, point, kind) = (fields.next()?, fields.next()?, fields.next()?);
            Some((unescape(point), kind))
        })
        .filter(|(point, _)| path.starts_with(point))
        .max_by_key(|(point, _)| point.components().count())?;
    let (point, kind) = holder;
    matches!(kind, "tmpfs" | "ramfs").then(|| Local::Memory {
        mount: point.display().to_string(),
        kind: kind.to_string(),
    })
}

/// A mount point of /proc/mounts, whose spaces and tabs are octal escapes.
fn unescape(field: &str) -> PathBuf {
    let bytes = field.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let octal = bytes.get(i + 1..i + 4).and_then(|d| {
            let d = std::str::from_utf8(d).ok()?;
            u8::from_str_radix(d, 8).ok()
        });
        match (bytes[i], octal) {
            (b'\\', Some(b)) => {
                out.push(b);
                i += 4;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    PathBuf::from(String::from_utf8_lossy(&out).into_owned())
}

/// `name` in a folder of PATH, as a file.
fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// The two jobs of a sweep: the array of slices and the merge. The options
/// are sbatch's, beside `--parsable`, the user's `--slurm-arg`s and the
/// merge's dependency, which [`sbatch_job`] adds.
pub fn jobs(sweep: &Sweep) -> (Job, Job) {
    let shards = sweep.shards().display().to_string();
    let logs = sweep.logs().display().to_string();
    // sbatch reads `%` in a log's name as a pattern: `%%` is a `%`.
    let log = |name: &str| format!("--output={}/{name}", logs.replace('%', "%%"));
    let n = sweep.slices;
    let mut slice = format!(
        "#!/bin/bash\n# Slice $SLURM_ARRAY_TASK_ID of {n} of a duet compare sweep.\n\
         exec {} compare {} \\\n",
        quote(&sweep.program),
        quote(&sweep.script)
    );
    for pair in sweep.grid.chunks(2) {
        let words: Vec<String> = pair.iter().map(|w| quote(w)).collect();
        let _ = writeln!(slice, "  {} \\", words.join(" "));
    }
    let _ = writeln!(
        slice,
        "  --shard \"$SLURM_ARRAY_TASK_ID/{n}\" --out {} \\\n  \
         --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\" --quiet",
        quote(&shards)
    );
    let merge = format!(
        "#!/bin/bash\n# The merge of the {n} slices of a duet compare sweep.\n\
         exec {} compare {} --merge {} --out {}\n",
        quote(&sweep.program),
        quote(&sweep.script),
        quote(&shards),
        quote(&sweep.out)
    );
    let chdir = format!("--chdir={}", sweep.out);
    (
        Job {
            options: vec![
                "--job-name=duet-slices".into(),
                format!("--array=1-{n}"),
                chdir.clone(),
                log("slice-%A_%a.out"),
            ],
            script: slice,
        },
        Job {
            options: vec!["--job-name=duet-merge".into(), chdir, log("merge-%j.out")],
            script: merge,
        },
    )
}

/// What `--slurm-dry-run` prints: a bash script that submits the two jobs
/// as duet would, each batch script in a here-document.
pub fn dry_run(sweep: &Sweep, array: &Job, merge: &Job, extra: &[String]) -> String {
    let words = |job: &Job| -> String {
        job.options
            .iter()
            .chain(extra)
            .map(|w| quote(w))
            .collect::<Vec<_>>()
            .join(" ")
    };
    format!(
        "#!/bin/bash\n\
         # What `duet compare --slurm {n}` submits: {n} slices as a job array, then\n\
         # their merge, which starts once every slice has succeeded.\n\
         set -euo pipefail\n\
         mkdir -p {shards} {logs}\n\
         array=$(sbatch --parsable {array_options} <<'DUET_SLICES'\n\
         {array_script}DUET_SLICES\n\
         )\n\
         sbatch --parsable {merge_options} --dependency=afterok:\"${{array%%;*}}\" <<'DUET_MERGE'\n\
         {merge_script}DUET_MERGE\n",
        n = sweep.slices,
        shards = quote(&sweep.shards().display().to_string()),
        logs = quote(&sweep.logs().display().to_string()),
        array_options = words(array),
        array_script = array.script,
        merge_options = words(merge),
        merge_script = merge.script,
    )
}

/// Why one sbatch call gave no job id.
struct Failed {
    status: String,
    message: String,
}

impl Failed {
    fn of(self, job: Role, array: Option<String>) -> Refusal {
        Refusal::Refused {
            job,
            status: self.status,
            message: self.message,
            array,
        }
    }
}

/// Submits `job` (after `after`, when given) and returns its id.
fn sbatch_job(
    sbatch: &Path,
    job: &Job,
    extra: &[String],
    after: Option<&str>,
) -> Result<String, Failed> {
    let mut command = Command::new(sbatch);
    command.arg("--parsable").args(&job.options).args(extra);
    if let Some(id) = after {
        command.arg(format!("--dependency=afterok:{id}"));
    }
    let failed = |status: String, message: String| Failed { status, message };
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| failed("it could not be started".into(), e.to_string()))?;
    if let Some(mut stdin) = child.stdin.take() {
        // A refusal before reading the script shows in the status below.
        let _ = stdin.write_all(job.script.as_bytes());
    }
    let output = child
        .wait_with_output()
        .map_err(|e| failed("it did not finish".into(), e.to_string()))?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    // `--parsable` prints `ID` or `ID;CLUSTER`.
    let id = stdout.trim().split(';').next().unwrap_or("").trim();
    if !output.status.success() {
        return Err(failed(output.status.to_string(), stderr));
    }
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(failed(
            format!("it printed `{}` for a job id", stdout.trim()),
            stderr,
        ));
    }
    Ok(id.to_string())
}

/// `word` as bash reads it back: bare when it holds no character the shell
/// treats specially, else in single quotes (`'` as `'\''`), and with
/// `$'...'` for control characters so that no word spans lines.
pub fn quote(word: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "_@%+=:,./-".contains(c);
    if !word.is_empty() && word.chars().all(plain) {
        return word.to_string();
    }
    if word.chars().any(char::is_control) {
        let mut out = String::from("$'");
        for c in word.chars() {
            match c {
                '\'' | '\\' => {
                    out.push('\\');
                    out.push(c);
                }
                c if (c as u32) < 0x80 && c.is_control() => {
                    let _ = write!(out, "\\x{:02x}", c as u32);
                }
                c if c.is_control() => {
                    let _ = write!(out, "\\u{:04x}", c as u32);
                }
                c => out.push(c),
            }
        }
        out.push('\'');
        return out;
    }
    format!("'{}'", word.replace('\'', r"'\''"))
}

#[cfg(test)]
mod tests;
