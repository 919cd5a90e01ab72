//! The robot loop: a simulated differential-drive robot that follows a risk-aware global plan
//! with a local controller, senses obstacles its map does not contain, replans, and visits an
//! ordered list of goals — the paper's integration of A* and TEB (section 2.5) and its
//! experiments (Fig. 8: obstacles appearing on the path; Fig. 11: rooms, doors and a corridor,
//! four unknown obstacles, goals G1 then G2).
//!
//! # One tick ([`Simulation::tick`])
//! 1. *Sense*: at the sensor's rate a lidar scan of the true [`world::World`] is merged into the
//!    robot's [`belief::Belief`] (its own map, re-inflated with the same risk zones).
//! 2. *Mission*: when the current goal is reached (position and optional heading), move on.
//! 3. *Plan*: the global path is planned on the belief with the project's pipeline
//!    ([`crate::plan::run_leg`]: risk map → A*/JPS → redundant-point removal → B-spline) when there is none, when newly sensed cells
//!    block the next `local_window_m` of it (the footprint on the path would come closer than
//!    TEB's `min_obstacle_dist` to them), or when the robot is more than `max_deviation_m`
//!    off it. When no path exists the robot stops and retries; after `unreachable_patience_s` the
//!    goal is declared unreachable and the mission stops.
//! 4. *Control*: TEB on the local window (receding horizon, warm-started, [`control`]) or the
//!    preview deviation-angle tracker combined with a collision cost on the robot's own map
//!    ([`preview`]); a safety check refuses forward motion that would run into a sensed
//!    obstacle within the braking distance; the drive's velocity, wheel-speed and acceleration
//!    limits apply.
//! 5. *Act*: exact arc integration of the command over the tick ([`crate::robot::integrate_arc`]),
//!    then the collision check of the footprint against the *true* world, moving obstacles
//!    included, and the recording of the state.
//!
//! ```
//! use amrplan::{geom::Cell, grid::{GridFrame, OccupancyGrid}, sim::{SimConfig, SimSetup, Simulation}};
//! let map = OccupancyGrid::from_picture("
//!     @@@@@@@@@@
//!     @........@
//!     @........@
//!     @........@
//!     @@@@@@@@@@
//! ").unwrap();
//! let mut config = SimConfig::default();
//! config.robot.footprint = amrplan::robot::Footprint::Circle { radius_m: 0.1 };
//! config.teb.min_obstacle_dist = 0.05;
//! let setup = SimSetup {
//!     frame: GridFrame::new(0.2, map.height()),
//!     map,
//!     start: Cell::new(2, 2),
//!     goals: vec![Cell::new(7, 2)],
//!     unknown: vec![],
//!     moving: vec![],
//!     config,
//! };
//! let mut sim = Simulation::new(&setup).unwrap();
//! let out = sim.run_to_end(60.0).unwrap();
//! assert_eq!((out.status.as_str(), out.goals_reached, out.collisions), ("completed", 1, 0));
//! assert_eq!(sim.recording().states.len(), out.ticks);
//! ```
//!
//! *Changes while it runs*: [`Simulation::add_unknown_obstacle`] and
//! [`Simulation::add_moving_obstacle`] place obstacles at the current time (or schedule them);
//! the run then goes on exactly as if the scenario had listed them with that appearance time.
//!
//! Determinism: no clock and no global random source; the time step is an argument and the
//! sensor noise comes from [`SimConfig::seed`], so the same inputs give the same recording bit
//! for bit.

pub mod belief;
pub mod control;
pub mod mission;
mod planner;
pub mod preview;
pub mod record;
pub mod sensor;
pub mod smoothness;
pub mod world;

use crate::geom::{Cell, Point, Pose};
use crate::grid::{GridFrame, OccupancyGrid};
use crate::io::scenario::{Scenario, ScenarioError};
use crate::limits::{LimitError, Limits};
use crate::plan::config::read_strict;
use crate::plan::{PlanError, PlannerConfig, SettingsError};
use crate::robot::{RobotConfig, RobotError, Twist, integrate_arc};
use crate::teb::{TebConfig, TebError, TebInput};
use belief::Belief;
use control::{Controller, PathLine, TebCommand, TebController};
use mission::{Goal, Mission};
use preview::{CollisionModel, PreviewConfig, avoiding_command};
use record::{Event, PlanRecord, Recording, ReplanReason, StateRecord, cells, pose3, xy};
use sensor::{SensorConfig, SensorError, SplitMix64};
use serde::{Deserialize, Serialize};
use smoothness::SmoothnessMeter;
use world::{Appeared, MovingObstacle, UnknownObstacle, World, WorldError};

/// Cell size used when a scenario does not give one (a common ROS map resolution).
///
/// # Units
/// Metres per cell.
pub const DEFAULT_RESOLUTION_M: f64 = 0.05;

