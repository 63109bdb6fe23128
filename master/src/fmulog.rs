//! The FMUs' log lines. The fmi crate's C logger forwards every FMU message to the `log` facade
//! (target = instance name, module path "logger"); this module installs a `log::Log` that keeps
//! the last messages of each instance (with their level: the crate maps fmi2OK to Info,
//! fmi2Warning to Warn, fmi2Discard to Trace, fmi2Error and fmi2Fatal to Error), so a failed
//! call can be reported with its messages, counts each instance's `fmi2Warning` messages and
//! keeps its first ones. Everything is keyed by instance name: each session names its
//! instances apart.
//!
//! FMI 3.0: the crate's FMI 3.0 logger (module path "fmu", target the category) does not say
//! which instance spoke; the loop's FMI 3.0 slave notes its id before every call
//! ([`cosim::fmi3_caller`]) and [`name_fmi3_instance`] tells this module the id's name. Its
//! levels: fmi3OK Info, fmi3Warning and fmi3Discard Warn, fmi3Error and fmi3Fatal Error; a
//! discard is not counted as a warning.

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
    /// The log category, when the crate tells it (FMI 3.0 messages; FMI 2.0 ones: `None`).
    pub category: Option<String>,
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
    /// FMI 3.0 instance ids -> instance names.
    fmi3_names: Mutex<HashMap<u64, String>>,
    echo: AtomicBool,
}

static CAPTURE: std::sync::LazyLock<Capture> = std::sync::LazyLock::new(|| Capture {
    entries: Mutex::new(HashMap::new()),
    fmi3_names: Mutex::new(HashMap::new()),
    echo: AtomicBool::new(false),
});

struct Forward;

impl log::Log for Forward {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        let (target, counted, category) = match record.module_path() {
            Some("logger") => (record.target().to_string(), true, None),
            Some("fmu") => {
                // FMI 3.0: the instance called last on this thread; a discard is logged at
                // Warn by the crate but is not a warning
                let id = cosim::fmi3_caller();
                let name = CAPTURE
                    .fmi3_names
                    .lock()
                    .ok()
                    .and_then(|m| m.get(&id).cloned())
                    .unwrap_or_else(|| "fmi3".into());
                let category = record.target().to_string();
                (name, category != "logStatusDiscard", Some(category))
            }
            _ => return, // the fmi crate's own trace messages
        };
        let msg = Message {
            level: record.level(),
            text: record.args().to_string(),
            category,
        };
        if CAPTURE.echo.load(Ordering::Relaxed) {
            eprintln!("{target}: {}", msg.line());
        }
        if let Ok(mut map) = CAPTURE.entries.lock() {
            let e = map.entry(target).or_default();
            if msg.level == log::Level::Warn && counted {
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

/// File the FMI 3.0 messages of instance `id` ([`cosim::Fmi3Slave::id`]) under `name`.
pub fn name_fmi3_instance(id: u64, name: &str) {
    if let Ok(mut m) = CAPTURE.fmi3_names.lock() {
        m.insert(id, name.to_string());
    }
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
