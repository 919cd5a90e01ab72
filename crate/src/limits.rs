//! How much work and memory one input may ask for: map size, goal count, obstacle count, input
//! length, simulation steps. One place, so every entry point (the MovingAI, PGM + YAML, scenario
//! and share-link readers, the wasm constructors and settings, the CLI) refuses the same things
//! with the same message, before allocating anything sized by the input.
//!
//! The numbers are ours, not the paper's: 4096 × 4096 cells is 16.8 M cells (the largest MovingAI
//! maps are 1024 × 1024 to 2048 × 2048 — Sturtevant 2012), small enough that the distance field and
//! the cost map (≈ 20 bytes a cell) fit a browser tab, large enough for a warehouse at 5 cm per
//! cell (205 m square). The grid type itself refuses more than [`crate::grid::MAX_CELLS`]; a
//! [`Limits`] may only narrow that.
//!
//! This module sits below `io` in the layering (it uses only `grid`'s hard ceiling).

use crate::grid::MAX_CELLS;
use serde::{Deserialize, Serialize};

/// Something an input asked for that is past a [`Limits`] value. Every message names what is too
/// big, by how much, and what to do.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LimitError {
    /// A side of zero cells.
    #[error("the map is {width}×{height} cells; both sides must be at least 1 cell")]
    EmptyMap {
        /// Width asked for, in cells.
        width: u64,
        /// Height asked for, in cells.
        height: u64,
    },
    /// A map larger than the limits.
    #[error(
        "the map is {width}×{height} cells, more than the limit of {max_cells} cells in all and {max_width}×{max_height} a side; use a smaller map or a coarser resolution"
    )]
    MapTooLarge {
        /// Width asked for, in cells.
        width: u64,
        /// Height asked for, in cells.
        height: u64,
        /// [`Limits::max_width_cells`].
        max_width: u32,
        /// [`Limits::max_height_cells`].
        max_height: u32,
        /// [`Limits::max_cells`].
        max_cells: u64,
    },
    /// More items of some kind than allowed.
    #[error("{count} {what} is more than the limit of {max}; {hint}")]
    TooMany {
        /// What was counted ("goals", "moving obstacles", "queries", …).
        what: &'static str,
        /// How many there were (or were announced).
        count: u64,
        /// The limit.
        max: u64,
        /// What to do about it.
        hint: &'static str,
    },
    /// An input text or file longer than allowed.
    #[error("the {what} is {bytes} bytes, more than the limit of {max} bytes; use a smaller file")]
    InputTooLarge {
        /// Which input ("map file", "scenario", …).
        what: &'static str,
        /// Its length in bytes.
        bytes: u64,
        /// [`Limits::max_input_bytes`].
        max: u64,
    },
    /// A stream or file that went on past the limit: it was read up to the limit plus one byte
    /// and no further, so its full length is not known.
    #[error("the {what} is more than {max} bytes, the limit; use a smaller file")]
    InputOverLimit {
        /// Which input ("map file", "scenario", …).
        what: &'static str,
        /// [`Limits::max_input_bytes`] (or the limit the reader was given).
        max: u64,
    },
    /// A number (a command-line option, a file's field) outside the range it must lie in.
    #[error("{name} {value} is {problem}: {accepted}")]
    OutOfRange {
        /// Where the number came from (`--steps`, `resolution`, …).
        name: String,
        /// The number as given.
        value: String,
        /// "not a number", "out of range", …
        problem: &'static str,
        /// What would be accepted, with the range ("use a whole number of ticks from 1 to 100000").
        accepted: String,
    },
    /// A [`Limits`] value that makes no sense.
    #[error("limit {name} = {value} is invalid: {hint}")]
    BadLimit {
        /// Field name.
        name: &'static str,
        /// The value given.
        value: u64,
        /// What would be accepted.
        hint: &'static str,
    },
}

