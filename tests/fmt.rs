//! `duet fmt`'s engine never changes what a script means: on every shipped,
//! golden and fuzz-corpus script that parses, and on mutated shipped
//! scripts, the formatted script parses to the same tree and checks to the
//! same program (spans aside) with the same diagnostics, keeps every comment
//! and every other character but blanks and line ends, in order, and
//! formatting it again changes nothing. A script that does not parse gives
//! back its syntax errors. The docs' example scripts are formatted.

mod common;

use std::path::{Path, PathBuf};

use duet::lang::format::format;
use duet::lang::syntax::tree::TokenKind;
use duet::lang::{Context, check, source, syntax};
use duet::program::Program;
use proptest::prelude::*;

/// Every file under `dir`, recursively, sorted.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let path = entry.expect("dir entry").path();
            if path.is_dir() {
                stack.push(path);
            } else {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The scripts to format: the shipped ones, every golden `.task` and every
/// fuzz-corpus input that is UTF-8 text.
fn corpus() -> Vec<(PathBuf, String)> {
    let root = common::root();
    let mut paths = common::shipped_scripts();
    paths.extend(
        files_under(&root.join("tests/golden"))
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "task")),
    );
    paths.extend(files_under(&root.join("fuzz/corpus")));
    paths
        .into_iter()
        .filter_map(|p| {
            let bytes = std::fs::read(&p).expect("read");
            let text = source::from_bytes(p.display().to_string(), bytes)
                .ok()?
                .text;
            Some((p, text))
        })
        .collect()
}

/// `text` with every `Span { start: A, end: B }` of a `{:?}` written
/// `Span`: the tree and program as they mean, wherever they stand.
fn spanless(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("Span { start: ") {
        out.push_str(&rest[..i]);
        out.push_str("Span");
        let after = &rest[i..];
        let end = after.find('}').expect("a span's closing brace");
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    out
}

/// The program without the places it was written at.
fn program_without_spans(p: &Program) -> Program {
    let mut p = p.clone();
    let none = duet::span::Span::default();
    if let Some((_, s)) = &mut p.robot {
        *s = none;
    }
    for o in &mut p.objects {
        o.span = none;
        o.at_span = none;
    }
    for f in &mut p.fixtures {
        f.span = none;
    }
    for t in &mut p.tasks {
        t.span = none;
        for op in &mut t.ops {
            op.span = none;
        }
    }
    for g in &mut p.actual {
        if let duet::program::actual::Origin::Script(s) = &mut g.origin {
            *s = none;
        }
    }
    for r in &mut p.uncertainty.ranges {
        r.span = none;
    }
    if let duet::program::uncertainty::Declared::Script(s) = &mut p.uncertainty.declared {
        *s = none;
    }
    p
}

/// The comments of `text`, as the lossless tree finds them, without
/// trailing blanks.
fn comments(text: &str) -> Vec<String> {
    syntax::tree(text)
        .root
        .tokens()
        .iter()
        .filter(|t| t.kind == TokenKind::Comment)
        .map(|t| text[t.span.range()].trim_end().to_string())
        .collect()
}

/// Asserts everything formatting `text` must hold to; `Ok(true)` when it
/// formatted, `Ok(false)` when the script does not parse.
fn formats_faithfully(text: &str) -> Result<bool, String> {
    let parsed = syntax::parse(text);
    let out = match format(text) {
        Err(errors) => {
            // Refused exactly when it has syntax errors, and they are those.
            if errors.is_empty() || errors != parsed.diagnostics {
                return Err(format!("refused with {errors:?}"));
            }
            return Ok(false);
        }
        Ok(out) => out,
    };
    if parsed.diagnostics.iter().any(|d| d.is_error()) {
        return Err("formatted a script with syntax errors".into());
    }
    // Only blanks and line ends change.
    let ink = |s: &str| s.chars().filter(|c| !c.is_whitespace()).collect::<String>();
    if ink(text) != ink(&out) {
        return Err(format!("characters changed:\n{out}"));
    }
    if comments(text) != comments(&out) {
        return Err(format!("comments changed:\n{out}"));
    }
    let again = format(&out).map_err(|e| format!("the output does not parse: {e:?}\n{out}"))?;
    if again != out {
        return Err(format!("not idempotent:\n{out}\n-----\n{again}"));
    }
    let tree = |s: &str| spanless(&format!("{:?}", syntax::parse(s).script));
    if tree(text) != tree(&out) {
        return Err(format!("the tree changed:\n{out}"));
    }
    let (before, after) = (
        check(text, Context::default()),
        check(&out, Context::default()),
    );
    let codes = |c: &duet::lang::Checked| {
        c.diagnostics
            .iter()
            .map(|d| d.error.code())
            .collect::<Vec<_>>()
    };
    if codes(&before) != codes(&after) {
        return Err(format!(
            "diagnostics changed: {:?} → {:?}\n{out}",
            codes(&before),
            codes(&after)
        ));
    }
    let program = |c: &duet::lang::Checked| c.program.as_ref().map(program_without_spans);
    if program(&before) != program(&after) {
        return Err(format!("the program changed:\n{out}"));
    }
    Ok(true)
}

#[test]
fn every_corpus_script_that_parses_formats_to_the_same_program() {
    let mut formatted = 0;
    let mut refused = 0;
    let mut failures = String::new();
    let scripts = corpus();
    for (path, text) in &scripts {
        match formats_faithfully(text) {
            Ok(true) => formatted += 1,
            Ok(false) => refused += 1,
            Err(e) => failures.push_str(&format!("{}: {e}\n", path.display())),
        }
    }
    assert!(failures.is_empty(), "{failures}");
    // The loop ran over the corpus, and most of it parses.
    assert!(
        formatted >= 150 && refused >= 10,
        "{formatted} formatted, {refused} refused of {}",
        scripts.len()
    );
}

/// The ```text blocks of README.md and docs/language.md that are scripts.
fn doc_examples() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for doc in ["README.md", "docs/language.md"] {
        let text = std::fs::read_to_string(common::root().join(doc)).expect("read doc");
        let mut rest = text.as_str();
        while let Some(i) = rest.find("```text\n") {
            let block = &rest[i + 8..];
            let end = block.find("```").expect("closed block");
            out.push((doc.to_string(), block[..end].to_string()));
            rest = &block[end..];
        }
    }
    out
}

