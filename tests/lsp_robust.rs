//! `duet lsp` against what an editor should not do and what it may: a bad
//! client, a document of 100k lines, edits faster than plans, robot lines.

mod common;

use std::time::{Duration, Instant};

use common::lsp::*;
use serde_json::{Value, json};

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
