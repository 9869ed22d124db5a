//! The language server on random edits of the shipped scripts: it never
//! panics, every request is answered, and the diagnostics it publishes for
//! a text are those `duet check --format json` gives for the same text
//! (codes, severities, messages with their help, labels and related
//! places), at the same places once `duet check`'s 1-based lines and
//! character columns are taken to the protocol's 0-based lines and UTF-16
//! columns. The server runs in-process, over `Connection::memory()`.

mod common;

use std::time::Duration;

use lsp_server::{Connection, Message, Notification, Request, RequestId};
use proptest::prelude::*;
use serde_json::{Value, json};

/// Text beyond ASCII, for names, comments and strings.
const WIDE: &[&str] = &[
    "cräte",
    "高さ",
    "😀",
    "# 😀 „x“\n",
    "𝑥",
    "\"é😀\"",
    "\r",
    "\u{200b}",
];

struct Session {
    client: Connection,
    server: Option<std::thread::JoinHandle<duet::lsp::Exit>>,
    next_id: i32,
}

impl Session {
    fn start() -> Session {
        let (server_side, client) = Connection::memory();
        let server = std::thread::spawn(move || duet::lsp::serve(&server_side));
        let mut s = Session {
            client,
            server: Some(server),
            next_id: 1,
        };
        let init = s.request("initialize", json!({"capabilities": {}}));
        assert!(init.get("capabilities").is_some());
        s.notify("initialized", json!({}));
        s
    }

    fn notify(&self, method: &str, params: Value) {
        let n = Notification::new(method.to_string(), params);
        self.client
            .sender
            .send(n.into())
            .expect("the server is running");
    }

    fn recv(&self) -> Message {
        self.client
            .receiver
            .recv_timeout(Duration::from_secs(60))
            .expect("the server answers (a panic would have stopped it)")
    }

    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = RequestId::from(self.next_id);
        self.next_id += 1;
        let r = Request::new(id.clone(), method.to_string(), params);
        self.client
            .sender
            .send(r.into())
            .expect("the server is running");
        loop {
            if let Message::Response(r) = self.recv()
                && r.id == id
            {
                return r
                    .response_result
                    .unwrap_or_else(|e| panic!("`{method}` failed: {} {}", e.code, e.message));
            }
        }
    }

    /// The first diagnostics published for `uri` at `version`: the check's.
    fn checked(&self, uri: &str, version: i32) -> Vec<Value> {
        loop {
            if let Message::Notification(n) = self.recv() {
                let p = &n.params;
                if n.method == "textDocument/publishDiagnostics"
                    && p["uri"] == uri
                    && p["version"] == version
                {
                    return p["diagnostics"].as_array().cloned().unwrap_or_default();
                }
            }
        }
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = self.request("shutdown", Value::Null);
            self.notify("exit", Value::Null);
            let exit = self
                .server
                .take()
                .map(|s| s.join().expect("the server thread"));
            assert_eq!(exit, Some(duet::lsp::Exit::Clean));
        }
    }
}

/// The byte offset of `duet check`'s 1-based line and character column.
fn offset(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text
        .split_inclusive('\n')
        .take(line - 1)
        .map(str::len)
        .sum();
    let rest = &text[start.min(text.len())..];
    start
        + rest
            .chars()
            .take(column - 1)
            .map(char::len_utf8)
            .sum::<usize>()
}

/// The protocol's position of a byte offset: lines end at `\n`, `\r\n`
/// or a lone `\r`; columns count UTF-16 units.
fn position(text: &str, offset: usize) -> Value {
    let before = &text[..offset];
    let mut line = 0;
    let mut line_start = 0;
    let bytes = before.as_bytes();
    for (i, b) in bytes.iter().enumerate() {
        let ends = match b {
            b'\n' => true,
            b'\r' => text.as_bytes().get(i + 1) != Some(&b'\n'),
            _ => false,
        };
        if ends {
            line += 1;
            line_start = i + 1;
        }
    }
    let column: usize = before[line_start..].chars().map(char::len_utf16).sum();
    json!({"line": line, "character": column})
}

