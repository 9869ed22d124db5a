//! The answers of the server's parts on small scripts: completion in each
//! place, the hovers of settings, members and declarations, references,
//! the outline and the semantic tokens.

use super::analysis::{Analysis, Folder, analyze};
use super::planner::PlanState;
use super::{complete, hover, navigate, symbols};

const SCRIPT: &str = "\
# A peg, 高さ 😀.
fixture socket {
  hole at (0.40 m, -0.78 m) width 5 cm depth 6 cm
}

let 高さ = 4 cm
let home = (0.2 m, -0.5 m)

object cräte {
  size 4 cm x 16 cm
  mass 0.3 kg
  at (0.20 m, -0.70 m)
}

controller vss {
  surface 20 /s
}

sim {
  integrator rk4
}

task insert {
  approach both to cräte.left + (0 m, 高さ) in 2 s
  grasp cräte with 10 N
  insert cräte into socket depth 6 cm in 2 s
}
";

fn analysis() -> Analysis {
    analyze(SCRIPT.to_string(), &Folder::None)
}

/// The byte offset just after the `n`th (0-based) `needle`.
fn after(text: &str, needle: &str, n: usize) -> usize {
    let at = text.match_indices(needle).nth(n).map(|(i, _)| i);
    at.unwrap_or_else(|| panic!("no {needle}")) + needle.len()
}

/// The labels completed with the text `typed` inserted at `offset` of the
/// script (on a line of its own when `own_line`).
fn completed(typed: &str, line_after: &str) -> Vec<String> {
    let at = after(SCRIPT, line_after, 0);
    let text = format!("{}\n{typed}{}", &SCRIPT[..at], &SCRIPT[at..]);
    let a = analyze(text, &Folder::None);
    let offset = at + 1 + typed.len();
    complete::complete(&a, offset)
        .into_iter()
        .map(|c| c.label)
        .collect()
}

#[test]
fn completion_in_each_place() {
    let task = "  grasp cräte with 10 N";
    let steps = [
        "approach",
        "grasp",
        "lift",
        "move",
        "rotate",
        "place",
        "insert",
        "release",
        "retreat",
        "wait",
        "pick_and_place",
        "pin_in_hole",
        "rotate_translate",
    ];
    assert_eq!(completed("  ", task), steps);
    assert_eq!(completed("  gr", task), steps, "the word typed is replaced");
    assert_eq!(completed("  grasp ", task), ["cräte"]);
    assert_eq!(completed("  release c", task), ["cräte"]);
    assert_eq!(completed("  retreat ", task), ["left", "right", "both"]);
    assert_eq!(completed("  insert cräte into ", task), ["socket"]);
    assert_eq!(
        completed("  move cräte to ", task),
        ["socket", "高さ", "home", "cräte"]
    );
    // The points of an object, and of a hole.
    assert_eq!(
        completed("  move cräte to cräte.", task),
        [
            "center",
            "left",
            "right",
            "top",
            "bottom",
            "top_left",
            "top_right",
            "bottom_left",
            "bottom_right"
        ]
    );
    assert_eq!(
        completed("  move cräte to socket.to", task),
        ["center", "top", "bottom", "left", "right"]
    );
    assert_eq!(completed("  wait 2 ", task), ["s", "ms"]);
    assert_eq!(completed("  lift cräte by 2 c", task), ["m", "cm", "mm"]);
    assert_eq!(
        completed("  lift cräte by 2 cm ", task),
        ["in", "path", "with force"]
    );
    assert_eq!(
        completed("  lift cräte by 2 cm in 1 s ", task),
        ["path", "with force"]
    );
    assert_eq!(
        completed("  lift cräte by 2 cm path ", task),
        ["quintic", "exponential"]
    );
    assert!(completed("  lift cräte by ", task).contains(&"高さ".to_string()));
    assert!(
        completed("  # grasp ", task).is_empty(),
        "nothing in a comment"
    );
    // Outside the tasks: items, properties, settings and their words.
    assert_eq!(
        completed("", "let home = (0.2 m, -0.5 m)"),
        [
            "let",
            "robot",
            "object",
            "fixture",
            "controller",
            "sensor",
            "sim",
            "uncertainty",
            "task"
        ]
    );
    assert_eq!(
        completed("  ", "  mass 0.3 kg"),
        ["size", "mass", "at", "friction"]
    );
    assert_eq!(completed("  mass 2 ", "  mass 0.3 kg"), ["kg", "g"]);
    assert_eq!(
        completed("  ", "  surface 20 /s"),
        [
            "surface",
            "boundary",
            "model_frequency",
            "model_damping",
            "margin",
            "law",
            "compensation"
        ]
    );
    assert_eq!(
        completed("  integrator ", "  integrator rk4"),
        ["rk4", "euler"]
    );
    assert_eq!(completed("  step 2 ", "  integrator rk4"), ["s", "ms"]);
}

fn hover_at(a: &Analysis, offset: usize) -> String {
    hover::hover(a, &PlanState::NotPlanned, offset).map_or(String::new(), |(text, _)| text)
}

