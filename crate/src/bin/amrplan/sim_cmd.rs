//! `amrplan sim SCENARIO.json`: run the robot simulation of a scenario and print its outcome; or
//! compare both controllers (`--compare`), or measure how much faster than real time it runs
//! (`--bench`: wall time is read here, never in the library).

use crate::args::Args;
use crate::limits_opt::{self, read_file_within};
use crate::out::outln;
use amrplan::io::scenario::{MapSource, Scenario, ScenarioError, parse_scenario_with};
use amrplan::limits::Limits;
use amrplan::sim::control::{Controller, TebCommand};
use amrplan::sim::{SimError, SimOutcome, SimSetup, Simulation};
use std::path::Path;
use std::time::Instant;

const WITH_VALUE: &[&str] = &["controller", "record", "seed", "max-time", "dt", "steps", "max-cells", "max-goals"];
const SWITCHES: &[&str] = &["json", "compare", "bench"];

const USAGE: &str = "amrplan sim SCENARIO.json [--controller teb|preview] [--json] [--record FILE] \
[--seed N] [--dt S] [--max-time S] [--max-cells N] [--max-goals N] | --compare | --bench [--steps N]";

/// Reads a scenario file and loads a `{"file": ...}` map from beside it, both within `limits`;
/// returns the scenario and the map file's path when it came from one.
pub fn load_scenario(path: &str, limits: &Limits) -> Result<(Scenario, Option<String>), String> {
    let text = read_file_within(path, limits)?;
    let mut s = parse_scenario_with(&text, limits).map_err(|e| format!("{path}: {e}"))?;
    let dir = Path::new(path).parent().unwrap_or(Path::new("."));
    match &s.map {
        MapSource::File { file } => {
            let map_path = dir.join(file).to_string_lossy().into_owned();
            let map_text = read_file_within(&map_path, limits)?;
            s.resolve_map(map_text);
            Ok((s, Some(map_path)))
        }
        // A string is the map itself; one that names a file beside the scenario was meant as
        // {"file": ...}. Said so here, where the file can be seen, instead of "'s' is not a map
        // character" from the picture reader.
        MapSource::Text(t) if !t.trim().is_empty() && !t.trim().contains('\n') && dir.join(t.trim()).is_file() => {
            let name = t.trim();
            Err(format!(
                "{path}: \"map\" is the text '{name}', the name of a file beside the scenario; a string there is the map itself, so to use the file write \"map\": {{\"file\": \"{name}\"}}"
            ))
        }
        MapSource::Text(_) => Ok((s, None)),
    }
}

fn parse_controller(text: &str) -> Result<Controller, String> {
    crate::args::parse_choice("controller", text)
}

fn setup(args: &Args, limits: &Limits) -> Result<SimSetup, String> {
    let path = args.positional.first().ok_or_else(|| format!("a scenario file is required\nusage: {USAGE}"))?;
    let (scenario, map_path) = load_scenario(path, limits)?;
    let mut setup = SimSetup::from_scenario_with(&scenario, limits).map_err(|e| match (&e, &map_path) {
        // A map file that does not read is named with its own path: the line numbers are its.
        (SimError::Scenario(ScenarioError::Map(message)), Some(map)) => format!("{map}: {message}"),
        _ => e.to_string(),
    })?;
    if let Some(c) = args.get("controller") {
        setup.config.controller = parse_controller(c)?;
    }
    setup.config.seed = args.seed("seed", setup.config.seed)?;
    setup.config.dt_s = args.real("dt", setup.config.dt_s, amrplan::limits::SIM_STEP_S)?;
    Ok(setup)
}

/// Runs the subcommand.
pub fn run(argv: &[String]) -> Result<(), String> {
    let args = Args::parse(argv, WITH_VALUE, SWITCHES)?;
    let limits = limits_opt::from_args(&args)?;
    let setup = setup(&args, &limits)?;
    let max_time: f64 = args.real("max-time", 600.0, amrplan::limits::SIM_TIME_S)?;
    if args.has("bench") {
        return bench(&setup, args.count("steps", 1000, amrplan::limits::BENCH_STEPS)? as usize, &limits);
    }
    if args.has("compare") {
        return compare(&setup, max_time, &limits);
    }
    // The recording's file is opened before the run, so a path that cannot be written fails at
    // once instead of after the whole simulation.
    let record = match args.get("record") {
        Some(file) => Some((file, std::fs::File::create(file).map_err(|e| format!("cannot write {file}: {e}"))?)),
        None => None,
    };
    let mut sim = Simulation::new_within(&setup, &limits).map_err(|e| e.to_string())?;
    let out = sim.run_to_end(max_time).map_err(|e| e.to_string())?;
    // The outcome is printed first: a recording that then fails to write loses only itself.
    if args.has("json") {
        outln!("{}", serde_json::to_string(&out).map_err(|e| e.to_string())?);
    } else {
        print_outcome(&out);
    }
    if let Some((file, handle)) = record {
        let mut w = std::io::BufWriter::new(handle);
        serde_json::to_writer(&mut w, sim.recording())
            .map_err(|e| e.to_string())
            .and_then(|()| std::io::Write::flush(&mut w).map_err(|e| e.to_string()))
            .map_err(|e| format!("cannot write {file}: {e}"))?;
    }
    Ok(())
}

