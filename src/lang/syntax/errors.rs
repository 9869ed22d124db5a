//! Turning pest's errors into diagnostics that name tokens the way a user
//! writes them: what was expected, what stands there instead, and the form of
//! the construct for the help line.

use super::{Rule, invisible, is_step_keyword_rule};
use crate::lang::ast::allowed_clauses;
use crate::lang::diag::{Diagnostic, Error, Found};
use crate::lang::suggest;
use crate::lang::units::Unit;
use crate::span::Span;
use pest::unicode::{XID_CONTINUE, XID_START};

/// How a rule is named in "expected ..." (pest's `renamed_rules`). `None`
/// hides rules a user would not think of at that point.
pub(super) fn token_name(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::item_alone | Rule::script => "an item (`object`, `fixture`, `task`, `let`, ...)",
        Rule::step | Rule::step_alone | Rule::steps => "a step",
        Rule::expr => "a value",
        Rule::ident | Rule::task_name | Rule::block_name => "a name",
        Rule::name => "a value",
        Rule::unit => "a unit",
        Rule::number | Rule::quantity => "a number",
        Rule::string => "a quoted file path",
        Rule::arms => "`left`, `right` or `both`",
        Rule::object_item => "an object",
        Rule::size_prop => "`size`",
        Rule::mass_prop => "`mass`",
        Rule::at_prop => "`at`",
        Rule::friction_prop | Rule::friction_clause => "`friction`",
        Rule::box_shape => "`box`",
        Rule::hole_shape => "`hole`",
        Rule::width_prop => "`width`",
        Rule::depth_prop => "`depth`",
        Rule::setting => "a setting",
        Rule::at_time | Rule::at_word => "`at`",
        Rule::range_line => "a range `NAME LO to HI`",
        Rule::uncertainty_item => "`uncertainty`",
        Rule::in_clause => "`in`",
        Rule::rotate_clause => "`rotate`",
        Rule::path_clause => "`path`",
        Rule::force_clause => "`with force`",
        Rule::exponential => "`exponential(...)`",
        Rule::path_arg => "a path parameter such as `alpha 4`",
        Rule::ramp => "`ramp`",
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::lparen => "`(`",
        Rule::rparen => "`)`",
        Rule::comma => "`,`",
        Rule::equals => "`=`",
        Rule::arrow => "`->`",
        Rule::EOI => "the end of the line",
        Rule::op | Rule::neg => return None,
        other => {
            let name = format!("{other:?}");
            return name.strip_prefix("kw_").map(keyword_name);
        }
    })
}

/// Keyword rule names as `` `keyword` ``, interned for the `&'static str` list.
pub(super) fn keyword_name(kw: &str) -> &'static str {
    KEYWORD_NAMES
        .iter()
        .find(|(k, _)| *k == kw)
        .map(|(_, n)| *n)
        .unwrap_or("a keyword")
}

pub(super) const KEYWORD_NAMES: &[(&str, &str)] = &[
    ("let", "`let`"),
    ("robot", "`robot`"),
    ("object", "`object`"),
    ("fixture", "`fixture`"),
    ("controller", "`controller`"),
    ("sensor", "`sensor`"),
    ("sim", "`sim`"),
    ("uncertainty", "`uncertainty`"),
    ("task", "`task`"),
    ("approach", "`approach`"),
    ("grasp", "`grasp`"),
    ("lift", "`lift`"),
    ("move", "`move`"),
    ("rotate", "`rotate`"),
    ("place", "`place`"),
    ("insert", "`insert`"),
    ("release", "`release`"),
    ("retreat", "`retreat`"),
    ("wait", "`wait`"),
    ("pick_and_place", "`pick_and_place`"),
    ("pin_in_hole", "`pin_in_hole`"),
    ("rotate_translate", "`rotate_translate`"),
    ("to", "`to`"),
    ("in", "`in`"),
    ("into", "`into`"),
    ("with", "`with`"),
    ("by", "`by`"),
    ("on", "`on`"),
    ("depth", "`depth`"),
    ("friction", "`friction`"),
    ("path", "`path`"),
    ("force", "`force`"),
    ("ramp", "`ramp`"),
    ("over", "`over`"),
    ("x", "`x`"),
    ("from", "`from`"),
    ("at", "`at`"),
    ("size", "`size`"),
    ("mass", "`mass`"),
    ("box", "`box`"),
    ("hole", "`hole`"),
    ("width", "`width`"),
    ("quintic", "`quintic`"),
    ("exponential", "`exponential`"),
];

