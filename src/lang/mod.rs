//! Level I: the `.task` language. A script is parsed into a typed tree
//! ([`syntax`], [`ast`]), its declarations are resolved (`resolve`), its
//! tasks are checked step by step and lowered into SI-unit operations
//! (`lower`), which make the [`crate::program::Program`] handed down to the
//! levels below. Every mistake is a [`diag::Diagnostic`] with its span, a code
//! and words (`wording`); the report room (`crate::report`) renders them.
//! [`check::check`] runs it all. [`format::format`] rewrites a script in the
//! canonical layout (`duet fmt`), from the lossless view of it that
//! [`syntax::tree()`] gives.

pub mod actual;
pub mod ast;
pub mod check;
pub(crate) mod consteval;
pub(crate) mod defaults;
pub mod diag;
pub mod format;
pub(crate) mod geometry;
pub mod limits;
pub(crate) mod lower;
pub(crate) mod real;
pub(crate) mod resolve;
pub mod robot_line;
pub mod set;
pub(crate) mod settings;
pub mod source;
pub(crate) mod steps;
pub(crate) mod suggest;
pub mod syntax;
pub(crate) mod units;
pub(crate) mod wording;

pub use check::{Checked, check};
pub use defaults::Context;
