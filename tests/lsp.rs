//! `duet lsp` as an editor sees it: the program run as a child process and
//! spoken to over JSON-RPC with `Content-Length` framing, through a whole
//! session, with the exact answers asserted. Positions are the protocol's:
//! 0-based lines, columns in UTF-16 units (`𝑥` is two of them).

mod common;

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// How long any answer may take before the test fails (a debug build
/// planning in the background on a busy machine).
const PATIENCE: Duration = Duration::from_secs(60);

struct Client {
    child: Child,
    stdin: Option<ChildStdin>,
    messages: Receiver<Value>,
    /// Notifications that arrived while an answer was awaited.
    waiting: Vec<Value>,
    next_id: i64,
}

impl Client {
    fn start() -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_duet"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("start duet lsp");
        let stdout = child.stdout.take().expect("stdout");
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let mut out = BufReader::new(stdout);
            while let Some(body) = read_frame(&mut out) {
                let value: Value = serde_json::from_slice(&body).expect("the server writes JSON");
                if tx.send(value).is_err() {
                    return;
                }
            }
        });
        Client {
            stdin: child.stdin.take(),
            child,
            messages: rx,
            waiting: Vec::new(),
            next_id: 1,
        }
    }

    fn write_raw(&mut self, bytes: &[u8]) {
        let stdin = self.stdin.as_mut().expect("stdin open");
        stdin.write_all(bytes).expect("write to duet lsp");
        stdin.flush().expect("flush");
    }

    fn send(&mut self, message: Value) {
        let body = message.to_string();
        let mut framed = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
        framed.extend_from_slice(body.as_bytes());
        self.write_raw(&framed);
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    fn next(&mut self, what: &str) -> Value {
        match self.messages.recv_timeout(PATIENCE) {
            Ok(v) => v,
            Err(RecvTimeoutError::Timeout) => panic!("no {what} within {PATIENCE:?}"),
            Err(RecvTimeoutError::Disconnected) => panic!("duet lsp ended while awaiting {what}"),
        }
    }

    /// Sends a request and returns its whole response.
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let m = self.next(method);
            if m.get("id") == Some(&json!(id)) && m.get("method").is_none() {
                return m;
            }
            self.waiting.push(m);
        }
    }

    /// The result of a request that must succeed.
    fn result(&mut self, method: &str, params: Value) -> Value {
        let response = self.request(method, params);
        assert!(response.get("error").is_none(), "{method}: {response}");
        response["result"].clone()
    }

    /// The next diagnostics published for `uri` at `version` that `keep`
    /// accepts (earlier ones of that version are passed over, other
    /// messages kept).
    fn diagnostics(
        &mut self,
        uri: &str,
        version: i64,
        keep: impl Fn(&[Value]) -> bool,
    ) -> Vec<Value> {
        let deadline = Instant::now() + PATIENCE;
        let mut seen = std::mem::take(&mut self.waiting).into_iter();
        // What is not these diagnostics is kept for later.
        let mut others = Vec::new();
        loop {
            let m = match seen.next() {
                Some(m) => m,
                None => {
                    assert!(
                        Instant::now() < deadline,
                        "no diagnostics of version {version} accepted"
                    );
                    self.next("diagnostics")
                }
            };
            let p = &m["params"];
            if m["method"] == "textDocument/publishDiagnostics"
                && p["uri"] == uri
                && p["version"] == version
            {
                let list = p["diagnostics"].as_array().cloned().unwrap_or_default();
                if keep(&list) {
                    others.extend(seen);
                    self.waiting = others;
                    return list;
                }
                continue;
            }
            others.push(m);
        }
    }

    fn finish(mut self) -> i32 {
        let r = self.request("shutdown", Value::Null);
        assert_eq!(r["result"], Value::Null, "{r}");
        self.notify("exit", Value::Null);
        drop(self.stdin.take());
        self.child.wait().expect("wait").code().unwrap_or(-1)
    }
}

