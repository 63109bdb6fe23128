//! The FMUs' log lines. The fmi crate's C logger forwards every FMU message to the `log` facade
//! (target = instance name, module path "logger"); this module installs a `log::Log` that keeps
//! the last lines of each instance, so a failed call can be reported with its messages, and
//! counts each instance's `fmi2Warning` messages (the crate logs them at level Warn).

use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, Once};

const KEEP: usize = 200;

struct Capture {
    lines: Mutex<HashMap<String, VecDeque<String>>>,
    warnings: Mutex<HashMap<String, usize>>,
    echo: AtomicBool,
}

static CAPTURE: std::sync::LazyLock<Capture> = std::sync::LazyLock::new(|| Capture {
    lines: Mutex::new(HashMap::new()),
    warnings: Mutex::new(HashMap::new()),
    echo: AtomicBool::new(false),
});

struct Forward;

impl log::Log for Forward {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        if record.module_path() != Some("logger") {
            return; // the fmi crate's own trace messages
        }
        let line = format!("[{}] {}", record.level(), record.args());
        if CAPTURE.echo.load(Ordering::Relaxed) {
            eprintln!("{}: {line}", record.target());
        }
        if record.level() == log::Level::Warn {
            if let Ok(mut map) = CAPTURE.warnings.lock() {
                *map.entry(record.target().to_string()).or_default() += 1;
            }
        }
        if let Ok(mut map) = CAPTURE.lines.lock() {
            let q = map.entry(record.target().to_string()).or_default();
            if q.len() == KEEP {
                q.pop_front();
            }
            q.push_back(line);
        }
    }

    fn flush(&self) {}
}

static FORWARD: Forward = Forward;
static INIT: Once = Once::new();

/// Install the logger (once per process; a no-op when the program has its own).
pub fn install() {
    INIT.call_once(|| {
        if log::set_logger(&FORWARD).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
}

/// Print FMU messages to stderr as they arrive.
pub fn set_echo(on: bool) {
    CAPTURE.echo.store(on, Ordering::Relaxed);
}

/// Take (and forget) the lines logged by the instance `name`.
pub fn take(name: &str) -> Vec<String> {
    CAPTURE
        .lines
        .lock()
        .ok()
        .and_then(|mut m| m.remove(name))
        .map(Vec::from)
        .unwrap_or_default()
}

/// Take (and forget) the number of `fmi2Warning` messages of the instance `name`.
pub fn take_warnings(name: &str) -> usize {
    CAPTURE
        .warnings
        .lock()
        .ok()
        .and_then(|mut m| m.remove(name))
        .unwrap_or(0)
}