fn print_outcome(o: &SimOutcome) {
    outln!("status: {} ({})", o.status, o.message);
    outln!("controller: {}", o.controller);
    outln!("goals reached: {} of {}", o.goals_reached, o.goals_total);
    outln!("time: {:.1} s, distance: {:.2} m, replans: {}", o.time_s, o.distance_m, o.replans);
    outln!("collisions: {}, minimum clearance: {:.3} m", o.collisions, o.min_clearance_m);
    outln!("mean tracking error: {:.3} m over {} ticks", o.mean_tracking_error_m, o.ticks);
    outln!("largest wheel speed |V_L|, |V_R|: {:.3} m/s", o.max_wheel_speed_mps);
    outln!(
        "smoothness: RMS dα/dt {:.2} rad/s³, α sign changes {:.2} per s (α = angular acceleration of the executed ω)",
        o.rms_alpha_rate_radps3,
        o.alpha_sign_changes_per_s
    );
}

/// Runs both controllers on the same scenario (and the TEB once more with its raw band command)
/// and prints their outcomes side by side (markdown).
fn compare(setup: &SimSetup, max_time: f64, limits: &Limits) -> Result<(), String> {
    let mut runs = Vec::new();
    let mut names = Vec::new();
    // The TEB as configured, the TEB with its raw band command (the first segment's twist at
    // once, no α filter: what it did before the smoothing, for the figures beside each other),
    // and the preview tracker.
    let variants = [
        ("teb", Controller::Teb, false),
        ("teb (raw band command)", Controller::Teb, true),
        ("preview", Controller::Preview, false),
    ];
    for (name, c, raw) in variants {
        let mut s = setup.clone();
        s.config.controller = c;
        if raw {
            s.config.teb_command = TebCommand::FirstSegment;
            s.config.teb_alpha_filter_gain = 1.0;
        }
        let mut sim = Simulation::new_within(&s, limits).map_err(|e| e.to_string())?;
        runs.push(sim.run_to_end(max_time).map_err(|e| e.to_string())?);
        names.push(name);
    }
    outln!("| | {} |", names.join(" | "));
    outln!("|---|{}", "---|".repeat(runs.len()));
    let row = |name: &str, f: &dyn Fn(&SimOutcome) -> String| {
        outln!("| {name} | {} |", runs.iter().map(f).collect::<Vec<_>>().join(" | "));
    };
    row("status", &|o| o.status.clone());
    row("goals", &|o| format!("{}/{}", o.goals_reached, o.goals_total));
    row("collisions", &|o| o.collisions.to_string());
    row("min clearance (m)", &|o| format!("{:.3}", o.min_clearance_m));
    row("time (s)", &|o| format!("{:.1}", o.time_s));
    row("distance (m)", &|o| format!("{:.2}", o.distance_m));
    row("replans", &|o| o.replans.to_string());
    row("mean tracking error (m)", &|o| format!("{:.3}", o.mean_tracking_error_m));
    row("max wheel speed (m/s)", &|o| format!("{:.3}", o.max_wheel_speed_mps));
    row("RMS dα/dt (rad/s³)", &|o| format!("{:.2}", o.rms_alpha_rate_radps3));
    row("α sign changes (1/s)", &|o| format!("{:.2}", o.alpha_sign_changes_per_s));
    outln!(
        "(min_obstacle_dist = {:.3} m; preview = preview deviation angle + collision cost, weight {}; \
         teb commands the band's velocity at the end of the tick through an α filter of gain {}; \
         α = angular acceleration of the executed ω, dα/dt its change per second)",
        setup.config.teb.min_obstacle_dist,
        setup.config.preview.collision_weight,
        setup.config.teb_alpha_filter_gain
    );
    Ok(())
}

/// Steps `steps` ticks (restarting the scenario whenever a run finishes) for each controller
/// and prints wall time against simulated time.
fn bench(setup: &SimSetup, steps: usize, limits: &Limits) -> Result<(), String> {
    outln!(
        "{steps} ticks of dt = {} s per controller (runs restart when they finish); release build: cargo run --release",
        setup.config.dt_s
    );
    outln!("| controller | ticks | simulated (s) | wall (s) | faster than real time | µs per tick | runs |");
    outln!("|---|---|---|---|---|---|---|");
    for c in [Controller::Teb, Controller::Preview] {
        let mut s = setup.clone();
        s.config.controller = c;
        s.config.record_bands = false;
        let (mut ticks, mut simulated, mut runs) = (0usize, 0.0f64, 1usize);
        let mut sim = Simulation::new_within(&s, limits).map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        while ticks < steps {
            if sim.is_finished() {
                simulated += sim.time_s();
                sim = Simulation::new_within(&s, limits).map_err(|e| e.to_string())?;
                runs += 1;
            }
            sim.tick(s.config.dt_s).map_err(|e| e.to_string())?;
            ticks += 1;
        }
        let wall = t0.elapsed().as_secs_f64();
        simulated += sim.time_s();
        outln!(
            "| {} | {ticks} | {simulated:.1} | {wall:.3} | {:.0}× | {:.0} | {runs} |",
            c.name(),
            simulated / wall,
            wall * 1e6 / ticks as f64
        );
    }
    Ok(())
}
