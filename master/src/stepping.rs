//! Stepping: a [`Session`] loads the FMUs of a system once through the `fmi` crate and flies
//! any number of scenarios with the shared loop of the `cosim` crate (docs/system-format.md
//! "The loop over N components") and the [`Recorder`] of the output rows; a non-OK status
//! ends the flight as a [`Failure`] with the FMU's log lines. [`run`] is one flight in a
//! session of its own.

use std::fmt;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use cosim::{Fmi3Me, Fmi3Slave, Links, MeSlave, MeStats, Slave, Status, System};
use fmi::fmi2::instance::{Common, InstanceCS, InstanceME};
use fmi::fmi3::Fmi3Model;

use crate::fmu::Import;

use crate::fmulog::{self, Message};
use crate::output::{Recorder, RowPlan, Source};
use crate::plan::Plan;
use crate::{Error, Fmu, Options, Scenario, Typed, Var};

/// A non-OK status that ended the run.
#[derive(Clone, Debug)]
pub struct Failure {
    /// The component's name.
    pub fmu: String,
    /// The component's index in the system.
    pub component: usize,
    /// The FMI call with its arguments.
    pub call: String,
    /// Simulation time of the call (the communication point for fmi2DoStep).
    pub time: f64,
    /// "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal" or "fmi2Pending" (FMI 3.0:
    /// "fmi3Warning", ...), or "non-finite value".
    pub status: String,
    /// The FMU's log lines (last ones, of that instance).
    pub log: Vec<String>,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {} returned {} at t = {}",
            self.fmu, self.call, self.status, self.time
        )?;
        for l in &self.log {
            write!(f, "\n  {} log: {l}", self.fmu)?;
        }
        Ok(())
    }
}

/// The result of a run (complete or ended by a non-OK status).
#[derive(Clone, Debug)]
pub struct Run {
    /// The scenario as run (command-line overrides applied).
    pub scenario: Scenario,
    /// The components' names, in the system's order (the vectors below follow it).
    pub names: Vec<String>,
    /// Their FMU files.
    pub paths: Vec<PathBuf>,
    /// `time`, then `<component>.<output>`... of each component in order.
    pub header: Vec<String>,
    /// Rows, row-major, `header.len()` values each.
    pub data: Vec<f64>,
    /// Steps completed.
    pub steps: u64,
    /// Steps the scenario asks for.
    pub steps_planned: u64,
    pub failure: Option<Failure>,
    /// `fmi2Warning` messages of each component during the run.
    pub warnings: Vec<usize>,
    /// Unzipping and parsing the FMUs.
    pub load_time: Duration,
    /// Instantiation (or reset), initialization and the stepping loop.
    pub wall_time: Duration,
    /// Every instance was reset (fmi2Reset) for this flight rather than made.
    pub reused: bool,
    /// The messages of each component during this flight (the last 200).
    pub log: Vec<Vec<Message>>,
    /// The first `fmi2Warning` messages of each component (at most 10).
    pub first_warnings: Vec<Vec<String>>,
    /// The loop got through initialization (the row at `start_time` was observed).
    pub initialized: bool,
    /// The observation (`steps`, 0 = after initialization) whose row could not be recorded.
    pub record_failed_at: Option<u64>,
    /// The values the loop moved last (the non-finite ones when that ended the flight), at
    /// [`cosim::Links::outputs`] of each component of [`Run::links`].
    pub exchange: Vec<f64>,
    /// The system's links (which value of [`Run::exchange`] is whose).
    pub links: cosim::Links,
    /// The start values set, by name, of each component, in order.
    pub start_values: Vec<Vec<(String, Typed)>>,
    /// The model identifiers of the components.
    pub identifiers: Vec<String>,
    /// The FMI versions (2 or 3) of the components.
    pub fmi_versions: Vec<u8>,
    /// The interface each component flew with.
    pub interfaces: Vec<crate::Interface>,
    /// What the integrator did, for each component flown as Model Exchange.
    pub me_stats: Vec<Option<MeStats>>,
}