/// Words that start a step and words that start an item, for suggestions.
pub const STEP_KEYWORDS: &[&str] = &[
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
pub const ITEM_KEYWORDS: &[&str] = &[
    "let",
    "robot",
    "object",
    "fixture",
    "controller",
    "sensor",
    "sim",
    "uncertainty",
    "task",
];

/// Whether `word` is a name as the grammar reads one (keywords are too).
pub(super) fn is_name(word: &str) -> bool {
    let mut chars = word.chars();
    chars.next().is_some_and(|c| c == '_' || XID_START(c))
        && chars.all(|c| XID_CONTINUE(c) || invisible::is_invisible(c))
}

/// The span of the first whole occurrence of `word` in `text` after its first word.
pub(super) fn find_word(text: &str, word: &str) -> Span {
    let skip = text.find(char::is_whitespace).unwrap_or(0);
    let at = text[skip..].find(word).map_or(0, |i| i + skip);
    Span::new(at, at + word.len())
}

pub(super) fn is_keyword(word: &str) -> bool {
    KEYWORD_NAMES.iter().any(|(k, _)| *k == word)
}

/// Turns a pest error found in a piece of `source` (`len` bytes from byte
/// `offset`) into a diagnostic located in the whole source.
pub(super) fn syntax_error(
    e: &pest::error::Error<Rule>,
    source: &str,
    offset: usize,
    len: usize,
) -> Diagnostic {
    let pos = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    } + offset;
    let pos = pos.min(source.len());
    let rules = match &e.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => positives.clone(),
        pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
    };
    // At the start of a step, a keyword tried after its first letter matched
    // stands for "a step" (see the grammar's `step`).
    let mut rules = rules;
    if rules.iter().any(|r| is_step_keyword_rule(*r)) {
        rules.retain(|r| !is_step_keyword_rule(*r));
        rules.push(Rule::step);
    }
    let mut expected: Vec<&'static str> = Vec::new();
    for r in &rules {
        if let Some(n) = token_name(*r)
            && !expected.contains(&n)
        {
            expected.push(n);
        }
    }
    // After a whole step, offer only the clauses that step takes.
    if rules.contains(&Rule::EOI) {
        let chunk = &source[offset..(offset + len).min(source.len())];
        let step = chunk.split_whitespace().next().unwrap_or("");
        if STEP_KEYWORDS.contains(&step) {
            let allowed = allowed_clauses(step);
            expected.retain(|e| match clause_of_token(e) {
                Some(c) => allowed.contains(&c),
                None => true,
            });
            // The grammar looks ahead before it tries a clause, so the
            // clauses are not among pest's attempts: name them here.
            for c in allowed {
                let token = clause_token(c);
                if !expected.contains(&token) {
                    expected.push(token);
                }
            }
        }
    }
    let (found, found_span) = found_at(source, pos);
    if let Some(d) = misread_value(source, pos, &found, found_span, &expected) {
        return d;
    }
    let word = match &found {
        Found::Token(t) if t.chars().all(|c| c.is_alphanumeric() || c == '_') => Some(t.clone()),
        _ => None,
    };

    if let Some(word) = &word {
        if follows_number(source, pos) && !is_keyword(word) {
            let error = Error::UnknownUnit {
                word: word.clone(),
                suggestion: Unit::suggest(word),
            };
            return Diagnostic::new(error, found_span);
        }
        if STEP_KEYWORDS.contains(&word.as_str()) && rules.contains(&Rule::item_alone) {
            return Diagnostic::new(Error::StepOutsideTask { word: word.clone() }, found_span);
        }
        let candidates: Vec<&'static str> = if rules.contains(&Rule::step) {
            STEP_KEYWORDS.to_vec()
        } else if rules.contains(&Rule::item_alone) {
            ITEM_KEYWORDS.to_vec()
        } else {
            expected
                .iter()
                .filter_map(|n| n.strip_prefix('`')?.strip_suffix('`'))
                .collect()
        };
        if let Some(s) = suggest::closest(word, candidates.iter().copied())
            && !is_keyword(word)
        {
            let suggestion = candidates.iter().copied().find(|c| *c == s);
            let error = Error::UnknownKeyword {
                word: word.clone(),
                suggestion,
            };
            return Diagnostic::new(error, found_span);
        }
    }
    if pos >= offset + len
        && let Some(b) = unclosed_brace(&source[offset..pos])
    {
        return Diagnostic::new(Error::Unclosed, Span::new(offset + b, offset + b + 1));
    }
    if expected.is_empty() {
        expected.push("something else");
    }
    let chunk = &source[offset..(offset + len).min(source.len())];
    let form = form_of(chunk);
    Diagnostic::new(
        Error::Unexpected {
            expected,
            found,
            form,
        },
        found_span,
    )
}