fn read_frame(out: &mut impl BufRead) -> Option<Vec<u8>> {
    let mut length = None;
    loop {
        let mut line = String::new();
        if out.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(n) = line.strip_prefix("Content-Length: ") {
            length = n.parse().ok();
        }
    }
    let mut body = vec![0; length?];
    out.read_exact(&mut body).ok()?;
    Some(body)
}

fn position(line: u32, character: u32) -> Value {
    json!({"line": line, "character": character})
}

fn range(line: u32, start: u32, end: u32) -> Value {
    json!({"start": position(line, start), "end": position(line, end)})
}

fn at(uri: &str, line: u32, character: u32) -> Value {
    json!({"textDocument": {"uri": uri}, "position": position(line, character)})
}

/// The code, range and message of each diagnostic, and its severity.
fn summary(diagnostics: &[Value]) -> Vec<(String, Value, String, i64)> {
    diagnostics
        .iter()
        .map(|d| {
            (
                d["code"].as_str().unwrap_or("").to_string(),
                d["range"].clone(),
                d["message"].as_str().unwrap_or("").to_string(),
                d["severity"].as_i64().unwrap_or(0),
            )
        })
        .collect()
}

const V1: &str = "\
# Carry cräte 😀 across the table.
fixture table {
  box from (0.05 m, -0.90 m) to (0.55 m, -0.76 m)
}

let 高さ = 8 cm
let 𝑥 = 1 s

object cräte {
  size 8 cm x 12 cm
  mass 0.5 kg
  at (0.22 m, -0.70 m)
}

task carry {
  approach both to cräte in 2 s
  grasp cräte with 12 N friction 0.6 in 0.5 s
  lift cräte by 高さ in 1.5 s  # „Höhe“ 😀
  move cräte to (𝑥, 5 kg) in 2 s
  place crate on table in 1.5 s
  release cräte in 0.5 s
  retreat both by 6 cm in 1 s
}
";

fn initialize(client: &mut Client) {
    let caps = json!({"workspace": {"workspaceEdit": {"documentChanges": true}}});
    let init = client.result("initialize", json!({"capabilities": caps}));
    let c = &init["capabilities"];
    assert_eq!(c["positionEncoding"], "utf-16");
    assert_eq!(c["textDocumentSync"], 1, "full-document sync");
    for provider in [
        "hoverProvider",
        "definitionProvider",
        "referencesProvider",
        "documentSymbolProvider",
        "documentFormattingProvider",
    ] {
        assert_eq!(c[provider], true, "{provider}");
    }
    assert_eq!(c["renameProvider"]["prepareProvider"], true);
    assert_eq!(c["semanticTokensProvider"]["full"], true);
    client.notify("initialized", json!({}));
}