/// Why a simulation could not be set up or stepped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The scenario file is unusable.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The `sim` settings or the obstacle lists of a scenario do not parse.
    #[error("scenario {what}: {message}")]
    Settings {
        /// Which part.
        what: &'static str,
        /// What serde found.
        message: String,
    },
    /// A simulation setting is out of range.
    #[error("sim setting {name} is invalid: {hint}")]
    Config {
        /// Field name.
        name: &'static str,
        /// What would be accepted.
        hint: &'static str,
    },
    /// The robot description is invalid.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// The TEB configuration is invalid.
    #[error(transparent)]
    Teb(#[from] TebError),
    /// The planner refused its configuration (risk zones, search, pruning, spline) or the map.
    /// It holds the pipeline's own error, which keeps each stage's, so a caller can match the
    /// stage and variant (for example [`PlanError::is_unreachable`]).
    #[error("planner: {0}")]
    Planner(#[from] PlanError),
    /// The sensor configuration is invalid.
    #[error(transparent)]
    Sensor(#[from] SensorError),
    /// The world could not be made.
    #[error(transparent)]
    World(#[from] WorldError),
    /// The scenario has no start.
    #[error("the scenario has no start; add \"start\": [x, y]")]
    NoStart,
    /// The scenario has no goal.
    #[error("a mission needs at least one goal; add \"goals\": [[x, y], ...]")]
    NoGoals,
    /// A start or goal off the map.
    #[error("{what} {cell} is outside the {width}×{height} map")]
    Outside {
        /// "start" or "goal N".
        what: String,
        /// The cell.
        cell: Cell,
        /// Map width in cells.
        width: u32,
        /// Map height in cells.
        height: u32,
    },
    /// The robot would start overlapping an obstacle.
    #[error("the robot's footprint at the start {cell} overlaps an obstacle; move the start or shrink the footprint")]
    StartInCollision {
        /// The start cell.
        cell: Cell,
    },
    /// More goals or obstacles, or a larger map, than the [`Limits`] allow.
    #[error(transparent)]
    Limit(#[from] LimitError),
    /// An obstacle added during the run would overlap the robot where it stands.
    #[error("the {what} would overlap the robot at ({x:.2}, {y:.2}) m; place it further away")]
    ObstacleOnRobot {
        /// "unknown obstacle" or "moving obstacle".
        what: &'static str,
        /// Robot position, m.
        x: f64,
        /// Robot position, m.
        y: f64,
    },
    /// A time step that is not a positive number of seconds.
    #[error("time step {0} s is invalid; give a positive number of seconds (at most 10)")]
    BadStep(f64),
}

/// Every setting of a simulation run. `Default` uses the defaults of each stage (teb_local_planner's
/// for TEB and the drive limits, the paper's for the risk zones).
///
/// # Units
/// Metres, seconds, radians as the suffixes say.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimConfig {
    /// Time step of [`Simulation::run_to_end`], s (default 0.1: a 10 Hz control loop).
    pub dt_s: f64,
    /// Seed of the sensor noise (default 0).
    pub seed: u64,
    /// Which controller drives (default TEB).
    pub controller: Controller,
    /// How the TEB controller reads its command off the band (default: the band's velocity
    /// profile at the end of the tick).
    pub teb_command: TebCommand,
    /// Gain of the first-order filter on the TEB controller's angular acceleration, in (0, 1]
    /// (default 0.7; 1: no filter): each tick the executed α moves this fraction of the way from
    /// the last tick's α to the one the band wants (then the drive's limits apply). It damps the
    /// tick-to-tick jitter of the re-optimised bands (α sign changes) at the price of a lag of
    /// about (1/gain − 1) ticks in the turn. The preview tracker is not filtered: its sampled
    /// turn rates jump by a grid step, and a filter there made α change sign more often (README,
    /// "Robot simulation").
    pub teb_alpha_filter_gain: f64,
    /// The robot: track width, footprint, limits. TEB's velocity and acceleration limits,
    /// footprint and track width are taken from here, so the band plans for the drive that
    /// executes it.
    pub robot: RobotConfig,
    /// The local planner (its limits and footprint are overwritten from `robot`).
    pub teb: TebConfig,
    /// The preview tracker.
    pub preview: PreviewConfig,
    /// The lidar.
    pub sensor: SensorConfig,
    /// The global planner: risk zones of the robot's map, search, pruning and spline (a
    /// scenario's `settings`).
    pub planner: PlannerConfig,
    /// Length of the part of the global path given to TEB each cycle, and checked for blocking,
    /// m (default 2.0).
    pub local_window_m: f64,
    /// Distance from the global path beyond which it is planned again, m (default 0.5).
    pub max_deviation_m: f64,
    /// Distance within which a goal counts as reached, m (default 0.1, teb_local_planner's
    /// xy_goal_tolerance is 0.2).
    pub goal_tolerance_m: f64,
    /// Heading error within which a goal heading counts as reached, rad (default 0.2).
    pub heading_tolerance_rad: f64,
    /// Heading at the start, rad (default 0).
    pub start_heading_rad: f64,
    /// Heading wanted at each goal, rad (`null` or missing: any heading).
    pub goal_headings_rad: Vec<Option<f64>>,
    /// How long the robot waits, stopped, for a path to open before the goal is declared
    /// unreachable, s (default 3).
    pub unreachable_patience_s: f64,
    /// How long the robot may drive without getting [`SimConfig::stall_progress_m`] closer to
    /// its goal along the global path before the run stops as [`Status::Stuck`], s (default 30;
    /// 0: never). A robot that cannot close in on its goal (one nearer a wall than the TEB's
    /// `min_obstacle_dist`, or boxed in) would otherwise dither until the time limit. move_base
    /// has the like in `oscillation_timeout` (off there: a real robot waits for its operator; a
    /// simulation must end, and say why).
    pub stall_timeout_s: f64,
    /// How much the path left to the goal must shrink to count as progress, m (default 0.1).
    pub stall_progress_m: f64,
    /// The safety check stops forward motion whose arc, over the braking distance, would bring
    /// the footprint closer than this to a sensed obstacle, m (default 0.02).
    pub safety_margin_m: f64,
    /// Keep the TEB band of every tick in the recording (default true).
    pub record_bands: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt_s: 0.1,
            seed: 0,
            controller: Controller::Teb,
            teb_command: TebCommand::default(),
            teb_alpha_filter_gain: 0.7,
            robot: RobotConfig::default(),
            teb: TebConfig::default(),
            preview: PreviewConfig::default(),
            sensor: SensorConfig::default(),
            planner: PlannerConfig::default(),
            local_window_m: 2.0,
            max_deviation_m: 0.5,
            goal_tolerance_m: 0.1,
            heading_tolerance_rad: 0.2,
            start_heading_rad: 0.0,
            goal_headings_rad: Vec::new(),
            unreachable_patience_s: 3.0,
            stall_timeout_s: 30.0,
            stall_progress_m: 0.1,
            safety_margin_m: 0.02,
            record_bands: true,
        }
    }
}

impl SimConfig {
    /// Checks every setting (and every stage's own configuration).
    pub fn validate(&self) -> Result<(), SimError> {
        let cfg = |name, hint| Err(SimError::Config { name, hint });
        // The range `amrplan sim --dt` takes: a step below 0.1 ms turns a mission into billions
        // of ticks.
        let step = crate::limits::SIM_STEP_S;
        if !(self.dt_s.is_finite() && self.dt_s >= step.min && self.dt_s <= step.max) {
            return cfg("dt_s", "a time step from 0.0001 to 10 seconds");
        }
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.local_window_m) {
            return cfg("local_window_m", "a positive length in metres");
        }
        if !pos(self.max_deviation_m) {
            return cfg("max_deviation_m", "a positive distance in metres");
        }
        if !pos(self.goal_tolerance_m) {
            return cfg("goal_tolerance_m", "a positive distance in metres");
        }
        if !pos(self.heading_tolerance_rad) {
            return cfg("heading_tolerance_rad", "a positive angle in radians");
        }
        if !self.start_heading_rad.is_finite() || self.goal_headings_rad.iter().flatten().any(|h| !h.is_finite()) {
            return cfg("start_heading_rad / goal_headings_rad", "finite angles in radians");
        }
        if !(self.unreachable_patience_s.is_finite() && self.unreachable_patience_s >= 0.0) {
            return cfg("unreachable_patience_s", "a time ≥ 0 s");
        }
        if !(self.stall_timeout_s.is_finite() && self.stall_timeout_s >= 0.0) {
            return cfg("stall_timeout_s", "a time ≥ 0 s (0: never stop for lack of progress)");
        }
        if !pos(self.stall_progress_m) {
            return cfg("stall_progress_m", "a positive distance in metres");
        }
        if !(self.safety_margin_m.is_finite() && self.safety_margin_m >= 0.0) {
            return cfg("safety_margin_m", "a distance ≥ 0 m");
        }
        if !(self.teb_alpha_filter_gain > 0.0 && self.teb_alpha_filter_gain <= 1.0) {
            return cfg("teb_alpha_filter_gain", "a gain above 0 and at most 1 (1: no filter)");
        }
        if let Err(hint) = self.preview.validate() {
            return cfg("preview", hint);
        }
        self.robot.validate()?;
        self.sensor.validate()?;
        self.effective_teb().validate()?;
        self.planner.validate()?;
        Ok(())
    }

    /// The TEB configuration with the robot's limits, footprint and track width.
    pub fn effective_teb(&self) -> TebConfig {
        let l = &self.robot.limits;
        TebConfig {
            max_vel_x: l.max_vel_x_mps,
            max_vel_x_backwards: l.max_vel_x_backwards_mps,
            max_vel_theta: l.max_vel_theta_radps,
            acc_lim_x: l.acc_lim_x_mps2,
            acc_lim_theta: l.acc_lim_theta_radps2,
            footprint_model: self.robot.footprint,
            track_width: self.robot.track_width_m,
            max_wheel_speed: l.max_wheel_speed_mps,
            ..self.teb
        }
    }
}

