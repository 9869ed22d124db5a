//! The frame stays put: no room of `src/` imports a room it is not allowed
//! to. The imports are the table of docs/architecture.md (between
//! `<!-- layering:begin -->` and `<!-- layering:end -->`); this test reads
//! every `crate::` path of every file of every room and checks it there.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// room → the rooms it may import, from docs/architecture.md.
fn documented() -> BTreeMap<String, BTreeSet<String>> {
    rows().into_iter().collect()
}

/// The rows of the layering table of docs/architecture.md, top to bottom.
fn rows() -> Vec<(String, BTreeSet<String>)> {
    let doc = std::fs::read_to_string(root().join("docs/architecture.md"))
        .unwrap_or_else(|e| panic!("read docs/architecture.md: {e}"));
    let begin = doc
        .find("<!-- layering:begin -->")
        .expect("layering:begin marker");
    let end = doc
        .find("<!-- layering:end -->")
        .expect("layering:end marker");
    let mut table = Vec::new();
    for line in doc[begin..end].lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let room = cells[1].trim_matches('`').to_string();
        let allowed = names_in(cells[2]);
        table.push((room, allowed));
    }
    assert!(
        table.len() >= 10,
        "the layering table is too short: {table:?}"
    );
    table
}

/// The back-quoted names of a table cell.
fn names_in(cell: &str) -> BTreeSet<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// The rooms of `src/`: each folder, and each file beside lib.rs and main.rs.
fn rooms() -> BTreeMap<String, Vec<PathBuf>> {
    let src = root().join("src");
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(&src).expect("read src") {
        let path = entry.expect("dir entry").path();
        let name = path
            .file_stem()
            .and_then(|n| n.to_str())
            .expect("file name")
            .to_string();
        if path.is_dir() {
            let mut files = Vec::new();
            rust_files(&path, &mut files);
            out.entry(name).or_insert_with(Vec::new).extend(files);
        } else if path.extension().is_some_and(|e| e == "rs") && name != "lib" && name != "main" {
            out.entry(name).or_insert_with(Vec::new).push(path);
        }
    }
    out
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("read dir") {
        let path = entry.expect("dir entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Every room named by a `crate::` path in `source` (comments left out):
/// `crate::plan::x`, and each member of `crate::{plan::x, model}`.
fn imports(source: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for line in source.lines() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("crate::") {
            let before = rest[..i].chars().next_back();
            rest = &rest[i + "crate::".len()..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue; // e.g. `mycrate::`
            }
            if let Some(group) = rest.strip_prefix('{') {
                let mut depth = 0;
                let mut item = String::new();
                for c in group.chars() {
                    match c {
                        '{' => depth += 1,
                        '}' if depth == 0 => break,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            out.insert(head(&item));
                            item.clear();
                            continue;
                        }
                        _ => {}
                    }
                    if depth == 0 {
                        item.push(c);
                    }
                }
                out.insert(head(&item));
            } else {
                out.insert(head(rest));
            }
        }
    }
    out.remove("");
    out
}

/// The first path segment of `text`.
fn head(text: &str) -> String {
    text.trim_start()
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect()
}

#[test]
fn the_scanner_sees_plain_and_grouped_paths() {
    let src = "use crate::plan::PlanError;\n\
               use crate::{model::{ArmModel, Elbow}, span::Span};\n\
               // crate::lang in a comment\n\
               let x = crate::robot::Robot::dual_planar();\n";
    let found = imports(src);
    let expected: BTreeSet<String> = ["plan", "model", "span", "robot"].map(String::from).into();
    assert_eq!(found, expected);
}

#[test]
fn every_room_of_src_is_in_the_documented_order() {
    let table = documented();
    for room in rooms().keys() {
        assert!(
            table.contains_key(room),
            "src/{room} is not in the layering table of docs/architecture.md"
        );
    }
    for allowed in table.values() {
        for name in allowed {
            assert!(
                table.contains_key(name),
                "`{name}` is not a room of the table"
            );
        }
    }
}

/// Every room each room imports: room → (imported room → the first file
/// that imports it).
fn used() -> BTreeMap<String, BTreeMap<String, String>> {
    let names: BTreeSet<String> = rooms().keys().cloned().collect();
    let mut out = BTreeMap::new();
    for (room, files) in rooms() {
        let mut uses = BTreeMap::new();
        for file in files {
            let source = std::fs::read_to_string(&file).expect("read source");
            let shown = file
                .strip_prefix(root())
                .unwrap_or(&file)
                .display()
                .to_string();
            for import in imports(&source) {
                if import != room && names.contains(&import) {
                    uses.entry(import).or_insert_with(|| shown.clone());
                }
            }
        }
        out.insert(room, uses);
    }
    out
}

/// The imports against the table: each as "FILE (ROOM) imports crate::X".
fn violations(
    table: &BTreeMap<String, BTreeSet<String>>,
    used: &BTreeMap<String, BTreeMap<String, String>>,
) -> Vec<String> {
    let mut wrong = Vec::new();
    for (room, uses) in used {
        let Some(allowed) = table.get(room) else {
            continue; // every_room_of_src_is_in_the_documented_order names it
        };
        for (import, file) in uses {
            if table.contains_key(import) && !allowed.contains(import) {
                wrong.push(format!("{file} ({room}) imports crate::{import}"));
            }
        }
    }
    wrong
}

#[test]
fn no_room_imports_a_room_above_it() {
    let wrong = violations(&documented(), &used());
    assert!(
        wrong.is_empty(),
        "imports against docs/architecture.md:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_check_catches_the_planner_importing_the_plant() {
    // The planner and the plant stand side by side; a planner file that
    // reaches into the plant must be named.
    let table = documented();
    let mut used = used();
    used.get_mut("plan")
        .expect("src/plan is a room")
        .insert("plant".into(), "src/plan/collide.rs".into());
    assert_eq!(
        violations(&table, &used),
        ["src/plan/collide.rs (plan) imports crate::plant"]
    );
    // And the same through the scanner, from source text.
    assert!(imports("use crate::plant::FixtureBox;").contains("plant"));
}

#[test]
fn every_listed_import_is_used() {
    // The table is what the code does: a row that names a room its room no
    // longer imports would let a new arrow in unnoticed.
    let used = used();
    let mut stale = Vec::new();
    for (room, allowed) in documented() {
        if room == "cli" {
            continue; // the binary may use every room, through `duet::`
        }
        let uses = used.get(&room).cloned().unwrap_or_default();
        for name in allowed {
            if !uses.contains_key(&name) {
                stale.push(format!(
                    "`{room}` is listed as importing `{name}`, and does not"
                ));
            }
        }
    }
    assert!(
        stale.is_empty(),
        "rows of docs/architecture.md the code no longer bears out:\n{}",
        stale.join("\n")
    );
}

#[test]
fn each_row_names_only_rooms_below_it() {
    // So the table is one order from top to bottom, and has no circle.
    let rows = rows();
    for (i, (room, allowed)) in rows.iter().enumerate() {
        for name in allowed {
            assert!(
                rows[i + 1..].iter().any(|(r, _)| r == name),
                "`{room}` may import `{name}`, which is not below it in the table"
            );
        }
    }
}
