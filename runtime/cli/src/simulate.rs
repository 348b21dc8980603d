//! `excavator simulate` and `excavator compare`: the paper's experiments against the
//! built-in plant simulator.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use clap::{Args, Subcommand};
use excavator_control::Machine;
use excavator_sim::report::{self, metrics, plots, tables};
use excavator_sim::run::{ControllerKind, Recording};
use excavator_sim::scenario::{self, Perturbation, Scenario};
use excavator_sim::soil;
use excavator_spec::LoadedSpec;
use excavator_spec::ir::MachineSpec;

use crate::Failure;
use crate::machines::with_machine;
use crate::output::Outputs;

/// Which machine runs: a built-in one (its generated code) or any spec (its reference model).
#[derive(Args, Debug, Clone)]
#[group(multiple = false)]
pub struct MachineArg {
    /// A built-in machine (see `excavator machines`): its generated controller code runs.
    /// The default is pc05.
    #[arg(long)]
    pub machine: Option<String>,
    /// Any spec, run at once without compiling: the reference model stands in for the
    /// generated code.
    #[arg(long)]
    pub spec: Option<PathBuf>,
}

/// What both commands share.
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    #[command(flatten)]
    pub machine: MachineArg,
    /// The task: dig (penetrate–drag–curl, Figs. 5–6), cut (the arm cylinder's square wave,
    /// Fig. 7), load (one truck-loading pass, Figs. 11–12), free (a rectangle in the air),
    /// excite (moves across the joint box for identification; run it with --soil none).
    #[arg(long, default_value = "dig", value_parser = clap::builder::PossibleValuesParser::new(excavator_sim::tasks::TASKS))]
    pub task: String,
    /// The soil below the ground (z = 0), or `none`.
    #[arg(long, default_value = "sandy-loam")]
    pub soil: String,
    /// The run's length, s (default: the task's length; at most what 4 GiB of recording
    /// holds, about 2 h at a 1 ms axis sample).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Seeds the sensor noise; a run is reproducible bit for bit for a given seed.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub seed: u64,
    /// Changes the plant against the controller's spec, e.g. `mass=+20%,valve-gain=-10%`
    /// (mass, inertia, friction, bulk-modulus, valve-gain).
    #[arg(long, default_value = "")]
    pub perturb: String,
    /// The plant's longest integration step, s, from 1e-6 to 0.01 (default: ωh = 0.5 for
    /// the fastest oil-column mode, at most 1 ms; the axis sample is divided into whole
    /// steps no longer than this).
    #[arg(long, allow_negative_numbers = true)]
    pub plant_step: Option<f64>,
    /// The plant's own spec, when it is not the controller's (e.g. the plant.yaml of a
    /// perturbed run, to run a controller from an identified spec against it); --perturb
    /// then applies to it.
    #[arg(long)]
    pub plant: Option<PathBuf>,
    /// Where the CSV, the figures and the summary go.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Skip the figures (faster; the CSV and the summary are still written).
    #[arg(long)]
    pub no_plots: bool,
    /// Also write view.gif: the side view from 1 s before the first contact to 3 s after it,
    /// for a README or an issue tracker.
    #[arg(long)]
    pub gif: bool,
}

#[derive(Subcommand, Debug)]
pub enum SimCommand {
    /// Run one controller on one task against the plant simulator; write a CSV time series,
    /// the paper's figures (PNG and SVG) and a summary to --out, and print the summary.
    /// Without arguments: PC05 digging sandy loam under impedance control, into out/.
    Simulate {
        #[command(flatten)]
        run: RunArgs,
        /// impedance (the paper's), position (joint-space PD) or hybrid (position/force).
        #[arg(long, default_value = "impedance", value_parser = ["impedance", "position", "hybrid"])]
        controller: String,
    },
    /// Run the impedance, position and hybrid controllers on the same task and print the
    /// comparison the paper implies (tracking, the contact transient, energy, saturation).
    Compare {
        #[command(flatten)]
        run: RunArgs,
    },
}

impl Default for RunArgs {
    fn default() -> Self {
        RunArgs {
            machine: MachineArg { machine: None, spec: None },
            task: "dig".into(),
            soil: "sandy-loam".into(),
            duration: None,
            seed: 1,
            perturb: String::new(),
            plant_step: None,
            plant: None,
            out: PathBuf::from("out"),
            no_plots: false,
            gif: false,
        }
    }
}

/// The default main job: `excavator simulate` with every default.
pub fn default_job() -> Result<(), Failure> {
    run(SimCommand::Simulate { run: RunArgs::default(), controller: "impedance".into() })
}

