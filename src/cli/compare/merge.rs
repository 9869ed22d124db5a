//! `duet compare [FILE] --merge DIR...`: the shards' rows joined into the
//! table of the whole grid, once every shard is checked to be of the same
//! grid (its fingerprint), every case to lie in it and to be there once
//! (or twice the same), none to be missing, and FILE, when given, to be the
//! grid's script. A refusal is a command-line error (exit 2) naming the
//! shard files.

use std::path::{Path, PathBuf};

use duet::report::compare::{Comparison, Row};

use super::super::grid::{self, Fingerprint, MAX_CASES};
use super::super::outdir::Access;
use super::super::{Context, ExitStatus, output};
use super::{CompareArgs, finish, open_out};

/// One line of a shard file, as `--shard` writes it.
#[derive(serde::Deserialize)]
struct Line {
    names: Vec<String>,
    #[serde(default)]
    drawn: Vec<String>,
    grid: Fingerprint,
    row: Row,
}

/// Where a row was read.
#[derive(Clone, Copy)]
struct Place<'a> {
    file: &'a Path,
    line: usize,
}

impl std::fmt::Display for Place<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "`{}` line {}", self.file.display(), self.line)
    }
}

/// The first line's grid and columns, and where it was read.
struct First<'a> {
    grid: Fingerprint,
    names: Vec<String>,
    drawn: Vec<String>,
    at: Place<'a>,
}

/// The refusal of a merge.
fn refuse(message: String, help: Option<&str>) -> ExitStatus {
    eprintln!("error: {message}");
    if let Some(help) = help {
        eprintln!("  help: {help}");
    }
    ExitStatus::Usage
}

/// The shard files of `args`: the `.jsonl` files of each folder, sorted,
/// and each file named. A folder without one is refused.
fn shard_files(args: &[PathBuf]) -> Result<Vec<PathBuf>, ExitStatus> {
    let mut files = Vec::new();
    for p in args {
        if !p.is_dir() {
            files.push(p.clone());
            continue;
        }
        let entries = std::fs::read_dir(p).map_err(|e| {
            refuse(
                format!("cannot read the folder `{}`: {e}", p.display()),
                None,
            )
        })?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|f| f.extension().is_some_and(|x| x == "jsonl"))
            .collect();
        if found.is_empty() {
            return Err(refuse(
                format!(
                    "`{}` holds no shards: no `.jsonl` file is in it",
                    p.display()
                ),
                Some("give the folder that `duet compare ... --shard K/N --out DIR` wrote into"),
            ));
        }
        found.sort();
        files.extend(found);
    }
    Ok(files)
}

/// `files` named, the first few of them.
fn named(files: &[PathBuf]) -> String {
    let mut names: Vec<String> = files
        .iter()
        .take(4)
        .map(|f| format!("`{}`", f.display()))
        .collect();
    if files.len() > 4 {
        names.push(format!("{} more", files.len() - 4));
    }
    names.join(", ")
}