impl Run {
    pub fn ok(&self) -> bool {
        self.failure.is_none()
    }

    pub fn ncols(&self) -> usize {
        self.header.len()
    }

    pub fn nrows(&self) -> usize {
        self.data.len() / self.ncols().max(1)
    }

    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.ncols();
        &self.data[i * n..(i + 1) * n]
    }

    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The values of a column (e.g. "plant.z").
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some((0..self.nrows()).map(|i| self.row(i)[j]).collect())
    }
}

/// Sessions of this process so far: the second session's instances are "<name>-2", ... so
/// that their log lines stay apart.
static SESSIONS: AtomicUsize = AtomicUsize::new(0);

/// An instance of either FMI version, Co-Simulation or Model Exchange (one per component of
/// a session, never moved while flying: the variants' sizes do not matter). The loop steps
/// them as `&mut [&mut Inst]`; a Model Exchange instance is stepped by [`MeSlave`], which
/// integrates it (the loop does not know).
#[allow(clippy::large_enum_variant)]
pub(crate) enum Inst {
    V2(InstanceCS),
    V3(Fmi3Slave),
    Me2(MeSlave<InstanceME>),
    Me3(MeSlave<Fmi3Me>),
}

impl Inst {
    /// `fmi2Reset` / `fmi3Reset`.
    fn reset(&mut self) -> bool {
        match self {
            Inst::V2(i) => Common::reset(i).is_ok(),
            Inst::V3(s) => fmi::fmi3::Common::reset(s.calling()).is_ok(),
            Inst::Me2(m) => Common::reset(&mut m.inst).is_ok(),
            Inst::Me3(m) => fmi::fmi3::Common::reset(m.inst.calling()).is_ok(),
        }
    }

    /// The interface of this instance: Model Exchange or not.
    fn is_me(&self) -> bool {
        matches!(self, Inst::Me2(_) | Inst::Me3(_))
    }

    /// A Model Exchange instance: its counters to zero and the tolerance of the next flight.
    fn restart(&mut self, tolerance: f64) {
        match self {
            Inst::Me2(m) => m.restart(tolerance),
            Inst::Me3(m) => m.restart(tolerance),
            _ => {}
        }
    }

    /// What the integrator did (Model Exchange only).
    fn me_stats(&self) -> Option<MeStats> {
        match self {
            Inst::Me2(m) => Some(m.stats()),
            Inst::Me3(m) => Some(m.stats()),
            _ => None,
        }
    }

    /// FMI 3.0 with logging off: switch on the FMU's status categories, so that its warnings
    /// and errors reach the log (an FMU that refuses keeps its silence; nothing else changes).
    fn status_logging(&mut self, categories: &[String]) {
        if categories.is_empty() {
            return;
        }
        let cats: Vec<&str> = categories.iter().map(String::as_str).collect();
        match self {
            Inst::V3(s) => {
                let _ = fmi::fmi3::Common::set_debug_logging(s.calling(), true, &cats);
            }
            Inst::Me3(m) => {
                let _ = fmi::fmi3::Common::set_debug_logging(m.inst.calling(), true, &cats);
            }
            _ => {}
        }
    }
}

/// The loop's calls on the instance of any variant.
macro_rules! each {
    ($self:expr, $i:ident => $e:expr) => {
        match $self {
            Inst::V2($i) => $e,
            Inst::V3($i) => $e,
            Inst::Me2($i) => $e,
            Inst::Me3($i) => $e,
        }
    };
}

