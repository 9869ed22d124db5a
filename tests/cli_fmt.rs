//! `duet fmt`: the shipped scripts are formatted; files and folders are
//! rewritten in place through a temporary file, keeping their permissions
//! and links; `--check` changes nothing and prints a diff; `-` formats
//! standard input; a script that does not parse is reported as `duet check`
//! reports it and left as it is while the others are formatted; exit codes
//! 0, 1 and 2.

mod common;

use std::path::Path;

use common::{duet, duet_in};

const MESSY: &str = "object crate { size 8 cm x 12 cm mass 0.5 kg at (0.22 m,-0.70 m) }\nfixture table {\n box from (0.05 m, -0.90 m) to (0.55 m, -0.76 m)\n}\ntask t {\n    approach both to crate in 2 s # go\n}\n";

fn formatted(text: &str) -> String {
    duet::lang::format::format(text).expect("parses")
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).expect("read")
}

#[test]
fn the_shipped_scripts_are_formatted() {
    let out = duet(&["fmt", "--check", "tasks/"]);
    assert_eq!(out.code, 0, "{}{}", out.stdout, out.stderr);
    assert!(out.stdout.is_empty(), "{}", out.stdout);
    assert!(
        out.stderr
            .contains("0 files would be formatted, 4 already formatted")
    );
}

#[test]
fn files_and_folders_are_rewritten_in_place() {
    let dir = tempfile::tempdir().expect("temp dir");
    let root = dir.path();
    std::fs::create_dir_all(root.join("sub/deeper")).expect("mkdir");
    std::fs::create_dir_all(root.join(".hidden")).expect("mkdir");
    let files = [
        root.join("a.task"),
        root.join("sub/b.task"),
        root.join("sub/deeper/c.task"),
    ];
    for f in &files {
        std::fs::write(f, MESSY).expect("write");
    }
    std::fs::write(root.join("sub/notes.txt"), MESSY).expect("write");
    std::fs::write(root.join(".hidden/d.task"), MESSY).expect("write");
    let already = root.join("sub/done.task");
    std::fs::write(&already, formatted(MESSY)).expect("write");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::Permissions::from_mode(0o640);
        std::fs::set_permissions(&files[0], mode).expect("chmod");
    }
    let out = duet_in(root, &["fmt", "."], None);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stdout.is_empty());
    assert!(
        out.stderr
            .contains("3 files formatted, 1 already formatted"),
        "{}",
        out.stderr
    );
    for f in &files {
        assert_eq!(read(f), formatted(MESSY), "{}", f.display());
    }
    // Not a script, or in a hidden folder: left alone.
    assert_eq!(read(&root.join("sub/notes.txt")), MESSY);
    assert_eq!(read(&root.join(".hidden/d.task")), MESSY);
    // No temporary file is left behind.
    for folder in [
        root.to_path_buf(),
        root.join("sub"),
        root.join("sub/deeper"),
    ] {
        let names: Vec<String> = std::fs::read_dir(&folder)
            .expect("read dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        assert!(!names.iter().any(|n| n.ends_with(".fmt")), "{names:?}");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&files[0])
            .expect("stat")
            .permissions()
            .mode();
        assert_eq!(mode & 0o777, 0o640);
    }
    // A second run changes nothing.
    let out = duet_in(root, &["fmt", "a.task", "sub"], None);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(
        out.stderr
            .contains("0 files formatted, 4 already formatted"),
        "{}",
        out.stderr
    );
}

#[cfg(unix)]
#[test]
fn a_link_is_written_through() {
    let dir = tempfile::tempdir().expect("temp dir");
    let real = dir.path().join("real.task");
    let link = dir.path().join("link.task");
    std::fs::write(&real, MESSY).expect("write");
    std::os::unix::fs::symlink(&real, &link).expect("symlink");
    let out = duet_in(dir.path(), &["fmt", "link.task"], None);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(
        std::fs::symlink_metadata(&link)
            .expect("stat")
            .file_type()
            .is_symlink()
    );
    assert_eq!(read(&real), formatted(MESSY));
}

