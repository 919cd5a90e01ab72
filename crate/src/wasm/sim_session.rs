//! [`SimSession`]: the robot simulation on the page ([`crate::sim::Simulation`]) with flat views
//! of its state history, band, maps and lidar for drawing.

use super::{cells_of, js_err, page_limits};
use crate::geom::Cell;
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// The robot simulation on the page ([`crate::sim`]): a scenario's mission run tick by tick, with
/// flat typed-array views of the state history, the current band, the true and sensed maps and the
/// lidar rays for drawing and plotting. Obstacles placed while it runs go straight into the
/// running simulation ([`crate::sim::Simulation::add_unknown_obstacle`]): the history up to now
/// stays as it was and nothing is replayed.
#[wasm_bindgen]
pub struct SimSession {
    setup: crate::sim::SimSetup,
    sim: crate::sim::Simulation,
}

/// A ROS map_server map (the YAML text and the bytes of the PGM image it names) as MovingAI
/// `.map` text and its cell size, `{text, resolutionM}`, for the planner's module to open
/// (`Session.fromMapText`, then `setResolution`). Unknown cells count as obstacles. The readers
/// live in this module, which the page loads on demand, so the planner's first-load module stays
/// within its size budget.
#[wasm_bindgen(js_name = rosMapAsText)]
pub fn ros_map_as_text(yaml: &str, pgm_bytes: &[u8]) -> Result<JsValue, JsError> {
    use crate::io::{movingai, pgm};
    let meta = pgm::parse_map_yaml(yaml).map_err(js_err)?;
    let ros = pgm::load_ros_map(&meta, pgm_bytes).map_err(js_err)?;
    page_limits().check_size(ros.grid.width() as u64, ros.grid.height() as u64).map_err(js_err)?;
    #[derive(Serialize)]
    #[serde(rename_all = "camelCase")]
    struct RosMapText {
        text: String,
        resolution_m: f64,
    }
    let out = RosMapText { text: movingai::write_map(&ros.grid), resolution_m: ros.frame.resolution_m };
    serde_wasm_bindgen::to_value(&out).map_err(js_err)
}

/// Obstacles placed now appear this long after the current time.
///
/// # Units
/// Seconds.
const APPEAR_AFTER_S: f64 = 1e-9;

/// The fastest moving obstacle the page places: the core's limit for every moving obstacle.
pub use crate::sim::world::MAX_OBSTACLE_SPEED_MPS;

/// Values per state in [`SimSession::states_from`]: t, x, y, θ, v, ω, V_L, V_R, clearance.
pub const SIM_STATE_STRIDE: usize = 9;

/// Values before the poses of each candidate in [`SimSession::candidates_at`]:
/// class id, cost, chosen, initial plan, pose count.
pub const CANDIDATE_HEADER: usize = 5;

/// The small per-frame summary of a run for the page's status line.
///
/// # Units
/// Seconds, metres, m/s and rad/s as the suffixes say.
#[derive(Clone, Debug, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct SimSummary {
    /// The core's outcome so far (status, goals, collisions, time, distance, clearance, replans).
    pub outcome: crate::sim::SimOutcome,
    /// True when the run is over and the robot at rest.
    pub finished: bool,
    /// Events recorded so far.
    pub events: usize,
    /// TEB optimisations and LM iterations so far.
    pub teb_optimisations: usize,
    /// LM iterations so far.
    pub teb_iterations: usize,
    /// TEB's min_obstacle_dist in use, m.
    pub min_obstacle_dist_m: f64,
    /// TEB's inflation_dist in use, m.
    pub inflation_dist_m: f64,
    /// Drive limits in use: forward and backward speed, m/s.
    pub max_vel_x_mps: f64,
    /// Largest backward speed, m/s.
    pub max_vel_x_backwards_mps: f64,
    /// Largest turn rate, rad/s.
    pub max_vel_theta_radps: f64,
    /// Largest wheel rim speed, m/s.
    pub max_wheel_speed_mps: f64,
    /// Largest linear acceleration, m/s².
    pub acc_lim_x_mps2: f64,
    /// Largest angular acceleration, rad/s².
    pub acc_lim_theta_radps2: f64,
    /// The local window handed to TEB, m.
    pub local_window_m: f64,
    /// Lidar range, m.
    pub sensor_range_m: f64,
    /// Time step of the run, s.
    pub dt_s: f64,
}

