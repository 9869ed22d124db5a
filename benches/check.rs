//! Parsing, checking and formatting a generated 10,000-line script (goal:
//! under 20 ms each).

use criterion::{Criterion, criterion_group, criterion_main};
use duet::lang::{Context, check, format, syntax};

/// A scene and one task that carries a crate back and forth between two
/// places on a table, seven steps a round, until the script is `lines` long.
fn script(lines: usize) -> String {
    let mut s = String::from(
        "# generated\n\
         fixture table {\n  box from (0.05 m, -0.90 m) to (0.55 m, -0.76 m)\n}\n\
         object crate {\n  size 8 cm x 12 cm\n  mass 0.5 kg\n  at (0.22 m, -0.70 m)\n}\n\
         let raise = 8 cm\n\
         task shuttle {\n",
    );
    let rounds = [(0.38, 0.22), (0.22, 0.38)];
    let mut i = 0;
    while s.lines().count() < lines - 1 {
        let (to, _) = rounds[i % 2];
        s.push_str("  approach both to crate in 2 s\n");
        s.push_str("  grasp crate with 12 N friction 0.6 in 0.5 s\n");
        s.push_str("  lift crate by raise in 1.5 s with force ramp 12 N -> 14 N over 0.5 s\n");
        s.push_str(&format!(
            "  move crate to ({to} m, -0.62 m) rotate 0 deg in 2 s path exponential(alpha 4, m 2)\n"
        ));
        s.push_str("  place crate on table in 1.5 s  # down\n");
        s.push_str("  release crate in 0.5 s\n");
        s.push_str("  retreat both by 6 cm in 1 s\n");
        i += 1;
    }
    s.push_str("}\n");
    s
}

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
