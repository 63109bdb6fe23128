//! The FMUs' log lines. The fmi crate's C logger forwards every FMU message to the `log` facade
//! (target = instance name, module path "logger"); this module installs a `log::Log` that keeps
//! the last messages of each instance (with their level: the crate maps fmi2OK to Info,
//! fmi2Warning to Warn, fmi2Discard to Trace, fmi2Error and fmi2Fatal to Error), so a failed
//! call can be reported with its messages, counts each instance's `fmi2Warning` messages and
//! keeps its first ones. Everything is keyed by instance name: each session names its
//! instances apart.

use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, Once};

const KEEP: usize = 200;
/// The first warnings kept per instance (the fmpy master's logger keeps as many).
const FIRST_WARNINGS: usize = 10;

/// One FMU message as the fmi crate delivered it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Message {
    pub level: log::Level,
    pub text: String,
}

impl Message {
    /// `[LEVEL] text`: the native master's line.
    pub fn line(&self) -> String {
        format!("[{}] {}", self.level, self.text)
    }
}

/// What one instance logged since the last [`take`].
#[derive(Clone, Debug, Default)]
pub struct Captured {
    /// The last messages (at most 200).
    pub messages: Vec<Message>,
    /// `fmi2Warning` messages.
    pub warnings: usize,
    /// The first `fmi2Warning` messages' texts (at most 10).
    pub first_warnings: Vec<String>,
}

#[derive(Default)]
struct Entry {
    messages: VecDeque<Message>,
    warnings: usize,
    first_warnings: Vec<String>,
}

struct Capture {
    entries: Mutex<HashMap<String, Entry>>,
    echo: AtomicBool,
}

static CAPTURE: std::sync::LazyLock<Capture> = std::sync::LazyLock::new(|| Capture {
    entries: Mutex::new(HashMap::new()),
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
        let msg = Message {
            level: record.level(),
            text: record.args().to_string(),
        };
        if CAPTURE.echo.load(Ordering::Relaxed) {
            eprintln!("{}: {}", record.target(), msg.line());
        }
        if let Ok(mut map) = CAPTURE.entries.lock() {
            let e = map.entry(record.target().to_string()).or_default();
            if msg.level == log::Level::Warn {
                e.warnings += 1;
                if e.first_warnings.len() < FIRST_WARNINGS {
                    e.first_warnings.push(msg.text.clone());
                }
            }
            if e.messages.len() == KEEP {
                e.messages.pop_front();
            }
            e.messages.push_back(msg);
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

/// Take (and forget) what the instance `name` logged.
pub fn take(name: &str) -> Captured {
    CAPTURE
        .entries
        .lock()
        .ok()
        .and_then(|mut m| m.remove(name))
        .map(|e| Captured {
            messages: Vec::from(e.messages),
            warnings: e.warnings,
            first_warnings: e.first_warnings,
        })
        .unwrap_or_default()
}
