//! The CAN runtime's commands: `dbc`, `sil`, `run`, `sim-machine` and `replay`
//! (`excavator-can`). Every run is recorded as a candump log with its events beside it
//! (`<log>.events`).

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use excavator_can::candump::CandumpWriter;
use excavator_can::codec::Codec;
use excavator_can::frame::Timestamp;
use excavator_can::lines::{LOG_BUFFER, WholeLines};
use excavator_can::pc::DEFAULT_TIMEOUT_SAMPLES;
use excavator_can::realtime::{self, End};
use excavator_can::record::{EventSink, Recorder};
use excavator_can::replay;
use excavator_can::socketcan_bus::SocketCanBus;
use excavator_control::Machine;
use excavator_sil::builtin::AnyCodec;
use excavator_sil::session::{Realtime, SessionError, Side};
use excavator_sil::sil::{self, SilOptions, SilRun};
use excavator_sim::scenario::{self, Scenario};
use excavator_spec::LoadedSpec;
use excavator_spec::ir::{Direction, MachineSpec};

use crate::Failure;
use crate::machines::with_machine;
use crate::output::log::LogFiles;
use crate::output::{Outputs, write_failure};
use crate::simulate::MachineArg;

/// The scenario of a run on the bus (the machine side's world, the PC's task).
#[derive(Args, Debug, Clone)]
pub struct ScenarioArgs {
    /// The task: dig, cut, load or free (as `excavator simulate`).
    #[arg(long, default_value = "dig", value_parser = clap::builder::PossibleValuesParser::new(excavator_sim::tasks::TASKS))]
    pub task: String,
    /// The soil (for the virtual machine), or `none`.
    #[arg(long, default_value = "sandy-loam")]
    pub soil: String,
    /// The run's length, s (default: the task's length).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Seeds the virtual machine's sensor noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// N of the watchdogs: a sensor (or, on the machine, a set-point) not heard for N
    /// controller samples puts the machine in the safe state.
    #[arg(long, default_value_t = DEFAULT_TIMEOUT_SAMPLES, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub timeout_samples: u32,
}

/// What `run` and `sim-machine` take.
#[derive(Args, Debug, Clone)]
pub struct RealtimeArgs {
    #[command(flatten)]
    pub machine: MachineArg,
    /// A SocketCAN interface (can0, vcan0) or `virtual`.
    #[arg(long, value_name = "IFACE|virtual")]
    pub can: String,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The candump log to write (default: excavator-<command>-<unix time>-<pid>.log).
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
pub enum CanCommand {
    /// Write a spec's CAN layout as a DBC file to stdout (nodes PC and MACHINE, SI units,
    /// cycle times as GenMsgCycleTime), for cantools, SavvyCAN or CANalyzer.
    Dbc {
        /// The spec (YAML); without it, the built-in PC05 spec.
        spec: Option<PathBuf>,
    },
    /// Software in the loop: the controller and the virtual machine on the in-process
    /// virtual bus in simulated time, exchanging only CAN frames. Writes the bus as a
    /// candump log to --log, the DBC beside it (<log>.dbc) and the events (<log>.events);
    /// prints the bus load measured against the validator's prediction and the difference
    /// from the in-process simulation.
    Sil {
        #[command(flatten)]
        machine: MachineArg,
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// The candump log to write.
        #[arg(long, value_name = "FILE")]
        log: PathBuf,
    },
    /// The controller's real-time loop on a CAN bus: each controller sample it takes the
    /// latest sensor frames, runs the controller and sends the set-points; its watchdog
    /// clears the axis enable (the safe state) on a silent sensor, a bad frame, a NaN, an
    /// e-stop frame or SIGINT. `--can virtual` runs it against the virtual machine on the
    /// in-process bus in real time. Deadline misses and jitter are measured and reported.
    Run(RealtimeArgs),
    /// The plant simulator as the machine on a CAN bus, answering as its axis controllers
    /// would (status frames out at their cycle times, set-points and enable in), in real
    /// time. `--can virtual` puts the controller beside it on the in-process bus.
    SimMachine(RealtimeArgs),
    /// Decode a candump log with the machine's layout into a CSV time series (a header of
    /// `signal [unit]` columns, one row per instant at which frames arrived, each signal its
    /// latest value) and plots of the decoded signals. Malformed lines and frames that do
    /// not decode are reported with file:line and never used.
    Replay {
        /// The candump log (`candump -l` format).
        log: PathBuf,
        #[command(flatten)]
        machine: MachineArg,
        /// Where replay.csv and the figures go.
        #[arg(long, default_value = "out/replay")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_plots: bool,
    },
}

pub fn run(command: CanCommand) -> Result<(), Failure> {
    match command {
        CanCommand::Dbc { spec } => dbc(spec.as_deref()),
        CanCommand::Sil { machine, scenario, log } => run_sil(&machine, &scenario, &log),
        CanCommand::Run(args) => run_realtime(args, Side::Pc),
        CanCommand::SimMachine(args) => run_realtime(args, Side::Machine),
        CanCommand::Replay { log, machine, out, no_plots } => replay(&log, &machine, &out, no_plots),
    }
}

fn dbc(spec: Option<&Path>) -> Result<(), Failure> {
    let (loaded, _) = crate::spec_arg::load(spec)?;
    std::io::stdout().lock().write_all(excavator_can::dbc::dbc(&loaded.spec).as_bytes()).map_err(Failure::Output)
}

/// The spec and, for a built-in machine, its name.
fn load_machine(arg: &MachineArg) -> Result<(Option<String>, LoadedSpec), Failure> {
    match (&arg.machine, &arg.spec) {
        (_, Some(path)) => Ok((None, crate::spec_arg::load(Some(path))?.0)),
        (name, None) => {
            let name = name.as_deref().unwrap_or("pc05");
            let (loaded, _) = crate::spec_arg::load_built_in(crate::machines::find(name)?)?;
            Ok((Some(name.to_owned()), loaded))
        }
    }
}

fn scenario_of(args: &ScenarioArgs) -> Result<Scenario, Failure> {
    let soil = crate::simulate::soil_arg(&args.soil)?;
    let duration = crate::simulate::duration_arg(args.duration)?;
    Ok(Scenario { task: args.task.clone(), soil, duration, seed: args.seed, ..Scenario::default() })
}

fn out(text: &str) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()).map_err(Failure::Output)
}