#[test]
fn the_docs_example_scripts_are_formatted() {
    let mut scripts = 0;
    for (doc, block) in doc_examples() {
        if let Ok(formatted) = format(&block) {
            assert_eq!(formatted, block, "an example in {doc} is not formatted");
            scripts += 1;
        }
    }
    assert!(scripts >= 5, "only {scripts} example scripts");
}

/// Layout to put at the end of a line.
const AT_LINE_END: &[&str] = &[
    "\n",
    "\n\n\n",
    " # note",
    "\t#note  ",
    "\n# own line",
    "\n    # indented\n",
    "\r",
];
/// Layout to put before a token.
const BEFORE_TOKEN: &[&str] = &[" ", "\t", "   "];

/// `text` with layout put in at token boundaries the grammar allows it at:
/// blanks before a token (not beside the `.` of a named point), line ends
/// and comments at the end of a line.
fn relay(text: &str, picks: &[(prop::sample::Index, prop::sample::Index)]) -> String {
    let tokens = syntax::tree(text).root.tokens();
    if tokens.is_empty() {
        return text.to_string();
    }
    let mut spots: Vec<(usize, &str)> = picks
        .iter()
        .filter_map(|(at, piece)| {
            let i = at.index(tokens.len());
            let t = tokens[i];
            let beside_dot =
                t.kind == TokenKind::Dot || (i > 0 && tokens[i - 1].kind == TokenKind::Dot);
            let at = t.span.start as usize;
            match t.kind {
                TokenKind::LineEnd => Some((at, *piece.get(AT_LINE_END))),
                _ if beside_dot => None,
                _ => Some((at, *piece.get(BEFORE_TOKEN))),
            }
        })
        .collect();
    // One piece a place: a `\r` stays right before its `\n`.
    spots.sort_by_key(|s| std::cmp::Reverse(s.0));
    spots.dedup_by_key(|s| s.0);
    let mut out = text.to_string();
    for (at, piece) in spots {
        out.insert_str(at, piece);
    }
    out
}

fn shipped() -> Vec<String> {
    common::shipped_scripts()
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("read"))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Shipped scripts cut and spliced with pieces of the language.
    #[test]
    fn mutated_scripts_format_faithfully(
        which in any::<prop::sample::Index>(),
        cuts in proptest::collection::vec((any::<prop::sample::Index>(), 0usize..8, proptest::sample::select(common::TOKENS)), 1..6),
    ) {
        let scripts = shipped();
        let text = common::mutate(&scripts[which.index(scripts.len())], &cuts);
        if let Err(e) = formats_faithfully(&text) {
            prop_assert!(false, "{e}\n--- input\n{text}");
        }
    }

    /// Shipped scripts with blanks, line ends and comments put in.
    #[test]
    fn relaid_scripts_format_faithfully(
        which in any::<prop::sample::Index>(),
        picks in proptest::collection::vec((any::<prop::sample::Index>(), any::<prop::sample::Index>()), 1..24),
    ) {
        let scripts = shipped();
        let text = relay(&scripts[which.index(scripts.len())], &picks);
        // Layout where the grammar allows it: the script still parses.
        match formats_faithfully(&text) {
            Ok(formatted) => prop_assert!(
                formatted,
                "refused: {:?}\n{text:?}",
                syntax::parse(&text).diagnostics
            ),
            Err(e) => prop_assert!(false, "{e}\n--- input\n{text}"),
        }
    }
}

/// A task body long enough to be read in two pieces at once formats as a
/// short one does.
#[test]
fn a_long_task_formats_faithfully() {
    let steps = "  wait 1 s # a pause\n\n\n    wait 2  s\n".repeat(2000);
    let text = format!("task t {{\n{steps}  # the end\n\n}}\n");
    assert!(text.len() > 64 * 1024);
    assert_eq!(formats_faithfully(&text), Ok(true));
    let out = format(&text).expect("parses");
    assert_eq!(out.lines().filter(|l| *l == "  wait 2 s").count(), 2000);
}