pub fn merge(ctx: &Context, args: &CompareArgs) -> ExitStatus {
    let files = match shard_files(&args.merge) {
        Ok(f) => f,
        Err(status) => return status,
    };
    let texts: Vec<String> = match files.iter().map(std::fs::read_to_string).collect() {
        Ok(t) => t,
        Err(_) => {
            let (f, e) = files
                .iter()
                .find_map(|f| std::fs::read_to_string(f).err().map(|e| (f, e)))
                .expect("a file failed to read");
            return refuse(
                format!("cannot read the shard `{}`: {e}", f.display()),
                None,
            );
        }
    };
    let mut first: Option<First> = None;
    let mut rows: Vec<(Row, Place)> = Vec::new();
    for (f, text) in files.iter().zip(&texts) {
        let lines = text.lines().enumerate();
        for (i, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
            let here = Place {
                file: f,
                line: i + 1,
            };
            let l: Line = match serde_json::from_str(line) {
                Ok(l) => l,
                Err(e) => {
                    return refuse(
                        format!("{here} is not a shard's row: {e}"),
                        Some("shards are the `.jsonl` files `duet compare --shard K/N` writes"),
                    );
                }
            };
            match &first {
                None if l.grid.cases > MAX_CASES => {
                    return refuse(
                        format!(
                            "{here}: the grid has {} cases; one command holds at most \
                             {MAX_CASES}",
                            l.grid.cases
                        ),
                        None,
                    );
                }
                None => {
                    first = Some(First {
                        grid: l.grid.clone(),
                        names: l.names,
                        drawn: l.drawn,
                        at: here,
                    })
                }
                Some(First { grid, at, .. }) => {
                    let differ = grid.differences(&l.grid);
                    if !differ.is_empty() {
                        return refuse(
                            format!(
                                "{at} and {here} are shards of different grids: they differ in {}",
                                differ.join("; ")
                            ),
                            Some(
                                "merge only the shards of one sweep: the same script, robot \
                                 file, duet, `--controller`, `--set`, `--seeds` and `--shard K/N`",
                            ),
                        );
                    }
                }
            }
            rows.push((l.row, here));
        }
    }
    let Some(First {
        grid, names, drawn, ..
    }) = first
    else {
        return refuse(format!("the shards {} hold no rows", named(&files)), None);
    };
    if let Some(file) = &args.file {
        let loaded = match duet::lang::source::load(file) {
            Ok(l) => l,
            Err(e) => return output::emit_load_error(ctx, args.format, &e),
        };
        if grid::hash(loaded.text.as_bytes()) != grid.script_hash {
            return refuse(
                format!(
                    "`{}` is not the script of the shards' grid: {} were made from `{}` \
                     ({}), and `{}` differs from it",
                    file.display(),
                    named(&files),
                    grid.script,
                    grid.script_hash,
                    file.display()
                ),
                Some("give the script the sweep ran, or leave FILE out"),
            );
        }
    }
    let cases = grid.cases as usize;
    if let Some((r, at)) = rows.iter().find(|(r, _)| r.case >= cases || r.of != cases) {
        return refuse(
            format!(
                "{at}: case {} is outside the grid of {cases} cases",
                r.case + 1
            ),
            None,
        );
    }
    rows.sort_by_key(|(r, _)| r.case);
    if let Some(pair) = rows
        .windows(2)
        .find(|w| w[0].0.case == w[1].0.case && w[0].0 != w[1].0)
    {
        return refuse(
            format!(
                "case {} is at {} and at {} with different rows",
                pair[0].0.case + 1,
                pair[0].1,
                pair[1].1
            ),
            Some("a shard of another run of the sweep is among them: keep one run's shards"),
        );
    }
    let mut rows: Vec<Row> = rows.into_iter().map(|(r, _)| r).collect();
    rows.dedup_by_key(|r| r.case);
    if rows.len() != cases {
        let missing: Vec<String> = (0..cases)
            .filter(|i| rows.binary_search_by_key(i, |r| r.case).is_err())
            .take(10)
            .map(|i| (i + 1).to_string())
            .collect();
        return refuse(
            format!(
                "the shards hold {} of {cases} cases; missing cases {} (numbered from 1); \
                 read from {}",
                rows.len(),
                missing.join(", "),
                named(&files)
            ),
            Some("run the slices that hold them (case C is in slice (C − 1) mod N + 1)"),
        );
    }
    let comparison = Comparison {
        script: grid.script,
        names,
        drawn,
        units: Default::default(),
        rows,
        summary: Vec::new(),
    };
    // Taken once the shards are found to make one grid: a refused merge
    // touches nothing.
    let out = match open_out(args, Access::Alone) {
        Ok(out) => out,
        Err(status) => return status,
    };
    finish(ctx, args, out.as_ref(), comparison)
}