/// Everything needed to start a run: the map the robot is given, the true world's extra
/// obstacles, start, goals and settings.
#[derive(Clone, Debug, PartialEq)]
pub struct SimSetup {
    /// The static map (known to the robot).
    pub map: OccupancyGrid,
    /// Where the map sits in the world.
    pub frame: GridFrame,
    /// Start cell (the robot starts at its centre).
    pub start: Cell,
    /// Goal cells in visiting order.
    pub goals: Vec<Cell>,
    /// Static obstacles not in the map.
    pub unknown: Vec<UnknownObstacle>,
    /// Moving obstacles.
    pub moving: Vec<MovingObstacle>,
    /// Settings.
    pub config: SimConfig,
}

impl SimSetup {
    /// Reads a scenario: its map (already resolved if it was a file), start and goals; the
    /// `unknown_obstacles` and `dynamic_obstacles` lists; the simulation settings under the key
    /// `"sim"` ([`SimConfig`]); and `settings` (the [`PlannerConfig`] shared with `amrplan plan`,
    /// plus an optional `settings.teb`), which take precedence over `"sim"`'s `planner` and `teb`.
    pub fn from_scenario(s: &Scenario) -> Result<Self, SimError> {
        Self::from_scenario_with(s, &Limits::default())
    }

    /// [`SimSetup::from_scenario`] with the map read within `limits` instead of the defaults.
    pub fn from_scenario_with(s: &Scenario, limits: &Limits) -> Result<Self, SimError> {
        let map = s.grid_with(limits)?;
        let start = s.start.ok_or(SimError::NoStart)?;
        s.check_points(&map)?;
        // Read as strictly as the settings: a misspelled key is named, not dropped for a default
        // (a mistyped obstacle field would otherwise put the obstacle at the origin, unmoving).
        let bad = |what| move |e: SettingsError| SimError::Settings { what, message: e.to_string() };
        let mut config: SimConfig = match s.extra.get("sim") {
            Some(v) => read_strict(v, &[]).map_err(bad("\"sim\""))?,
            None => SimConfig::default(),
        };
        if !s.settings.is_null() {
            // The one settings schema, read strictly: a misspelled key is named, not ignored.
            config.planner = PlannerConfig::from_value(&s.settings)
                .map_err(|e| SimError::Settings { what: "settings", message: e.to_string() })?;
            if s.settings.get("teb").is_some() {
                config.teb = config.planner.teb;
            }
        }
        let unknown = s
            .unknown_obstacles
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let o: UnknownObstacle =
                    read_strict(v, &["rect", "cells"]).map_err(|e| in_list("unknown_obstacles", i, e))?;
                if o.cell_list().is_empty() {
                    let message = format!(
                        "entry {}: an unknown obstacle needs cells: \"rect\": [x, y, width, height] (width and height ≥ 1) or \"cells\": [[x, y], ...]",
                        i + 1
                    );
                    return Err(SimError::Settings { what: "unknown_obstacles", message });
                }
                Ok(o)
            })
            .collect::<Result<Vec<UnknownObstacle>, _>>()?;
        let moving = s
            .dynamic_obstacles
            .iter()
            .enumerate()
            .map(|(i, v)| read_strict(v, &["stop_s"]).map_err(|e| in_list("dynamic_obstacles", i, e)))
            .collect::<Result<Vec<MovingObstacle>, _>>()?;
        let res = s.resolution_m.unwrap_or(DEFAULT_RESOLUTION_M);
        let mut frame = GridFrame::new(res, map.height());
        if let Some([x, y]) = s.origin_m {
            // Within a thousand kilometres: beyond, a 5 cm cell is lost in the rounding of its
            // world coordinates (at 1e308 every cell had the same), and the footprint checks with it.
            if !(x.abs() <= MAX_ORIGIN_M && y.abs() <= MAX_ORIGIN_M) {
                let message = format!(
                    "[{}, {}] is out of range: give coordinates within ±{MAX_ORIGIN_M} m",
                    crate::geom::ShownNumber(x),
                    crate::geom::ShownNumber(y)
                );
                return Err(SimError::Settings { what: "origin_m", message });
            }
            frame.origin = Point::new(x, y);
        }
        Ok(Self { map, frame, start, goals: s.goals.clone(), unknown, moving, config })
    }
}

/// The farthest a scenario's map origin may lie from the world's, in x and in y.
///
/// # Units
/// Metres.
pub const MAX_ORIGIN_M: f64 = 1e6;

/// A scenario list entry that does not read, with its list and 1-based position.
fn in_list(what: &'static str, index: usize, e: SettingsError) -> SimError {
    SimError::Settings { what, message: format!("entry {}: {e}", index + 1) }
}