impl Slave for Inst {
    fn fmi3(&self) -> bool {
        matches!(self, Inst::V3(_) | Inst::Me3(_))
    }
    fn setup_experiment(&mut self, start: f64, stop: f64) -> Status {
        each!(self, i => Slave::setup_experiment(i, start, stop))
    }
    fn set_start(&mut self, vr: u32, value: Typed) -> Status {
        each!(self, i => Slave::set_start(i, vr, value))
    }
    fn enter_initialization_mode(&mut self) -> Status {
        each!(self, i => Slave::enter_initialization_mode(i))
    }
    fn exit_initialization_mode(&mut self) -> Status {
        each!(self, i => Slave::exit_initialization_mode(i))
    }
    #[inline(always)]
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        each!(self, i => Slave::get_real(i, vrs, out))
    }
    #[inline(always)]
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        each!(self, i => Slave::set_real(i, vrs, values))
    }
    #[inline(always)]
    fn do_step(&mut self, t: f64, h: f64) -> Status {
        each!(self, i => Slave::do_step(i, t, h))
    }
    fn terminate(&mut self) -> Status {
        each!(self, i => Slave::terminate(i))
    }
}

/// Instance ids of this process for the FMI 3.0 log ([`cosim::fmi3_caller`]).
static FMI3_IDS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// One component of the loop: the loaded FMU and its instance (made by the first flight).
struct Slot {
    /// Dropped (fmi2FreeInstance / fmi3FreeInstance) before the FMU's unpacked folder.
    inst: Option<Inst>,
    fmu: Fmu,
    /// Instance name (the key of its log lines).
    name: String,
    /// The instance's last call returned fmi2Error or fmi2Fatal: free it and make a new one.
    errored: bool,
}

impl Slot {
    /// Ready for a flight with `interface`: reset (`true`), or freed and made anew
    /// (`false`; also when the instance is of the other interface).
    fn prepare(&mut self, logging: bool, interface: crate::Interface) -> Result<bool, Error> {
        fmulog::take(&self.name); // nothing before this flight belongs to it
        let tolerance = match interface {
            crate::Interface::ModelExchange { tolerance } => Some(tolerance),
            crate::Interface::CoSimulation => None,
        };
        if let (Some(inst), false) = (self.inst.as_mut(), self.errored) {
            if inst.is_me() == tolerance.is_some() && inst.reset() {
                fmulog::take(&self.name);
                if let Some(tol) = tolerance {
                    inst.restart(tol);
                }
                if !logging {
                    inst.status_logging(&self.fmu.status_categories);
                }
                return Ok(true);
            }
        }
        self.inst = None; // fmi2FreeInstance
        self.errored = false;
        fmulog::take(&self.name);
        let made = match (&self.fmu.import, tolerance, self.fmu.me) {
            (Import::V2(imp), None, _) => {
                imp.instantiate_cs(&self.name, false, logging).map(Inst::V2)
            }
            (Import::V3(imp), None, _) => {
                let id = FMI3_IDS.fetch_add(1, Ordering::Relaxed);
                fmulog::name_fmi3_instance(id, &self.name);
                imp.instantiate_cs(&self.name, false, logging, false, false, &[])
                    .map(|i| Inst::V3(Fmi3Slave::new(i, id, self.fmu.enum_vrs())))
            }
            (Import::V2(imp), Some(tol), Some(me)) => {
                imp.instantiate_me(&self.name, false, logging).map(|i| {
                    Inst::Me2(MeSlave::new(
                        i,
                        me.states,
                        me.event_indicators,
                        tol,
                        me.needs_completed_step,
                    ))
                })
            }
            (Import::V3(imp), Some(tol), Some(me)) => {
                let id = FMI3_IDS.fetch_add(1, Ordering::Relaxed);
                fmulog::name_fmi3_instance(id, &self.name);
                imp.instantiate_me(&self.name, false, logging).map(|i| {
                    Inst::Me3(MeSlave::new(
                        Fmi3Me::new(i, id, self.fmu.enum_vrs()),
                        me.states,
                        me.event_indicators,
                        tol,
                        me.needs_completed_step,
                    ))
                })
            }
            (_, Some(_), None) => return Err(self.no_me()),
        };
        match made {
            Ok(mut i) => {
                if !logging {
                    i.status_logging(&self.fmu.status_categories);
                }
                self.inst = Some(i);
                Ok(false)
            }
            Err(_) => {
                self.errored = true;
                Err(Error::Fmu {
                    path: self.fmu.path.clone(),
                    msg: format!(
                        "{} failed (returned NULL){}",
                        match (self.fmu.fmi_version(), tolerance.is_some()) {
                            (3, false) => "fmi3InstantiateCoSimulation",
                            (3, true) => "fmi3InstantiateModelExchange",
                            _ => "fmi2Instantiate",
                        },
                        fmulog::take(&self.name)
                            .messages
                            .iter()
                            .map(|m| format!("\n  log: {}", m.line()))
                            .collect::<String>()
                    ),
                })
            }
        }
    }
}