/// Errors whose cause stands at or just before `pos`: a degree sign after a
/// number, `NaN` or `inf` before a unit, and `with force` with no value
/// after it.
fn misread_value(
    source: &str,
    pos: usize,
    found: &Found,
    found_span: Span,
    expected: &[&'static str],
) -> Option<Diagnostic> {
    if let Found::Token(t) = found {
        let mut chars = t.chars();
        if let (Some(c), None) = (chars.next(), chars.next())
            && matches!(c, '°' | 'º' | '˚')
            && follows_number(source, pos)
            && let Some((at, number)) = word_before(source, pos)
        {
            let sign = if source[..at].ends_with('-') { "-" } else { "" };
            let number = format!("{sign}{number}");
            return Some(Diagnostic::new(Error::DegreeSign { number }, found_span));
        }
    }
    let (at, word) = word_before(source, pos)?;
    let span = Span::new(at, at + word.len());
    let unit_follows = matches!(found, Found::Token(t) if Unit::from_symbol(t).is_some());
    if unit_follows && suggest::is_number_word(word) {
        let word = word.to_string();
        return Some(Diagnostic::new(Error::NumberWord { word }, span));
    }
    let with = source[..at].trim_end_matches([' ', '\t']);
    let after_with = with.ends_with("with")
        && with.len() < at
        && with[..with.len() - 4]
            .chars()
            .next_back()
            .is_none_or(|c| c == ' ' || c == '\t');
    if word == "force" && after_with && expected.contains(&"a value") {
        let word = word.to_string();
        return Some(Diagnostic::new(Error::KeywordAsName { word }, span));
    }
    // In a settings block, a word after a number that names no setting was
    // read as the next setting, which then has no value: it is the number's
    // unit (`step 1 mss`, `actual crate.mass 1.5 kgs`), as it is everywhere
    // else.
    let setting = |w: &str| {
        w == "actual"
            || crate::lang::settings::BLOCKS
                .iter()
                .any(|b| b.settings.iter().any(|s| s.key == w))
    };
    if expected.contains(&"a value")
        && is_name(word)
        && !is_keyword(word)
        && !setting(word)
        && follows_number(source, at)
    {
        let error = Error::UnknownUnit {
            word: word.to_string(),
            suggestion: Unit::suggest(word),
        };
        return Some(Diagnostic::new(error, span));
    }
    None
}

/// The word that ends just before `pos` (blanks aside), with its offset.
fn word_before(source: &str, pos: usize) -> Option<(usize, &str)> {
    let before = source[..pos].trim_end_matches([' ', '\t']);
    let start = before
        .rfind(|c: char| !(c.is_alphanumeric() || c == '_' || c == '.'))
        .map_or(0, |i| {
            i + before[i..].chars().next().map_or(1, char::len_utf8)
        });
    let word = &before[start..];
    (!word.is_empty()).then_some((start, word))
}

/// The form of the step or item that `text` starts with, for help lines.
pub(super) fn form_of(text: &str) -> Option<&'static str> {
    let word = text
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .find(|w| !w.is_empty())?;
    Some(match word {
        "approach" => "approach left|right|both to OBJECT-or-POINT [in T] [path ...]",
        "grasp" => "grasp OBJECT [with F] [friction MU] [in T]",
        "lift" => "lift OBJECT by D [in T] [path ...] [with force ...]",
        "move" => "move OBJECT to (x, y) [rotate A] [in T] [path ...] [with force ...]",
        "rotate" => "rotate OBJECT by A [in T] [path ...] [with force ...]",
        "place" => "place OBJECT on FIXTURE [in T] [path ...] [with force ...]",
        "insert" => "insert OBJECT into HOLE depth D [in T] [path ...] [with force ...]",
        "release" => "release OBJECT [in T]",
        "retreat" => "retreat left|right|both [by D] [in T] [path ...]",
        "wait" => "wait T",
        "pick_and_place" => "pick_and_place OBJECT to (x, y) [with force F] [friction MU]",
        "pin_in_hole" => "pin_in_hole OBJECT into HOLE depth D [with force F] [friction MU]",
        "rotate_translate" => {
            "rotate_translate OBJECT to (x, y) by A [in T] [path ...] [with force F] [friction MU]"
        }
        "let" => "let NAME = VALUE",
        "robot" => "robot \"FILE\"",
        "object" => "object NAME { size W x H  mass M  at (x, y)  [friction MU] }",
        "fixture" => {
            "fixture NAME { box from (x, y) to (x, y) }, or fixture NAME { hole at (x, y) width W depth D }"
        }
        "controller" => "controller vss|pd|computed_torque { SETTING VALUE ... }",
        "sensor" => "sensor force { noise F  rate HZ }",
        "sim" => "sim { step T  control HZ  integrator rk4|euler }",
        "uncertainty" => "uncertainty { NAME LO to HI ... }",
        "task" => "task NAME { one step per line }",
        _ => return None,
    })
}

