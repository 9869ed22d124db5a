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

/// Run in the page after its own scripts: moves the slider to the middle,
/// reads every plot's cursor, clicks the first plot three quarters across,
/// reads the slider and the cursors again, and writes it all as JSON into
/// `<pre id="probe">`.
const PROBE: &str = r#"<script>
(function () {
  var out = {};
  try {
    var s = document.getElementById("replay-slider");
    var panels = [].slice.call(document.querySelectorAll(".chart .panel"));
    function cursors(a) { return panels.map(function (p) { return +p.getAttribute(a); }); }
    out.before_px = cursors("data-cursor-px");
    s.value = String(Math.floor(+s.max / 2));
    s.dispatchEvent(new Event("input"));
    out.slider_t = window.duetReplay.time();
    out.t = cursors("data-cursor-t");
    out.px = cursors("data-cursor-px");
    var u = window.duetCharts[0], r = u.over.getBoundingClientRect();
    var x = r.left + 0.75 * r.width;
    // A click as a mouse makes it: move, press, release, click.
    ["mousemove", "mousedown", "mouseup", "click"].forEach(function (type) {
      u.over.dispatchEvent(new MouseEvent(type, { clientX: x, clientY: r.top + 10, bubbles: true, button: 0, buttons: type === "mousedown" ? 1 : 0 }));
    });
    out.clicked_t = u.posToVal(0.75 * r.width, "x");
    out.after_t = window.duetReplay.time();
    out.after = cursors("data-cursor-t");
    var f = JSON.parse(document.getElementById("replay-data").textContent).frames;
    out.spacing = 0;
    for (var i = 1; i < f.length; i++) out.spacing = Math.max(out.spacing, f[i][0] - f[i - 1][0]);
  } catch (e) { out.error = String(e); }
  var pre = document.createElement("pre");
  pre.id = "probe";
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
})();
</script>"#;

/// One time cursor for the replay and every plot: setting the slider moves
/// every plot's cursor to the slider's time, and clicking a plot moves the
/// slider (and so every cursor) to the frame nearest the clicked time.
#[test]
fn the_slider_and_the_plots_share_one_time_cursor() {
    let Some(chromium) = chromium() else { return };
    let dir = tempfile::tempdir().unwrap();
    let report = report_of(SHORT, dir.path());
    let html = std::fs::read_to_string(&report).unwrap();
    let probed = dir.path().join("probed.html");
    let at = html.rfind("</body>").expect("a body");
    std::fs::write(&probed, format!("{}{PROBE}{}", &html[..at], &html[at..])).unwrap();
    let dom = browse(&chromium, &probed, &["--dump-dom"]);
    assert!(
        dom.contains("data-charts=\"ready\""),
        "the plots were not drawn"
    );
    let probe = dom
        .split_once("<pre id=\"probe\">")
        .and_then(|(_, rest)| rest.split_once("</pre>"))
        .map(|(p, _)| p.replace("&amp;", "&"))
        .expect("the probe ran");
    let p: serde_json::Value = serde_json::from_str(&probe).expect(&probe);
    assert!(p.get("error").is_none(), "{probe}");
    let list = |k: &str| -> Vec<f64> {
        p[k].as_array()
            .unwrap_or_else(|| panic!("{k}: {probe}"))
            .iter()
            .map(|v| v.as_f64().unwrap_or(f64::NAN))
            .collect()
    };
    let (t, px, before) = (list("t"), list("px"), list("before_px"));
    let slider_t = p["slider_t"].as_f64().expect("slider time");
    // Two or more figures of six panels: the run's five time plots.
    assert!(t.len() >= 12, "{} plots", t.len());
    assert!(slider_t > 0.1, "the slider did not move: {slider_t}");
    for (i, &c) in t.iter().enumerate() {
        assert_eq!(
            c, slider_t,
            "plot {i}'s cursor is at {c} s, the slider at {slider_t} s"
        );
        assert!(
            px[i] > before[i] + 10.0,
            "plot {i}'s cursor line did not move: {} → {}",
            before[i],
            px[i]
        );
    }
    let (clicked, after) = (
        p["clicked_t"].as_f64().unwrap(),
        p["after_t"].as_f64().unwrap(),
    );
    assert!(
        after > slider_t,
        "the click did not move the slider: {after} s: {probe}"
    );
    // The nearest of the replay's frames.
    let spacing = p["spacing"].as_f64().expect("spacing");
    assert!(
        (after - clicked).abs() <= spacing / 2.0 + 1e-3,
        "clicked {clicked} s, slider at {after} s, frames {spacing} s apart"
    );
    for (i, c) in list("after").into_iter().enumerate() {
        assert_eq!(c, after, "plot {i} after the click");
    }
}
