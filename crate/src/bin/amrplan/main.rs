//! The `amrplan` command line: plan on map files, run benchmarks, reproduce the paper's tables.

mod args;
mod distance_bench;
mod limits_opt;
mod out;
mod plan_bench;
mod plan_cmd;
mod prune_bench;
mod search_bench;
mod sim_cmd;
mod table1_cmd;
mod teb_bench;

use amrplan::grid::CornerRule;
use amrplan::prune::PruneMethod;
use amrplan::search::{Algorithm, Heuristic};
use amrplan::sim::control::Controller;
use out::{errln, outln};
use std::process::ExitCode;

/// The usage text; the named values are listed from the types' serde names, as the JSON
/// settings write them.
fn usage() -> String {
    let names = |list: Vec<&str>| list.join("|");
    USAGE
        .replace("{algo}", &names(args::choices::<Algorithm>()))
        .replace("{heuristic}", &names(args::choices::<Heuristic>()))
        .replace("{corner}", &names(args::choices::<CornerRule>()))
        .replace("{prune}", &names(args::choices::<PruneMethod>()))
        .replace("{controller}", &names(args::choices::<Controller>()))
}

const USAGE: &str = "\
amrplan: risk-aware A*/JPS + B-spline + TEB path planning on grid maps

USAGE:
    amrplan plan --map FILE.map|FILE.yaml --start X,Y --goal X,Y [--goal X,Y ...] [--json]
                 [--inner CELLS] [--outer CELLS] [--weight K] [--profile constant|exponential:DECAY]
                 [--algo {algo}]
                 [--heuristic {heuristic}] [--rule eight|four]
                 [--corner {corner}] [--prune {prune}]
                 [--refine CELLS] [--corridor CELLS]   (vertex sliding radius, corner pulling; 0 = off)
                 [--keep-outer-cost] [--resolution M] [--spacing M]
                 [--max-cells N] [--max-goals N]   (limits: default 4096×4096 cells, 1024 goals)
    amrplan table1 [--json] [--inner CELLS] [--outer CELLS] [--resolution M] [--refine CELLS] [--corridor CELLS]
    amrplan bench distance [--size N] [--density P] [--seed S] [--reps R] [--samples K] [--map FILE.map]
    amrplan sim SCENARIO.json [--controller {controller}] [--json] [--record FILE] [--compare] [--bench]
    amrplan bench search --algo {algo} --map FILE.map --scen FILE.scen
                         [--rule eight|four] [--corner {corner}] [--trace]
                         [--inner CELLS] [--outer CELLS] [--weight K] [--profile ...]
                         (bench search --help: the output and what cost means with risk zones)
    amrplan bench prune --map FILE.map --scen FILE.scen [--corridor CELLS] [--reps R]
                        (corner pulling off vs on, same queries, same process)
    amrplan bench teb [--json] [--runs N]
    amrplan bench plan [--sizes 256,1024,4096] [--kinds open,random,maze] [--reps R] [--algo A]   (every stage, peak memory)
    amrplan help

Named values are the names the JSON settings use. A .yaml map is a ROS map_server map (its PGM
image beside it; its resolution is used). Cells are (column, row) with row 0 at the top, as in
MovingAI map files. Every number is checked against its range; the message gives the range.";

fn main() -> ExitCode {
    let mut argv = Vec::new();
    for a in std::env::args_os().skip(1) {
        match a.into_string() {
            Ok(a) => argv.push(a),
            Err(a) => {
                errln!("error: the argument {a:?} is not UTF-8 text; amrplan takes UTF-8 arguments and file names");
                return ExitCode::from(out::finish(2));
            }
        }
    }
    let status = match run(&argv) {
        Ok(()) => 0,
        Err(msg) => {
            errln!("error: {msg}");
            2
        }
    };
    ExitCode::from(out::finish(status))
}

/// Runs the command line `argv` (without the program name).
fn run(argv: &[String]) -> Result<(), String> {
    let Some((cmd, rest)) = argv.split_first() else {
        return Err(format!("a command is needed\n\n{}", usage()));
    };
    let cmd = cmd.as_str();
    // `bench search --help` and `bench prune --help` have their own pages; every other command
    // answers --help with the usage.
    let asks_help = rest.iter().any(|a| a == "--help" || a == "-h");
    if asks_help && !(cmd == "bench" && rest.first().is_some_and(|w| w == "search" || w == "prune")) {
        outln!("{}", usage());
        return Ok(());
    }
    match cmd {
        "plan" => plan_cmd::run(rest),
        "table1" => table1_cmd::run(rest),
        "sim" => sim_cmd::run(rest),
        "bench" => match rest.split_first() {
            Some((what, more)) if what == "search" => search_bench::run(more),
            Some((what, more)) if what == "teb" => teb_bench::run(more),
            Some((what, more)) if what == "prune" => prune_bench::run(more),
            Some((what, more)) if what == "distance" => distance_bench::run(more),
            Some((what, more)) if what == "plan" => plan_bench::run(more),
            _ => Err(format!(
                "bench needs a subject: 'bench search ...', 'bench prune ...', 'bench teb ...' or 'bench distance ...'\n\n{}",
                usage()
            )),
        },
        "help" | "--help" | "-h" => {
            outln!("{}", usage());
            Ok(())
        }
        other => Err(format!("unknown command '{other}'\n\n{}", usage())),
    }
}