impl Slot {
    /// The refusal of `"interface": "model-exchange"` for an FMU without it: a scenario
    /// error (the key is refused), naming the FMU file, the component and the model.
    fn no_me(&self) -> Error {
        Error::Scenario(format!(
            "{}: component {:?} asks for \"interface\": \"model-exchange\", but this FMU ({}) \
             has no ModelExchange interface (its modelDescription.xml has no <ModelExchange> \
             element); fly it as \"co-simulation\"",
            self.fmu.path.display(),
            self.fmu.role,
            self.fmu.model_identifier()
        ))
    }
}

/// The FMUs of a system loaded once, flying any number of scenarios on the same instances
/// (one per component): the first flight instantiates every FMU, each later one resets them
/// (fmi2Reset), or frees and instantiates anew an instance whose last call returned
/// fmi2Error or fmi2Fatal (or whose reset failed); the rule of the fmpy master's
/// `quadsim.master.Session`.
pub struct Session {
    system: System,
    links: Links,
    slots: Vec<Slot>,
    opts: Options,
    flights: u64,
    load_time: Duration,
}

impl Session {
    /// Load (unzip, parse) the FMUs of the system `opts.system` (default
    /// `systems/quadrotor.json`): [`Session::with_system`].
    pub fn new(opts: &Options) -> Result<Session, Error> {
        let system = match &opts.system {
            Some(p) => System::from_path(p).map_err(Error::Scenario)?,
            None => crate::scenario::default_system()?,
        };
        Session::with_system(system, opts)
    }

    /// Load (unzip, parse) the FMU of each component of `system` (`opts.fmus`, else the
    /// system's, else those of `opts.fmi_version`, FMI 2.0 when not given:
    /// [`Options::fmu_path`]), check each is its component's model, and resolve the system's
    /// connections against their variables; nothing is instantiated yet.
    pub fn with_system(system: System, opts: &Options) -> Result<Session, Error> {
        fmulog::install();
        if opts.echo_fmu_log {
            fmulog::set_echo(true);
        }
        opts.check_fmus(&system)?;
        let t_load = Instant::now();
        let version = opts.fmi_version.unwrap_or(2);
        let mut fmus = Vec::with_capacity(system.components.len());
        for (i, c) in system.components.iter().enumerate() {
            let path = opts.fmu_path(&system, i, version);
            let fmu = Fmu::load(&c.name, &path)?;
            if fmu.model_identifier() != c.model {
                return Err(Error::Fmu {
                    path,
                    msg: format!(
                        "component {:?} of {} is model {}, but this FMU is {}: is it the {}?",
                        c.name,
                        system.source,
                        c.model,
                        fmu.model_identifier(),
                        c.name
                    ),
                });
            }
            fmus.push(fmu);
        }
        let links =
            Links::resolve(&system, |i, name| fmus[i].port(name)).map_err(Error::Scenario)?;
        let load_time = t_load.elapsed();
        let id = SESSIONS.fetch_add(1, Ordering::Relaxed);
        let suffix = if id == 0 {
            String::new()
        } else {
            format!("-{}", id + 1)
        };
        let slots = fmus
            .into_iter()
            .map(|fmu| Slot {
                name: format!("{}{suffix}", fmu.role),
                inst: None,
                fmu,
                errored: false,
            })
            .collect();
        Ok(Session {
            system,
            links,
            slots,
            opts: opts.clone(),
            flights: 0,
            load_time,
        })
    }

