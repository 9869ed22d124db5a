//! Limits on what duet will read, so that no input can exhaust memory or
//! the stack: the numbers alone, which the rooms of the language enforce
//! (the nesting before the parser runs, in `syntax::nesting`). They are
//! documented in docs/language.md ("Limits").

/// Largest script, in bytes (4 MiB; a 10,000-line script is about 0.4 MiB).
pub const MAX_SOURCE_BYTES: usize = 4 * 1024 * 1024;

/// Deepest nesting of parentheses. pest recurses once per level and has no
/// depth guard of its own that gives a useful message.
pub const MAX_NESTING: usize = 32;

/// Half the width of the scene, m: every point lies within this of the
/// origin in x and y, and every size is at most this.
pub const SCENE_EXTENT: f64 = 100.0;

/// Most operators in one expression (beyond parentheses): evaluation
/// recurses once per operator.
pub const MAX_OPERATORS: usize = 256;

/// Largest exponent of a base dimension (m, kg, s, rad) in a quantity.
pub const MAX_EXPONENT: i8 = 8;

/// Most diagnostics printed for one file; the rest are counted.
pub const MAX_DIAGNOSTICS: usize = 200;