/// The most an input may ask for. `Default` is what the page and the CLI use; the CLI can raise
/// or lower the map and goal limits (`--max-cells`, `--max-goals`), and the library's `*_with`
/// readers take any `Limits`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct Limits {
    /// Widest map, in cells (default 4096).
    pub max_width_cells: u32,
    /// Tallest map, in cells (default 4096).
    pub max_height_cells: u32,
    /// Most cells in a map (default 4096 × 4096); at most [`MAX_CELLS`].
    pub max_cells: u64,
    /// Most goals in a route, a mission, a scenario or a share link (default 1024).
    pub max_goals: usize,
    /// Most unknown or moving obstacles in a simulation, each list (default 4096).
    pub max_obstacles: usize,
    /// Most queries read from a MovingAI `.scen` file (default 100 000; the largest benchmark
    /// files hold a few thousand).
    pub max_queries: usize,
    /// Longest text or file given to a reader, in bytes (default 64 MiB: a 4096 × 4096 `.map`
    /// file is 16.8 MB, a plain PGM of that size up to 67 MB is refused — save it as binary P5).
    pub max_input_bytes: usize,
    /// Longest settings JSON in a share link, in bytes (default 1 MiB).
    pub max_settings_bytes: usize,
    /// Most bytes of free-form JSON in one scenario file: its `settings`, obstacle lists and keys
    /// this version does not know, together (default 2 MiB; the project's scenarios hold a few
    /// KiB). They are kept as JSON trees, which take up to about 32 times their text, so this keeps
    /// a hostile file's trees under 64 MiB; the map text itself is not counted.
    pub max_json_tree_bytes: usize,
    /// Most ticks one `run_to_end` call may simulate before it stops with "budget exhausted"
    /// (default 100 000: 10 000 s of simulated time at the default 0.1 s step).
    pub max_sim_steps: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_width_cells: 4096,
            max_height_cells: 4096,
            max_cells: 4096 * 4096,
            max_goals: 1024,
            max_obstacles: 4096,
            max_queries: 100_000,
            max_input_bytes: 64 << 20,
            max_settings_bytes: 1 << 20,
            max_json_tree_bytes: 2 << 20,
            max_sim_steps: 100_000,
        }
    }
}

impl Limits {
    /// Checks that the limits themselves are usable: every value at least 1 and the map limits
    /// within what the grid type can hold.
    pub fn validate(&self) -> Result<(), LimitError> {
        let bad = |name, value: u64, hint| Err(LimitError::BadLimit { name, value, hint });
        let side = "between 1 and 8192 cells";
        if !(1..=8192).contains(&self.max_width_cells) {
            return bad("max_width_cells", self.max_width_cells as u64, side);
        }
        if !(1..=8192).contains(&self.max_height_cells) {
            return bad("max_height_cells", self.max_height_cells as u64, side);
        }
        if !(1..=MAX_CELLS).contains(&self.max_cells) {
            return bad("max_cells", self.max_cells, "between 1 and 67108864 (8192×8192) cells");
        }
        for (name, v) in [
            ("max_goals", self.max_goals),
            ("max_obstacles", self.max_obstacles),
            ("max_queries", self.max_queries),
            ("max_input_bytes", self.max_input_bytes),
            ("max_settings_bytes", self.max_settings_bytes),
            ("max_json_tree_bytes", self.max_json_tree_bytes),
            ("max_sim_steps", self.max_sim_steps),
        ] {
            if v == 0 {
                return bad(name, 0, "at least 1");
            }
        }
        Ok(())
    }

    /// The default limits with a different cell budget (the CLI's `--max-cells N`): each side may
    /// be up to the grid type's 8192 cells, the total at most `max_cells`.
    pub fn with_max_cells(self, max_cells: u64) -> Self {
        Self { max_cells, max_width_cells: 8192, max_height_cells: 8192, ..self }
    }

