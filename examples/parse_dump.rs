use duet::lang::ast::Item;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let src = std::fs::read_to_string(path).unwrap();
    let p = duet::lang::syntax::parse(&src);
    for d in &p.diagnostics {
        println!("{:?} at {:?} {:?}", d.error, d.span, &src[d.span.range()]);
    }
    for it in &p.script.items {
        match it {
            Item::Task(t) => {
                println!("task {}", t.name.name);
                for s in &t.steps {
                    println!(
                        "   {} {:?} clauses={}",
                        s.kind.keyword(),
                        &src[s.span.range()],
                        s.clauses.len()
                    );
                }
            }
            Item::Object(o) => println!("object {} props={}", o.name.name, o.props.len()),
            Item::Fixture(o) => println!(
                "fixture {} {:?}",
                o.name.name,
                std::mem::discriminant(&o.shape)
            ),
            Item::Settings(b) => println!(
                "settings {:?} {:?} n={}",
                b.kind,
                b.name.as_ref().map(|n| &n.name),
                b.settings.len()
            ),
            Item::Broken(b) => println!(
                "BROKEN {:?} {:?} {:?}",
                b.keyword,
                b.name.as_ref().map(|n| &n.name),
                &src[b.span.range()]
            ),
            other => println!("{:?}", std::mem::discriminant(other)),
        }
    }
}
