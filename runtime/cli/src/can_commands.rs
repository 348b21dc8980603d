//! The CAN runtime's commands: `dbc`, `sil`, `run`, `sim-machine` and `replay`
//! (`excavator-can`). Every run is recorded as a candump log with its events beside it
//! (`<log>.events`).

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use excavator_can::candump::CandumpWriter;
use excavator_can::codec::Codec;
use excavator_can::frame::Timestamp;
use excavator_can::pc::DEFAULT_TIMEOUT_SAMPLES;
use excavator_can::realtime::{self, End};
use excavator_can::record::{EventSink, Recorder};
use excavator_can::replay;
use excavator_can::socketcan_bus::SocketCanBus;
use excavator_can::whole_lines::{LOG_BUFFER, WholeLines};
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
    /// The task: dig, cut, load, free or excite (as `excavator simulate`).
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
    /// controller samples puts the machine in the safe state. At least 2 (the minimum is
    /// derived from the spec's cycle times: with 1 every message is late half a cycle after
    /// each of its frames).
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
        /// Change the virtual machine's plant against the controller's spec, as `simulate
        /// --perturb` does (`mass=+20%,friction=+50%`).
        #[arg(long, default_value = "")]
        perturb: String,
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
    /// latest value) and plots of the decoded signals. Malformed lines (binary junk, a line
    /// over 1024 bytes) and frames that do not decode are reported with file:line and never
    /// used. Frames that go back in time are counted and sorted by time; a log of several
    /// interfaces needs --interface.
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
        /// Replay only the frames of this interface (as the log names it: can0, vcan0,
        /// virtual). Needed when the log has frames from more than one.
        #[arg(long, value_name = "IFACE")]
        interface: Option<String>,
    },
}