/// Merges `patch` into `base` object by object (other values replace).
fn merge_json(base: &mut serde_json::Value, patch: &serde_json::Value) {
    match (base, patch) {
        (serde_json::Value::Object(b), serde_json::Value::Object(p)) => {
            for (k, v) in p {
                merge_json(b.entry(k.clone()).or_insert(serde_json::Value::Null), v);
            }
        }
        (b, p) => *b = p.clone(),
    }
}

#[wasm_bindgen]
impl SimSession {
    /// Sets a run up from scenario JSON text. `map_text` is the text of the scenario's map file
    /// when the scenario names one (`"map": {"file": ...}`); `settings_json` (empty for none) is
    /// a partial [`crate::sim::SimConfig`] merged over the scenario's own settings.
    #[wasm_bindgen(js_name = fromScenarioJson)]
    pub fn from_scenario_json(
        text: &str,
        map_text: Option<String>,
        settings_json: &str,
    ) -> Result<SimSession, JsError> {
        let mut scenario = crate::io::scenario::parse_scenario(text).map_err(js_err)?;
        if let (crate::io::scenario::MapSource::File { .. }, Some(t)) = (&scenario.map, map_text) {
            scenario.resolve_map(t);
        }
        let mut setup = crate::sim::SimSetup::from_scenario(&scenario).map_err(js_err)?;
        if !settings_json.trim().is_empty() {
            let patch: serde_json::Value =
                serde_json::from_str(settings_json).map_err(|e| JsError::new(&format!("sim settings: {e}")))?;
            let mut base = serde_json::to_value(&setup.config).map_err(js_err)?;
            merge_json(&mut base, &patch);
            setup.config = serde_json::from_value(base).map_err(|e| JsError::new(&format!("sim settings: {e}")))?;
        }
        let sim = crate::sim::Simulation::new(&setup).map_err(js_err)?;
        Ok(SimSession { setup, sim })
    }

    /// The default settings of every stage ([`crate::sim::SimConfig::default`]) as JSON.
    #[wasm_bindgen(js_name = defaultSettingsJson)]
    pub fn default_settings_json() -> String {
        serde_json::to_string(&crate::sim::SimConfig::default()).unwrap_or_default()
    }

    /// The settings in use as JSON; `teb` is the effective TEB configuration (its limits,
    /// footprint and track width come from `robot`).
    #[wasm_bindgen(js_name = settingsJson)]
    pub fn settings_json(&self) -> String {
        let cfg = self.sim.config();
        let mut v = serde_json::to_value(cfg).unwrap_or_default();
        if let (Some(obj), Ok(teb)) = (v.as_object_mut(), serde_json::to_value(cfg.effective_teb())) {
            obj.insert("teb".into(), teb);
        }
        v.to_string()
    }

    /// Map width in cells.
    #[wasm_bindgen(getter)]
    pub fn width(&self) -> u32 {
        self.setup.map.width()
    }

    /// Map height in cells.
    #[wasm_bindgen(getter)]
    pub fn height(&self) -> u32 {
        self.setup.map.height()
    }

    /// The frame `[resolution_m, origin_x_m, origin_y_m, height_cells]` (world y points up, row 0
    /// is the top).
    pub fn frame(&self) -> Vec<f64> {
        let f = self.setup.frame;
        vec![f.resolution_m, f.origin.x, f.origin.y, f64::from(f.height_cells)]
    }

    /// Start and goal cells, flat `[sx, sy, g1x, g1y, ...]`.
    pub fn points(&self) -> Vec<i32> {
        let mut out = vec![self.setup.start.x, self.setup.start.y];
        for g in &self.setup.goals {
            out.extend([g.x, g.y]);
        }
        out
    }

    /// Simulated time, s.
    #[wasm_bindgen(getter, js_name = timeS)]
    pub fn time_s(&self) -> f64 {
        self.sim.time_s()
    }

    /// True when the run is over and the robot at rest.
    #[wasm_bindgen(getter)]
    pub fn finished(&self) -> bool {
        self.sim.is_finished()
    }

    /// Runs up to `n` ticks of `dt_s` seconds (fewer when the run ends); returns how many ran.
    /// More ticks than the step budget ([`crate::limits::Limits::max_sim_steps`]) in one call is an error.
    pub fn tick(&mut self, dt_s: f64, n: u32) -> Result<u32, JsError> {
        let budget = page_limits().max_sim_steps;
        if n as usize > budget {
            return Err(JsError::new(&format!(
                "{n} ticks in one call is more than the budget of {budget}; ask for fewer per call"
            )));
        }
        let mut ran = 0;
        while ran < n && !self.sim.is_finished() {
            self.sim.tick(dt_s).map_err(js_err)?;
            ran += 1;
        }
        Ok(ran)
    }