#[test]
fn hovers_of_settings_members_and_declarations() {
    let a = analysis();
    assert_eq!(
        hover_at(&a, after(SCRIPT, "  surf", 0)),
        "**`surface`** of `controller vss` — slope λ of the sliding surface σ = ė + λe\n\na frequency or rate, > 0; default 20 Hz"
    );
    assert_eq!(
        hover_at(&a, after(SCRIPT, "  integ", 0)),
        "**`integrator`** of `sim` — fixed-step RK4 or semi-implicit Euler\n\none of `rk4`, `euler`; default `rk4`"
    );
    // The left point of a 4 cm wide crate at x = 0.20 m.
    assert_eq!(
        hover_at(&a, after(SCRIPT, "cräte.le", 0)),
        "**`cräte.left`** — the point (0.18 m, -0.7 m) (where the script starts)"
    );
    assert_eq!(
        hover_at(&a, after(SCRIPT, "into sock", 0)),
        "**fixture `socket`** — defined on line 2, column 9\n\na hole at (0.4 m, -0.78 m), 5 cm wide and 6 cm deep"
    );
    assert_eq!(
        hover_at(&a, after(SCRIPT, "let ho", 0)),
        "**value `home`** — defined on line 7, column 5\n\n= the point (0.2 m, -0.5 m)"
    );
    assert_eq!(
        hover_at(&a, after(SCRIPT, "  gra", 0)),
        "**`grasp`** — not planned: the script has errors"
    );
    assert_eq!(
        hover_at(&a, after(SCRIPT, "width 5", 0)),
        "**5 cm** = 0.05 m — a length (SI: m)"
    );
    assert_eq!(
        hover_at(&a, after(SCRIPT, "surface 20 /", 0)),
        "**20 /s** = 20 Hz — a frequency or rate (SI: Hz)"
    );
}

#[test]
fn references_with_and_without_their_declaration() {
    let a = analysis();
    let text = |spans: Vec<crate::span::Span>| -> Vec<usize> {
        spans.iter().map(|s| s.start as usize).collect()
    };
    let use_ = after(SCRIPT, "grasp cr", 0);
    let all = text(navigate::references(&a, use_, true));
    let decl = SCRIPT.find("cräte {").unwrap_or(0);
    assert_eq!(all[0], decl);
    assert_eq!(
        all.len(),
        4,
        "the declaration, the anchor's base, the grasp, the insert"
    );
    let uses = text(navigate::references(&a, use_, false));
    assert_eq!(uses, all[1..]);
    // From a member, to the object it is a point of.
    let member = after(SCRIPT, "cräte.le", 0);
    assert_eq!(
        navigate::definition(&a, member).map(|s| s.start as usize),
        Some(decl)
    );
    assert_eq!(
        navigate::prepare_rename(&a, member).err().as_deref(),
        Some("`left` is a point of `cräte`, not a name of the script")
    );
    for bad in ["1x", "with", "both", "cm", "a b", ""] {
        assert!(navigate::rename(&a, use_, bad).is_err(), "{bad}");
    }
    assert_eq!(navigate::rename(&a, use_, "kiste").map(|s| s.len()), Ok(4));
}

#[test]
fn the_outline_holds_every_item_and_each_task_its_steps() {
    let a = analysis();
    let outline = symbols::outline(&a);
    let names: Vec<(&str, Option<usize>)> = outline
        .iter()
        .map(|s| (s.name.as_str(), s.children.as_ref().map(Vec::len)))
        .collect();
    assert_eq!(
        names,
        [
            ("socket", None),
            ("高さ", None),
            ("home", None),
            ("cräte", None),
            ("controller vss", None),
            ("sim", None),
            ("insert", Some(3))
        ]
    );
    let steps = outline[6].children.as_deref().unwrap_or(&[]);
    assert_eq!(steps[1].name, "grasp cräte with 10 N");
}

#[test]
fn semantic_tokens_colour_the_script_in_utf16_units() {
    let a = analyze(
        "# 😀 cräte\nlet 高さ = 4 cm  # x\ntask t {\n  lift 高さ by 高さ\n}\n".into(),
        &Folder::None,
    );
    let mut decoded = Vec::new();
    let (mut line, mut col) = (0, 0);
    for t in symbols::tokens(&a) {
        if t.delta_line > 0 {
            col = 0;
        }
        line += t.delta_line;
        col += t.delta_start;
        decoded.push((line, col, t.length, t.token_type, t.token_modifiers_bitset));
    }
    // keyword 0, value 1, task 4, number 6, unit 7, comment 8, operator 13.
    assert_eq!(
        decoded,
        [
            (0, 0, 10, 8, 0), // `# 😀 cräte`: the emoji is two units
            (1, 0, 3, 0, 0),  // let
            (1, 4, 2, 1, 1),  // 高さ, declared
            (1, 7, 1, 13, 0), // =
            (1, 9, 1, 6, 0),  // 4
            (1, 11, 2, 7, 0), // cm
            (1, 15, 3, 8, 0), // # x
            (2, 0, 4, 0, 0),  // task
            (2, 5, 1, 4, 1),  // t, declared
            (3, 2, 4, 0, 0),  // lift
            (3, 7, 2, 1, 0),  // 高さ, a value used
            (3, 10, 2, 0, 0), // by (the lexer's: the tree keeps no span of it)
            (3, 13, 2, 1, 0), // 高さ
        ]
    );
}