#[test]
fn a_whole_session() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("carry.task");
    let uri = format!("file://{}", file.display());
    let mut client = Client::start();
    initialize(&mut client);

    // A script with three errors and a warning, non-ASCII names among them.
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "duet-task", "version": 1, "text": V1}}),
    );
    let v1 = client.diagnostics(&uri, 1, |_| true);
    assert_eq!(
        summary(&v1),
        vec![
            (
                "duet::unit::mismatch".into(),
                range(18, 17, 19),
                "the x of a point must be a length, but this is a duration\nhelp: write `8 cm`".into(),
                1
            ),
            (
                "duet::unit::mismatch".into(),
                range(18, 21, 25),
                "the y of a point must be a length, but this is a mass\nhelp: write `5 m`".into(),
                1
            ),
            (
                "duet::name::unknown".into(),
                range(19, 8, 13),
                "unknown object `crate`\nhelp: did you mean `cräte`?".into(),
                1
            ),
            (
                "duet::place::floating".into(),
                range(20, 2, 24),
                "`cräte` is 8 cm above `table` and will fall\nhelp: set it down on `table` before letting go".into(),
                2
            ),
        ]
    );
    // The label is the first related place, at the finding's own range.
    assert_eq!(
        v1[2]["relatedInformation"],
        json!([{"location": {"uri": uri, "range": range(19, 8, 13)}, "message": "no object is called `crate`"}])
    );
    assert_eq!(v1[2]["source"], "duet");

    // Fix the point: the unknown name is left, and so the warning.
    let v2_text = V1.replace("(𝑥, 5 kg)", "(0.38 m, -0.62 m)");
    change(&mut client, &uri, 2, &v2_text);
    let v2 = client.diagnostics(&uri, 2, |_| true);
    let codes: Vec<String> = summary(&v2).into_iter().map(|d| d.0).collect();
    assert_eq!(codes, ["duet::name::unknown", "duet::place::floating"]);
    assert_eq!(v2[0]["range"], range(19, 8, 13));

    // Fix the name and retreat a metre: the script checks clean, and the
    // plan's findings follow on the retreat's line.
    let v3_text = v2_text
        .replace("place crate", "place cräte")
        .replace("retreat both by 6 cm", "retreat both by 1 m");
    change(&mut client, &uri, 3, &v3_text);
    let checked = client.diagnostics(&uri, 3, |_| true);
    assert!(checked.is_empty(), "{checked:?}");
    let planned = client.diagnostics(&uri, 3, |d| !d.is_empty());
    let reach: Vec<(String, Value)> = summary(&planned).into_iter().map(|d| (d.0, d.1)).collect();
    assert_eq!(
        reach,
        vec![
            ("duet::plan::reach".into(), range(21, 2, 28)),
            ("duet::plan::reach".into(), range(21, 2, 28)),
        ]
    );
    assert!(
        planned[0]["message"]
            .as_str()
            .is_some_and(|m| m.starts_with("the left arm cannot reach"))
    );
    assert!(
        planned[1]["message"]
            .as_str()
            .is_some_and(|m| m.starts_with("the right arm cannot reach"))
    );

    // Hover on a step: its phases as `duet plan` planned them.
    std::fs::write(&file, &v3_text).expect("write the script");
    let plan = common::duet(&["plan", file.to_str().expect("utf-8"), "--format", "json"]);
    let plan: Value = serde_json::from_str(&plan.stdout).expect("plan JSON");
    let hover = client.result("textDocument/hover", at(&uri, 16, 3));
    assert_eq!(hover["contents"]["kind"], "markdown");
    assert_eq!(
        hover["contents"]["value"],
        expected_step_hover(&plan, 17, "grasp", "")
    );
    assert_eq!(hover["range"], range(16, 2, 7));
    let hover = client.result("textDocument/hover", at(&uri, 21, 4));
    let infeasible = "not feasible: duet::plan::reach";
    assert_eq!(
        hover["contents"]["value"],
        expected_step_hover(&plan, 22, "retreat", infeasible)
    );

    // Hover on a number, and on a name with its value.
    let hover = client.result("textDocument/hover", at(&uri, 16, 20));
    assert_eq!(
        hover["contents"]["value"],
        "**12 N** = 12 N — a force (SI: N)"
    );
    assert_eq!(hover["range"], range(16, 19, 23));
    let hover = client.result("textDocument/hover", at(&uri, 21, 18));
    assert_eq!(
        hover["contents"]["value"],
        "**1 m** = 1 m — a length (SI: m)"
    );
    let hover = client.result("textDocument/hover", at(&uri, 17, 16));
    assert_eq!(
        hover["contents"]["value"],
        "**value `高さ`** — defined on line 6, column 5\n\n= 8 cm (0.08 m, a length)"
    );

    // Go to the definition of `cräte` from the grasp.
    let definition = client.result("textDocument/definition", at(&uri, 16, 10));
    assert_eq!(definition, json!({"uri": uri, "range": range(8, 7, 12)}));

    // The uses of `cräte`, and the colours of the script.
    let uses = client.result(
        "textDocument/references",
        json!({"textDocument": {"uri": uri}, "position": position(16, 10), "context": {"includeDeclaration": false}}),
    );
    let lines: Vec<u64> = uses
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .map(|l| l["range"]["start"]["line"].as_u64().unwrap_or(0))
        .collect();
    assert_eq!(lines, [15, 16, 17, 18, 19, 20]);
    let tokens = client.result(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": uri}}),
    );
    let data = tokens["data"].as_array().map_or(0, Vec::len);
    assert!(data > 0 && data % 5 == 0, "{tokens}");

    // Completion: objects after `grasp `, fixtures and objects after
    // `place cräte on `, lengths after `retreat both by 1 `.
    let labels = |result: &Value| -> Vec<String> {
        let items = result.as_array().cloned().unwrap_or_default();
        items
            .iter()
            .map(|i| i["label"].as_str().unwrap_or("").to_string())
            .collect()
    };
    let grasp = client.result("textDocument/completion", at(&uri, 16, 8));
    assert_eq!(labels(&grasp), ["cräte"]);
    assert_eq!(grasp[0]["kind"], 7, "an object is a class");
    let place = client.result("textDocument/completion", at(&uri, 19, 17));
    assert_eq!(labels(&place), ["table", "cräte"]);
    let units = client.result("textDocument/completion", at(&uri, 21, 20));
    assert_eq!(labels(&units), ["m", "cm", "mm"]);

    // Rename `cräte` across the script, naming the version it is for.
    let rename = client.result(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": position(8, 9), "newName": "kiste"}),
    );
    let expected: Vec<Value> = [
        (8, 7, 12),
        (15, 19, 24),
        (16, 8, 13),
        (17, 7, 12),
        (18, 7, 12),
        (19, 8, 13),
        (20, 10, 15),
    ]
    .iter()
    .map(|&(l, s, e)| json!({"range": range(l, s, e), "newText": "kiste"}))
    .collect();
    assert_eq!(
        rename,
        json!({"documentChanges": [{"textDocument": {"uri": uri, "version": 3}, "edits": expected}]})
    );
    let refused = client.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": position(8, 9), "newName": "task"}),
    );
    assert_eq!(
        refused["error"]["message"],
        "`task` is a keyword of the language"
    );
    let refused = client.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri}, "position": position(8, 9), "newName": "table"}),
    );
    assert_eq!(
        refused["error"]["message"],
        "`table` is already the name of a fixture on line 2"
    );

    // Formatting: nothing to do on a formatted script, one edit of the
    // whole text otherwise, and a refusal while it does not parse.
    let options =
        json!({"textDocument": {"uri": uri}, "options": {"tabSize": 2, "insertSpaces": true}});
    assert_eq!(
        client.result("textDocument/formatting", options.clone()),
        json!([])
    );
    let messy = v3_text.replace("  grasp cräte with 12 N", "grasp   cräte   with 12N");
    change(&mut client, &uri, 4, &messy);
    let end = messy.lines().count() as u32;
    assert_eq!(
        client.result("textDocument/formatting", options.clone()),
        json!([{"range": {"start": position(0, 0), "end": position(end, 0)}, "newText": v3_text}])
    );
    change(&mut client, &uri, 5, &format!("{messy}task {{\n"));
    let refused = client.request("textDocument/formatting", options);
    assert_eq!(
        refused["error"]["message"],
        "the script is not formatted, for it has syntax errors: line 24, column 6: expected a name, found `{`"
    );

    assert_eq!(client.finish(), 0, "exit after shutdown is a clean end");
}

