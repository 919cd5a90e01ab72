//! The `--max-cells N` and `--max-goals N` options: the [`Limits`] a command reads its inputs
//! within (the library's defaults otherwise); and reading every file the CLI takes (maps, `.scen`
//! lists, scenarios, ROS map YAML and PGM) through one bounded reader.
//!
//! The reader never asks how long a file is and then trusts it: it reads at most the limit plus
//! one byte, whatever the file is (a regular file, a pipe, a FIFO, `/dev/zero`), so a stream that
//! does not end costs the limit and no more, and is refused as "more than N bytes".

use crate::args::Args;
use amrplan::grid::{GridFrame, OccupancyGrid};
use amrplan::io::{movingai, pgm};
use amrplan::limits::{CountRange, Limits};
use std::io::Read;
use std::path::Path;

/// The option names, for a subcommand's list of options that take a value.
pub const OPTIONS: [&str; 2] = ["max-cells", "max-goals"];

/// `--max-cells`: from one cell to what the grid type can hold (8192 × 8192).
const MAX_CELLS: CountRange = CountRange { min: 1, max: amrplan::grid::MAX_CELLS, unit: "cells" };

/// `--max-goals`: from one goal to a million.
const MAX_GOALS: CountRange = CountRange { min: 1, max: 1_000_000, unit: "goals" };

/// The limits the options ask for, validated.
pub fn from_args(args: &Args) -> Result<Limits, String> {
    let mut limits = Limits::default();
    if args.get("max-cells").is_some() {
        limits = limits.with_max_cells(args.count("max-cells", limits.max_cells, MAX_CELLS)?);
    }
    limits.max_goals = args.count("max-goals", limits.max_goals as u64, MAX_GOALS)? as usize;
    limits.validate().map_err(|e| format!("{e} (from --max-cells / --max-goals)"))?;
    Ok(limits)
}

/// Reads the file at `path` (any kind: regular, pipe, FIFO, device) within
/// [`Limits::max_input_bytes`]: it stops after the limit plus one byte and then refuses the file
/// as "more than N bytes". `what` names the input in messages ("map file").
pub fn read_bytes(path: &str, what: &'static str, limits: &Limits) -> Result<Vec<u8>, String> {
    let max = limits.max_input_bytes;
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read '{path}': {e}"))?;
    // A regular file says its length: one allocation of the right size, and a file known to be
    // too long is refused before reading. Other kinds grow the buffer as they are read.
    let known = file.metadata().ok().filter(|m| m.is_file()).map(|m| m.len());
    if let Some(len) = known.filter(|&l| l > max as u64) {
        let e = amrplan::limits::LimitError::InputTooLarge { what, bytes: len, max: max as u64 };
        return Err(format!("{path}: {e}"));
    }
    let mut buf = Vec::with_capacity(known.map_or(64 << 10, |l| l as usize + 1));
    file.take(max as u64 + 1).read_to_end(&mut buf).map_err(|e| format!("cannot read '{path}': {e}"))?;
    if buf.len() > max {
        return Err(format!("{path}: {}", limits.input_over_limit(what)));
    }
    Ok(buf)
}

/// [`read_bytes`] for a text file: the bytes must be UTF-8, and the message says where they are not.
pub fn read_text(path: &str, what: &'static str, limits: &Limits) -> Result<String, String> {
    String::from_utf8(read_bytes(path, what, limits)?).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        format!("{path}: the {what} is not UTF-8 text (byte {at} is not); save it as UTF-8 or plain ASCII")
    })
}

/// Reads a text file within the limits, refusing it when it is longer than they allow.
pub fn read_file_within(path: &str, limits: &Limits) -> Result<String, String> {
    read_text(path, "file", limits)
}

/// A map from a file: MovingAI `.map` text, or a ROS map_server `.yaml` (`.yml`) file and the PGM
/// image it names (relative to the YAML file), both read within `limits`. A ROS map brings its
/// own frame (resolution and origin); a `.map` file has none.
pub fn read_map(path: &str, limits: &Limits) -> Result<(OccupancyGrid, Option<GridFrame>), String> {
    let is_yaml =
        Path::new(path).extension().is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"));
    if !is_yaml {
        let text = read_text(path, "map file", limits)?;
        let grid = movingai::parse_map_with(&text, limits).map_err(|e| format!("{path}: {e}"))?;
        return Ok((grid, None));
    }
    let yaml = read_text(path, "map YAML file", limits)?;
    let meta = pgm::parse_map_yaml(&yaml).map_err(|e| format!("{path}: {e}"))?;
    let dir = Path::new(path).parent().unwrap_or(Path::new("."));
    let image_path = dir.join(&meta.image).to_string_lossy().into_owned();
    // Said with the YAML that names the image: the missing file is that file's business.
    let image = read_bytes(&image_path, "PGM image", limits)
        .map_err(|e| format!("{path}: its image '{}' (beside it): {e}", meta.image))?;
    let ros = pgm::load_ros_map_with(&meta, &image, limits).map_err(|e| format!("{image_path}: {e}"))?;
    Ok((ros.grid, Some(ros.frame)))
}