/// The most ticks [`Simulation::run_to_end_within`] spends braking the robot to rest once the run
/// has stopped: 10 000 s at the default step, far more than any sensible drive needs; it only
/// guards the loop against a deceleration limit so small that braking would never end.
pub const BRAKE_STEPS: usize = 100_000;

/// Where a run stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Still driving (or waiting for a path to open).
    Running,
    /// Every goal reached.
    Completed,
    /// A goal has no path on the robot's map; the robot stopped.
    GoalUnreachable,
    /// The robot made no progress towards its goal for [`SimConfig::stall_timeout_s`]; it
    /// stopped, and the message says what is known of why.
    Stuck,
    /// [`Simulation::run_to_end`] ran out of time first.
    Timeout,
    /// [`Simulation::run_to_end_within`] spent its step budget before the run finished.
    BudgetExhausted,
}

impl Status {
    /// The name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Status::Running => "running",
            Status::Completed => "completed",
            Status::GoalUnreachable => "goal_unreachable",
            Status::Stuck => "stuck",
            Status::Timeout => "timeout",
            Status::BudgetExhausted => "budget_exhausted",
        }
    }
}

/// The outcome of a run, as `amrplan sim` prints it.
///
/// # Units
/// Seconds and metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimOutcome {
    /// Final status: "completed", "goal_unreachable", "stuck", "timeout", "budget_exhausted" or
    /// "running".
    pub status: String,
    /// A sentence for people (which goal was unreachable and why, ...).
    pub message: String,
    /// Controller used.
    pub controller: String,
    /// Goals reached.
    pub goals_reached: usize,
    /// Goals in the mission.
    pub goals_total: usize,
    /// Times the footprint started to overlap a true obstacle.
    pub collisions: usize,
    /// Smallest true clearance of the footprint over the run, m.
    pub min_clearance_m: f64,
    /// Simulated time, s.
    pub time_s: f64,
    /// Distance driven, m.
    pub distance_m: f64,
    /// Global replans (plans beyond the first one for each goal).
    pub replans: usize,
    /// Mean distance from the robot to the global path while driving, m.
    pub mean_tracking_error_m: f64,
    /// Ticks simulated.
    pub ticks: usize,
    /// Largest executed wheel rim speed max(|V_L|, |V_R|) over the run (Eq. 6), m/s.
    #[serde(default)]
    pub max_wheel_speed_mps: f64,
    /// RMS of the rate of change of the executed angular acceleration, dα/dt, rad/s³
    /// ([`smoothness`] defines it).
    #[serde(default)]
    pub rms_alpha_rate_radps3: f64,
    /// Sign changes of the executed angular acceleration α per second of the run, 1/s.
    #[serde(default)]
    pub alpha_sign_changes_per_s: f64,
}

/// A running simulation.
#[derive(Clone, Debug)]
pub struct Simulation {
    cfg: SimConfig,
    teb_cfg: TebConfig,
    world: World,
    belief: Belief,
    mission: Mission,
    pose: Pose,
    twist: Twist,
    time_s: f64,
    path: Option<PathLine>,
    s_progress: f64,
    teb: TebController,
    rng: SplitMix64,
    status: Status,
    message: String,
    next_scan_s: f64,
    no_path_since: Option<f64>,
    /// The least path length left to the current goal seen since the last progress (reset to
    /// the new path's at every replan), m, and when it last shrank by `stall_progress_m`, s.
    progress_left_m: f64,
    progress_at_s: f64,
    pending_replan: Option<ReplanReason>,
    safety_active: bool,
    in_contact: bool,
    collisions: usize,
    min_clearance_m: f64,
    distance_m: f64,
    replans: usize,
    tracking_sum: f64,
    tracking_n: usize,
    ticks: usize,
    recording: Recording,
    /// Where the footprint was judged for contact in the middle of the last tick (the start
    /// pose before the first tick): an obstacle added between ticks is judged there too.
    mid_pose: Pose,
    /// The limits the run was set up within (obstacles added later are checked against them).
    limits: Limits,
    /// Unknown obstacles given so far (setup and added).
    unknown_count: usize,
    /// Smoothness of the executed turn rate.
    smooth: SmoothnessMeter,
    /// Largest executed wheel rim speed so far, m/s.
    max_wheel_mps: f64,
    /// Angular acceleration executed in the last tick, rad/s².
    alpha_radps2: f64,
}

impl Simulation {
    /// Sets up a run. Errors on invalid settings, a start or goal off the map, no goal, or a
    /// start where the footprint overlaps a true obstacle.
    pub fn new(setup: &SimSetup) -> Result<Self, SimError> {
        Self::new_within(setup, &Limits::default())
    }

    /// [`Simulation::new`] checking the map size, goals and obstacles against `limits` instead
    /// of the defaults (the CLI's `--max-cells` / `--max-goals`).
    pub fn new_within(setup: &SimSetup, limits: &Limits) -> Result<Self, SimError> {
        let cfg = setup.config.clone();
        cfg.validate()?;
        let map = &setup.map;
        let outside =
            |what: String, cell: Cell| SimError::Outside { what, cell, width: map.width(), height: map.height() };
        if !map.in_bounds(setup.start) {
            return Err(outside("start".into(), setup.start));
        }
        if setup.goals.is_empty() {
            return Err(SimError::NoGoals);
        }
        let f = setup.frame;
        if !(f.resolution_m.is_finite() && f.resolution_m > 0.0 && f.resolution_m <= 1e3) {
            return Err(SimError::Config {
                name: "resolution_m",
                hint: "a cell size in metres, above 0 and at most 1000",
            });
        }
        if !(f.origin.x.is_finite() && f.origin.y.is_finite()) {
            return Err(SimError::Config { name: "origin_m", hint: "a finite position [x, y] in metres" });
        }
        limits.check_size(map.width() as u64, map.height() as u64)?;
        limits.check_goals(setup.goals.len())?;
        let hint = "remove some, or split the scenario";
        limits.check_count("unknown obstacles", setup.unknown.len(), limits.max_obstacles, hint)?;
        limits.check_count("moving obstacles", setup.moving.len(), limits.max_obstacles, hint)?;
        for u in &setup.unknown {
            check_rect_area(u, map, limits)?;
        }
        if let Some((i, &g)) = setup.goals.iter().enumerate().find(|(_, g)| !map.in_bounds(**g)) {
            return Err(outside(format!("goal {}", i + 1), g));
        }
        let world = World::new(map, setup.frame, &setup.unknown, &setup.moving)?;
        let belief = Belief::new(map, setup.frame, &cfg.planner)?;
        let p = setup.frame.cell_center(setup.start);
        let pose = Pose::new(p.x, p.y, cfg.start_heading_rad);
        if world.footprint_clearance_m(&cfg.robot.footprint, pose) <= 0.0 {
            return Err(SimError::StartInCollision { cell: setup.start });
        }
        let goals = setup
            .goals
            .iter()
            .enumerate()
            .map(|(i, &c)| Goal {
                cell: c,
                position: setup.frame.cell_center(c),
                heading_rad: cfg.goal_headings_rad.get(i).copied().flatten(),
            })
            .collect();
        let mission = Mission::new(goals, cfg.goal_tolerance_m, cfg.heading_tolerance_rad);
        let clearance = world.footprint_clearance_m(&cfg.robot.footprint, pose);
        Ok(Self {
            teb_cfg: cfg.effective_teb(),
            rng: SplitMix64::new(cfg.seed),
            recording: Recording { seed: cfg.seed, start: pose3(pose), ..Recording::default() },
            cfg,
            world,
            belief,
            mission,
            pose,
            twist: Twist::default(),
            time_s: 0.0,
            path: None,
            s_progress: 0.0,
            teb: TebController::default(),
            status: Status::Running,
            message: String::new(),
            next_scan_s: 0.0,
            no_path_since: None,
            progress_left_m: f64::INFINITY,
            progress_at_s: 0.0,
            pending_replan: Some(ReplanReason::NewGoal),
            safety_active: false,
            in_contact: false,
            collisions: 0,
            min_clearance_m: clearance,
            distance_m: 0.0,
            replans: 0,
            tracking_sum: 0.0,
            tracking_n: 0,
            ticks: 0,
            mid_pose: pose,
            limits: *limits,
            unknown_count: setup.unknown.len(),
            smooth: SmoothnessMeter::default(),
            max_wheel_mps: 0.0,
            alpha_radps2: 0.0,
        })
    }

