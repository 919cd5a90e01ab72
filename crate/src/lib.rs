//! amrplan: risk-aware path planning for mobile robots on grid maps.
//!
//! The method of "Autonomous mobile robot path planning based on enhanced A* algorithm integrating
//! with time elastic band": a risk map with an inner zone (never entered) and an outer zone
//! (entered at a cost k(m)) around obstacles, A* with f = g + h + k, Jump Point Search and
//! redundant-point removal, cubic B-spline smoothing, and a Timed Elastic Band local optimiser
//! driving a simulated differential-drive robot.
//!
//! # Modules, in pipeline order
//! A module depends only on modules above it (`tests/architecture.rs` checks it).
//!
//! | module | what it does |
//! |---|---|
//! | [`geom`] | cells, points, vectors, poses: the vocabulary |
//! | [`grid`] | the occupancy grid, its world frame, neighbour rules, painting |
//! | [`limits`] | how big any input may be |
//! | [`io`] | MovingAI `.map`/`.scen`, ROS PGM + YAML, scenario JSON, share links |
//! | [`distance`] | the exact Euclidean distance transform and clearance field |
//! | [`risk`] | the inner and outer risk zones and k(m) (section 2.2) |
//! | [`search`] | Dijkstra, A\* with f = g + h + k, JPS (sections 2.1, 2.3) |
//! | [`clearance`] | exact distance from points and segments to the obstacles, fast far away |
//! | [`prune`] | redundant-point removal (Fig. 4), refinement, corner pulling, keeping k |
//! | [`spline`] | cubic B-spline smoothing (section 2.4, Fig. 5) |
//! | [`optim`] | Levenberg–Marquardt on banded least squares |
//! | [`teb`] | the Timed Elastic Band (section 2.5, Eq. 7–10) |
//! | [`robot`] | differential drive: wheel speeds ⇄ (v, ω) (Eq. 6), footprint |
//! | [`metrics`] | the Table 1 measures and more |
//! | [`mod@plan`] | the one pipeline: [`PlannerConfig`] → [`plan()`] / [`Planner`] → every stage |
//! | [`present`] | what the page shows besides paths (risk curve, g along a path, zone colours) |
//! | [`sim`] | the robot loop: sense, plan locally, act, replan; multi-goal missions |
//! | [`error`] | the crate-wide [`Error`] for the CLI and the page |
//! | `threads` | two halves of long work side by side on native builds, in turn in the browser |
//! | `wasm` | the JavaScript boundary (wasm32 only) |
//!
//! # From a map drawn as text to a timed trajectory
//! ```
//! use amrplan::{Cell, GridFrame, OccupancyGrid, PlannerConfig, TebOutcome, plan};
//! let grid = OccupancyGrid::from_picture("
//!     ....................
//!     ....................
//!     ........###.........
//!     ........###.........
//!     ........###.........
//!     ....................
//!     ....................
//! ").unwrap();
//! let frame = GridFrame::new(0.1, grid.height()); // 10 cm cells
//! let mut cfg = PlannerConfig::default();
//! cfg.teb.min_obstacle_dist = 0.15; // teb_local_planner's 0.5 m would fill this 2 m map
//! let p = plan(&grid, frame, Cell::new(0, 3), &[Cell::new(19, 3)], &cfg).unwrap();
//! let leg = &p.legs[0];
//! assert!(leg.pruned.points.len() < leg.search.path.cells.len()); // redundant points removed
//! let TebOutcome::Ran(teb) = &leg.teb else { panic!("no trajectory: {:?}", leg.teb) };
//! assert!(teb.trajectory.duration_s() > 0.0);
//! let report = p.report(&amrplan::risk::CostMap::uniform(&grid), frame);
//! assert_eq!(report.stages.len(), 4); // search, pruned, spline, TEB
//! ```

#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

pub mod clearance;
pub mod distance;
pub mod error;
pub mod geom;
pub mod grid;
pub mod io;
pub mod limits;
pub mod metrics;
pub mod optim;
pub mod plan;
pub mod present;
pub mod prune;
pub mod risk;
pub mod robot;
pub mod search;
pub mod sim;
pub mod spline;
pub mod teb;
mod threads;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

/// The README's code blocks, compiled and run as doc tests so that the README stays true.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeDoctests;

pub use error::Error;
pub use geom::{Cell, Point, Pose, Vec2};
pub use grid::{GridFrame, OccupancyGrid};
pub use plan::{Leg, Plan, PlanError, PlanOptions, Planner, PlannerConfig, TebOutcome, plan};
pub use risk::{CostMap, RiskConfig};
pub use search::{Algorithm, SearchConfig};
pub use sim::{SimConfig, SimSetup, Simulation};
pub use teb::{TebConfig, Trajectory};