/// The events written so far, or the first error writing them.
fn finish_events(events: Option<&EventSink>, files: &LogFiles) -> Result<(), Failure> {
    match events.map(EventSink::finish) {
        Some(Err(e)) => {
            let mut path = files.log_path().into_os_string();
            path.push(".events");
            Err(write_failure(Path::new(&path), "events", &e))
        }
        _ => Ok(()),
    }
}

fn run_sil(arg: &MachineArg, scenario_args: &ScenarioArgs, log: &Path) -> Result<(), Failure> {
    let s = scenario_of(scenario_args)?;
    let (name, loaded) = load_machine(arg)?;
    let spec = &loaded.spec;
    let codec = codec_of(name.as_deref(), &spec.can)?;
    // The log and its side files are checked now, and created only once the run is known
    // to fit (after the reference run): an existing log stays as it was until then.
    let mut files = LogFiles::new(log)?;
    let stop = crate::signals::stop_on_signals()?;
    let mut events = None;
    let mut options = || -> Result<SilOptions, Failure> {
        let out = files.open_log()?;
        events = files.open_events()?;
        Ok(SilOptions {
            timeout_samples: scenario_args.timeout_samples,
            log: Some(Box::new(WholeLines::new(out, LOG_BUFFER))),
            stop: Some(stop.clone()),
            events: events.clone(),
            ..SilOptions::default()
        })
    };
    let (run, reference) = match &name {
        Some(n) => with_machine!(n.as_str(), |m| sil_and_reference(m, spec, &s, &codec, &mut options))?,
        None => sil_and_reference(&excavator_model::ReferenceModel::new(spec), spec, &s, &codec, &mut options)?,
    };
    if let Some(e) = &run.log_error {
        return Err(write_failure(log, "candump log", e));
    }
    finish_events(events.as_ref(), &files)?;
    files.write_side("dbc", "DBC", &excavator_can::dbc::dbc(spec))?;
    let mut text = sil_summary(name.as_deref().unwrap_or(&spec.name), &codec, &run);
    let (max, rms) = tip_difference(&run, &reference);
    text.push_str(&format!(
        "SIL vs in-process simulation: tip differs by {:.3} mm at most, {:.3} mm RMS, over {} axis samples\n",
        max * 1e3,
        rms * 1e3,
        run.samples.len().min(reference.samples.len())
    ));
    if let Some(signal) = run.stopped_by {
        text.push_str(&format!("stopped early by {} through the safe state\n", signal.name()));
    }
    text.push_str(&files.commit()?);
    out(&text)?;
    match (&run.plant_error, &run.trip) {
        (Some(e), _) => Err(Failure::Run(format!("the plant stopped: {e}"))),
        (None, Some(_)) if run.stopped_by.is_some() => Ok(()),
        (None, Some(t)) => Err(Failure::Run(format!(
            "the watchdog put the machine in the safe state at {} s: {}",
            Timestamp(t.time),
            t.cause
        ))),
        (None, None) => Ok(()),
    }
}