/// The clause a clause keyword starts, as `allowed_clauses` names it.
pub(super) fn clause_of_token(token: &str) -> Option<&'static str> {
    Some(match token {
        "`in`" => "in",
        "`rotate`" => "rotate",
        "`path`" => "path",
        "`with`" | "`with force`" => "with force",
        "`friction`" => "friction",
        _ => return None,
    })
}

/// How a clause is named in "expected ...".
pub(super) fn clause_token(clause: &str) -> &'static str {
    match clause {
        "in" => "`in`",
        "rotate" => "`rotate`",
        "path" => "`path`",
        "with force" => "`with force`",
        _ => "`friction`",
    }
}

/// What stands at `pos`: a word, a number, one character, or the end of the
/// line or file.
pub(super) fn found_at(source: &str, pos: usize) -> (Found, Span) {
    let rest = &source[pos..];
    let Some(c) = rest.chars().next() else {
        return (Found::EndOfFile, Span::at(pos));
    };
    if c == '\n' || rest.starts_with("\r\n") {
        return (Found::EndOfLine, Span::at(pos));
    }
    let len = if c.is_alphanumeric() || c == '_' || c == '.' {
        rest.find(|ch: char| !(ch.is_alphanumeric() || ch == '_' || ch == '.'))
            .unwrap_or(rest.len())
    } else {
        c.len_utf8()
    };
    let token = rest[..len].trim_end_matches('.');
    let len = if token.is_empty() { len } else { token.len() };
    (
        Found::Token(rest[..len].to_string()),
        Span::new(pos, pos + len),
    )
}

/// Whether the text just before `pos` (spaces aside) is the end of a number,
/// not the tail of a name such as `p2`.
pub(super) fn follows_number(source: &str, pos: usize) -> bool {
    let numeric = |c: char| c.is_ascii_digit() || c == '.';
    word_before(source, pos).is_some_and(|(_, w)| w.starts_with(numeric) && w.ends_with(numeric))
}

/// The offset of the first `{` in `text` that has no matching `}`.
pub(super) fn unclosed_brace(text: &str) -> Option<usize> {
    let mut open = Vec::new();
    let mut in_comment = false;
    for (i, c) in text.char_indices() {
        match c {
            '#' => in_comment = true,
            '\n' => in_comment = false,
            '{' if !in_comment => open.push(i),
            '}' if !in_comment => {
                open.pop();
            }
            _ => {}
        }
    }
    open.first().copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_word_before_a_place_is_found_past_any_character() {
        assert!(follows_number("\u{FEFF}5 ", 5));
        assert!(follows_number("wait 1.5 ", 9));
        assert!(!follows_number("wait p2 ", 8));
        assert!(!follows_number("\u{A0}", 2));
        assert_eq!(word_before("lift cräte by inf", 18), Some((15, "inf")));
        assert_eq!(word_before("\u{200B}inf", 6), Some((3, "inf")));
    }
}
