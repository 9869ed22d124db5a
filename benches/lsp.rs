//! The language server driven in-process (over `Connection::memory()`) on a
//! generated 1,000-line script: how long after a change its diagnostics
//! are published (goal: 50 ms), and how long a hover and a completion take
//! to be answered (goal: 10 ms each). The plan of each clean version runs
//! on the server's own thread meanwhile, as it does in an editor.

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use lsp_server::{Connection, Message, Notification, Request, RequestId};
use serde_json::{Value, json};

mod scripts;
use scripts::script;

const URI: &str = "untitled:shuttle.task";

struct Client {
    connection: Connection,
    next: i32,
}

impl Client {
    fn notify(&self, method: &str, params: Value) {
        let n = Notification::new(method.to_string(), params);
        self.connection.sender.send(n.into()).expect("server up");
    }

    fn request(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        let id = RequestId::from(self.next);
        let r = Request::new(id.clone(), method.to_string(), params);
        self.connection.sender.send(r.into()).expect("server up");
        loop {
            match self.connection.receiver.recv().expect("server up") {
                Message::Response(r) if r.id == id => {
                    return r.response_result.expect("the request is answered");
                }
                _ => {}
            }
        }
    }

    /// Waits for the diagnostics of `version`.
    fn published(&self, version: i32) -> usize {
        loop {
            if let Message::Notification(n) = self.connection.receiver.recv().expect("server up")
                && n.method == "textDocument/publishDiagnostics"
                && n.params["version"] == version
            {
                return n.params["diagnostics"].as_array().map_or(0, Vec::len);
            }
        }
    }
}

fn bench(c: &mut Criterion) {
    let clean = script(1_000);
    assert!(clean.lines().count() >= 1_000);
    // The edit: the duration of an approach in the middle of the task
    // becomes a mass, and back. The grasp follows on the next line.
    let approach = "  approach both to crate in 2 s\n";
    let middle = clean.len() / 2;
    let at = middle
        + clean[middle..]
            .find(approach)
            .expect("a step in the middle");
    let edited = approach.replace("in 2 s", "in 2 kg");
    let broken = format!("{}{edited}{}", &clean[..at], &clean[at + approach.len()..]);
    let line = clean[..at].matches('\n').count() as u32;

    let (server, connection) = Connection::memory();
    std::thread::spawn(move || duet::lsp::serve(&server));
    let mut client = Client {
        connection,
        next: 0,
    };
    client.request("initialize", json!({"capabilities": {}}));
    client.notify("initialized", json!({}));
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": URI, "languageId": "duet-task", "version": 0, "text": clean}}),
    );
    assert_eq!(client.published(0), 0);

    let mut version = 0;
    c.bench_function("lsp diagnostics after a change, 1,000 lines", |b| {
        b.iter_custom(|n| {
            let mut total = Duration::ZERO;
            for _ in 0..n {
                version += 1;
                let text = if version % 2 == 1 { &broken } else { &clean };
                let start = Instant::now();
                client.notify(
                    "textDocument/didChange",
                    json!({"textDocument": {"uri": URI, "version": version}, "contentChanges": [{"text": text}]}),
                );
                let found = client.published(version);
                total += start.elapsed();
                assert_eq!(found, usize::from(version % 2 == 1));
            }
            total
        })
    });

    // Hover and completion on the last version (clean or not).
    let spot = |line: u32, character: u32| json!({"textDocument": {"uri": URI}, "position": {"line": line, "character": character}});
    c.bench_function("lsp hover on a number, 1,000 lines", |b| {
        b.iter(|| client.request("textDocument/hover", spot(line + 1, 20)))
    });
    c.bench_function("lsp hover on a step, 1,000 lines", |b| {
        b.iter(|| client.request("textDocument/hover", spot(line + 1, 3)))
    });
    c.bench_function("lsp completion after `grasp `, 1,000 lines", |b| {
        b.iter(|| client.request("textDocument/completion", spot(line + 1, 8)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
