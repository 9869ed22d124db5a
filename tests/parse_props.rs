//! Properties of the front end on arbitrary input: parsing and checking never
//! panic, and every span they report lies inside the input, on character
//! boundaries.

mod common;

use duet::lang::ast::visit_spans;
use duet::lang::diag::validate_spans;
use duet::lang::{Context, check, source, syntax};
use proptest::prelude::*;

/// Checks `text` and asserts that every span is valid.
fn check_spans(text: &str) {
    let parsed = syntax::parse(text);
    validate_spans(text, &parsed.diagnostics).unwrap();
    visit_spans(&parsed.script, &mut |s| {
        let (a, b) = (s.start as usize, s.end as usize);
        assert!(
            a <= b && b <= text.len(),
            "AST span {a}..{b} outside {}",
            text.len()
        );
        assert!(text.is_char_boundary(a) && text.is_char_boundary(b));
    });
    let checked = check(text, Context::default());
    validate_spans(text, &checked.diagnostics).unwrap();
    // A clean program must really be clean.
    assert_eq!(checked.program.is_some(), !checked.has_errors());
}

/// The acceptance scripts (the shipped ones), for mutation.
fn scripts() -> Vec<String> {
    let texts: Vec<String> = common::shipped_scripts()
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{e}")))
        .collect();
    assert!(!texts.is_empty());
    texts
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        match source::from_bytes("fuzz.task".into(), bytes) {
            Ok(loaded) => check_spans(&loaded.text),
            Err(e) => validate_spans(&e.text, std::slice::from_ref(&e.diagnostic)).unwrap(),
        }
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,300}") {
        check_spans(&text);
    }

    #[test]
    fn token_soup_never_panics(tokens in proptest::collection::vec(proptest::sample::select(common::TOKENS), 0..120)) {
        let text: String = tokens.iter().map(|t| format!("{t} ")).collect();
        check_spans(&text);
    }

    #[test]
    fn mutated_scripts_never_panic(
        which in any::<prop::sample::Index>(),
        cuts in proptest::collection::vec((any::<prop::sample::Index>(), 0usize..8, proptest::sample::select(common::TOKENS)), 1..6),
    ) {
        let scripts = scripts();
        let text = common::mutate(&scripts[which.index(scripts.len())], &cuts);
        check_spans(&text);
    }
}

#[test]
fn acceptance_scripts_have_valid_spans_and_check_clean() {
    for s in scripts() {
        check_spans(&s);
        let checked = check(&s, Context::default());
        assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
    }
}

/// A long task body is read in two pieces, split at a line break even when
/// the middle of the text falls inside a multi-byte character.
#[test]
fn long_bodies_split_on_character_boundaries() {
    for pad in 0..4 {
        let line = format!("  wait 1 s # {}{}\n", "x".repeat(pad), "😀".repeat(50));
        let text = format!("task t {{\n{}}}\n", line.repeat(400));
        assert!(text.len() > 64 * 1024);
        let checked = check(&text, Context::default());
        assert!(
            checked.diagnostics.is_empty(),
            "{:?}",
            checked.diagnostics.first()
        );
        let ops: usize = checked
            .program
            .expect("clean")
            .tasks
            .iter()
            .map(|t| t.ops.len())
            .sum();
        assert_eq!(ops, 400);
        check_spans(&text);
    }
}

/// Long flat expressions and deep nesting behind a lone carriage return are
/// refused with a diagnostic, not a stack overflow.
#[test]
fn long_expressions_and_hidden_nesting_are_refused() {
    let long = format!(
        "let a = 1 m{}\ntask t {{\n  wait 1 s\n}}\n",
        " + 1 m".repeat(20_000)
    );
    let checked = check(&long, Context::default());
    assert!(
        checked
            .diagnostics
            .iter()
            .any(|d| d.error.code() == "duet::syntax::expression"),
        "{:?}",
        checked.diagnostics
    );
    let cr = format!(
        "# c\rlet a = {}1 m{}\ntask t {{\n  wait 1 s\n}}\n",
        "(".repeat(5000),
        ")".repeat(5000)
    );
    // A lone \r does not end a comment, for the parser as for the nesting
    // check: the deep `let` is part of the comment.
    let checked = check(&cr, Context::default());
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    check_spans(&cr);
    // Outside a comment a lone \r is not a line end but an error.
    let bare = "task t {\n  wait 1 s\r  wait 2 s\n}\n";
    assert!(check(bare, Context::default()).has_errors());
    check_spans(bare);
}