    /// Checks a map size before anything of that size is allocated.
    ///
    /// ```
    /// use amrplan::limits::Limits;
    /// assert!(Limits::default().check_size(4096, 4096).is_ok());
    /// let err = Limits::default().check_size(100_000, 100_000).unwrap_err();
    /// assert!(err.to_string().contains("100000×100000"));
    /// ```
    pub fn check_size(&self, width: u64, height: u64) -> Result<(), LimitError> {
        if width == 0 || height == 0 {
            return Err(LimitError::EmptyMap { width, height });
        }
        let cells = width.saturating_mul(height);
        if width > self.max_width_cells as u64
            || height > self.max_height_cells as u64
            || cells > self.max_cells.min(MAX_CELLS)
        {
            return Err(LimitError::MapTooLarge {
                width,
                height,
                max_width: self.max_width_cells,
                max_height: self.max_height_cells,
                max_cells: self.max_cells.min(MAX_CELLS),
            });
        }
        Ok(())
    }

    /// The error for an input that was read up to [`Limits::max_input_bytes`] plus one byte.
    pub fn input_over_limit(&self, what: &'static str) -> LimitError {
        LimitError::InputOverLimit { what, max: self.max_input_bytes as u64 }
    }

    /// Checks a goal count.
    pub fn check_goals(&self, count: usize) -> Result<(), LimitError> {
        self.check_count("goals", count, self.max_goals, "split the route into several missions")
    }

    /// Checks the length of an input text or file named `what`.
    pub fn check_input(&self, what: &'static str, bytes: usize) -> Result<(), LimitError> {
        if bytes > self.max_input_bytes {
            return Err(LimitError::InputTooLarge { what, bytes: bytes as u64, max: self.max_input_bytes as u64 });
        }
        Ok(())
    }

    /// Checks a count of `what` against `max`.
    pub fn check_count(
        &self,
        what: &'static str,
        count: usize,
        max: usize,
        hint: &'static str,
    ) -> Result<(), LimitError> {
        if count > max {
            return Err(LimitError::TooMany { what, count: count as u64, max: max as u64, hint });
        }
        Ok(())
    }
}

/// The range a real number must lie in, with its unit, for the numbers the CLI and the map files
/// take (`--resolution`, `--max-time`, `resolution:` in a ROS map YAML, …). The bounds are
/// inclusive; NaN and infinities are never in range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RealRange {
    /// Smallest accepted value.
    pub min: f64,
    /// Largest accepted value.
    pub max: f64,
    /// What the number measures, for messages ("metres per cell").
    pub unit: &'static str,
}

/// The range a whole number (a count) must lie in, with what it counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CountRange {
    /// Smallest accepted value.
    pub min: u64,
    /// Largest accepted value.
    pub max: u64,
    /// What is counted, for messages ("runs", "ticks").
    pub unit: &'static str,
}

impl RealRange {
    /// `value` if it is finite and within the range; otherwise an error naming `name`, the value
    /// and the range.
    ///
    /// ```
    /// use amrplan::limits::RESOLUTION_M;
    /// assert_eq!(RESOLUTION_M.check("--resolution", 0.05), Ok(0.05));
    /// let err = RESOLUTION_M.check("--resolution", 1e300).unwrap_err().to_string();
    /// assert!(err.contains("--resolution") && err.contains("0.0001 to 100"), "{err}");
    /// ```
    pub fn check(&self, name: &str, value: f64) -> Result<f64, LimitError> {
        if value.is_finite() && (self.min..=self.max).contains(&value) {
            return Ok(value);
        }
        let problem = if value.is_finite() { "out of range" } else { "not a finite number" };
        Err(self.error(name, &value.to_string(), problem))
    }

    /// The error for a number given as `text` that is wrong in the way `problem` says.
    pub fn error(&self, name: &str, text: &str, problem: &'static str) -> LimitError {
        LimitError::OutOfRange {
            name: name.to_string(),
            value: text.to_string(),
            problem,
            accepted: format!("use a number from {} to {} {}", self.min, self.max, self.unit),
        }
    }
}

impl CountRange {
    /// `value` if it is within the range; otherwise an error naming `name`, the value and the range.
    pub fn check(&self, name: &str, value: u64) -> Result<u64, LimitError> {
        if (self.min..=self.max).contains(&value) {
            return Ok(value);
        }
        Err(self.error(name, &value.to_string(), "out of range"))
    }