    /// Adds a static obstacle the robot's map does not contain while the run goes on (the
    /// page places one mid-run without replaying from t = 0). `appear_s` is absolute simulated
    /// time: an obstacle due now or earlier appears at once, a later one when its time comes.
    /// The run then goes on exactly as if the scenario had listed the obstacle from the start
    /// (same recording, same outcome): it is judged for contact at the current pose and the
    /// last tick's middle pose, and the robot learns of it only by sensing it.
    ///
    /// Errors: a non-finite time, more obstacles or a larger rectangle than the run's
    /// [`Limits`], or cells that would appear under the robot.
    pub fn add_unknown_obstacle(&mut self, u: &UnknownObstacle) -> Result<(), SimError> {
        let l = &self.limits;
        let hint = "remove some, or split the scenario";
        l.check_count("unknown obstacles", self.unknown_count + 1, l.max_obstacles, hint)?;
        check_rect_area(u, self.world.grid(), l)?;
        if !u.appear_s.is_finite() {
            return Err(WorldError::BadAppearTime { index: self.unknown_count, value: u.appear_s }.into());
        }
        if u.appear_s <= self.time_s && self.footprint_overlaps_cells(&u.cell_list()) {
            return Err(SimError::ObstacleOnRobot { what: "unknown obstacle", x: self.pose.pos.x, y: self.pose.pos.y });
        }
        let appeared = self.world.add_unknown(u)?;
        self.unknown_count += 1;
        self.after_world_change(appeared);
        Ok(())
    }

    /// Adds a moving obstacle while the run goes on. Its times (`appear_s`, `start_s`,
    /// `stop_s`) are absolute simulated time, as in a scenario's `dynamic_obstacles`: to place a
    /// disc that exists and moves from now on, give `appear_s` and `start_s` = [`Simulation::time_s`].
    /// The run goes on exactly as if the scenario had listed it.
    ///
    /// Errors: non-finite numbers or a negative radius, more moving obstacles than the run's
    /// [`Limits`], or a disc that would appear on the robot.
    pub fn add_moving_obstacle(&mut self, m: &MovingObstacle) -> Result<(), SimError> {
        let l = &self.limits;
        let hint = "remove some, or split the scenario";
        l.check_count("moving obstacles", self.world.moving().len() + 1, l.max_obstacles, hint)?;
        if m.is_present(self.time_s) {
            let fp = self.cfg.robot.footprint;
            let centre = m.position(self.time_s);
            let h = self.pose.heading();
            let (discs, n) = fp.discs();
            if discs[..n].iter().any(|&(o, r)| (self.pose.pos + h * o).distance(centre) <= r + m.radius_m) {
                return Err(SimError::ObstacleOnRobot {
                    what: "moving obstacle",
                    x: self.pose.pos.x,
                    y: self.pose.pos.y,
                });
            }
        }
        let appeared = self.world.add_moving(m)?;
        self.after_world_change(appeared);
        Ok(())
    }

    /// Whether a footprint disc at the current pose touches one of `cells` (exact distance
    /// from the disc centre to the cell squares).
    fn footprint_overlaps_cells(&self, cells: &[Cell]) -> bool {
        let f = self.world.frame();
        let half = 0.5 * f.resolution_m;
        let h = self.pose.heading();
        let (discs, n) = self.cfg.robot.footprint.discs();
        cells.iter().filter(|c| self.world.grid().in_bounds(**c)).any(|&c| {
            let q = f.cell_center(c);
            discs[..n].iter().any(|&(o, r)| {
                let p = self.pose.pos + h * o;
                let dx = ((p.x - q.x).abs() - half).max(0.0);
                let dy = ((p.y - q.y).abs() - half).max(0.0);
                dx.hypot(dy) <= r
            })
        })
    }

    /// Records what appeared and judges the current state against the changed world, as the
    /// tick that ended now would have.
    fn after_world_change(&mut self, appeared: Appeared) {
        if appeared.is_empty() {
            return;
        }
        self.note_appeared(&appeared);
        let clearance = self.judge_contact();
        if let Some(last) = self.recording.states.last_mut() {
            last.clearance_m = last.clearance_m.min(clearance);
        }
    }

    fn note_appeared(&mut self, appeared: &Appeared) {
        if !appeared.cells.is_empty() {
            self.recording.events.push(Event::ObstacleAppeared { t_s: self.time_s, cells: cells(&appeared.cells) });
        }
        for &index in &appeared.moving {
            self.recording.events.push(Event::MovingObstacleAppeared { t_s: self.time_s, index });
        }
    }