fn sil_and_reference<M: Machine + Clone>(
    m: &M,
    spec: &MachineSpec,
    s: &Scenario,
    codec: &AnyCodec,
    options: &mut dyn FnMut() -> Result<SilOptions, Failure>,
) -> Result<(SilRun, excavator_sim::run::Recording), Failure> {
    // The in-process reference first: it is the quicker of the two, and its recording the
    // larger, so a run too long to record is refused before the SIL run (and before its
    // files are created), not after it.
    let reference = scenario::simulate(m, spec, s, |_| {}).map_err(crate::simulate::scenario_failure)?;
    let run = sil::run(m, spec, s, codec, options()?).map_err(|e| match e {
        sil::SilError::Scenario(e) => crate::simulate::scenario_failure(e),
        e => Failure::Run(e.to_string()),
    })?;
    Ok((run, reference))
}

fn tip_difference(run: &SilRun, rec: &excavator_sim::run::Recording) -> (f64, f64) {
    let d: Vec<f64> =
        run.samples.iter().zip(&rec.samples).map(|(a, b)| (a.tip - b.tip).fixed_rows::<2>(0).norm()).collect();
    let max = d.iter().copied().fold(0.0, f64::max);
    (max, (d.iter().map(|x| x * x).sum::<f64>() / d.len().max(1) as f64).sqrt())
}

fn sil_summary(machine: &str, codec: &AnyCodec, run: &SilRun) -> String {
    let (actual, worst) = run.measured_load();
    let mut t = format!(
        "{machine}: software in the loop on the virtual bus with {}; {:.1} s simulated, axis sample {} ms, controller sample {} ms\n",
        codec.describe(),
        run.duration,
        run.axis_sample_time * 1e3,
        run.controller_sample_time * 1e3
    );
    t.push_str(&format!(
        "frames on the bus: {} ({} from the machine, {} from the controller)\n",
        run.meter.frames, run.machine.frames_sent, run.pc.frames_sent
    ));
    t.push_str(&format!(
        "bus load at {} kbit/s: measured {:.1} % (actual stuff bits), {:.1} % (worst-case stuffing); the validator predicts {:.1} %\n",
        run.bitrate / 1e3,
        actual * 100.0,
        worst * 100.0,
        run.predicted_load * 100.0
    ));
    t.push_str(&format!(
        "controller: {} samples, {} bad frames, {} unknown IDs, {} set-points clamped; machine: {} bad frames, {} samples with the valves held at zero\n",
        run.pc.samples, run.pc.bad_frames, run.pc.unknown_ids, run.pc.clamped, run.machine.bad_frames, run.machine.safe_samples
    ));
    match &run.trip {
        Some(trip) => t.push_str(&format!("watchdog: safe state at {} s: {}\n", Timestamp(trip.time), trip.cause)),
        None => t.push_str("watchdog: never tripped\n"),
    }
    t
}

fn run_realtime(a: RealtimeArgs, side: Side) -> Result<(), Failure> {
    let (can, args) = (a.can.as_str(), &a.scenario);
    let s = scenario_of(args)?;
    let (name, loaded) = load_machine(&a.machine)?;
    let spec = &loaded.spec;
    let codec = codec_of(name.as_deref(), &spec.can)?;
    let bus = if can == "virtual" {
        None
    } else {
        Some(SocketCanBus::open(can).map_err(|e| Failure::Usage(format!("--can {can}: {e}")))?)
    };
    let command = match side {
        Side::Pc => "run",
        Side::Machine => "sim-machine",
    };
    let log =
        a.log.clone().unwrap_or_else(|| crate::output::log::default_log(command, realtime::epoch_us() / 1_000_000));
    let mut files = LogFiles::new(&log)?;
    // The handlers first: a signal from here on ends the run through the safe state.
    let interrupt = crate::signals::stop_on_signals()?;
    let recorder =
        Recorder::new(Some(CandumpWriter::new(Box::new(WholeLines::new(files.open_log()?, LOG_BUFFER)), can)));
    let events = files.open_events()?;
    let job = Realtime {
        spec,
        scenario: &s,
        codec,
        bus,
        recorder,
        events: events.clone(),
        interrupt: interrupt.clone(),
        side,
        timeout: args.timeout_samples,
    };
    let report = match &name {
        Some(n) => with_machine!(n.as_str(), |m| job.go(m).map_err(|e| session_failure(e, &log))),
        None => job.go(&excavator_model::ReferenceModel::new(spec)).map_err(|e| session_failure(e, &log)),
    }?;
    finish_events(events.as_ref(), &files)?;
    let mut text = report.text;
    text.push_str(&files.commit()?);
    out(&text)?;
    match report.end {
        End::Done => Ok(()),
        // Asked to stop, and stopped through the safe state: what the signal asked for.
        End::Stopped(_) if interrupt.raised().is_some() => Ok(()),
        End::Stopped(cause) => Err(Failure::Run(format!("the watchdog put the machine in the safe state: {cause}"))),
        End::Failed(why) => Err(Failure::Run(why)),
    }
}