#[test]
fn check_changes_nothing_and_prints_a_diff() {
    let dir = tempfile::tempdir().expect("temp dir");
    let messy = dir.path().join("messy.task");
    let clean = dir.path().join("clean.task");
    std::fs::write(&messy, MESSY).expect("write");
    std::fs::write(&clean, formatted(MESSY)).expect("write");
    let out = duet_in(
        dir.path(),
        &["fmt", "--check", "messy.task", "clean.task"],
        None,
    );
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert_eq!(read(&messy), MESSY);
    assert!(
        out.stdout
            .starts_with("--- messy.task\n+++ messy.task (formatted)\n@@ "),
        "{}",
        out.stdout
    );
    assert!(
        out.stdout
            .contains("\n-    approach both to crate in 2 s # go\n")
    );
    assert!(
        out.stdout
            .contains("\n+  approach both to crate in 2 s  # go\n")
    );
    assert!(!out.stdout.contains("clean.task"));
    assert!(
        out.stderr
            .contains("1 file would be formatted, 1 already formatted")
    );
    let out = duet_in(dir.path(), &["fmt", "--check", "clean.task"], None);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(out.stdout.is_empty());
}

#[test]
fn standard_input_goes_to_standard_output() {
    let out = duet_in(common::root(), &["fmt", "-"], Some(MESSY.as_bytes()));
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(out.stdout, formatted(MESSY));
    assert!(out.stderr.is_empty(), "{}", out.stderr);
    let out = duet_in(
        common::root(),
        &["fmt", "--check", "-"],
        Some(MESSY.as_bytes()),
    );
    assert_eq!(out.code, 1);
    assert!(
        out.stdout
            .starts_with("--- <stdin>\n+++ <stdin> (formatted)\n")
    );
    let out = duet_in(
        common::root(),
        &["fmt", "-"],
        Some(b"task t {\n  wait\n}\n"),
    );
    assert_eq!(out.code, 1);
    assert!(out.stdout.is_empty(), "{}", out.stdout);
    assert!(
        out.stderr.contains("duet::syntax::unexpected"),
        "{}",
        out.stderr
    );
}

#[test]
fn a_script_that_does_not_parse_is_reported_as_check_does_and_left_alone() {
    let dir = tempfile::tempdir().expect("temp dir");
    let shipped = read(&common::root().join("tasks/pick_and_place.task"));
    let broken = shipped.replace("retreat both by 6 cm in 1 s", "retreat both by   6 cm in");
    assert_ne!(broken, shipped);
    std::fs::write(dir.path().join("broken.task"), &broken).expect("write");
    std::fs::write(dir.path().join("good.task"), MESSY).expect("write");
    let out = duet_in(
        dir.path(),
        &["--color", "never", "fmt", "broken.task", "good.task"],
        None,
    );
    assert_eq!(out.code, 1, "{}", out.stderr);
    assert_eq!(read(&dir.path().join("broken.task")), broken);
    assert_eq!(read(&dir.path().join("good.task")), formatted(MESSY));
    let check = duet_in(
        dir.path(),
        &["--color", "never", "check", "broken.task"],
        None,
    );
    assert_eq!(check.code, 1);
    assert!(check.stderr.contains("duet::syntax::unexpected"));
    assert_eq!(
        out.stderr,
        check.stderr + "1 file formatted, 0 already formatted, 1 file not formatted\n"
    );
}

#[test]
fn files_that_cannot_be_read_exit_with_2_and_the_rest_are_formatted() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("good.task"), MESSY).expect("write");
    std::fs::write(dir.path().join("bytes.task"), b"task t {\xff}\n").expect("write");
    let out = duet_in(
        dir.path(),
        &["fmt", "missing.task", "bytes.task", "good.task"],
        None,
    );
    assert_eq!(out.code, 2, "{}", out.stderr);
    assert!(out.stderr.contains("no such file"), "{}", out.stderr);
    assert!(out.stderr.contains("duet::input::utf8"), "{}", out.stderr);
    assert_eq!(read(&dir.path().join("good.task")), formatted(MESSY));
    assert_eq!(
        std::fs::read(dir.path().join("bytes.task")).expect("read"),
        b"task t {\xff}\n"
    );
    // No file named: a bad command line.
    assert_eq!(duet(&["fmt"]).code, 2);
}