    /// The true clearance of the footprint at the current pose and the last tick's middle pose;
    /// updates the minimum and counts a collision when contact begins.
    fn judge_contact(&mut self) -> f64 {
        let fp = self.cfg.robot.footprint;
        let clearance =
            self.world.footprint_clearance_m(&fp, self.pose).min(self.world.footprint_clearance_m(&fp, self.mid_pose));
        self.min_clearance_m = self.min_clearance_m.min(clearance);
        let contact = clearance <= 0.0;
        if contact && !self.in_contact {
            self.collisions += 1;
            self.recording.events.push(Event::Collision { t_s: self.time_s, at: xy(self.pose.pos) });
        }
        self.in_contact = contact;
        clearance
    }

    /// Sets up a run from a scenario (see [`SimSetup::from_scenario`]).
    pub fn from_scenario(s: &Scenario) -> Result<Self, SimError> {
        Self::new(&SimSetup::from_scenario(s)?)
    }

    /// True when the run is over: not running any more and the robot has come to rest.
    pub fn is_finished(&self) -> bool {
        self.status != Status::Running && self.twist == Twist::default()
    }

    /// The current status.
    pub fn status(&self) -> Status {
        self.status
    }

    /// The robot's pose now.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The robot's velocity now.
    pub fn twist(&self) -> Twist {
        self.twist
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The true world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The robot's own map.
    pub fn belief(&self) -> &Belief {
        &self.belief
    }

    /// The current global path, if any.
    pub fn path(&self) -> Option<&PathLine> {
        self.path.as_ref()
    }

    /// The mission and its progress.
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// The settings in use.
    pub fn config(&self) -> &SimConfig {
        &self.cfg
    }

    /// Everything recorded so far.
    pub fn recording(&self) -> &Recording {
        &self.recording
    }

    /// Takes the recording out (leaving an empty one).
    pub fn take_recording(&mut self) -> Recording {
        std::mem::take(&mut self.recording)
    }

    /// The smoothness of the executed turn rate so far ([`smoothness`]).
    pub fn smoothness(&self) -> smoothness::Smoothness {
        self.smooth.result()
    }

    /// TEB optimisations run so far and their LM iterations.
    pub fn teb_counts(&self) -> (usize, usize) {
        (self.teb.optimisations, self.teb.lm_iterations)
    }

    /// The outcome so far.
    pub fn outcome(&self) -> SimOutcome {
        let smooth = self.smooth.result();
        SimOutcome {
            status: self.status.name().to_string(),
            message: if self.message.is_empty() { self.status.name().replace('_', " ") } else { self.message.clone() },
            controller: self.cfg.controller.name().to_string(),
            goals_reached: self.mission.index(),
            goals_total: self.mission.goals.len(),
            collisions: self.collisions,
            min_clearance_m: self.min_clearance_m,
            time_s: self.time_s,
            distance_m: self.distance_m,
            replans: self.replans,
            mean_tracking_error_m: if self.tracking_n > 0 { self.tracking_sum / self.tracking_n as f64 } else { 0.0 },
            ticks: self.ticks,
            max_wheel_speed_mps: self.max_wheel_mps,
            rms_alpha_rate_radps3: smooth.rms_alpha_rate_radps3,
            alpha_sign_changes_per_s: smooth.alpha_sign_changes_per_s,
        }
    }

    /// Runs ticks of [`SimConfig::dt_s`] until the run is finished or `max_time_s` of simulated
    /// time has passed (then the status becomes [`Status::Timeout`] and the robot is braked to
    /// rest), within the default step budget ([`Limits::max_sim_steps`]).
    pub fn run_to_end(&mut self, max_time_s: f64) -> Result<SimOutcome, SimError> {
        self.run_to_end_within(max_time_s, Limits::default().max_sim_steps)
    }

    /// As [`Simulation::run_to_end`], but at most `max_steps` ticks while the mission runs: when
    /// they are spent first, the status becomes [`Status::BudgetExhausted`] (the message says
    /// so), and the robot is braked to rest in at most [`BRAKE_STEPS`] more ticks. A time limit
    /// that is not a number is an error; an infinite one leaves the budget as the only bound.
    pub fn run_to_end_within(&mut self, max_time_s: f64, max_steps: usize) -> Result<SimOutcome, SimError> {
        if max_time_s.is_nan() {
            return Err(SimError::Config {
                name: "max_time_s",
                hint: "a number of seconds (infinity = no time limit)",
            });
        }
        let dt = self.cfg.dt_s;
        let (mut steps, mut braking) = (0usize, 0usize);
        while !self.is_finished() {
            if self.status == Status::Running && self.time_s >= max_time_s {
                self.status = Status::Timeout;
                self.message = format!("stopped after {max_time_s} s of simulated time");
            }
            if self.status == Status::Running && steps >= max_steps {
                self.status = Status::BudgetExhausted;
                self.message = format!(
                    "budget exhausted: {max_steps} steps of {dt} s simulated without finishing; raise the step budget or shorten the mission"
                );
            }
            if self.status != Status::Running {
                if braking >= BRAKE_STEPS {
                    break;
                }
                braking += 1;
            }
            self.tick(dt)?;
            steps += 1;
        }
        Ok(self.outcome())
    }

    /// Advances the simulation by `dt_s` seconds: sense, check the mission, plan, control, act,
    /// record. Does nothing once the run is finished.
    pub fn tick(&mut self, dt_s: f64) -> Result<(), SimError> {
        if !(dt_s.is_finite() && dt_s > 0.0 && dt_s <= 10.0) {
            return Err(SimError::BadStep(dt_s));
        }
        if self.is_finished() {
            return Ok(());
        }
        let t = self.time_s;
        // 1. sense
        let mut delta = belief::BeliefDelta::default();
        if t + 1e-9 >= self.next_scan_s {
            let scan = sensor::scan(&self.world, self.pose, &self.cfg.sensor, &mut self.rng);
            delta = self.belief.integrate(&scan);
            self.next_scan_s += self.cfg.sensor.period_s;
            if self.next_scan_s <= t {
                self.next_scan_s = t + self.cfg.sensor.period_s;
            }
        }
        // 2. mission
        if self.status == Status::Running && self.mission.reached(self.pose) {
            self.recording.events.push(Event::GoalReached { t_s: t, goal: self.mission.index() });
            self.mission.advance();
            self.path = None;
            self.teb.reset();
            (self.progress_left_m, self.progress_at_s) = (f64::INFINITY, t);
            if self.mission.is_done() {
                self.status = Status::Completed;
                self.message = format!("all {} goals reached", self.mission.goals.len());
                self.recording.events.push(Event::MissionComplete { t_s: t });
            } else {
                self.pending_replan = Some(ReplanReason::NewGoal);
            }
        }
        // 3. plan
        if self.status == Status::Running {
            if let Some(reason) = self.replan_reason(!delta.is_empty()) {
                self.replan(reason, t);
            }
        }
        // 4. control
        let (target, band, preview) = self.control(dt_s, t);
        let target = self.safety(target, t);
        let target = self.filter_turn(target, dt_s);
        let limited =
            self.cfg.robot.saturate(self.cfg.robot.accelerate(self.twist, self.cfg.robot.saturate(target), dt_s));
        let cmd = if self.status != Status::Running
            && limited.v_mps.abs() < 1e-6 * self.cfg.robot.limits.max_vel_x_mps
            && limited.omega_radps.abs() < 1e-6
        {
            Twist::default()
        } else {
            limited
        };
        // 5. act
        let before = self.pose;
        self.pose = integrate_arc(self.pose, cmd, dt_s);
        self.alpha_radps2 = (cmd.omega_radps - self.twist.omega_radps) / dt_s;
        self.twist = cmd;
        self.time_s = t + dt_s;
        self.ticks += 1;
        self.distance_m += (cmd.v_mps * dt_s).abs();
        let appeared = self.world.advance(self.time_s);
        self.note_appeared(&appeared);
        self.mid_pose = integrate_arc(before, cmd, 0.5 * dt_s);
        let clearance = self.judge_contact();
        let mut tracking = 0.0;
        if let Some(path) = &self.path {
            let (s, _) = path.project(self.pose.pos, self.s_progress, 0.3, 1.0);
            self.s_progress = s;
            tracking = path.distance_m(self.pose.pos);
            if self.status == Status::Running {
                self.tracking_sum += tracking;
                self.tracking_n += 1;
            }
            let left = path.length_m() - self.s_progress;
            if left < self.progress_left_m - self.cfg.stall_progress_m {
                (self.progress_left_m, self.progress_at_s) = (left, self.time_s);
            }
        } else {
            // Waiting for a path to open is `unreachable_patience_s`'s to judge, not a stall.
            self.progress_at_s = self.time_s;
        }
        if self.status == Status::Running
            && self.cfg.stall_timeout_s > 0.0
            && self.time_s - self.progress_at_s >= self.cfg.stall_timeout_s
        {
            self.stop_stuck();
        }
        let wheels = self.cfg.robot.wheels(cmd);
        self.smooth.push(cmd.omega_radps, dt_s);
        self.max_wheel_mps = self.max_wheel_mps.max(wheels.left_mps.abs()).max(wheels.right_mps.abs());
        self.recording.states.push(StateRecord {
            t_s: self.time_s,
            pose: pose3(self.pose),
            v_mps: cmd.v_mps,
            omega_radps: cmd.omega_radps,
            wheels_mps: [wheels.left_mps, wheels.right_mps],
            band,
            preview: preview.map(xy),
            sensed: cells(&delta.marked),
            cleared: cells(&delta.cleared),
            clearance_m: clearance,
            tracking_error_m: tracking,
            goal: self.mission.index(),
            candidates: if self.cfg.record_bands { self.teb.take_candidates() } else { Vec::new() },
        });
        Ok(())
    }

    /// Ends the run as [`Status::Stuck`], with what is known of why: a goal nearer an obstacle
    /// than the TEB's `min_obstacle_dist` is one the band is kept away from.
    fn stop_stuck(&mut self) {
        let Some(goal) = self.mission.current().copied() else { return };
        let index = self.mission.index();
        let left = self.path.as_ref().map_or(f64::NAN, |p| p.length_m() - self.s_progress);
        let fp = self.cfg.robot.footprint;
        let heading = goal.heading_rad.unwrap_or(self.pose.theta_rad);
        let clearance = fp.clearance_m(self.belief.field(), Pose { pos: goal.position, theta_rad: heading });
        let need = self.teb_cfg.min_obstacle_dist;
        let why = if clearance < need {
            format!(
                "; the robot's footprint at G{} is {clearance:.2} m from an obstacle, closer than the TEB's min_obstacle_dist ({need:.2} m), which keeps the band away from it: move G{} into the open or lower min_obstacle_dist",
                index + 1,
                index + 1
            )
        } else {
            " (boxed in, or swaying between two ways round an obstacle)".to_string()
        };
        let message = format!(
            "no progress towards G{} ({}, {}) for {} s, {left:.2} m of path left{why}",
            index + 1,
            goal.cell.x,
            goal.cell.y,
            crate::geom::ShownNumber(self.cfg.stall_timeout_s)
        );
        self.status = Status::Stuck;
        self.message = message.clone();
        self.recording.events.push(Event::Stuck { t_s: self.time_s, goal: index, message });
    }

    /// Whether (and why) the global path must be planned again this tick.
    fn replan_reason(&mut self, belief_changed: bool) -> Option<ReplanReason> {
        if let Some(r) = self.pending_replan.take() {
            return Some(r);
        }
        let Some(path) = &self.path else {
            return Some(ReplanReason::Retry);
        };
        if belief_changed {
            // Blocked: the footprint, placed on the path ahead, would come closer to a believed
            // obstacle than TEB's min_obstacle_dist. (The risk zones themselves are not the test:
            // a smoothed path may graze the inner zone's cells while keeping its clearance.)
            let field = self.belief.field();
            let fp = self.cfg.robot.footprint;
            let step = 0.5 * self.belief.frame().resolution_m;
            let mut s = self.s_progress + fp.bounding_radius_m().min(0.2);
            let end = (self.s_progress + self.cfg.local_window_m).min(path.length_m());
            while s <= end {
                let pose = Pose { pos: path.point_at(s), theta_rad: path.heading_at(s) };
                if fp.clearance_m(field, pose) < self.teb_cfg.min_obstacle_dist {
                    return Some(ReplanReason::Blocked);
                }
                s += step;
            }
        }
        if path.distance_m(self.pose.pos) > self.cfg.max_deviation_m {
            return Some(ReplanReason::Deviation);
        }
        None
    }

    fn replan(&mut self, reason: ReplanReason, t: f64) {
        let Some(goal) = self.mission.current().copied() else { return };
        let found = planner::global_path(
            self.belief.risk_stage(),
            self.belief.frame(),
            self.pose.pos,
            goal.cell,
            &self.cfg.planner,
        );
        match found {
            Ok(points) => {
                let path = PathLine::new(&points);
                self.s_progress = path.project(self.pose.pos, 0.0, 0.0, f64::INFINITY).0;
                self.recording.plans.push(PlanRecord {
                    t_s: t,
                    goal: self.mission.index(),
                    path: path.points.iter().map(|&p| xy(p)).collect(),
                });
                self.recording.events.push(Event::Replanned { t_s: t, reason, plan: self.recording.plans.len() - 1 });
                if reason != ReplanReason::NewGoal {
                    self.replans += 1;
                }
                // Progress is measured along the path being followed: a detour is no stall.
                self.progress_left_m = path.length_m() - self.s_progress;
                self.path = Some(path);
                self.teb.reset();
                self.no_path_since = None;
            }
            Err(error) => {
                let message = error.to_string();
                self.path = None;
                self.teb.reset();
                let since = *self.no_path_since.get_or_insert_with(|| {
                    self.recording.events.push(Event::NoPath { t_s: t, message: message.clone() });
                    t
                });
                if t - since >= self.cfg.unreachable_patience_s {
                    let goal = self.mission.index();
                    self.status = Status::GoalUnreachable;
                    self.message = format!(
                        "goal {} ({}, {}) unreachable: {message}",
                        goal + 1,
                        goal_cell(&self.mission).x,
                        goal_cell(&self.mission).y
                    );
                    self.recording.events.push(Event::GoalUnreachable { t_s: t, goal, message });
                }
            }
        }
    }

    /// The wanted command (before limits) with the band and preview point behind it.
    fn control(&mut self, dt_s: f64, t: f64) -> (Twist, Vec<[f64; 3]>, Option<Point>) {
        let stop = (Twist::default(), Vec::new(), None);
        if self.status != Status::Running {
            return stop;
        }
        let Some(goal) = self.mission.current().copied() else { return stop };
        if self.mission.position_reached(self.pose) {
            // in place: turn to the goal heading
            let err = self.mission.heading_error_rad(self.pose);
            return (Twist::new(0.0, 2.0 * err), Vec::new(), None);
        }
        let Some(path) = &self.path else { return stop };
        let moving = control::sensed_moving(&self.world, self.pose, self.cfg.sensor.range_m, t);
        match self.cfg.controller {
            Controller::Preview => {
                let obstacles = CollisionModel {
                    field: self.belief.field(),
                    min_obstacle_dist_m: self.teb_cfg.min_obstacle_dist,
                    inflation_dist_m: self.teb_cfg.inflation_dist,
                    moving: &moving,
                };
                let choice = avoiding_command(
                    &self.cfg.preview,
                    &self.cfg.robot,
                    &obstacles,
                    self.pose,
                    self.twist,
                    path,
                    self.s_progress,
                    true,
                );
                (choice.twist, Vec::new(), Some(choice.target))
            }
            Controller::Teb => {
                let len = path.length_m();
                let s0 = self.s_progress;
                let s1 = (s0 + self.cfg.local_window_m).min(len);
                let last = s1 >= len - 1e-9;
                let window = path.window(s0, s1);
                let local_goal = if last {
                    Pose { pos: goal.position, theta_rad: goal.heading_rad.unwrap_or_else(|| path.heading_at(len)) }
                } else {
                    Pose { pos: path.point_at(s1), theta_rad: path.heading_at(s1) }
                };
                let input = TebInput {
                    start: self.pose,
                    start_twist: self.twist,
                    goal: local_goal,
                    goal_twist: last.then_some(Twist::default()),
                    path: &window,
                    field: self.belief.field(),
                    moving: &moving,
                };
                let grid = Some((self.belief.grid(), &self.belief.frame()));
                match self.teb.command(&self.teb_cfg, &input, grid, self.cfg.teb_command, dt_s) {
                    Ok(cmd) => {
                        let band = if self.cfg.record_bands {
                            self.teb.band().map(|b| b.poses.iter().map(|&p| pose3(p)).collect()).unwrap_or_default()
                        } else {
                            Vec::new()
                        };
                        (cmd, band, None)
                    }
                    Err(e) => {
                        self.recording.events.push(Event::LocalPlannerError { t_s: t, message: e.to_string() });
                        self.pending_replan = Some(ReplanReason::Recovery);
                        stop
                    }
                }
            }
        }
    }

    /// The wanted turn rate passed through the first-order filter of the angular acceleration
    /// ([`SimConfig::teb_alpha_filter_gain`]): α = α_last + gain · (α_wanted − α_last). The speed is
    /// left as it is, so a safety stop is never delayed.
    fn filter_turn(&self, target: Twist, dt_s: f64) -> Twist {
        let gain = self.cfg.teb_alpha_filter_gain;
        if gain >= 1.0 || self.cfg.controller != Controller::Teb {
            return target;
        }
        let w0 = self.twist.omega_radps;
        let wanted = (target.omega_radps - w0) / dt_s;
        let alpha = self.alpha_radps2 + gain * (wanted - self.alpha_radps2);
        Twist::new(target.v_mps, w0 + alpha * dt_s)
    }

    /// Refuses forward motion that would, within the braking distance, bring the footprint
    /// closer than the safety margin to a sensed obstacle while getting closer.
    fn safety(&mut self, target: Twist, t: f64) -> Twist {
        let fp = self.cfg.robot.footprint;
        let field = self.belief.field();
        let now = fp.clearance_m(field, self.pose);
        let v = target.v_mps.abs().max(self.twist.v_mps.abs());
        let horizon = v / self.cfg.robot.limits.acc_lim_x_mps2 + self.cfg.dt_s;
        let mut danger = false;
        for k in 1..=4 {
            let p = integrate_arc(self.pose, target, horizon * k as f64 / 4.0);
            let c = fp.clearance_m(field, p);
            if c < self.cfg.safety_margin_m && c < now {
                danger = true;
                break;
            }
        }
        if danger && target.v_mps != 0.0 {
            if !self.safety_active {
                self.recording.events.push(Event::SafetyStop { t_s: t });
            }
            self.safety_active = true;
            return Twist::new(0.0, target.omega_radps);
        }
        self.safety_active = false;
        target
    }
}

/// A rectangle's cells are listed one by one, so its area is checked before they are.
fn check_rect_area(u: &UnknownObstacle, map: &OccupancyGrid, limits: &Limits) -> Result<(), SimError> {
    if let Some([_, _, w, h]) = u.rect {
        let area = (w.max(0) as u64).saturating_mul(h.max(0) as u64);
        let area = usize::try_from(area).unwrap_or(usize::MAX);
        limits.check_count("cells in one unknown obstacle's rectangle", area, map.len(), "keep it within the map")?;
    }
    Ok(())
}

fn goal_cell(m: &Mission) -> Cell {
    m.current().map(|g| g.cell).unwrap_or_default()
}
