//! Timing helpers shared by the benchmarks, and their error type.

use std::time::Duration;

/// A benchmark's error: what failed, as text (the harness only reports it).
pub type Error = Box<dyn std::error::Error + Send + Sync>;

/// A benchmark's result.
pub type Result<T> = std::result::Result<T, Error>;

/// An error saying `message`.
pub fn fail(message: String) -> Error {
    message.into()
}

/// `anyhow`'s `with_context` and `context`, for the harness's own messages.
pub trait Context<T> {
    /// The error prefixed with what was being done.
    fn with_context<S: std::fmt::Display>(self, what: impl FnOnce() -> S) -> Result<T>;
    /// The error (or absence) described as `what`.
    fn context(self, what: &str) -> Result<T>;
}

impl<T, E: std::fmt::Display> Context<T> for std::result::Result<T, E> {
    fn with_context<S: std::fmt::Display>(self, what: impl FnOnce() -> S) -> Result<T> {
        self.map_err(|e| fail(format!("{}: {e}", what())))
    }
    fn context(self, what: &str) -> Result<T> {
        self.map_err(|e| fail(format!("{what}: {e}")))
    }
}

impl<T> Context<T> for Option<T> {
    fn with_context<S: std::fmt::Display>(self, what: impl FnOnce() -> S) -> Result<T> {
        self.ok_or_else(|| fail(what().to_string()))
    }
    fn context(self, what: &str) -> Result<T> {
        self.ok_or_else(|| fail(what.to_string()))
    }
}

/// The median of some durations (the upper one of an even count).
pub fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// A duration in milliseconds.
pub fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// VmHWM from /proc (Linux); elsewhere nothing is printed.
pub fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// A table of a report: aligned text for the terminal, or Markdown (`lumen bench
/// --markdown`) to paste into docs/ as it is.
pub struct Table {
    markdown: bool,
    widths: Vec<usize>,
}

impl Table {
    /// Prints `title` and the header; `widths` are the text columns' widths (the first left
    /// aligned, the others right aligned).
    pub fn start(markdown: bool, title: &str, header: &[&str], widths: &[usize]) -> Self {
        let table = Self { markdown, widths: widths.to_vec() };
        if markdown {
            println!("\n{title}\n");
        } else {
            println!("{title}");
        }
        table.row(&header.iter().map(|h| h.to_string()).collect::<Vec<_>>());
        if markdown {
            println!("|{}", "---|".repeat(header.len()));
        }
        table
    }

    /// Prints one row.
    pub fn row(&self, cells: &[String]) {
        if self.markdown {
            println!("| {} |", cells.join(" | "));
            return;
        }
        let mut line = String::from(" ");
        for (i, cell) in cells.iter().enumerate() {
            let w = self.widths.get(i).copied().unwrap_or(0);
            // A column of width 0 is free text after the figures.
            line += &match (i, w) {
                (0, _) => format!(" {cell:<w$}"),
                (_, 0) => format!("   {cell}"),
                _ => format!(" {cell:>w$}"),
            };
        }
        println!("{}", line.trim_end());
    }
}