    /// The system the session flies.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// The loaded FMUs, in the system's order.
    pub fn fmus(&self) -> impl Iterator<Item = &Fmu> {
        self.slots.iter().map(|s| &s.fmu)
    }

    /// The loaded FMU of component `name`.
    pub fn fmu(&self, name: &str) -> Option<&Fmu> {
        self.system.index(name).map(|i| &self.slots[i].fmu)
    }

    /// Flights flown (or tried) so far.
    pub fn flights(&self) -> u64 {
        self.flights
    }

    /// Unzipping and parsing the FMUs.
    pub fn load_time(&self) -> Duration {
        self.load_time
    }

    /// The outputs a flight records, per component: every output of every FMU in
    /// modelDescription order (`None`), or the columns `"<component>.<output>"` given,
    /// grouped by component in the system's order, each in the order given.
    pub fn recorded(&self, outputs: Option<&[String]>) -> Result<Vec<Vec<&Var>>, Error> {
        let Some(cols) = outputs else {
            return Ok(self
                .slots
                .iter()
                .map(|s| s.fmu.outputs().collect())
                .collect());
        };
        let mut out = vec![vec![]; self.slots.len()];
        for col in cols {
            let (comp, name) = col.split_once('.').unwrap_or((col.as_str(), ""));
            let i = self.system.index(comp);
            match i.and_then(|i| self.slots[i].fmu.var(name)) {
                Some(v) if v.causality == fmi::fmi2::schema::Causality::Output => {
                    out[i.expect("found")].push(v)
                }
                _ => {
                    return Err(Error::Scenario(format!(
                        "cannot record {col:?}: not an output \"<component>.<name>\" of {} (components: {})",
                        self.system.source,
                        self.system.names().join(", ")
                    )))
                }
            }
        }
        Ok(out)
    }

    /// The columns of a flight: `time`, then the recorded outputs ([`Session::recorded`]).
    pub fn columns(&self, outputs: Option<&[String]>) -> Result<Vec<String>, Error> {
        let sets = self.recorded(outputs)?;
        let mut header = vec!["time".to_string()];
        for (slot, vars) in self.slots.iter().zip(sets) {
            RowPlan::columns(&slot.fmu.role, vars, &mut header);
        }
        Ok(header)
    }

    /// The plan of `scenario` on this session's FMUs, and each component's interface: every
    /// refusal (another system, a start value of a wrong name, type or range, a preset, an
    /// interface the FMU does not offer) before any instance is made.
    fn plan(&self, scenario: &Scenario) -> Result<(Plan, Vec<crate::Interface>), Error> {
        if scenario.system_given && !scenario.system.same_loop(&self.system) {
            return Err(Error::Scenario(format!(
                "the scenario flies the system {}, this session flies {}",
                scenario.system.source, self.system.source
            )));
        }
        let mut sc = Plan::scenario(scenario, &self.opts)?;
        sc.system = self.system.clone(); // (the same loop, or the scenario named none)
        let fmus: Vec<&Fmu> = self.slots.iter().map(|s| &s.fmu).collect();
        let plan = Plan::new(sc, &self.opts, &self.system, &fmus)?;
        let interfaces: Vec<crate::Interface> = self
            .system
            .components
            .iter()
            .map(|c| {
                plan.sc
                    .section(&c.name)
                    .map(|s| s.interface)
                    .unwrap_or_default()
            })
            .collect();
        for (slot, itf) in self.slots.iter().zip(&interfaces) {
            if matches!(itf, crate::Interface::ModelExchange { .. }) && slot.fmu.me.is_none() {
                return Err(slot.no_me());
            }
        }
        Ok((plan, interfaces))
    }