pub fn run(command: CanCommand) -> Result<(), Failure> {
    match command {
        CanCommand::Dbc { spec } => dbc(spec.as_deref()),
        CanCommand::Sil { machine, scenario, perturb, log } => run_sil(&machine, &scenario, &perturb, &log),
        CanCommand::Run(args) => run_realtime(args, Side::Pc),
        CanCommand::SimMachine(args) => run_realtime(args, Side::Machine),
        CanCommand::Replay { log, machine, out, no_plots, interface } => {
            replay(&log, &machine, &out, no_plots, interface.as_deref())
        }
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

/// `--timeout-samples`, checked against the machine's cycle times: a value with which the
/// watchdog trips in every run, faults or not, is a usage error with the reason.
fn timeout_arg(n: u32, spec: &MachineSpec) -> Result<(), Failure> {
    let (least, why) = excavator_can::pc::minimum_timeout_samples(&spec.can, spec.controller.sample_time);
    if n < least {
        return Err(Failure::Usage(format!(
            "--timeout-samples {n}: the watchdog would put the machine in the safe state in every run: {why}; {} needs at least {least}",
            spec.name
        )));
    }
    Ok(())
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

fn run_sil(arg: &MachineArg, scenario_args: &ScenarioArgs, perturb: &str, log: &Path) -> Result<(), Failure> {
    let perturbation =
        excavator_sim::scenario::Perturbation::parse(perturb).map_err(|e| Failure::Usage(format!("--perturb: {e}")))?;
    let s = Scenario { perturbation, ..scenario_of(scenario_args)? };
    let (name, loaded) = load_machine(arg)?;
    let spec = &loaded.spec;
    timeout_arg(scenario_args.timeout_samples, spec)?;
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
    text.push_str(&match tip_difference(&run, &reference) {
        Some((max, rms, n)) => format!(
            "SIL vs in-process simulation: tip differs by {:.3} mm at most, {:.3} mm RMS, over {n} axis samples\n",
            max * 1e3,
            rms * 1e3,
        ),
        None => "SIL vs in-process simulation: n/a (no axis samples to compare)\n".to_owned(),
    });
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

/// The largest and the RMS tip difference and the samples they are over; `None` when there
/// are none to compare.
fn tip_difference(run: &SilRun, rec: &excavator_sim::run::Recording) -> Option<(f64, f64, usize)> {
    let d: Vec<f64> =
        run.samples.iter().zip(&rec.samples).map(|(a, b)| (a.tip - b.tip).fixed_rows::<2>(0).norm()).collect();
    if d.is_empty() {
        return None;
    }
    let max = d.iter().copied().fold(0.0, f64::max);
    Some((max, (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt(), d.len()))
}

fn sil_summary(machine: &str, codec: &AnyCodec, run: &SilRun) -> String {
    // Over the time simulated, which is less than asked when the plant stopped early.
    let simulated = if run.duration < run.requested - 0.5 * run.axis_sample_time {
        format!("{:.3} s simulated of {:.1} s asked", run.duration, run.requested)
    } else {
        format!("{:.1} s simulated", run.duration)
    };
    let mut t = format!(
        "{machine}: software in the loop on the virtual bus with {}; {simulated}, axis sample {} ms, controller sample {} ms\n",
        codec.describe(),
        run.axis_sample_time * 1e3,
        run.controller_sample_time * 1e3
    );
    t.push_str(&format!(
        "frames on the bus: {} ({} from the machine, {} from the controller)\n",
        run.meter.frames, run.machine.frames_sent, run.pc.frames_sent
    ));
    let predicted = run.predicted_load * 100.0;
    t.push_str(&match run.measured_load() {
        Some((actual, worst)) => format!(
            "bus load at {} kbit/s: measured {:.1} % (actual stuff bits), {:.1} % (worst-case stuffing); the validator predicts {predicted:.1} %\n",
            run.bitrate / 1e3,
            actual * 100.0,
            worst * 100.0,
        ),
        None => format!(
            "bus load at {} kbit/s: measured n/a (no time simulated); the validator predicts {predicted:.1} %\n",
            run.bitrate / 1e3
        ),
    });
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
    timeout_arg(args.timeout_samples, spec)?;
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
pub(crate) fn codec_of(name: Option<&str>, layout: &excavator_spec::ir::CanLayout) -> Result<AnyCodec, Failure> {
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

/// Rows at most the figures of a replay show: a longer log is plotted every k-th row (the
/// CSV has them all).
const MAX_PLOTTED_ROWS: usize = 50_000;
/// Malformed lines and unused frames reported one by one, each; the rest are counted.
const MAX_REPORTED: usize = 100;

/// Opens a log to read: a regular file (a device or a pipe never ends, or blocks) of at most
/// `MAX_LOG_BYTES`.
fn open_log(log: &Path, display: &str) -> Result<std::io::BufReader<std::fs::File>, Failure> {
    use excavator_can::candump::MAX_LOG_BYTES;
    let meta = std::fs::metadata(log).map_err(|e| Failure::Usage(format!("{display}: cannot read the log: {e}")))?;
    if meta.is_dir() {
        return Err(Failure::Usage(format!("{display}: is a directory, not a candump log")));
    }
    if !meta.is_file() {
        return Err(Failure::Usage(format!(
            "{display}: is not a regular file (a device, a pipe or a socket), so it has no end to read to: give a candump log file"
        )));
    }
    if meta.len() > MAX_LOG_BYTES {
        return Err(Failure::Usage(format!(
            "{display}: the log is {} bytes; replay reads at most {MAX_LOG_BYTES} bytes (256 MiB): split it at a line (split -l) and replay the parts",
            meta.len()
        )));
    }
    let file = std::fs::File::open(log).map_err(|e| Failure::Usage(format!("{display}: cannot read the log: {e}")))?;
    Ok(std::io::BufReader::new(file))
}

fn report_lines(display: &str, what: &str, errors: &[excavator_can::candump::LogError]) {
    let mut err = std::io::stderr().lock();
    for e in errors.iter().take(MAX_REPORTED) {
        let _ = writeln!(err, "{display}:{}: {}", e.line, e.message);
    }
    if errors.len() > MAX_REPORTED {
        let _ = writeln!(err, "{display}: … and {} more {what} (not shown)", errors.len() - MAX_REPORTED);
    }
}

fn replay(
    log: &Path,
    arg: &MachineArg,
    out_dir: &Path,
    no_plots: bool,
    interface: Option<&str>,
) -> Result<(), Failure> {
    let (name, loaded) = load_machine(arg)?;
    let spec = &loaded.spec;
    let codec = codec_of(name.as_deref(), &spec.can)?;
    let display = log.display().to_string();
    let reader = open_log(log, &display)?;
    let mut parsed = excavator_can::candump::read_log(reader)
        .map_err(|e| Failure::Usage(format!("{display}: cannot read the log: {e}")))?;
    if parsed.truncated {
        return Err(Failure::Usage(format!(
            "{display}: the log grew past {} bytes while it was read",
            excavator_can::candump::MAX_LOG_BYTES
        )));
    }
    let (other_interfaces, out_of_order) =
        replay::prepare(&mut parsed, interface).map_err(|e| Failure::Usage(format!("{display}: {e}")))?;
    // Nothing is written before the log is known to be replayable.
    let mut outputs = Outputs::in_dir(out_dir)?;
    let csv_path = outputs.path("replay.csv");
    let every = parsed.records.len().div_ceil(MAX_PLOTTED_ROWS).max(1);
    let mut csv = std::io::BufWriter::new(outputs.create("replay.csv", "CSV")?);
    let layout = codec.layout();
    let mut written = csv.write_all(replay::csv_header(layout, &replay::columns(layout)).as_bytes());
    let mut plotted: Vec<(u64, Vec<Option<f64>>)> = Vec::new();
    let mut line = String::new();
    let mut k = 0usize;
    let mut r = replay::decode_log(parsed, &codec, layout, |t, values| {
        line.clear();
        replay::csv_row(&mut line, t, values);
        if written.is_ok() {
            written = csv.write_all(line.as_bytes());
        }
        if !no_plots && k.is_multiple_of(every) {
            plotted.push((t, values.to_vec()));
        }
        k += 1;
    });
    written.and_then(|()| csv.flush()).map_err(|e| write_failure(&csv_path, "CSV", &e))?;
    drop(csv);
    r.out_of_order = out_of_order;
    r.other_interfaces = other_interfaces;
    report_lines(&display, "malformed lines", &r.malformed);
    report_lines(&display, "frames not used", &r.unused);
    if let Some((line, t, before_line, before)) = r.out_of_order.first {
        eprintln!(
            "{display}:{line}: note: {} frame{} earlier than a frame before {} (this one at {} s, line {before_line} at {} s); the frames were replayed sorted by time",
            r.out_of_order.frames,
            if r.out_of_order.frames == 1 { " is" } else { "s are" },
            if r.out_of_order.frames == 1 { "it" } else { "them" },
            Timestamp(t),
            Timestamp(before)
        );
    }
    if !no_plots && !plotted.is_empty() {
        crate::simulate::write_figures(&mut outputs, &replay_figures(spec, &r.columns, &plotted))?;
    }
    let files = outputs.commit()?;
    let mut summary = format!(
        "{display}: {} frames in {} lines, {} rows decoded with {}; {} malformed lines, {} frames not used",
        r.frames,
        r.lines,
        r.row_count,
        codec.describe(),
        r.malformed.len(),
        r.unused.len()
    );
    if r.out_of_order.frames > 0 {
        summary.push_str(&format!("; {} frames out of time order (sorted)", r.out_of_order.frames));
    }
    if let Some(i) = interface {
        summary.push_str(&format!("; interface {i}, {} frames of other interfaces not used", r.other_interfaces));
    }
    summary.push('\n');
    if every > 1 && !no_plots {
        summary.push_str(&format!("the figures show one row in {every} (replay.csv has them all)\n"));
    }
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