/// A built-in machine's generated codec, or the layout codec of a spec.
fn codec_of(name: Option<&str>, layout: &excavator_spec::ir::CanLayout) -> Result<AnyCodec, Failure> {
    fn generated<M: excavator_control::can::CanMachine>(
        _: &M,
        name: &str,
        layout: &excavator_spec::ir::CanLayout,
    ) -> Result<AnyCodec, Failure>
    where
        M::Messages: Send + Sync + 'static,
    {
        AnyCodec::generated::<M>(name, layout).map_err(|e| Failure::Internal(format!("{name}: {e}")))
    }
    match name {
        Some(n) => with_machine!(n, |m| generated(m, n, layout)),
        None => Ok(AnyCodec::layout(layout)),
    }
}

fn session_failure(e: SessionError, log: &Path) -> Failure {
    match e {
        SessionError::Scenario(e) => crate::simulate::scenario_failure(e),
        SessionError::Run(m) => Failure::Run(m),
        SessionError::Output(e) => write_failure(log, "candump log", &e),
    }
}

fn replay(log: &Path, arg: &MachineArg, out_dir: &Path, no_plots: bool) -> Result<(), Failure> {
    let (name, loaded) = load_machine(arg)?;
    let spec = &loaded.spec;
    let codec = codec_of(name.as_deref(), &spec.can)?;
    let display = log.display().to_string();
    let text =
        std::fs::read_to_string(log).map_err(|e| Failure::Usage(format!("{display}: cannot read the log: {e}")))?;
    let r = replay::decode(&text, &codec, codec.layout());
    for e in r.malformed.iter().chain(&r.unused) {
        eprintln!("{display}:{}: {}", e.line, e.message);
    }
    let mut outputs = Outputs::in_dir(out_dir)?;
    outputs.write("replay.csv", "CSV", r.csv(codec.layout()).as_bytes())?;
    if !no_plots && !r.rows.is_empty() {
        crate::simulate::write_figures(&mut outputs, &replay_figures(spec, &r.columns, &r.rows))?;
    }
    let files = outputs.commit()?;
    let mut summary = format!(
        "{display}: {} frames in {} lines, {} rows decoded with {}; {} malformed lines, {} frames not used\n",
        r.frames,
        text.lines().count(),
        r.rows.len(),
        codec.describe(),
        r.malformed.len(),
        r.unused.len()
    );
    for f in &files {
        summary.push_str(&format!("wrote {}\n", f.display()));
    }
    out(&summary)?;
    match r.malformed.len() {
        0 => Ok(()),
        n => Err(Failure::Run(format!(
            "{display}: {n} malformed line{} (reported above, not used)",
            if n == 1 { "" } else { "s" }
        ))),
    }
}

/// The decoded signals as figures: one panel per quantity (joint angles, ram forces,
/// piston velocities, set-points), one series per signal.
fn replay_figures(
    spec: &MachineSpec,
    columns: &[(usize, usize)],
    rows: &[(u64, Vec<Option<f64>>)],
) -> Vec<excavator_sim::report::plots::Figure> {
    use excavator_sim::report::plots::{Figure, Panel, Series};
    use excavator_spec::ir::SignalKind as K;
    /// A panel: its title, its y label, and which signals it shows.
    type Group = (&'static str, &'static str, fn(K) -> bool);
    let groups: [Group; 4] = [
        ("joint angles", "angle [rad]", |k| matches!(k, K::JointAngle(_))),
        ("ram forces and force set-points", "force [N]", |k| matches!(k, K::RamForce(_) | K::ForceSetpoint(_))),
        ("piston velocities and velocity set-points", "velocity [m/s]", |k| {
            matches!(k, K::PistonVelocity(_) | K::VelocitySetpoint(_))
        }),
        ("position set-points", "position [m]", |k| matches!(k, K::PositionSetpoint(_))),
    ];
    let layout = &spec.can;
    let panels = groups
        .iter()
        .map(|(title, y, pick)| Panel {
            title: (*title).into(),
            x_label: "time [s]".into(),
            y_label: (*y).into(),
            series: columns
                .iter()
                .enumerate()
                .filter(|(_, (m, s))| pick(layout.messages[*m].signals[*s].kind))
                .map(|(k, (m, s))| Series {
                    label: layout.messages[*m].signals[*s].name.clone(),
                    points: rows.iter().filter_map(|(t, v)| v[k].map(|x| (*t as f64 * 1e-6, x))).collect(),
                    reference: layout.messages[*m].direction == Direction::Command,
                })
                .collect(),
            equal_axes: false,
        })
        .filter(|p| !p.series.is_empty())
        .collect();
    vec![Figure { name: "replay_signals", title: format!("{}: CAN signals decoded from the log", spec.name), panels }]
}
