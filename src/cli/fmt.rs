//! `duet fmt`: scripts rewritten in the canonical layout (docs/fmt.md), in
//! place; `--check` changes nothing and prints what would change as a
//! unified diff; `-` formats standard input to standard output.
//!
//! Exit codes: 0 every script is formatted (or already was); 1 a script
//! would change (`--check`) or does not parse (its syntax errors are
//! reported as `duet check` reports them, and it is left as it is); 2 a file
//! or folder cannot be read or written, or a bad command line. Every file
//! named is dealt with, whatever happened to the ones before it.

use std::io::Write;
use std::path::{Path, PathBuf};

use duet::lang::format::format;
use duet::lang::source;
use duet::report::SourceFile;

use super::{Context, ExitStatus, Format, output};

#[derive(Debug, clap::Args)]
pub struct FmtArgs {
    /// Scripts to format, and folders: every `.task` file under a folder
    /// (hidden folders skipped). `-` formats standard input to standard
    /// output.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Change nothing: print a diff of each script that is not formatted,
    /// and exit with 1 if there is one.
    #[arg(long)]
    pub check: bool,
}

/// What became of one script.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outcome {
    Unchanged,
    /// Rewritten, or with `--check` would be.
    Changed,
    /// It does not parse: reported, and left as it is.
    SyntaxErrors,
    /// It cannot be read or written: reported.
    Io,
}

pub fn run(ctx: &Context, args: &FmtArgs) -> ExitStatus {
    let mut outcomes = Vec::new();
    for arg in &args.files {
        if arg.is_dir() {
            match task_files(arg) {
                Ok(files) => {
                    for file in files {
                        outcomes.push(one(ctx, &file, args.check));
                    }
                }
                Err(e) => {
                    eprintln!("error: cannot read the folder `{}`: {e}", arg.display());
                    outcomes.push(Outcome::Io);
                }
            }
        } else {
            outcomes.push(one(ctx, arg, args.check));
        }
    }
    let count = |o: Outcome| outcomes.iter().filter(|&&x| x == o).count();
    let files = |n: usize| format!("{n} file{}", if n == 1 { "" } else { "s" });
    let stdin_only = args.files.iter().all(|f| f.as_os_str() == "-");
    if !stdin_only {
        let changed = count(Outcome::Changed);
        let mut summary = match args.check {
            true => format!("{} would be formatted", files(changed)),
            false => format!("{} formatted", files(changed)),
        };
        summary += &format!(", {} already formatted", count(Outcome::Unchanged));
        let bad = count(Outcome::SyntaxErrors) + count(Outcome::Io);
        if bad > 0 {
            summary += &format!(", {} not formatted", files(bad));
        }
        eprintln!("{summary}");
    }
    if count(Outcome::Io) > 0 {
        ExitStatus::Error
    } else if count(Outcome::SyntaxErrors) > 0 || (args.check && count(Outcome::Changed) > 0) {
        ExitStatus::Failure
    } else {
        ExitStatus::Success
    }
}

/// Formats one script (`-`: standard input to standard output).
fn one(ctx: &Context, path: &Path, check: bool) -> Outcome {
    let stdin = path.as_os_str() == "-";
    let loaded = match source::load(path) {
        Ok(l) => l,
        Err(e) => {
            output::emit_load_error(ctx, Format::Human, &e);
            return Outcome::Io;
        }
    };
    let formatted = match format(&loaded.text) {
        Ok(f) => f,
        Err(errors) => {
            let file = SourceFile::new(loaded.name, loaded.text);
            output::emit(
                ctx,
                Format::Human,
                &file,
                &duet::report::finding::of_lang(&errors),
            );
            return Outcome::SyntaxErrors;
        }
    };
    let outcome = if formatted == loaded.text {
        Outcome::Unchanged
    } else {
        Outcome::Changed
    };
    let mut stdout = std::io::stdout().lock();
    if check {
        if outcome == Outcome::Changed {
            let diff = similar::TextDiff::from_lines(&loaded.text, &formatted)
                .unified_diff()
                .context_radius(3)
                .header(&loaded.name, &format!("{} (formatted)", loaded.name))
                .to_string();
            let _ = stdout.write_all(diff.as_bytes());
        }
        return outcome;
    }
    if stdin {
        let _ = stdout.write_all(formatted.as_bytes());
        return outcome;
    }
    if outcome == Outcome::Changed
        && let Err(e) = write_atomically(path, &formatted)
    {
        eprintln!("error: cannot write `{}`: {e}", path.display());
        return Outcome::Io;
    }
    outcome
}

/// Every `.task` file under `dir`, sorted, skipping hidden folders and not
/// following links to folders.
fn task_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut folders = vec![dir.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder)? {
            let entry = entry?;
            let path = entry.path();
            let hidden = entry.file_name().to_string_lossy().starts_with('.');
            let kind = entry.file_type()?;
            if kind.is_dir() {
                if !hidden {
                    folders.push(path);
                }
            } else if path.extension().is_some_and(|e| e == "task") {
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Replaces the file `path` (through links) by `text` in one step: a new
/// file beside it with the old one's permissions, renamed over it, so that
/// the script is never half written.
fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let real = std::fs::canonicalize(path)?;
    let dir = real.parent().unwrap_or(Path::new("."));
    let name = real
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let permissions = std::fs::metadata(&real)?.permissions();
    let mut attempt = 0;
    let (temporary, mut file) = loop {
        let temporary = dir.join(format!(".{name}.{}.{attempt}.fmt", std::process::id()));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)
        {
            Ok(file) => break (temporary, file),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => {
                attempt += 1;
            }
            Err(e) => return Err(e),
        }
    };
    let written = file
        .write_all(text.as_bytes())
        .and_then(|()| file.set_permissions(permissions))
        .and_then(|()| file.sync_all())
        .and_then(|()| std::fs::rename(&temporary, &real));
    if written.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    written
}