    /// The error for a count given as `text` that is wrong in the way `problem` says.
    pub fn error(&self, name: &str, text: &str, problem: &'static str) -> LimitError {
        LimitError::OutOfRange {
            name: name.to_string(),
            value: text.to_string(),
            problem,
            accepted: if self.unit.is_empty() {
                format!("use a whole number from {} to {}", self.min, self.max)
            } else {
                format!("use a whole number of {} from {} to {}", self.unit, self.min, self.max)
            },
        }
    }
}

/// Cell size, in the CLI (`--resolution`), ROS map YAML (`resolution:`) and scenario files
/// (`resolution_m`): 0.1 mm to 100 m per cell. Finer is no robot map; coarser makes the risk zones
/// and the robot smaller than a cell by orders of magnitude.
///
/// # Units
/// Metres per cell.
pub const RESOLUTION_M: RealRange = RealRange { min: 1e-4, max: 100.0, unit: "metres per cell" };

/// The spline's sample spacing (`--spacing`): 0.1 mm to 100 m.
///
/// # Units
/// Metres.
pub const SAMPLE_SPACING_M: RealRange = RealRange { min: 1e-4, max: 100.0, unit: "metres" };

/// Simulated time of one run (`sim --max-time`): a millisecond to about 11.6 days; a run is also
/// stopped by [`Limits::max_sim_steps`].
///
/// # Units
/// Seconds.
pub const SIM_TIME_S: RealRange = RealRange { min: 1e-3, max: 1e6, unit: "seconds" };

/// One simulation step (`sim --dt`): 0.1 ms to 10 s (the simulation's own ceiling).
///
/// # Units
/// Seconds.
pub const SIM_STEP_S: RealRange = RealRange { min: 1e-4, max: 10.0, unit: "seconds" };

/// The fraction of cells that are obstacles on a generated bench map (`bench distance --density`).
pub const DENSITY: RealRange = RealRange { min: 0.0, max: 1.0, unit: "(the fraction of cells blocked)" };

/// Ticks of a simulation benchmark (`sim --bench --steps`): at most the default
/// [`Limits::max_sim_steps`].
pub const BENCH_STEPS: CountRange = CountRange { min: 1, max: 100_000, unit: "ticks" };

/// Timed runs of a benchmark (`bench teb --runs`, `bench distance --reps`, `bench prune --reps`).
pub const BENCH_RUNS: CountRange = CountRange { min: 1, max: 1000, unit: "runs" };

/// Cells checked by brute force in `bench distance --samples` (each one scans every obstacle).
pub const BENCH_SAMPLES: CountRange = CountRange { min: 1, max: 100_000, unit: "cells" };

/// Side of a generated bench map (`bench distance --size`): the default [`Limits`]' 4096.
pub const BENCH_MAP_SIDE_CELLS: CountRange = CountRange { min: 1, max: 4096, unit: "cells" };

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_sizes_are_checked_per_side_and_in_total() {
        let l = Limits::default();
        l.validate().unwrap();
        assert!(l.check_size(4096, 4096).is_ok());
        assert!(matches!(l.check_size(4097, 1), Err(LimitError::MapTooLarge { .. })));
        assert!(matches!(l.check_size(0, 5), Err(LimitError::EmptyMap { .. })));
        assert!(l.check_size(u64::MAX, u64::MAX).is_err());
        let small = Limits { max_cells: 100, ..l };
        assert!(small.check_size(10, 10).is_ok());
        assert!(small.check_size(10, 11).is_err());
        let wide = l.with_max_cells(8192 * 16);
        assert!(wide.check_size(8192, 16).is_ok());
        assert!(wide.check_size(8192, 17).is_err());
    }

    #[test]
    fn nonsense_limits_are_refused() {
        assert!(Limits { max_goals: 0, ..Limits::default() }.validate().is_err());
        assert!(Limits { max_cells: MAX_CELLS + 1, ..Limits::default() }.validate().is_err());
        assert!(Limits { max_width_cells: 9000, ..Limits::default() }.validate().is_err());
    }
}