/// `duet check --format json`'s diagnostics of `text` in the protocol's
/// terms: (code, severity, message, start, end, label, related).
fn expected(text: &str, json: &Value, file: &str) -> Vec<Value> {
    let n = |v: &Value| v.as_u64().unwrap_or(0) as usize;
    let diagnostics = json["diagnostics"].as_array().cloned().unwrap_or_default();
    diagnostics
        .iter()
        .filter(|d| d["file"] == file)
        .map(|d| {
            let start = offset(text, n(&d["line"]), n(&d["column"]));
            let end = offset(text, n(&d["end_line"]), n(&d["end_column"]));
            let message = match d["help"].as_str() {
                Some(h) => format!("{}\nhelp: {h}", d["message"].as_str().unwrap_or("")),
                None => d["message"].as_str().unwrap_or("").to_string(),
            };
            let related: Vec<Value> = d["related"]
                .as_array()
                .cloned()
                .unwrap_or_default()
                .iter()
                .map(|r| {
                    json!([
                        position(text, offset(text, n(&r["line"]), n(&r["column"]))),
                        r["label"]
                    ])
                })
                .collect();
            json!({
                "code": d["code"],
                "severity": if d["severity"] == "error" { 1 } else { 2 },
                "message": message,
                "range": {"start": position(text, start), "end": position(text, end)},
                "label": d["label"],
                "related": related,
            })
        })
        .collect()
}

/// The published diagnostics in the same terms.
fn published(diagnostics: &[Value]) -> Vec<Value> {
    diagnostics
        .iter()
        .map(|d| {
            let info = d["relatedInformation"]
                .as_array()
                .cloned()
                .unwrap_or_default();
            // The label comes first, at the finding's own range.
            let label = &d["data"]["label"];
            let skip = usize::from(label.as_str().is_some_and(|l| !l.is_empty()));
            if skip == 1 {
                assert_eq!(info[0]["message"], *label);
                assert_eq!(info[0]["location"]["range"], d["range"]);
            }
            let related: Vec<Value> = info[skip..]
                .iter()
                .map(|r| json!([r["location"]["range"]["start"], r["message"]]))
                .collect();
            json!({
                "code": d["code"],
                "severity": d["severity"],
                "message": d["message"],
                "range": d["range"],
                "label": label,
                "related": related,
            })
        })
        .collect()
}

fn scripts() -> Vec<String> {
    common::shipped_scripts()
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

fn piece() -> impl Strategy<Value = &'static str> {
    prop_oneof![
        3 => proptest::sample::select(common::TOKENS),
        1 => proptest::sample::select(WIDE),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn published_diagnostics_are_duet_checks(
        which in any::<prop::sample::Index>(),
        edits in proptest::collection::vec(
            proptest::collection::vec((any::<prop::sample::Index>(), 0usize..8, piece()), 1..5),
            1..4,
        ),
        probes in proptest::collection::vec(any::<prop::sample::Index>(), 4),
    ) {
        let scripts = scripts();
        let dir = tempfile::tempdir().expect("tempdir");
        let file = dir.path().join("edited.task");
        let uri = format!("file://{}", file.display());
        let mut session = Session::start();
        let mut text = scripts[which.index(scripts.len())].clone();
        session.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "duet-task", "version": 0, "text": text}}),
        );
        prop_assert!(session.checked(&uri, 0).is_empty(), "a shipped script checks clean");
        for (version, cuts) in edits.iter().enumerate() {
            let version = version as i32 + 1;
            text = common::mutate(&text, cuts);
            session.notify(
                "textDocument/didChange",
                json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": text}]}),
            );
            std::fs::write(&file, &text).expect("write");
            let run = common::duet_in(dir.path(), &["check", "edited.task", "--format", "json"], None);
            let json: Value = serde_json::from_str(&run.stdout).expect("duet check's JSON");
            let got = published(&session.checked(&uri, version));
            prop_assert_eq!(got, expected(&text, &json, "edited.task"), "text: {:?}", text);
            // Every request on the edited text is answered.
            for probe in &probes {
                let at = probe.index(text.len() + 1);
                let lsp = position(&text, (0..=at).rev().find(|i| text.is_char_boundary(*i)).unwrap_or(0));
                let spot = json!({"textDocument": {"uri": uri}, "position": lsp});
                session.request("textDocument/hover", spot.clone());
                session.request("textDocument/completion", spot.clone());
                session.request("textDocument/definition", spot.clone());
                session.request("textDocument/references", json!({"textDocument": {"uri": uri}, "position": lsp, "context": {"includeDeclaration": true}}));
            }
            let doc = json!({"textDocument": {"uri": uri}});
            session.request("textDocument/semanticTokens/full", doc.clone());
            session.request("textDocument/documentSymbol", doc);
        }
    }
}