fn change(client: &mut Client, uri: &str, version: i64, text: &str) {
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": text}]}),
    );
}

/// `v` with at most `digits` decimals and no trailing zeros.
fn round(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// The hover of the step on 1-based `line`, made from `duet plan`'s JSON
/// and the built-in arm's torque limits.
fn expected_step_hover(plan: &Value, line: u64, word: &str, infeasible: &str) -> String {
    let robot = duet::robot::Robot::dual_planar();
    let limits = duet::robot::ArmSide::BOTH.map(|s| robot.arm(s).links.map(|l| l.torque_limit));
    let phases: Vec<&Value> = plan["phases"]
        .as_array()
        .expect("phases")
        .iter()
        .filter(|p| p["line"] == line)
        .collect();
    let n = |v: &Value| v.as_f64().expect("a number");
    let mut out = format!(
        "**`{word}`** — plans to {} phase{} of a {} s plan",
        phases.len(),
        if phases.len() == 1 { "" } else { "s" },
        round(n(&plan["duration"]), 3)
    );
    for p in &phases {
        let arms: Vec<&str> = p["arms"]
            .as_array()
            .expect("arms")
            .iter()
            .map(|a| a.as_str().unwrap_or(""))
            .collect();
        let chain = if p["chain"] == "closed" {
            ", closed chain"
        } else {
            ""
        };
        let which = match arms.as_slice() {
            ["left", "right"] => "both arms",
            ["left"] => "left arm",
            ["right"] => "right arm",
            _ => "no arm",
        };
        out += &format!(
            "\n\n`{}` {} s → {} s, {which}{chain}",
            p["name"].as_str().unwrap_or(""),
            round(n(&p["start"]), 3),
            round(n(&p["end"]), 3)
        );
        let mut torques = Vec::new();
        for (side, name) in [(0, "left"), (1, "right")] {
            if !arms.contains(&name) {
                continue;
            }
            let peaks: Vec<f64> = p["peak_torque"][name]
                .as_array()
                .expect("torques")
                .iter()
                .map(n)
                .collect();
            let (j, ratio) = (0..3)
                .map(|j| (j, peaks[j] / limits[side][j]))
                .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
            torques.push(format!(
                "{name} {} N·m at joint {} (margin {} %)",
                round(peaks[j], 2),
                j + 1,
                round(100.0 * (1.0 - ratio), 0)
            ));
        }
        if !torques.is_empty() {
            out += &format!("\n- peak torque: {}", torques.join("; "));
        }
        let (lo, hi) = (n(&p["squeeze"][0]), n(&p["squeeze"][1]));
        out += &if lo == hi {
            format!("\n- squeeze: {} N", round(lo, 2))
        } else {
            format!("\n- squeeze: {} N → {} N", round(lo, 2), round(hi, 2))
        };
        let links = |key: &str, k: usize| {
            format!(
                "{}, {}, {}",
                round(n(&p[key][k]), 1),
                round(n(&p[key][k + 1]), 1),
                round(n(&p[key][k + 2]), 1)
            )
        };
        out += &format!(
            "\n- interaction bound Δ (rad/s²): left {}; right {} (Δu: left {}; right {})",
            links("delta", 0),
            links("delta", 3),
            links("unmeasured_bound", 0),
            links("unmeasured_bound", 3)
        );
    }
    out += if infeasible.is_empty() {
        "\n\nfeasible"
    } else {
        "\n\n"
    };
    out += infeasible;
    out
}

#[test]
fn a_bad_client_is_answered_or_ignored_and_the_server_goes_on() {
    let mut client = Client::start();
    // Before `initialize`, a request is refused as the protocol says.
    let early = client.request("textDocument/hover", at("file:///t/x.task", 0, 0));
    assert_eq!(early["error"]["code"], -32002, "{early}");
    initialize(&mut client);
    let uri = "untitled:bad";
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "duet-task", "version": 1, "text": "task t {\n  wait 2 s\n}\n"}}),
    );
    assert!(client.diagnostics(uri, 1, |_| true).is_empty());
    // Not JSON; then JSON that is no message but has an id; then a frame
    // with no length; then a change whose text is not UTF-8 (a 0xFF byte).
    client.write_raw(b"Content-Length: 3\r\n\r\n{{{");
    client.write_raw(b"Content-Length: 25\r\n\r\n{\"jsonrpc\":\"2.0\",\"id\":99}");
    client.write_raw(b"Content-Type: nothing\r\n\r\n");
    let mut bad = br#"{"jsonrpc":"2.0","method":"textDocument/didChange","params":{"textDocument":{"uri":"untitled:bad","version":2},"contentChanges":[{"text":"task t {\n  "#.to_vec();
    bad.extend_from_slice(b"\xff wait 1 s\\n}\\n\"}]}}");
    client.write_raw(format!("Content-Length: {}\r\n\r\n", bad.len()).as_bytes());
    client.write_raw(&bad);
    // The bad byte reads as U+FFFD, an error at its place (columns 2..3).
    let v2 = client.diagnostics(uri, 2, |_| true);
    assert_eq!(
        summary(&v2)
            .into_iter()
            .map(|d| (d.0, d.1))
            .collect::<Vec<_>>(),
        vec![("duet::syntax::unexpected".to_string(), range(1, 2, 3))]
    );
    let invalid = client
        .waiting
        .iter()
        .find(|m| m["id"] == 99)
        .cloned()
        .unwrap_or(Value::Null);
    assert_eq!(invalid["error"]["code"], -32600, "{invalid}");
    // Unknown methods and unreadable parameters are answered as errors.
    let unknown = client.request("textDocument/inlayHint", at(uri, 0, 0));
    assert_eq!(unknown["error"]["code"], -32601);
    let unreadable = client.request("textDocument/hover", json!({"position": "here"}));
    assert_eq!(unreadable["error"]["code"], -32602);
    let closed = client.request("textDocument/hover", at("untitled:never-opened", 0, 0));
    assert_eq!(closed["error"]["code"], -32602);
    // A change older than the version held is stale and passed over.
    change(&mut client, uri, 4, "task t {\n  wait 4 s\n}\n");
    assert!(client.diagnostics(uri, 4, |_| true).is_empty());
    change(&mut client, uri, 3, "task t {\n  wait 3 kg\n}\n");
    let hover = client.result("textDocument/hover", at(uri, 1, 7));
    assert_eq!(
        hover["contents"]["value"],
        "**4 s** = 4 s — a duration (SI: s)"
    );
    // A robot file is read only beside a saved script.
    change(
        &mut client,
        uri,
        5,
        "robot \"arm.toml\"\ntask t {\n  wait 1 s\n}\n",
    );
    let robot = client.diagnostics(uri, 5, |_| true);
    assert_eq!(robot[0]["code"], "duet::robot::file", "{robot:?}");
    assert_eq!(robot[0]["range"], range(0, 6, 16));
    assert_eq!(client.finish(), 0);
}

