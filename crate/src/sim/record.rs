//! The recording of a run: every state of the robot (pose, v, ω, wheel speeds, band, the cells
//! sensing changed), every global plan and every event, for the page to replay and plot. The
//! recording is plain data; serialised with `serde_json` (round-trip floats) the same run gives
//! the same bytes.

use crate::geom::{Cell, Point, Pose};
use serde::{Deserialize, Serialize};

/// The state after one tick.
///
/// # Units
/// Seconds, metres, radians, m/s and rad/s as the suffixes say.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateRecord {
    /// Simulated time at the end of the tick, s.
    pub t_s: f64,
    /// Pose `[x, y, θ]` (m, m, rad).
    pub pose: [f64; 3],
    /// Linear velocity executed during the tick, m/s.
    pub v_mps: f64,
    /// Angular velocity executed during the tick, rad/s.
    pub omega_radps: f64,
    /// Wheel rim speeds `[V_L, V_R]` (Eq. 6), m/s.
    pub wheels_mps: [f64; 2],
    /// The TEB band this tick's command came from, `[x, y, θ]` per pose (empty for the preview
    /// controller and while stopped).
    pub band: Vec<[f64; 3]>,
    /// The preview point the preview controller steered to (`None` for TEB).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preview: Option<[f64; 2]>,
    /// Cells this tick's scan marked occupied, `[x, y]`.
    pub sensed: Vec<[i32; 2]>,
    /// Cells this tick's scan cleared again, `[x, y]`.
    pub cleared: Vec<[i32; 2]>,
    /// True clearance of the footprint from the world's obstacles (moving ones included), m.
    pub clearance_m: f64,
    /// Distance from the robot to the current global path, m.
    pub tracking_error_m: f64,
    /// 0-based index of the goal being driven to.
    pub goal: usize,
    /// The TEB's homotopy candidates this tick, the chosen one flagged (empty without homotopy
    /// planning, for the preview controller and while stopped).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub candidates: Vec<super::control::CandidateRecord>,
}

/// Why the global path was planned again.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReplanReason {
    /// First plan towards a goal.
    NewGoal,
    /// Newly sensed cells block the part of the path ahead.
    Blocked,
    /// The robot is further from the path than allowed.
    Deviation,
    /// The local planner failed or the robot was stopped.
    Recovery,
    /// A retry while waiting for a path to open.
    Retry,
}

/// Something that happened during the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Event {
    /// A global plan was made.
    Replanned {
        /// Time, s.
        t_s: f64,
        /// Why.
        reason: ReplanReason,
        /// Index into [`Recording::plans`].
        plan: usize,
    },
    /// No global path exists now; the robot stops and waits for one to open.
    NoPath {
        /// Time, s.
        t_s: f64,
        /// The search's message.
        message: String,
    },
    /// A goal was reached.
    GoalReached {
        /// Time, s.
        t_s: f64,
        /// 0-based goal index.
        goal: usize,
    },
    /// The goal stayed unreachable beyond the patience; the mission stops.
    GoalUnreachable {
        /// Time, s.
        t_s: f64,
        /// 0-based goal index.
        goal: usize,
        /// The search's message.
        message: String,
    },
    /// The robot made no progress towards its goal for the stall timeout; the mission stops.
    Stuck {
        /// Time, s.
        t_s: f64,
        /// 0-based goal index.
        goal: usize,
        /// What is known of why.
        message: String,
    },
    /// The footprint started to overlap a true obstacle.
    Collision {
        /// Time, s.
        t_s: f64,
        /// Position, m.
        at: [f64; 2],
    },
    /// The safety check stopped a command that would run into a sensed obstacle.
    SafetyStop {
        /// Time, s.
        t_s: f64,
    },
    /// The TEB optimisation failed (the robot brakes this tick and replans).
    LocalPlannerError {
        /// Time, s.
        t_s: f64,
        /// The error message.
        message: String,
    },
    /// Unknown obstacles appeared in the true world.
    ObstacleAppeared {
        /// Time, s.
        t_s: f64,
        /// The cells, `[x, y]`.
        cells: Vec<[i32; 2]>,
    },
    /// A moving obstacle came into existence (its `appear_s` came, or it was added now).
    MovingObstacleAppeared {
        /// Time, s.
        t_s: f64,
        /// Index into the world's moving obstacles.
        index: usize,
    },
    /// Every goal was reached.
    MissionComplete {
        /// Time, s.
        t_s: f64,
    },
}

/// One global plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanRecord {
    /// Time, s.
    pub t_s: f64,
    /// 0-based goal index.
    pub goal: usize,
    /// The path, `[x, y]` in metres.
    pub path: Vec<[f64; 2]>,
}

/// Everything that happened in a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Recording {
    /// The seed of the sensor noise.
    pub seed: u64,
    /// The initial pose `[x, y, θ]`.
    pub start: [f64; 3],
    /// One entry per tick.
    pub states: Vec<StateRecord>,
    /// Every global plan.
    pub plans: Vec<PlanRecord>,
    /// Every event, in time order.
    pub events: Vec<Event>,
}

pub(crate) fn pose3(p: Pose) -> [f64; 3] {
    [p.pos.x, p.pos.y, p.theta_rad]
}

pub(crate) fn xy(p: Point) -> [f64; 2] {
    [p.x, p.y]
}

pub(crate) fn cells(c: &[Cell]) -> Vec<[i32; 2]> {
    c.iter().map(|c| [c.x, c.y]).collect()
}