pub fn run(command: SimCommand) -> Result<(), Failure> {
    match command {
        SimCommand::Simulate { run, controller } => {
            let kind = ControllerKind::parse(&controller)
                .ok_or_else(|| Failure::Usage(format!("no controller is called {controller:?}")))?;
            simulate(&run, kind)
        }
        SimCommand::Compare { run } => compare(&run),
    }
}

/// The `--soil` argument: a preset's name, or `none`.
pub(crate) fn soil_arg(name: &str) -> Result<Option<soil::Soil>, Failure> {
    match name {
        "none" => Ok(None),
        name => soil::preset(name).map(Some).ok_or_else(|| {
            Failure::Usage(format!(
                "no soil is called {name:?} (the soils are {}, or none)",
                soil::preset_names().join(", ")
            ))
        }),
    }
}

/// The `--duration` argument, checked.
pub(crate) fn duration_arg(duration: Option<f64>) -> Result<Option<f64>, Failure> {
    match duration {
        Some(d) if !(d.is_finite() && d > 0.0) => {
            Err(Failure::Usage(format!("--duration: must be a positive number of seconds (got {d})")))
        }
        d => Ok(d),
    }
}

/// The scenario the arguments describe, for one controller.
fn scenario(args: &RunArgs, controller: ControllerKind) -> Result<Scenario, Failure> {
    let soil = soil_arg(&args.soil)?;
    let perturbation = Perturbation::parse(&args.perturb).map_err(|e| Failure::Usage(format!("--perturb: {e}")))?;
    duration_arg(args.duration)?;
    // Below a microsecond the default run would take hours (12 million steps a simulated
    // second); the step-halving study goes down to 31 µs.
    if let Some(h) = args.plant_step
        && !(h.is_finite() && (1e-6..=1e-2).contains(&h))
    {
        return Err(Failure::Usage(format!("--plant-step: must be a time from 1e-6 to 0.01 s (got {h})")));
    }
    Ok(Scenario {
        task: args.task.clone(),
        controller,
        soil,
        duration: args.duration,
        seed: args.seed,
        perturbation,
        plant_step: args.plant_step,
        plant: match &args.plant {
            Some(path) => Some(Box::new(crate::spec_arg::load(Some(path))?.0.spec)),
            None => None,
        },
        ..Scenario::default()
    })
}

/// A progress bar on stderr when it is a terminal, nothing otherwise.
fn progress_bar(label: &str) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(1000);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{msg:>24} {bar:40} {percent:>3}%") {
        bar.set_style(style);
    }
    bar.set_message(label.to_string());
    Some(bar)
}

/// Runs one scenario, reporting progress.
type RunOne<'a> = &'a dyn Fn(&Scenario, &mut dyn FnMut(f64)) -> Result<Recording, Failure>;

/// Runs the scenarios with the machine's controller; `(machine name, recordings)`.
/// Runs every scenario on the machine `args` name. Returns the machine's name, the
/// recordings and the wall-clock time of the simulation alone (without loading and
/// checking the spec), s.
fn run_all(args: &RunArgs, scenarios: &[Scenario]) -> Result<(String, Vec<Recording>, f64), Failure> {
    let mut wall = 0.0;
    let mut one = |m: RunOne| {
        let mut recordings = Vec::new();
        for s in scenarios {
            let bar = progress_bar(&format!("{} {}", s.controller.name(), s.task));
            let mut tick = |f: f64| {
                if let Some(b) = &bar {
                    b.set_position((f * 1000.0) as u64);
                }
            };
            let start = std::time::Instant::now();
            recordings.push(m(s, &mut tick)?);
            wall += start.elapsed().as_secs_f64();
            if let Some(b) = bar {
                b.finish_and_clear();
            }
        }
        Ok(recordings)
    };
    match (&args.machine.machine, &args.machine.spec) {
        (_, Some(path)) => {
            let (loaded, _) = crate::spec_arg::load(Some(path))?;
            let model = excavator_model::ReferenceModel::new(&loaded.spec);
            let recordings = one(&|s, tick| simulate_with(&model, &loaded.spec, s, tick))?;
            Ok((loaded.spec.name.clone(), recordings, wall))
        }
        (name, None) => {
            let name = name.as_deref().unwrap_or("pc05");
            let built_in = crate::machines::find(name)?;
            let (loaded, _) = crate::spec_arg::load_built_in(built_in)?;
            let recordings = with_machine!(name, |m| one(&|s, tick| simulate_with(m, &loaded.spec, s, tick)))?;
            Ok((name.to_string(), recordings, wall))
        }
    }
}

fn simulate_with<M: Machine + Clone>(
    m: &M,
    spec: &MachineSpec,
    s: &Scenario,
    tick: &mut dyn FnMut(f64),
) -> Result<Recording, Failure> {
    scenario::simulate(m, spec, s, tick).map_err(scenario_failure)
}