#[test]
fn a_document_of_100k_lines_is_checked_and_answered() {
    let mut text = String::from("task t {\n");
    for _ in 0..100_000 {
        text.push_str("  wait 2 kg\n");
    }
    text.push_str("}\n");
    let mut client = Client::start();
    initialize(&mut client);
    let uri = "untitled:long";
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "duet-task", "version": 1, "text": text}}),
    );
    // One error a line; the first thousand are published.
    let published = client.diagnostics(uri, 1, |_| true);
    assert_eq!(published.len(), 1000);
    assert_eq!(published[0]["range"], range(1, 7, 11));
    assert_eq!(published[999]["range"], range(1000, 7, 11));
    let hover = client.result("textDocument/hover", at(uri, 100_000, 8));
    assert_eq!(
        hover["contents"]["value"],
        "**2 kg** = 2 kg — a mass (SI: kg)"
    );
    assert_eq!(hover["range"], range(100_000, 7, 11));
    let outline = client.result(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri}}),
    );
    assert_eq!(
        outline[0]["children"].as_array().map(Vec::len),
        Some(100_000)
    );
    // Exit without shutdown: the protocol's exit code 1.
    client.notify("exit", Value::Null);
    drop(client.stdin.take());
    assert_eq!(client.child.wait().expect("wait").code(), Some(1));
}