    /// Runs ticks of the configured step until the run is finished, `max_time_s` of simulated
    /// time has passed (then it stops with status "timeout") or the step budget
    /// ([`crate::limits::Limits::max_sim_steps`]) is spent (status "budget_exhausted"); returns the summary.
    #[wasm_bindgen(js_name = runToEnd)]
    pub fn run_to_end(&mut self, max_time_s: f64) -> Result<JsValue, JsError> {
        if !(max_time_s.is_finite() && max_time_s > 0.0) {
            return Err(JsError::new("the time limit must be a positive number of seconds"));
        }
        self.sim.run_to_end(max_time_s).map_err(js_err)?;
        self.summary()
    }

    /// Starts the run again from t = 0 (with every obstacle placed so far).
    pub fn reset(&mut self) -> Result<(), JsError> {
        self.sim = crate::sim::Simulation::new(&self.setup).map_err(js_err)?;
        Ok(())
    }

    /// Places an unknown static obstacle on cell `(x, y)` from now on: in the true world, not on
    /// the robot's map until its lidar senses it. Returns false when the cell is off the map or
    /// already blocked; errors when it would land on the robot.
    #[wasm_bindgen(js_name = addUnknownObstacle)]
    pub fn add_unknown_obstacle(&mut self, x: i32, y: i32) -> Result<bool, JsError> {
        Ok(self.add_unknown_cells(&[x, y])? > 0)
    }

    /// Places unknown static obstacles on the cells `[x, y, ...]` (one obstacle for all of them);
    /// returns how many were new. Cells off the map, already blocked or placed are skipped; a cell
    /// under the robot is an error (nothing is placed).
    #[wasm_bindgen(js_name = addUnknownCells)]
    pub fn add_unknown_cells(&mut self, cells: &[i32]) -> Result<u32, JsError> {
        cells_of(cells, "the cell list")?;
        let limits = page_limits();
        let hint = "restart the run with fewer obstacles";
        limits
            .check_count("unknown obstacles", self.setup.unknown.len() + 1, limits.max_obstacles, hint)
            .map_err(js_err)?;
        let f = self.setup.frame;
        let reach =
            self.sim.config().robot.footprint.bounding_radius_m() + f.resolution_m * std::f64::consts::FRAC_1_SQRT_2;
        let grid = self.sim.world().grid();
        let mut fresh: Vec<[i32; 2]> = Vec::new();
        for xy in cells.chunks_exact(2) {
            let c = Cell::new(xy[0], xy[1]);
            if !grid.in_bounds(c)
                || grid.is_blocked(c)
                || fresh.contains(&[c.x, c.y])
                || self.setup.unknown.iter().any(|u| u.cell_list().contains(&c))
            {
                continue;
            }
            if f.cell_center(c).distance(self.sim.pose().pos) <= reach {
                return Err(JsError::new(&format!(
                    "cell ({}, {}) is under the robot; place the obstacle further away",
                    c.x, c.y
                )));
            }
            fresh.push([c.x, c.y]);
        }
        if fresh.is_empty() {
            return Ok(0);
        }
        let n = fresh.len() as u32;
        let ob = crate::sim::world::UnknownObstacle {
            rect: None,
            cells: fresh,
            appear_s: self.sim.time_s() + APPEAR_AFTER_S,
        };
        self.sim.add_unknown_obstacle(&ob).map_err(js_err)?;
        // A restart from t = 0 keeps it, appearing at the same time.
        self.setup.unknown.push(ob);
        Ok(n)
    }

