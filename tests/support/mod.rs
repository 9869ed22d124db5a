//! What the report and compare tests share: running duet, a scratch
//! folder, and headless Chromium.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs duet in the crate's folder: (exit code, stdout, stderr).
pub fn duet(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_duet"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .expect("spawn duet");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

pub fn path_str(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// The shipped tasks.
pub fn tasks() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks");
    let mut tasks: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("tasks/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "task"))
        .collect();
    tasks.sort();
    tasks
}

/// A short script that runs in a fraction of a second.
pub const SHORT: &str = "\
# Two arms reach for a box and take it.
fixture table {
  box from (0.05 m, -0.90 m) to (0.55 m, -0.76 m)
}
object crate {
  size 8 cm x 12 cm
  mass 0.5 kg
  at (0.22 m, -0.70 m)
}
task reach {
  approach both to crate in 1 s
  grasp crate with 12 N friction 0.6 in 0.5 s
}
";

/// The Chromium binary, if there is one. Without one the browser tests
/// skip, except under CI, which must have it (.ci/run installs it).
pub fn chromium() -> Option<PathBuf> {
    let names = ["chromium", "chromium-browser", "google-chrome", "chrome"];
    let found = std::env::var_os("DUET_CHROMIUM")
        .map(PathBuf::from)
        .or_else(|| {
            let path = std::env::var_os("PATH")?;
            std::env::split_paths(&path)
                .flat_map(|d| names.iter().map(move |n| d.join(n)))
                .find(|p| p.is_file())
        });
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but no chromium binary was found: install Debian's `chromium` (.ci/run does)"
        );
        eprintln!("skipped: no chromium binary on PATH (set DUET_CHROMIUM or install `chromium`)");
    }
    found
}

/// Runs headless Chromium on `page` with `extra` flags and a new empty
/// profile; returns its standard output.
pub fn browse(chromium: &Path, page: &Path, extra: &[&str]) -> String {
    let profile = tempfile::tempdir().expect("profile dir");
    let url = format!("file://{}", path_str(&page.canonicalize().expect("page")));
    let out = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=3000",
        ])
        .arg(format!("--user-data-dir={}", path_str(profile.path())))
        .args(extra)
        .arg(url)
        .output()
        .expect("spawn chromium");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The text of the top-level number `name` in pretty-printed JSON.
pub fn number_text<'a>(json: &'a str, name: &str) -> &'a str {
    let key = format!("\n  \"{name}\": ");
    let start = json.find(&key).unwrap_or_else(|| panic!("no {name}")) + key.len();
    let rest = &json[start..];
    rest[..rest.find([',', '\n']).unwrap_or(rest.len())].trim()
}