#[test]
fn a_plan_of_an_old_version_is_never_published() {
    let mut client = Client::start();
    initialize(&mut client);
    let uri = "untitled:plans";
    // Ten minutes to plan at 1 kHz: the thread is busy with it a while.
    let long = "task t {\n  wait 600 s\n}\n";
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "duet-task", "version": 1, "text": long}}),
    );
    // A job still waiting would be replaced by the next version (that is
    // the point), so let the thread start planning this one first; the
    // plan takes longer than this.
    assert!(client.diagnostics(uri, 1, |_| true).is_empty());
    std::thread::sleep(Duration::from_millis(200));
    change(&mut client, uri, 2, "task t {\n  wait 1.5 s\n}\n");
    assert!(client.diagnostics(uri, 2, |_| true).is_empty());
    client.waiting.clear(); // what came before version 2's diagnostics
    let hover = client.result("textDocument/hover", at(uri, 1, 3));
    assert_eq!(hover["contents"]["value"], "**`wait`** — being planned…");
    // Once planned, the hover is of the version it is asked on.
    let deadline = Instant::now() + PATIENCE;
    let planned = loop {
        let hover = client.result("textDocument/hover", at(uri, 1, 3));
        let text = hover["contents"]["value"]
            .as_str()
            .unwrap_or("")
            .to_string();
        if !text.ends_with("being planned…") {
            break text;
        }
        assert!(Instant::now() < deadline, "never planned");
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(
        planned.starts_with(
            "**`wait`** — plans to 1 phase of a 1.5 s plan\n\n`wait` 0 s → 1.5 s, no arm"
        ),
        "{planned}"
    );
    // Nothing was published for version 1 after version 2 arrived.
    let after: Vec<&Value> = client
        .waiting
        .iter()
        .filter(|m| m["method"] == "textDocument/publishDiagnostics")
        .collect();
    assert!(
        after.iter().all(|m| m["params"]["version"] == 2),
        "{after:?}"
    );
    assert_eq!(client.finish(), 0);
}

