//! report.html in a real browser (headless Chromium): the page's script
//! runs without error and draws, what comes from the script is escaped so
//! that nothing in it runs, and the screenshot is not blank. Skips with a
//! message when there is no Chromium, except under CI.

mod support;

use support::{SHORT, browse, chromium, duet, path_str};

const PAYLOAD: &str = "</script><img src=x onerror=\"document.title='pwned'\">";

fn report_of(script: &str, dir: &std::path::Path) -> std::path::PathBuf {
    let file = dir.join("short.task");
    std::fs::write(&file, script).unwrap();
    let out = dir.join("out");
    let (code, _, err) = duet(&["run", path_str(&file), "--out", path_str(&out), "--quiet"]);
    assert!(code == 0 || code == 3, "exit {code}: {err}");
    out.join("report.html")
}

#[test]
fn what_the_script_holds_is_shown_not_run() {
    let Some(chromium) = chromium() else { return };
    let dir = tempfile::tempdir().unwrap();
    // Wherever the language lets text in: comments, on their own line and
    // after a step.
    let script = format!(
        "# {PAYLOAD}\n{}",
        SHORT.replace(" in 1 s\n", &format!(" in 1 s # {PAYLOAD}\n"))
    );
    let report = report_of(&script, dir.path());
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(
        !html.contains(PAYLOAD),
        "the payload is in the page unescaped"
    );
    let dom = browse(&chromium, &report, &["--dump-dom"]);
    assert!(
        dom.contains("data-replay=\"ready\""),
        "the replay did not run: {}",
        &dom[..dom.len().min(400)]
    );
    assert!(!dom.contains("<img"), "an img element was injected");
    let title = dom
        .split_once("<title>")
        .and_then(|(_, rest)| rest.split_once("</title>"))
        .map(|(t, _)| t)
        .expect("a title");
    assert!(
        title.starts_with("duet run of ") && !title.contains("pwned"),
        "the title changed: {title}"
    );
    // The payload is shown as text, escaped.
    assert!(dom.contains("&lt;/script&gt;&lt;img src=x"));
}

#[test]
fn the_replay_runs_and_the_page_is_not_blank() {
    let Some(chromium) = chromium() else { return };
    let dir = tempfile::tempdir().unwrap();
    let report = report_of(SHORT, dir.path());
    let dom = browse(&chromium, &report, &["--dump-dom"]);
    assert!(
        dom.contains("data-replay=\"ready\""),
        "{}",
        &dom[..dom.len().min(400)]
    );
    let shot = dir.path().join("shot.png");
    let shot_flag = format!("--screenshot={}", path_str(&shot));
    browse(&chromium, &report, &["--window-size=1280,1000", &shot_flag]);
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&shot).expect("screenshot"),
    ));
    let mut reader = decoder.read_info().expect("png");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("frame");
    let bytes = &buf[..info.buffer_size()];
    let channels = info.color_type.samples();
    // Count pixels that differ clearly from the background.
    let first = &bytes[..channels];
    let differ = bytes
        .chunks(channels)
        .filter(|p| p.iter().zip(first).any(|(a, b)| a.abs_diff(*b) > 40))
        .count();
    let total = bytes.len() / channels;
    assert!(
        differ * 100 > total,
        "only {differ} of {total} pixels are drawn"
    );
}