    /// `scenario` checked against this session's FMUs without flying it ([`Session::fly`]'s
    /// refusals) and its start values as set: per component in the system's order, (name,
    /// value) of its preset, then its parameters, then the reference selector.
    pub fn start_values(&self, scenario: &Scenario) -> Result<Vec<Vec<(String, Typed)>>, Error> {
        let (plan, _) = self.plan(scenario)?;
        Ok(plan
            .names
            .into_iter()
            .zip(plan.starts)
            .map(|(names, starts)| {
                names
                    .into_iter()
                    .zip(starts.into_iter().map(|(_, t)| t))
                    .collect()
            })
            .collect())
    }

    /// Fly a scenario (the command-line overrides of the session's options applied).
    /// Setup problems (a bad scenario or parameter, an unknown output, a failed
    /// instantiation, a scenario of another system) are `Err`; a non-OK FMI status ends the
    /// flight and is reported in [`Run::failure`], with the rows recorded until then.
    pub fn fly(&mut self, scenario: &Scenario, outputs: Option<&[String]>) -> Result<Run, Error> {
        let (plan, interfaces) = self.plan(scenario)?;

        let sets = self.recorded(outputs)?;
        let mut header = vec!["time".to_string()];
        let mut owner = vec![usize::MAX];
        let mut cols = Vec::with_capacity(sets.len());
        for (i, (slot, vars)) in self.slots.iter().zip(sets).enumerate() {
            cols.push(RowPlan::columns(&slot.fmu.role, vars, &mut header));
            owner.resize(header.len(), i);
        }
        // After a Gauss-Seidel step, a Real column is what the loop's read after its
        // component's step got, unless an input it depends on was set since
        // (Links::set_after_read): when a row is recorded after every step, such columns are
        // served from that read (the loop reads them with the driving outputs, in one Get
        // call), the rest are read at the observation. (With rows further apart the loop would
        // read them at every step for the rows' few: each row reads its own.)
        let every = plan.sc.output_every();
        let gs = plan.sc.algorithm == cosim::Algorithm::GaussSeidel && every == 1;
        let serves = |i: usize, v: &Var| {
            gs && matches!(v.kind, crate::Kind::Real)
                && (!self.links.set_after_read(i) || self.slots[i].fmu.depends_on_no_input(v))
        };
        let extra: Vec<Vec<(u32, String)>> = cols
            .iter()
            .enumerate()
            .map(|(i, vars)| {
                vars.iter()
                    .filter(|v| serves(i, v) && self.links.index_of(i, &v.name).is_none())
                    .map(|v| (v.vr, v.name.clone()))
                    .collect()
            })
            .collect();
        let links = self.links.with_extra_reads(&extra);
        let setup = plan.setup(&links);
        let (first, n_first) = RowPlan::new(&cols, |_, _| Source::Read);
        let mut extras: Vec<_> = (0..cols.len()).map(|i| links.extras(i)).collect();
        let (after, n_after) = RowPlan::new(&cols, |i, v| {
            if !serves(i, v) {
                Source::Read
            } else if let Some(k) = links.index_of(i, &v.name) {
                Source::Served(k)
            } else {
                Source::Served(extras[i].next().expect("an extra read per served column"))
            }
        });
        let ncols = header.len();
        let rows = 1 + setup.steps / every;
        let mut rec = Recorder {
            first,
            after,
            vals: vec![0.0; n_first.max(n_after)],
            owner,
            data: Vec::with_capacity(rows as usize * ncols),
            header: &header,
            every,
            next: 0,
            failed_at: None,
        };

        self.flights += 1;
        let t_run = Instant::now();
        let logging = self.opts.fmu_logging;
        let mut reused = true;
        for (slot, itf) in self.slots.iter_mut().zip(&interfaces) {
            reused &= slot.prepare(logging, *itf)?;
        }
        let mut insts: Vec<&mut Inst> = self
            .slots
            .iter_mut()
            .map(|s| s.inst.as_mut().expect("prepare made every instance"))
            .collect();

        let reference = &plan.sc.reference;
        let external = |t: f64| reference.eval(t);
        let external = reference.is_external().then_some(&external);
        let outcome = cosim::run(&setup, &mut insts, external, &mut rec);
        let me_stats = insts.iter().map(|i| i.me_stats()).collect();
        drop(insts);
        let wall_time = t_run.elapsed();
        let logs: Vec<fmulog::Captured> =
            self.slots.iter().map(|s| fmulog::take(&s.name)).collect();
        let failure = outcome.failure.map(|f| {
            let i = f.component;
            if matches!(
                f.status,
                "fmi2Error" | "fmi2Fatal" | "fmi3Error" | "fmi3Fatal"
            ) {
                self.slots[i].errored = true;
            }
            Failure {
                fmu: self.system.components[i].name.clone(),
                component: i,
                call: f.call,
                time: f.time,
                status: f.status.into(),
                log: logs[i].messages.iter().map(Message::line).collect(),
            }
        });
        let initialized = !rec.data.is_empty();
        let record_failed_at = rec.failed_at;
        let data = rec.data;
        let start_values = plan
            .names
            .iter()
            .zip(&plan.starts)
            .map(|(names, vals)| {
                names
                    .iter()
                    .cloned()
                    .zip(vals.iter().map(|v| v.1))
                    .collect()
            })
            .collect();
        let mut warnings = vec![];
        let mut log = vec![];
        let mut first_warnings = vec![];
        for l in logs {
            warnings.push(l.warnings);
            log.push(l.messages);
            first_warnings.push(l.first_warnings);
        }

        Ok(Run {
            steps_planned: setup.steps,
            scenario: plan.sc,
            names: self
                .system
                .components
                .iter()
                .map(|c| c.name.clone())
                .collect(),
            paths: self.slots.iter().map(|s| s.fmu.path.clone()).collect(),
            header,
            data,
            steps: outcome.steps,
            failure,
            warnings,
            load_time: self.load_time,
            wall_time,
            reused,
            log,
            first_warnings,
            initialized,
            record_failed_at,
            exchange: links.connection_values(&outcome.exchange),
            links: self.links.clone(),
            start_values,
            identifiers: self
                .slots
                .iter()
                .map(|s| s.fmu.model_identifier().to_string())
                .collect(),
            fmi_versions: self.slots.iter().map(|s| s.fmu.fmi_version()).collect(),
            interfaces,
            me_stats,
        })
    }
}