    /// Adds a moving disc obstacle at `(x_m, y_m)` (world metres) that starts moving now with
    /// velocity `(vx_mps, vy_mps)`. Before now it waits at its start point, which is part of the
    /// replayed world from t = 0 (the robot may have sensed it there).
    #[wasm_bindgen(js_name = addMovingObstacle)]
    pub fn add_moving_obstacle(
        &mut self,
        x_m: f64,
        y_m: f64,
        vx_mps: f64,
        vy_mps: f64,
        radius_m: f64,
    ) -> Result<(), JsError> {
        if ![x_m, y_m, vx_mps, vy_mps, radius_m].iter().all(|v| v.is_finite()) || radius_m <= 0.0 {
            return Err(JsError::new("a moving obstacle needs a finite position and velocity and a positive radius"));
        }
        let f = self.setup.frame;
        let extent_m = f.resolution_m * f64::from(self.setup.map.width().max(self.setup.map.height()));
        if radius_m > extent_m || vx_mps.hypot(vy_mps) > MAX_OBSTACLE_SPEED_MPS {
            return Err(JsError::new(&format!(
                "a moving obstacle of radius {radius_m} m at {} m/s is out of range; give a radius up to the map's {extent_m} m and a speed up to {MAX_OBSTACLE_SPEED_MPS} m/s",
                vx_mps.hypot(vy_mps)
            )));
        }
        let limits = page_limits();
        let hint = "restart the run with fewer obstacles";
        limits
            .check_count("moving obstacles", self.setup.moving.len() + 1, limits.max_obstacles, hint)
            .map_err(js_err)?;
        let p = crate::geom::Point::new(x_m, y_m);
        if p.distance(self.sim.pose().pos) <= radius_m + self.sim.config().robot.footprint.bounding_radius_m() {
            return Err(JsError::new("the moving obstacle would start on the robot; place it further away"));
        }
        let m = crate::sim::world::MovingObstacle {
            start_m: [x_m, y_m],
            velocity_mps: [vx_mps, vy_mps],
            radius_m,
            start_s: self.sim.time_s(),
            stop_s: None,
            appear_s: self.sim.time_s(),
        };
        self.sim.add_moving_obstacle(&m).map_err(js_err)?;
        self.setup.moving.push(m);
        Ok(())
    }

    /// Number of states recorded (one per tick).
    #[wasm_bindgen(getter, js_name = stateCount)]
    pub fn state_count(&self) -> usize {
        self.sim.recording().states.len()
    }

    /// The states from index `from` on, flat with [`SIM_STATE_STRIDE`] values each:
    /// `t_s, x_m, y_m, θ_rad, v_mps, ω_radps, V_L_mps, V_R_mps, clearance_m`.
    #[wasm_bindgen(js_name = statesFrom)]
    pub fn states_from(&self, from: usize) -> Vec<f64> {
        let states = &self.sim.recording().states;
        let mut out = Vec::with_capacity(states.len().saturating_sub(from) * SIM_STATE_STRIDE);
        for s in states.iter().skip(from) {
            out.extend([
                s.t_s,
                s.pose[0],
                s.pose[1],
                s.pose[2],
                s.v_mps,
                s.omega_radps,
                s.wheels_mps[0],
                s.wheels_mps[1],
                s.clearance_m,
            ]);
        }
        out
    }

    /// The TEB band behind the command of state `i` (the last state when `i` is past the end),
    /// flat `[x, y, θ, ...]`; empty for the preview tracker and while stopped.
    #[wasm_bindgen(js_name = bandAt)]
    pub fn band_at(&self, i: usize) -> Vec<f64> {
        let states = &self.sim.recording().states;
        let Some(s) = states.get(i).or(states.last()) else { return Vec::new() };
        s.band.iter().flatten().copied().collect()
    }

    /// The TEB's homotopy candidates behind the command of state `i` (the last state when `i` is
    /// past the end), flat: per candidate a header of [`CANDIDATE_HEADER`] values
    /// `class_id, cost, chosen (1/0), initial_plan (1/0), n` followed by its `n` poses
    /// `x, y, θ` (metres, radians). Empty without homotopy planning, for the preview tracker and
    /// while stopped. `cost` is the selection cost ([`crate::sim::control::CandidateRecord::cost`]).
    #[wasm_bindgen(js_name = candidatesAt)]
    pub fn candidates_at(&self, i: usize) -> Vec<f64> {
        let states = &self.sim.recording().states;
        let Some(s) = states.get(i).or(states.last()) else { return Vec::new() };
        let mut out = Vec::new();
        for c in &s.candidates {
            out.extend([
                c.class_id as f64,
                c.cost,
                f64::from(u8::from(c.chosen)),
                f64::from(u8::from(c.initial_plan)),
                c.poses.len() as f64,
            ]);
            out.extend(c.poses.iter().flatten());
        }
        out
    }

    /// The preview point of state `i` (`[]` for TEB), `[x, y]`.
    #[wasm_bindgen(js_name = previewAt)]
    pub fn preview_at(&self, i: usize) -> Vec<f64> {
        let states = &self.sim.recording().states;
        states.get(i).or(states.last()).and_then(|s| s.preview).map(|p| p.to_vec()).unwrap_or_default()
    }

    /// The current global path, flat `[x, y, ...]` in metres.
    pub fn path(&self) -> Vec<f64> {
        self.sim.path().map(|p| p.points.iter().flat_map(|q| [q.x, q.y]).collect()).unwrap_or_default()
    }

