//! The progress bar of runs and sweeps: drawn on standard error only when
//! it is a terminal, never under `--format json` or `--quiet`, and only
//! once the work has taken more than half a second.

use std::io::IsTerminal;
use std::sync::{Arc, atomic::AtomicBool, atomic::Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long work runs before its bar appears.
const DELAY: Duration = Duration::from_millis(500);

pub struct Progress {
    bar: ProgressBar,
    done: Arc<AtomicBool>,
}

impl Progress {
    /// A bar of `len` steps (a spinner when `None`), shown if `wanted` and
    /// standard error is a terminal; `color` as the command's colours.
    pub fn start(len: Option<u64>, message: String, wanted: bool, color: bool) -> Progress {
        let bar = match len {
            Some(n) => ProgressBar::with_draw_target(Some(n), ProgressDrawTarget::hidden()),
            None => ProgressBar::hidden(),
        };
        let template = match (len.is_some(), color) {
            (true, true) => "{msg} [{bar:36.cyan/blue}] {pos}/{len} {elapsed} (eta {eta})",
            (true, false) => "{msg} [{bar:36}] {pos}/{len} {elapsed} (eta {eta})",
            (false, true) => "{spinner:.cyan} {msg} {elapsed}",
            (false, false) => "{spinner} {msg} {elapsed}",
        };
        if let Ok(style) = ProgressStyle::with_template(template) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(message);
        let done = Arc::new(AtomicBool::new(false));
        if wanted && std::io::stderr().is_terminal() {
            let (bar, done) = (bar.clone(), done.clone());
            std::thread::spawn(move || {
                std::thread::sleep(DELAY);
                if !done.load(Ordering::SeqCst) {
                    bar.set_draw_target(ProgressDrawTarget::stderr());
                    bar.enable_steady_tick(Duration::from_millis(100));
                }
            });
        }
        Progress { bar, done }
    }

    pub fn inc(&self) {
        self.bar.inc(1);
    }

    /// Removes the bar before the results are printed.
    pub fn finish(self) {
        self.done.store(true, Ordering::SeqCst);
        self.bar.finish_and_clear();
    }
}
