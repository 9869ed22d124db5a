//! Parsing, checking and formatting a generated 10,000-line script (goal:
//! under 20 ms each).

use criterion::{Criterion, criterion_group, criterion_main};
use duet::lang::{Context, check, format, syntax};

mod scripts;
use scripts::script;

fn bench(c: &mut Criterion) {
    let text = script(10_000);
    assert!(text.lines().count() >= 10_000);
    let checked = check(&text, Context::default());
    assert!(
        checked.diagnostics.is_empty(),
        "{:?}",
        &checked.diagnostics[..1]
    );
    c.bench_function("parse 10k lines", |b| b.iter(|| syntax::parse(&text)));
    c.bench_function("parse and check 10k lines", |b| {
        b.iter(|| check(&text, Context::default()))
    });
    // Blank lines go in between its blocks; the steps stay as they are.
    let formatted = format::format(&text).expect("parses");
    assert_eq!(formatted.lines().count(), text.lines().count() + 3);
    c.bench_function("lossless tree of 10k lines", |b| {
        b.iter(|| syntax::tree(&text))
    });
    c.bench_function("format 10k lines", |b| b.iter(|| format::format(&text)));
}

criterion_group!(benches, bench);
criterion_main!(benches);