/// Run a scenario in a session of its own, on the scenario's system. Setup problems are
/// `Err`; a non-OK FMI status ends the run and is reported in [`Run::failure`], with the
/// rows recorded until then. The FMUs are those of the scenario's `fmi_version` unless
/// `opts` names them or overrides the version.
pub fn run(scenario: &Scenario, opts: &Options) -> Result<Run, Error> {
    Plan::scenario(scenario, opts)?; // a bad scenario is reported before the FMUs load
    let opts = Options {
        fmi_version: Some(opts.fmi_version.unwrap_or(scenario.fmi_version)),
        ..opts.clone()
    };
    let mut session = Session::with_system(scenario.system.clone(), &opts)?;
    session.fly(scenario, None)
}

/// Why the FMUs refuse `scenario` before its first step, or None: a start value they reject
/// (`"mass": 0`), an instantiation or initialization that fails. That is bad input, found
/// before anything flies (the binary exits 2): the scenario's instantiation and initialization
/// run in memory with one step (what happens in a step is the flight's own result).
pub fn initialization_failure(
    scenario: &Scenario,
    opts: &Options,
) -> Result<Option<Failure>, Error> {
    let one = Scenario {
        duration: scenario.step,
        output_interval: Some(scenario.step),
        ..scenario.clone()
    };
    let run = run(&one, opts)?;
    Ok(if run.initialized { None } else { run.failure })
}