#[test]
fn the_robot_line_is_read_beside_the_document() {
    let dir = tempfile::tempdir().expect("tempdir");
    let sub = dir.path().join("scripts");
    std::fs::create_dir(&sub).expect("mkdir");
    let robot =
        std::fs::read_to_string(common::root().join("robots/dual_planar.toml")).expect("robot");
    std::fs::write(sub.join("arm.toml"), robot).expect("write");
    std::fs::write(sub.join("bad.toml"), "this is = = not toml\n").expect("write");
    std::fs::write(dir.path().join("above.toml"), "").expect("write");
    let mut client = Client::start();
    initialize(&mut client);
    let cases = [
        ("arm.toml", None),
        (
            "bad.toml",
            Some("cannot load robot file `bad.toml`: it is not valid on line 1".to_string()),
        ),
        (
            "../above.toml",
            Some(format!(
                "cannot load robot file `../above.toml`: it is outside `{}`, the folder robot files are read from (the script's folder, or `--root DIR`); nothing of it was read",
                sub.display()
            )),
        ),
    ];
    for (i, (file, expected)) in cases.iter().enumerate() {
        let uri = format!("file://{}/script{i}.task", sub.display());
        let text = format!("robot \"{file}\"\ntask t {{\n  wait 1 s\n}}\n");
        client.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "duet-task", "version": 1, "text": text}}),
        );
        let found = client.diagnostics(&uri, 1, |_| true);
        let messages: Vec<String> = found
            .iter()
            .map(|d| {
                d["message"]
                    .as_str()
                    .unwrap_or("")
                    .lines()
                    .next()
                    .unwrap_or("")
                    .to_string()
            })
            .collect();
        assert_eq!(
            messages,
            expected.iter().cloned().collect::<Vec<_>>(),
            "{file}"
        );
    }
    assert_eq!(client.finish(), 0);
}
