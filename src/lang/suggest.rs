//! "Did you mean ...?": the closest known word to a misspelt one.

/// The candidate closest to `word` by edit distance, if it is close enough to
/// be a likely typo: at most one edit per three characters (at least one), or
/// the same word in another case.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = word.to_lowercase();
    let limit = (word.chars().count() / 3).max(1);
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        if c == word {
            continue;
        }
        let d = if c.to_lowercase() == lower {
            0
        } else {
            strsim::osa_distance(&lower, &c.to_lowercase())
        };
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// Whether `word` is how another language writes a number that is not a
/// finite decimal (`NaN`, `inf`, `Infinity`): never one in a script.
pub fn is_number_word(word: &str) -> bool {
    ["nan", "inf", "infinity"]
        .iter()
        .any(|w| word.eq_ignore_ascii_case(w))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_words_only() {
        let words = ["crate", "table", "peg"];
        assert_eq!(closest("crat", words), Some("crate"));
        assert_eq!(closest("tabel", words), Some("table"));
        assert_eq!(closest("Peg", words), Some("peg"));
        assert_eq!(closest("socket", words), None);
        assert_eq!(closest("crate", words), None);
    }
}