/// A scenario that cannot run, as the command line reports it: a duration or step it
/// cannot take is a bad argument (exit 2), the rest a failed run (exit 1).
pub(crate) fn scenario_failure(e: scenario::ScenarioError) -> Failure {
    match e {
        scenario::ScenarioError::Settings(m) => Failure::Usage(m),
        e => Failure::Run(e.to_string()),
    }
}

/// Stages every figure (PNG and SVG, drawn in memory) with the run's other files.
pub(crate) fn write_figures(outputs: &mut Outputs, figures: &[plots::Figure]) -> Result<(), Failure> {
    for (name, bytes) in plots::render(figures).map_err(Failure::Run)? {
        outputs.write(&name, "figure", &bytes)?;
    }
    Ok(())
}

/// Stages a recording's CSV (and figures).
fn write_recording(rec: &Recording, outputs: &mut Outputs, stem: &str, with_plots: bool) -> Result<(), Failure> {
    outputs.write_with(&format!("{stem}.csv"), "CSV", |mut w| report::csv::write(rec, &mut w).map(drop))?;
    if with_plots {
        write_figures(outputs, &plots::figures(rec))?;
    }
    Ok(())
}

/// How well an excitation run determines the parameters: the condition number `identify`
/// would find in its readings, or why it would refuse them.
fn excitation_quality(args: &RunArgs, rec: &Recording) -> Result<String, Failure> {
    use excavator_sim::identification::{Settings, identify_log, log::JointLog};
    let (loaded, _) = spec_with_urdf(&args.machine)?;
    let model = excavator_model::ReferenceModel::new(&loaded.spec);
    Ok(match identify_log(&model, &loaded.spec, &JointLog::from_recording(rec), &Settings::default()) {
        Ok(r) => format!(
            "excitation: the regressor stacked over the run's sensor readings has condition number {:.1} (identify refuses above {:.0e})\n",
            r.identified.condition_number,
            excavator_model::identify::MAX_CONDITION
        ),
        Err(e) => format!("excitation: identify would refuse this run: {e}\n"),
    })
}

/// The reference model of the plant a scenario ran, whose geometry the view and the GIF
/// draw.
fn plant_model(args: &RunArgs, s: &Scenario) -> Result<excavator_model::ReferenceModel, Failure> {
    let (loaded, _) = spec_with_urdf(&args.machine)?;
    Ok(excavator_model::ReferenceModel::new(&scenario::plant_spec(&loaded.spec, s)))
}

/// The `view.html` of one run or of the controllers compared.
fn view_page(model: &excavator_model::ReferenceModel, recs: &[&Recording], title: &str) -> String {
    let runs: Vec<(&str, &Recording)> = recs.iter().map(|r| (r.controller.name(), *r)).collect();
    report::view::html(model, &runs, title)
}

/// What the plant is, for the summaries.
fn plant_words(args: &RunArgs, s: &Scenario) -> String {
    match &args.plant {
        Some(p) => format!("plant {} with perturbation {}", p.display(), s.perturbation),
        None => format!("plant perturbation {}", s.perturbation),
    }
}

fn describe(machine: &str, args: &RunArgs, s: &Scenario, rec: &Recording) -> String {
    format!(
        "{machine}: {} task, {} control, soil {}, {}, seed {}; {:.1} s simulated, axis sample {} ms, outer law {} ms, plant step {:.3} ms\n",
        rec.task,
        rec.controller.name(),
        args.soil,
        plant_words(args, s),
        s.seed,
        rec.samples.len() as f64 * rec.sample_time,
        rec.sample_time * 1e3,
        rec.controller_sample_time * 1e3,
        rec.plant_step * 1e3,
    )
}

/// The spec a command names, loaded and checked, with the text of the URDF it reads (to
/// copy beside a spec written from it, so that the folder is self-contained).
pub(crate) fn spec_with_urdf(machine: &MachineArg) -> Result<(LoadedSpec, Option<String>), Failure> {
    match (&machine.machine, &machine.spec) {
        (_, Some(path)) => {
            let (loaded, _) = crate::spec_arg::load(Some(path))?;
            let urdf = match loaded.files.get(1) {
                Some(f) => Some(std::fs::read_to_string(f).map_err(|e| {
                    Failure::Run(format!("{}: cannot read the URDF again to copy it: {e}", f.display()))
                })?),
                None => None,
            };
            Ok((loaded, urdf))
        }
        (name, None) => {
            let built_in = crate::machines::find(name.as_deref().unwrap_or("pc05"))?;
            Ok((crate::spec_arg::load_built_in(built_in)?.0, built_in.files.first().map(|f| f.1.to_owned())))
        }
    }
}

