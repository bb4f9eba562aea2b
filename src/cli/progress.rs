//! Progress for runs longer than about a second: a bar with an ETA where the total is known, a
//! spinner otherwise. Shown only when standard output is a terminal (a person is watching), or
//! when asked with the global `--progress` flag; otherwise nothing is written to standard error.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle, TermLike};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};

static ASKED: AtomicBool = AtomicBool::new(false);

/// Record the global `--progress` flag.
pub fn set_asked(asked: bool) {
    ASKED.store(asked, Ordering::Relaxed);
}

/// Whether progress is shown: asked for, or both standard output and standard error are
/// terminals.
pub fn enabled() -> bool {
    ASKED.load(Ordering::Relaxed) || (std::io::stdout().is_terminal() && std::io::stderr().is_terminal())
}

/// Progress asked for on a standard error that is not a terminal (a log file): each update is a
/// plain line, at most one per second, with no cursor movement.
#[derive(Debug, Default)]
struct LogLines {
    last: std::sync::Mutex<Option<std::time::Instant>>,
}

impl TermLike for LogLines {
    fn width(&self) -> u16 {
        100
    }
    fn move_cursor_up(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_down(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_right(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_left(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn write_line(&self, s: &str) -> std::io::Result<()> {
        use std::io::Write;
        if s.trim().is_empty() {
            return Ok(());
        }
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        let now = std::time::Instant::now();
        if last.is_some_and(|t| now.duration_since(t) < std::time::Duration::from_secs(1)) {
            return Ok(());
        }
        *last = Some(now);
        writeln!(std::io::stderr(), "{s}")
    }
    fn write_str(&self, s: &str) -> std::io::Result<()> {
        // indicatif writes a bar's last line without a newline; here every line ends one.
        self.write_line(s)
    }
    fn clear_line(&self) -> std::io::Result<()> {
        Ok(())
    }
    fn flush(&self) -> std::io::Result<()> {
        use std::io::Write;
        std::io::stderr().flush()
    }
}

/// A progress display that does nothing when progress is not shown.
pub struct Progress(Option<ProgressBar>);

impl Progress {
    /// A bar over `total` steps of `what` (ETA shown), or a spinner when `total` is `None`.
    pub fn new(total: Option<u64>, what: &str) -> Progress {
        if !enabled() {
            return Progress(None);
        }
        let b = match total {
            Some(t) => {
                let b = ProgressBar::new(t);
                b.set_style(
                    ProgressStyle::with_template(&format!(
                        "{{bar:30}} {{pos}}/{{len}} {what} {{elapsed}} (eta {{eta}}) {{msg}}"
                    ))
                    .unwrap_or(ProgressStyle::default_bar()),
                );
                b
            }
            None => {
                let b = ProgressBar::new_spinner();
                b.set_style(
                    ProgressStyle::with_template(&format!("{{spinner}} {what} {{elapsed}} {{msg}}"))
                        .unwrap_or(ProgressStyle::default_spinner()),
                );
                b.enable_steady_tick(std::time::Duration::from_millis(200));
                b
            }
        };
        if !std::io::stderr().is_terminal() {
            b.set_draw_target(ProgressDrawTarget::term_like_with_hz(Box::new(LogLines::default()), 1));
        }
        Progress(Some(b))
    }

    /// Set the position (and, if it changed, the total).
    pub fn set(&self, done: u64, total: Option<u64>, msg: &str) {
        if let Some(b) = &self.0 {
            if let Some(t) = total {
                b.set_length(t);
            }
            b.set_position(done);
            b.set_message(msg.to_string());
        }
    }

    /// Clear the display.
    pub fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}
