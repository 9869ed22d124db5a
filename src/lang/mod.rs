//! Level I: the `.task` language. A script is parsed into a typed tree
//! ([`syntax`], [`ast`]), its declarations are resolved ([`resolve`]), its
//! tasks are checked step by step and lowered into SI-unit operations
//! ([`lower`]), which make the [`crate::program::Program`] handed down to the
//! levels below. Every mistake is a [`diag::Diagnostic`] with its span, a code
//! and words ([`wording`]); the report room (`crate::report`) renders them.
//! [`check::check`] runs it all.

pub mod ast;
pub mod check;
pub mod consteval;
pub mod defaults;
pub mod diag;
pub mod geometry;
pub mod limits;
pub mod lower;
pub mod resolve;
pub mod settings;
pub mod source;
pub mod suggest;
pub mod syntax;
pub mod units;
pub mod wording;

pub use check::{Checked, check};
pub use defaults::Context;