/// The spec of the plant a perturbed run simulated, `plant.yaml`, and a copy of the URDF
/// it reads (`plant.urdf`).
fn plant_files(args: &RunArgs, p: &Perturbation) -> Result<Vec<(&'static str, &'static str, String)>, Failure> {
    let plant = args.plant.as_ref().map(|p| MachineArg { machine: None, spec: Some(p.clone()) });
    let (loaded, urdf) = spec_with_urdf(plant.as_ref().unwrap_or(&args.machine))?;
    let yaml = excavator_sim::plant_spec::plant_yaml(&loaded, p, urdf.as_ref().map(|_| "plant.urdf"))
        .map_err(|e| Failure::Run(format!("plant.yaml: {e}")))?;
    let mut files = vec![("plant.yaml", "the plant's spec", yaml)];
    files.extend(urdf.map(|u| ("plant.urdf", "the plant's URDF", u)));
    Ok(files)
}

fn simulate(args: &RunArgs, kind: ControllerKind) -> Result<(), Failure> {
    let s = scenario(args, kind)?;
    // Where the files go is checked before the run; they are written after it.
    let mut outputs = Outputs::in_dir(&args.out)?;
    outputs.check("simulation.csv", "CSV")?;
    outputs.check("summary.txt", "summary")?;
    outputs.check("view.html", "view")?;
    let (machine, mut recordings, wall) = run_all(args, std::slice::from_ref(&s))?;
    let rec = recordings.pop().ok_or_else(|| Failure::Internal("no recording".into()))?;
    let summary = metrics::summarize(&rec);
    let mut text = describe(&machine, args, &s, &rec);
    text.push_str(&tables::summary(&summary));
    if rec.task == "excite" {
        text.push_str(&excitation_quality(args, &rec)?);
    }
    write_recording(&rec, &mut outputs, "simulation", !args.no_plots)?;
    outputs.write("summary.txt", "summary", text.as_bytes())?;
    let title = format!("{machine}: {} task, {} control", rec.task, rec.controller.name());
    let model = plant_model(args, &s)?;
    outputs.write("view.html", "view", view_page(&model, &[&rec], &title).as_bytes())?;
    if args.gif {
        let bytes = report::animation::gif(&model, &rec).map_err(Failure::Run)?;
        outputs.write("view.gif", "GIF", &bytes)?;
    }
    if !s.perturbation.is_none() {
        for (name, what, text) in plant_files(args, &s.perturbation)? {
            outputs.write(name, what, text.as_bytes())?;
        }
    }
    let files = outputs.commit()?;
    let mut out = std::io::stdout().lock();
    let simulated = rec.samples.len() as f64 * rec.sample_time;
    write!(out, "{text}").map_err(Failure::Output)?;
    writeln!(out, "simulation wall clock {:.1} ms (real-time factor {:.0}×)", wall * 1e3, simulated / wall)
        .map_err(Failure::Output)?;
    for f in &files {
        writeln!(out, "wrote {}", f.display()).map_err(Failure::Output)?;
    }
    Ok(())
}

fn compare(args: &RunArgs) -> Result<(), Failure> {
    let scenarios = ControllerKind::ALL.map(|k| scenario(args, k)).into_iter().collect::<Result<Vec<_>, _>>()?;
    let mut outputs = Outputs::in_subdir(&args.out, &format!("compare-{}", args.task))?;
    outputs.check("comparison.txt", "comparison")?;
    outputs.check("view.html", "view")?;
    let (machine, recordings, _) = run_all(args, &scenarios)?;
    let summaries: Vec<(String, metrics::Summary)> =
        recordings.iter().map(|r| (r.controller.name().to_string(), metrics::summarize(r))).collect();
    let first = &scenarios[0];
    let mut text = format!(
        "{machine}: {} task, soil {}, {}, seed {}\n",
        args.task,
        args.soil,
        plant_words(args, first),
        first.seed
    );
    text.push_str(&tables::comparison(&summaries));
    for rec in &recordings {
        write_recording(rec, &mut outputs, rec.controller.name(), false)?;
    }
    if !args.no_plots {
        write_figures(&mut outputs, &plots::comparison_figures(&recordings))?;
    }
    outputs.write("comparison.txt", "comparison", text.as_bytes())?;
    let runs: Vec<&Recording> = recordings.iter().collect();
    let title = format!("{machine}: {} task, the three controllers", args.task);
    outputs.write("view.html", "view", view_page(&plant_model(args, first)?, &runs, &title).as_bytes())?;
    let files = outputs.commit()?;
    let mut out = std::io::stdout().lock();
    write!(out, "{text}").map_err(Failure::Output)?;
    for f in &files {
        writeln!(out, "wrote {}", f.display()).map_err(Failure::Output)?;
    }
    Ok(())
}
