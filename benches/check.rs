//! Parsing and checking a generated 10,000-line script (goal: under 20 ms).

use criterion::{Criterion, criterion_group, criterion_main};
use duet::lang::{Context, check, syntax};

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
}

criterion_group!(benches, bench);
criterion_main!(benches);