    /// The true map per cell, row-major: 0 free, 1 obstacle of the given map, 2 unknown obstacle
    /// present now, 3 unknown obstacle not yet appeared.
    #[wasm_bindgen(js_name = trueMap)]
    pub fn true_map(&self) -> Vec<u8> {
        let map = &self.setup.map;
        let world = self.sim.world().grid();
        let mut out: Vec<u8> = (0..map.len())
            .map(|i| u8::from(map.blocked()[i]) | (u8::from(!map.blocked()[i] && world.blocked()[i]) << 1))
            .collect();
        for u in &self.setup.unknown {
            for c in u.cell_list() {
                if map.in_bounds(c) && out[map.index(c)] == 0 {
                    out[map.index(c)] = 3;
                }
            }
        }
        out
    }

    /// The robot's own map per cell, row-major: 0 never seen, 1 seen free, 2 occupied by sensing
    /// (not in the given map), 3 obstacle of the given map.
    #[wasm_bindgen(js_name = beliefMap)]
    pub fn belief_map(&self) -> Vec<u8> {
        let b = self.sim.belief();
        let map = &self.setup.map;
        (0..map.len())
            .map(|i| {
                let c = map.cell_at(i);
                if map.blocked()[i] {
                    3
                } else if b.grid().is_blocked(c) {
                    2
                } else {
                    match b.seen(c) {
                        crate::sim::belief::Seen::Never => 0,
                        _ => 1,
                    }
                }
            })
            .collect()
    }

    /// One lidar scan of the true world from the current pose, without noise (for drawing):
    /// flat `[end_x, end_y, hit, ...]` per beam, metres (hit is 1 or 0).
    pub fn rays(&self) -> Vec<f64> {
        let cfg = crate::sim::sensor::SensorConfig { noise_std_m: 0.0, ..self.sim.config().sensor };
        let scan = crate::sim::sensor::scan(
            self.sim.world(),
            self.sim.pose(),
            &cfg,
            &mut crate::sim::sensor::SplitMix64::new(0),
        );
        let o = scan.origin;
        scan.beams
            .iter()
            .flat_map(|b| {
                [o.x + b.range_m * b.angle_rad.cos(), o.y + b.range_m * b.angle_rad.sin(), f64::from(u8::from(b.hit))]
            })
            .collect()
    }

    /// The moving obstacles now, flat `[x, y, radius, vx, vy, ...]` in metres and m/s.
    pub fn moving(&self) -> Vec<f64> {
        let t = self.sim.time_s();
        self.sim
            .world()
            .moving()
            .iter()
            .flat_map(|m| {
                let p = m.position(t);
                [p.x, p.y, m.radius_m, m.velocity_mps[0], m.velocity_mps[1]]
            })
            .collect()
    }

    /// The footprint's discs `[offset_along_heading, radius, ...]`, metres.
    pub fn footprint(&self) -> Vec<f64> {
        let (discs, n) = self.sim.config().robot.footprint.discs();
        discs[..n].iter().flat_map(|&(o, r)| [o, r]).collect()
    }

    /// The events so far as JSON (the core's [`crate::sim::record::Event`] list).
    #[wasm_bindgen(js_name = eventsJson)]
    pub fn events_json(&self) -> String {
        serde_json::to_string(&self.sim.recording().events).unwrap_or_default()
    }

    /// The summary of the run so far ([`SimSummary`]).
    pub fn summary(&self) -> Result<JsValue, JsError> {
        let cfg = self.sim.config();
        let teb = cfg.effective_teb();
        let l = &cfg.robot.limits;
        let (opt, it) = self.sim.teb_counts();
        let s = SimSummary {
            outcome: self.sim.outcome(),
            finished: self.sim.is_finished(),
            events: self.sim.recording().events.len(),
            teb_optimisations: opt,
            teb_iterations: it,
            min_obstacle_dist_m: teb.min_obstacle_dist,
            inflation_dist_m: teb.inflation_dist,
            max_vel_x_mps: l.max_vel_x_mps,
            max_vel_x_backwards_mps: l.max_vel_x_backwards_mps,
            max_vel_theta_radps: l.max_vel_theta_radps,
            max_wheel_speed_mps: l.max_wheel_speed_mps,
            acc_lim_x_mps2: l.acc_lim_x_mps2,
            acc_lim_theta_radps2: l.acc_lim_theta_radps2,
            local_window_m: cfg.local_window_m,
            sensor_range_m: cfg.sensor.range_m,
            dt_s: cfg.dt_s,
        };
        serde_wasm_bindgen::to_value(&s).map_err(js_err)
    }
}
