//! Scenario tests of the robot loop: the paper's Fig. 11 with both controllers, the unreachable
//! goal, the other scenarios of `maps/`, determinism, and the degenerate ladder.
//!
//! Collisions and clearance are checked twice: by the simulation's own report, and here, from the
//! recorded poses, by brute force over every blocked cell of the true world (map + unknown
//! obstacles) and the moving discs — an oracle that shares no code with the simulation.
// Native-only: these tests use proptest and the file system; the browser runs tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use amrplan::geom::{Cell, Point};
use amrplan::grid::{GridFrame, OccupancyGrid};
use amrplan::io::scenario::{MapSource, Scenario, parse_scenario};
use amrplan::robot::Footprint;
use amrplan::sim::control::CandidateRecord;
use amrplan::sim::control::Controller;
use amrplan::sim::record::{Event, Recording};
use amrplan::sim::smoothness::smoothness;
use amrplan::sim::world::{MovingObstacle, UnknownObstacle};
use amrplan::sim::{SimError, SimOutcome, SimSetup, Simulation};

fn load(name: &str) -> Scenario {
    let path = format!("{}/maps/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let mut s = parse_scenario(&text).unwrap();
    if let MapSource::File { file } = &s.map {
        let map = std::fs::read_to_string(format!("{}/maps/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap();
        s.resolve_map(map);
    }
    s
}

fn setup(name: &str, c: Controller) -> SimSetup {
    let mut s = SimSetup::from_scenario(&load(name)).unwrap();
    s.config.controller = c;
    s
}

fn run(setup: &SimSetup) -> (SimOutcome, Recording) {
    let mut sim = Simulation::new(setup).unwrap();
    let out = sim.run_to_end(300.0).unwrap();
    (out, sim.take_recording())
}

/// Smallest distance from the footprint, over every recorded pose, to the true obstacles, by
/// brute force: every blocked cell of map ∪ unknown obstacles (those present at that time) and
/// every moving disc.
fn oracle_min_clearance(setup: &SimSetup, rec: &Recording) -> f64 {
    let f = setup.frame;
    let mut blocked: Vec<(Point, f64)> = Vec::new(); // cell centre, appear time
    for i in 0..setup.map.len() {
        let c = setup.map.cell_at(i);
        if setup.map.is_blocked(c) {
            blocked.push((f.cell_center(c), f64::NEG_INFINITY));
        }
    }
    for u in &setup.unknown {
        for c in u.cell_list() {
            if setup.map.in_bounds(c) {
                blocked.push((f.cell_center(c), u.appear_s));
            }
        }
    }
    let half = 0.5 * f.resolution_m;
    let (discs, n) = setup.config.robot.footprint.discs();
    let mut best = f64::INFINITY;
    for s in &rec.states {
        let [x, y, th] = s.pose;
        for &(o, r) in &discs[..n] {
            let p = Point::new(x + o * th.cos(), y + o * th.sin());
            for &(c, t0) in &blocked {
                if t0 <= s.t_s {
                    let dx = ((p.x - c.x).abs() - half).max(0.0);
                    let dy = ((p.y - c.y).abs() - half).max(0.0);
                    best = best.min(dx.hypot(dy) - r);
                }
            }
            for m in setup.moving.iter().filter(|m| m.appear_s <= s.t_s) {
                best = best.min(moving_at(m, s.t_s).distance(p) - m.radius_m - r);
            }
        }
    }
    best
}

fn moving_at(m: &MovingObstacle, t: f64) -> Point {
    let end = m.stop_s.unwrap_or(f64::INFINITY);
    let dt = (t.min(end) - m.start_s).max(0.0);
    Point::new(m.start_m[0] + m.velocity_mps[0] * dt, m.start_m[1] + m.velocity_mps[1] * dt)
}

/// Every recorded command obeys Eq. 6 and the drive's limits, and consecutive commands its
/// acceleration limits; consecutive poses follow the arc of the command.
fn check_drive(setup: &SimSetup, rec: &Recording) {
    let r = &setup.config.robot;
    let l = &r.limits;
    let dt = setup.config.dt_s;
    let (mut v0, mut w0) = (0.0, 0.0);
    let mut prev = rec.start;
    for st in &rec.states {
        let [vl, vr] = st.wheels_mps;
        assert!(((vl + vr) / 2.0 - st.v_mps).abs() < 1e-9);
        assert!(((vr - vl) / r.track_width_m - st.omega_radps).abs() < 1e-9);
        assert!(st.v_mps <= l.max_vel_x_mps + 1e-9 && -st.v_mps <= l.max_vel_x_backwards_mps + 1e-9);
        assert!(st.omega_radps.abs() <= l.max_vel_theta_radps + 1e-9);
        assert!(vl.abs().max(vr.abs()) <= l.max_wheel_speed_mps + 1e-9);
        assert!((st.v_mps - v0).abs() <= l.acc_lim_x_mps2 * dt + 1e-9, "t {}", st.t_s);
        assert!((st.omega_radps - w0).abs() <= l.acc_lim_theta_radps2 * dt + 1e-9, "t {}", st.t_s);
        // closed-form arc: chord length 2 (v/ω) sin(ωdt/2), or v·dt on a straight line
        let chord = (st.pose[0] - prev[0]).hypot(st.pose[1] - prev[1]);
        let expect = if st.omega_radps.abs() < 1e-12 {
            st.v_mps.abs() * dt
        } else {
            (2.0 * st.v_mps / st.omega_radps * (0.5 * st.omega_radps * dt).sin()).abs()
        };
        assert!((chord - expect).abs() < 1e-9, "t {}: chord {chord} vs {expect}", st.t_s);
        (v0, w0, prev) = (st.v_mps, st.omega_radps, st.pose);
    }
}

#[test]
fn scenario_settings_are_read_and_refused_clearly() {
    let mut sc = load("fig11-indoor.json");
    let s = SimSetup::from_scenario(&sc).unwrap();
    assert_eq!(s.unknown.len(), 4);
    assert_eq!(s.config.planner.risk.inner_width.value, 0.4);
    assert_eq!(s.config.teb.min_obstacle_dist, 0.1);
    assert_eq!(s.config.sensor.rays, 360);
    sc.extra.insert("sim".into(), serde_json::json!({"sensor": {"rays": "many"}}));
    let err = SimSetup::from_scenario(&sc).unwrap_err();
    assert!(err.to_string().contains("\"sim\""), "{err}");
    sc.extra.remove("sim");
    sc.start = None;
    assert_eq!(SimSetup::from_scenario(&sc), Err(SimError::NoStart));
}

fn goals_in_order(rec: &Recording) -> Vec<usize> {
    rec.events.iter().filter_map(|e| if let Event::GoalReached { goal, .. } = e { Some(*goal) } else { None }).collect()
}

#[test]
fn fig11_both_controllers_reach_g1_then_g2_without_collision() {
    let mut rows = Vec::new();
    for c in [Controller::Teb, Controller::Preview] {
        let s = setup("fig11-indoor.json", c);
        let d_min = s.config.teb.min_obstacle_dist;
        let (out, rec) = run(&s);
        assert_eq!(out.status, "completed", "{c:?}: {out:?}");
        assert_eq!(goals_in_order(&rec), vec![0, 1], "{c:?}: G1 then G2");
        assert_eq!(out.collisions, 0, "{c:?}");
        let oracle = oracle_min_clearance(&s, &rec);
        assert!(oracle >= d_min - 0.02, "{c:?}: true clearance {oracle} < {d_min} − 2 cm");
        assert!(out.min_clearance_m >= d_min - 0.02, "{c:?}: reported {}", out.min_clearance_m);
        // the report's minimum includes mid-tick poses, so it can only be smaller than the oracle's
        assert!(out.min_clearance_m <= oracle + 1e-9, "{c:?}: {} vs {oracle}", out.min_clearance_m);
        // the four obstacles were unknown: the robot had to sense them and replan around them
        assert!(rec.states.iter().any(|st| !st.sensed.is_empty()), "{c:?}: nothing sensed");
        assert!(out.replans >= 1, "{c:?}: the sensed obstacles block the first plan");
        check_drive(&s, &rec);
        if c == Controller::Teb {
            assert!(rec.states.iter().filter(|st| !st.band.is_empty()).count() > rec.states.len() / 2);
        }
        // the robot ends at G2
        let g2 = s.frame.cell_center(s.goals[1]);
        let last = rec.states.last().unwrap().pose;
        assert!(Point::new(last[0], last[1]).distance(g2) <= s.config.goal_tolerance_m + 0.05);
        rows.push(out);
    }
    println!("\nFig. 11 (maps/fig11-indoor.json), both controllers:");
    println!("| controller | time (s) | path length (m) | min clearance (m) | mean tracking error (m) | replans |");
    println!("|---|---|---|---|---|---|");
    for o in &rows {
        println!(
            "| {} | {:.1} | {:.2} | {:.3} | {:.3} | {} |",
            o.controller, o.time_s, o.distance_m, o.min_clearance_m, o.mean_tracking_error_m, o.replans
        );
    }
}

#[test]
fn unreachable_goal_stops_safely_with_a_clear_status() {
    for c in [Controller::Teb, Controller::Preview] {
        let s = setup("unreachable.json", c);
        let (out, rec) = run(&s);
        assert_eq!(out.status, "goal_unreachable", "{c:?}: {out:?}");
        assert!(out.message.contains("unreachable"), "{}", out.message);
        assert_eq!(out.goals_reached, 0);
        assert_eq!(out.collisions, 0);
        assert!(oracle_min_clearance(&s, &rec) > 0.0);
        let last = rec.states.last().unwrap();
        assert_eq!((last.v_mps, last.omega_radps), (0.0, 0.0), "at rest at the end");
        assert!(rec.events.iter().any(|e| matches!(e, Event::GoalUnreachable { goal: 0, .. })));
    }
}

#[test]
fn other_scenarios_complete_without_collision() {
    for name in ["fig8-appearing.json", "moving-obstacle.json", "dead-end.json"] {
        for c in [Controller::Teb, Controller::Preview] {
            let s = setup(name, c);
            let (out, rec) = run(&s);
            assert_eq!(out.status, "completed", "{name} {c:?}: {out:?}");
            assert_eq!(out.collisions, 0, "{name} {c:?}");
            let oracle = oracle_min_clearance(&s, &rec);
            assert!(oracle > 0.0, "{name} {c:?}");
            if name == "moving-obstacle.json" {
                // both controllers predict the disc at constant velocity (TEB over the band's time
                // stamps, the preview tracker over its roll-outs) and keep min_obstacle_dist
                let d_min = s.config.teb.min_obstacle_dist;
                println!("{name} {c:?}: true clearance {oracle:.3} m, reported {:.3} m", out.min_clearance_m);
                assert!(oracle >= d_min, "{name} {c:?}: true clearance {oracle} < {d_min}");
                assert!(out.min_clearance_m >= d_min, "{name} {c:?}: reported {}", out.min_clearance_m);
            }
            if name == "dead-end.json" {
                assert!(out.replans >= 1, "{name} {c:?}: the dead end forces a replan");
            }
            if name == "fig8-appearing.json" {
                let appeared = rec.events.iter().filter(|e| matches!(e, Event::ObstacleAppeared { .. })).count();
                assert_eq!(appeared, 2, "{name}: both boxes appear");
            }
        }
    }
}

/// Smoothing the pulled path, the global path runs along the inner zones' edges; TEB, which keeps
/// its own distance from obstacles, still completes every scenario without touching one, and its
/// first plan is no longer than over the cell-centre path.
#[test]
fn teb_follows_pulled_paths_without_collision() {
    for name in ["fig11-indoor.json", "fig8-appearing.json", "moving-obstacle.json", "dead-end.json"] {
        let mut s = setup(name, Controller::Teb);
        s.config.planner.spline.over_pulled_path = true;
        let (out, rec) = run(&s);
        assert_eq!(out.status, "completed", "{name}: {out:?}");
        assert_eq!(out.collisions, 0, "{name}");
        assert!(oracle_min_clearance(&s, &rec) > 0.0, "{name}");
        let first_plan = |rec: &Recording| -> f64 {
            rec.plans[0].path.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum()
        };
        s.config.planner.spline.over_pulled_path = false;
        let (_, centre) = run(&s);
        assert!(
            first_plan(&rec) <= first_plan(&centre) + 1e-9,
            "{name}: pulled first plan {} m vs {} m",
            first_plan(&rec),
            first_plan(&centre)
        );
    }
}

#[test]
fn same_seed_same_recording_bit_for_bit() {
    let mut s = setup("fig8-appearing.json", Controller::Teb);
    s.config.sensor.noise_std_m = 0.01;
    s.config.seed = 42;
    let (o1, r1) = run(&s);
    let (o2, r2) = run(&s);
    assert_eq!(o1, o2);
    assert_eq!(r1, r2);
    assert_eq!(serde_json::to_string(&r1).unwrap(), serde_json::to_string(&r2).unwrap());
    // the recording survives a JSON round trip exactly (floats round-trip)
    let back: Recording = serde_json::from_str(&serde_json::to_string(&r1).unwrap()).unwrap();
    assert_eq!(back, r1);
    // and the seed matters: other noise, another run
    s.config.seed = 43;
    let (_, r3) = run(&s);
    assert_ne!(r1.states, r3.states);
}

fn tiny(pic: &str, start: Cell, goals: Vec<Cell>) -> SimSetup {
    let map = OccupancyGrid::from_picture(pic).unwrap();
    let mut config = amrplan::sim::SimConfig::default();
    config.robot.footprint = Footprint::Circle { radius_m: 0.1 };
    config.planner.risk = amrplan::risk::RiskConfig::NONE;
    config.unreachable_patience_s = 0.5;
    SimSetup { frame: GridFrame::new(0.1, map.height()), map, start, goals, unknown: vec![], moving: vec![], config }
}

#[test]
fn degenerate_ladder() {
    // start == goal, and a 1×1 map: reached at once, nothing driven
    let s = tiny(".", Cell::new(0, 0), vec![Cell::new(0, 0)]);
    let (out, _) = run(&s);
    assert_eq!((out.status.as_str(), out.goals_reached, out.distance_m), ("completed", 1, 0.0));
    // blocked start
    let s = tiny("#..\n...\n", Cell::new(0, 0), vec![Cell::new(2, 1)]);
    assert!(matches!(Simulation::new(&s), Err(SimError::StartInCollision { .. })));
    // no goal, goal off the map
    let s = tiny("...\n...\n", Cell::new(0, 0), vec![]);
    assert!(matches!(Simulation::new(&s), Err(SimError::NoGoals)));
    let s = tiny("...\n...\n", Cell::new(0, 0), vec![Cell::new(9, 9)]);
    assert!(matches!(Simulation::new(&s), Err(SimError::Outside { .. })));
    // no path: the goal is walled in on the known map
    let s = tiny("....#.\n....#.\n....#.\n", Cell::new(0, 1), vec![Cell::new(5, 1)]);
    let (out, _) = run(&s);
    assert_eq!(out.status, "goal_unreachable");
    assert_eq!((out.collisions, out.distance_m), (0, 0.0));
    // a two-cell route (the shortest non-trivial path) is driven
    let s = tiny("......\n......\n......\n", Cell::new(1, 1), vec![Cell::new(3, 1)]);
    let (out, _) = run(&s);
    assert_eq!(out.status, "completed", "{out:?}");
    assert!(out.distance_m >= 0.1 && out.distance_m < 0.4, "{}", out.distance_m);
    // invalid steps and settings
    let mut sim = Simulation::new(&s).unwrap();
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(sim.tick(dt), Err(SimError::BadStep(_))));
    }
    let mut bad = s.clone();
    bad.config.sensor.range_m = f64::NAN;
    assert!(Simulation::new(&bad).is_err());
    bad = s.clone();
    bad.config.robot.limits.max_vel_x_mps = -1.0;
    assert!(Simulation::new(&bad).is_err());
    bad = s.clone();
    bad.config.local_window_m = 0.0;
    assert!(matches!(Simulation::new(&bad), Err(SimError::Config { .. })));
}

/// The page places obstacles while the robot drives: adding a box and a moving disc at t = 10 s
/// through the live calls gives the same run, bit for bit, as a scenario that lists them with
/// `appear_s` = 10 s — and the additions do change the run.
#[test]
fn obstacles_added_mid_run_equal_a_scenario_where_they_appear_then() {
    for c in [Controller::Teb, Controller::Preview] {
        let base = setup("fig8-appearing.json", c);
        let boxed = UnknownObstacle { rect: Some([140, 22, 6, 12]), cells: vec![[150, 30]], appear_s: 10.0 };
        let disc = MovingObstacle {
            start_m: [5.2, 2.7],
            velocity_mps: [0.0, -0.1],
            radius_m: 0.2,
            start_s: 10.0,
            stop_s: Some(20.0),
            appear_s: 10.0,
        };
        let mut listed = base.clone();
        listed.unknown.push(boxed.clone());
        listed.moving.push(disc);
        let (want_out, want_rec) = run(&listed);

        let mut sim = Simulation::new(&base).unwrap();
        while sim.time_s() < 10.0 {
            sim.tick(base.config.dt_s).unwrap();
        }
        sim.add_unknown_obstacle(&boxed).unwrap();
        sim.add_moving_obstacle(&disc).unwrap();
        let out = sim.run_to_end(300.0).unwrap();
        let rec = sim.take_recording();
        assert_eq!(out, want_out, "{c:?}");
        assert_eq!(rec, want_rec, "{c:?}");

        assert_eq!(out.status, "completed", "{c:?}: {out:?}");
        assert_eq!(out.collisions, 0, "{c:?}");
        assert!(oracle_min_clearance(&listed, &rec) > 0.0, "{c:?}");
        let (_, plain) = run(&base);
        assert_ne!(plain.states, rec.states, "{c:?}: the added obstacles change the run");
        let t_box = rec.events.iter().find_map(|e| match e {
            Event::ObstacleAppeared { t_s, cells } if cells.contains(&[150, 30]) => Some(*t_s),
            _ => None,
        });
        assert!(t_box.is_some_and(|t| (10.0..10.0 + base.config.dt_s).contains(&t)), "{c:?}: {t_box:?}");
        assert!(rec.events.iter().any(|e| matches!(e, Event::MovingObstacleAppeared { index: 0, .. })));
    }
}

#[test]
fn obstacles_added_on_the_robot_or_with_bad_times_are_refused() {
    let base = setup("fig8-appearing.json", Controller::Teb);
    let mut sim = Simulation::new(&base).unwrap();
    let here = base.start;
    let on_robot = UnknownObstacle { cells: vec![[here.x, here.y]], ..Default::default() };
    assert!(matches!(sim.add_unknown_obstacle(&on_robot), Err(SimError::ObstacleOnRobot { .. })));
    // later, when the robot has left, the same cell may be scheduled (it is not checked then)
    let later = UnknownObstacle { appear_s: 50.0, ..on_robot.clone() };
    assert!(sim.add_unknown_obstacle(&later).is_ok());
    let bad = UnknownObstacle { appear_s: f64::NAN, ..Default::default() };
    assert!(matches!(sim.add_unknown_obstacle(&bad), Err(SimError::World(_))));
    let p = base.frame.cell_center(here);
    let disc = MovingObstacle { start_m: [p.x + 0.3, p.y], ..Default::default() };
    assert!(matches!(sim.add_moving_obstacle(&disc), Err(SimError::ObstacleOnRobot { .. })));
    let nan = MovingObstacle { start_m: [f64::NAN, 0.0], ..Default::default() };
    assert!(matches!(sim.add_moving_obstacle(&nan), Err(SimError::World(_))));
    // nothing refused was recorded or counted
    assert_eq!(sim.world().moving().len(), 0);
    assert!(sim.recording().events.iter().all(|e| !matches!(e, Event::ObstacleAppeared { .. })));
}

/// `SimError::Planner` carries the planner's own error, so callers match the stage and variant.
#[test]
fn planner_errors_keep_their_stage_and_variant() {
    let mut s = tiny("...\n...\n", Cell::new(0, 0), vec![Cell::new(2, 1)]);
    s.config.planner.risk.weight = f64::NAN;
    match Simulation::new(&s) {
        Err(SimError::Planner(e)) => {
            assert!(matches!(e, amrplan::PlanError::Risk(amrplan::risk::RiskError::Weight(_))), "{e:?}")
        }
        other => panic!("expected a planner error, got {other:?}"),
    }
    // a goal walled off on the known map: the recorded reason is the search's Unreachable message
    let s = tiny("....#.\n....#.\n....#.\n", Cell::new(0, 1), vec![Cell::new(5, 1)]);
    let (out, rec) = run(&s);
    assert_eq!(out.status, "goal_unreachable");
    let unreachable =
        amrplan::search::SearchError::Unreachable { start: Cell::new(0, 1), goal: Cell::new(5, 1), explored: 0 };
    let prefix = unreachable.to_string();
    let prefix = &prefix[..prefix.find(':').unwrap()];
    assert!(
        rec.events.iter().any(|e| matches!(e, Event::NoPath { message, .. } if message.starts_with(prefix))),
        "{:?}",
        rec.events
    );
}

/// The paper's Fig. 11 as drawn (maps/fig11-paper.json): boxes along the hall's right wall, door 1
/// and a right turn, four obstacles the map does not know in the room's centre, a narrow corridor
/// to G1, then door 2 into the small room to G2. Both controllers reach G1 then G2 without
/// touching anything (the oracle checks every recorded pose against the true world).
#[test]
fn fig11_paper_both_controllers_reach_g1_then_g2_without_collision() {
    for c in [Controller::Teb, Controller::Preview] {
        let s = setup("fig11-paper.json", c);
        assert_eq!(s.unknown.len(), 4);
        let (out, rec) = run(&s);
        assert_eq!(out.status, "completed", "{c:?}: {out:?}");
        assert_eq!(goals_in_order(&rec), vec![0, 1], "{c:?}: G1 then G2");
        assert_eq!(out.collisions, 0, "{c:?}");
        let oracle = oracle_min_clearance(&s, &rec);
        assert!(oracle > 0.0, "{c:?}: true clearance {oracle}");
        assert!(out.min_clearance_m <= oracle + 1e-9, "{c:?}");
        assert!(out.replans >= 1, "{c:?}: the four sensed obstacles block the first plan");
        check_drive(&s, &rec);
        println!(
            "fig11-paper {}: {:.1} s, {:.2} m, min clearance {:.3} m, {} replans",
            out.controller, out.time_s, out.distance_m, out.min_clearance_m, out.replans
        );
    }
}

/// Every scenario of `maps/` (every `.json` there but the preset index), with both controllers:
/// the executed wheel rim speeds V_L, V_R (Eq. 6) stay within the drive's `max_wheel_speed_mps`
/// at every tick, the outcome reports their largest value and the smoothness of the recorded
/// ω(t) as recomputed here from the recording, and every command obeys the drive's limits.
#[test]
fn wheel_speeds_stay_within_the_limit_in_every_scenario_of_maps() {
    let dir = format!("{}/maps", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".json") && n != "index.json")
        .collect();
    names.sort();
    assert!(names.len() >= 7, "scenarios in maps/: {names:?}");
    for name in &names {
        for c in [Controller::Teb, Controller::Preview] {
            let s = setup(name, c);
            let limit = s.config.robot.limits.max_wheel_speed_mps;
            let (out, rec) = run(&s);
            let mut largest = 0.0f64;
            for st in &rec.states {
                let [vl, vr] = st.wheels_mps;
                assert!(vl.abs() <= limit + 1e-9 && vr.abs() <= limit + 1e-9, "{name} {c:?} t {}: {vl}, {vr}", st.t_s);
                largest = largest.max(vl.abs()).max(vr.abs());
            }
            assert_eq!(out.max_wheel_speed_mps, largest, "{name} {c:?}");
            let omegas: Vec<f64> = rec.states.iter().map(|st| st.omega_radps).collect();
            let sm = smoothness(&omegas, s.config.dt_s);
            assert!((out.rms_alpha_rate_radps3 - sm.rms_alpha_rate_radps3).abs() < 1e-9, "{name} {c:?}");
            assert!((out.alpha_sign_changes_per_s - sm.alpha_sign_changes_per_s).abs() < 1e-9, "{name} {c:?}");
            check_drive(&s, &rec);
            println!(
                "{name} {}: {}, max |V_L|, |V_R| {largest:.3} of {limit} m/s, RMS dα/dt {:.2} rad/s³, {:.2} α sign changes/s",
                out.controller, out.status, out.rms_alpha_rate_radps3, out.alpha_sign_changes_per_s
            );
        }
    }
}

/// The side of the box centre `c` a polyline `[x, y, θ]` passes on: +1 above, −1 below, 0 when
/// it does not reach from 0.3 m before the box to 0.3 m past it; from the sign of the angle it
/// sweeps about the centre (clockwise = above).
fn side_of(poses: &[[f64; 3]], c: Point) -> i32 {
    let (first, last) = (poses.first().map_or(f64::INFINITY, |p| p[0]), poses.last().map_or(0.0, |p| p[0]));
    if !(first < c.x - 0.3 && last > c.x + 0.3) {
        return 0;
    }
    let mut swept = 0.0;
    for w in poses.windows(2) {
        let a = (w[0][1] - c.y).atan2(w[0][0] - c.x);
        let b = (w[1][1] - c.y).atan2(w[1][0] - c.x);
        swept += amrplan::geom::normalize_angle(b - a);
    }
    if swept < 0.0 { 1 } else { -1 }
}

/// `maps/box-on-path.json` (the page's scenario): a box the map does not know, on the path. Over
/// the whole run, the TEB keeps candidates on both sides of it; at every tick the chosen one is
/// the cheapest by the selection rule (its cost, times `selection_prefer_initial_plan` for the
/// global path's class and `selection_cost_hysteresis` for last tick's choice); and the chosen
/// side never changes while the robot approaches the box (no flip-flop), and is the side it
/// passes on.
#[test]
fn box_on_the_path_side_chosen_by_cost_and_kept() {
    let s = setup("box-on-path.json", Controller::Teb);
    let teb = s.config.effective_teb();
    let [bx, by, bw, bh] = s.unknown[0].rect.unwrap();
    let centre =
        s.frame.cell_center(Cell::new(bx, by)).lerp(s.frame.cell_center(Cell::new(bx + bw - 1, by + bh - 1)), 0.5);
    let (out, rec) = run(&s);
    assert_eq!(out.status, "completed", "{out:?}");
    assert_eq!(out.collisions, 0);
    let (mut both_sides, mut sides, mut last_choice) = (0, Vec::new(), None);
    for st in &rec.states {
        let cands: &[CandidateRecord] = &st.candidates;
        if cands.is_empty() {
            last_choice = None;
            continue;
        }
        assert_eq!(cands.iter().filter(|c| c.chosen).count(), 1, "t {}: one chosen", st.t_s);
        let score = |c: &CandidateRecord| {
            let mut v = c.cost;
            if Some(c.class_id) == last_choice {
                v *= teb.selection_cost_hysteresis;
            }
            if c.initial_plan {
                v *= teb.selection_prefer_initial_plan;
            }
            v
        };
        let chosen = cands.iter().find(|c| c.chosen).unwrap();
        for c in cands {
            assert!(
                score(chosen) <= score(c) + 1e-12,
                "t {}: chose {} over the cheaper {}",
                st.t_s,
                chosen.class_id,
                c.class_id
            );
        }
        last_choice = Some(chosen.class_id);
        let here: Vec<i32> = cands.iter().map(|c| side_of(&c.poses, centre)).collect();
        if here.contains(&1) && here.contains(&-1) {
            both_sides += 1;
        }
        let side = side_of(&chosen.poses, centre);
        if side != 0 && st.pose[0] < centre.x {
            sides.push(side);
        }
    }
    let changes = sides.windows(2).filter(|w| w[0] != w[1]).count();
    println!(
        "box-on-path: {both_sides} ticks with candidates on both sides; chosen side over {} ticks, {changes} changes",
        sides.len()
    );
    assert!(both_sides >= 5, "candidates on both sides in {both_sides} ticks");
    assert!(sides.len() >= 10, "a side chosen in {} ticks", sides.len());
    assert_eq!(changes, 0, "the chosen side changed {changes} times: {sides:?}");
    let at_box =
        rec.states.iter().min_by(|a, b| (a.pose[0] - centre.x).abs().total_cmp(&(b.pose[0] - centre.x).abs())).unwrap();
    let passed = if at_box.pose[1] > centre.y { 1 } else { -1 };
    assert_eq!(Some(&passed), sides.last(), "passed at y = {}", at_box.pose[1]);
}

/// Issue 16's smoothness goal on both Fig. 11 scenarios: the TEB's command as configured (the
/// band's velocity at the end of the tick, α filtered) against its raw band command (the first
/// segment's twist at once, unfiltered — the behaviour before): RMS dα/dt and α sign changes per
/// second at least halved, travel time at most 5 % longer, still no collision.
#[test]
fn fig11_teb_commands_twice_as_smooth_within_five_percent_of_the_time() {
    for name in ["fig11-paper.json", "fig11-indoor.json"] {
        let smooth = setup(name, Controller::Teb);
        let mut raw = smooth.clone();
        raw.config.teb_command = amrplan::sim::control::TebCommand::FirstSegment;
        raw.config.teb_alpha_filter_gain = 1.0;
        let (a, _) = run(&smooth);
        let (b, _) = run(&raw);
        println!(
            "{name}: RMS dα/dt {:.2} vs raw {:.2} rad/s³, α sign changes {:.2} vs {:.2} /s, time {:.1} vs {:.1} s",
            a.rms_alpha_rate_radps3,
            b.rms_alpha_rate_radps3,
            a.alpha_sign_changes_per_s,
            b.alpha_sign_changes_per_s,
            a.time_s,
            b.time_s
        );
        assert_eq!((a.status.as_str(), a.collisions), ("completed", 0), "{name}: {a:?}");
        assert!(2.0 * a.rms_alpha_rate_radps3 <= b.rms_alpha_rate_radps3, "{name}");
        assert!(2.0 * a.alpha_sign_changes_per_s <= b.alpha_sign_changes_per_s, "{name}");
        assert!(a.time_s <= 1.05 * b.time_s, "{name}");
    }
}

/// A corridor 3 m long and 1.2 m wide, closed at both ends, at 0.1 m per cell.
fn closed_corridor(goal: Cell, stall_timeout_s: f64) -> SimSetup {
    let row = |inner: char| format!("#{}#", inner.to_string().repeat(28));
    let mut pic = vec!["#".repeat(30)];
    pic.extend((0..12).map(|_| row('.')));
    pic.push("#".repeat(30));
    let map = OccupancyGrid::from_picture(&pic.join("\n")).unwrap();
    let mut config = amrplan::sim::SimConfig::default();
    config.robot.footprint = Footprint::Circle { radius_m: 0.1 };
    config.planner.risk = amrplan::risk::RiskConfig::NONE;
    config.stall_timeout_s = stall_timeout_s;
    SimSetup {
        frame: GridFrame::new(0.1, map.height()),
        map,
        start: Cell::new(3, 6),
        goals: vec![goal],
        unknown: vec![],
        moving: vec![],
        config,
    }
}

#[test]
fn a_robot_kept_from_its_goal_stops_as_stuck_and_says_why() {
    // The goal's cell touches the end wall: the footprint there is 0.1 m from it, while the TEB
    // keeps min_obstacle_dist (0.5 m by default) from every obstacle, so the band never closes
    // in. Without the stall test the robot dithered short of it until the time limit.
    let (out, rec) = run(&closed_corridor(Cell::new(28, 6), 20.0));
    assert_eq!((out.status.as_str(), out.goals_reached, out.collisions), ("stuck", 0, 0), "{out:?}");
    assert!(out.message.contains("min_obstacle_dist") && out.message.contains("G1"), "{}", out.message);
    // It stops within the timeout after its last progress, long before the 300 s limit.
    assert!(out.time_s < 60.0, "{out:?}");
    let stuck_at = rec.events.iter().find_map(|e| match e {
        Event::Stuck { t_s, goal: 0, .. } => Some(*t_s),
        _ => None,
    });
    assert!(stuck_at.is_some_and(|t| t >= 20.0), "{:?}", rec.events.last());
    // The same goal moved away from the end wall, in the middle of the corridor, is reached.
    let (out, _) = run(&closed_corridor(Cell::new(20, 6), 20.0));
    assert_eq!(out.status, "completed", "{out:?}");
    // A timeout of 0 never stops a run for lack of progress: the time limit does.
    let mut sim = Simulation::new(&closed_corridor(Cell::new(28, 6), 0.0)).unwrap();
    let out = sim.run_to_end(90.0).unwrap();
    assert_eq!(out.status, "timeout", "{out:?}");
}

#[test]
fn misspelled_keys_of_a_scenarios_sim_block_and_obstacles_are_named_not_dropped() {
    // Read like the settings: before, serde's defaults took the place of every key it did not
    // know, so a mistyped obstacle became one at the origin that never moved.
    let scenario = |extra: &str| {
        let text = format!(r#"{{"map": "......\n......\n......", "start": [0, 1], "goals": [[5, 1]]{extra}}}"#);
        SimSetup::from_scenario(&parse_scenario(&text).unwrap())
    };
    assert!(scenario("").is_ok());
    let cases = [
        (r#", "sim": {"dt_ss": 0.1}"#, ["\"sim\"", "dt_ss", "did you mean `dt_s`"]),
        (
            r#", "dynamic_obstacles": [{"start_m": [0.1, 0.1], "radius_m": 0.1}, {"position": [1, 1]}]"#,
            ["dynamic_obstacles", "entry 2", "start_m"],
        ),
        (r#", "unknown_obstacles": [{"cellz": [[2, 1]]}]"#, ["unknown_obstacles", "cellz", "did you mean `cells`"]),
        (r#", "unknown_obstacles": [{"rect": [2, 0, 0, 3]}]"#, ["unknown_obstacles", "entry 1", "needs cells"]),
    ];
    for (extra, words) in cases {
        let err = scenario(extra).expect_err(extra).to_string();
        for w in words {
            assert!(err.contains(w), "{extra}: '{w}' not in: {err}");
        }
    }
    // Optional fields that are left out when unset are still known keys.
    let ok = r#", "dynamic_obstacles": [{"start_m": [0.1, 0.1], "radius_m": 0.1, "stop_s": 3}], "unknown_obstacles": [{"rect": [2, 0, 1, 1], "cells": [[3, 2]]}]"#;
    assert!(scenario(ok).is_ok(), "{:?}", scenario(ok).err());
}

#[test]
fn a_scenario_is_held_to_the_ranges_the_command_line_and_the_page_use() {
    // "sim.dt_s" took any positive step (1e-9 s: a mission of billions of ticks) while `--dt`
    // refuses below 0.1 ms; a scenario's moving obstacle could go at any speed while the page
    // refuses above 50 m/s.
    let setup = |extra: &str| {
        let map = vec![".".repeat(40); 16].join("\\n");
        let text = format!(r#"{{"map": "{map}", "start": [8, 8], "goals": [[30, 8]]{extra}}}"#);
        SimSetup::from_scenario(&parse_scenario(&text).unwrap()).and_then(|s| Simulation::new(&s).map(|_| ()))
    };
    assert!(setup("").is_ok());
    let err = setup(r#", "sim": {"dt_s": 1e-9}"#).unwrap_err().to_string();
    assert!(err.contains("dt_s") && err.contains("0.0001 to 10"), "{err}");
    assert!(setup(r#", "sim": {"dt_s": 0.0001}"#).is_ok());
    let fast = r#", "dynamic_obstacles": [{"start_m": [0.2, 0.0], "velocity_mps": [30.0, 40.1], "radius_m": 0.01}]"#;
    let err = setup(fast).unwrap_err().to_string();
    assert!(err.contains("moving obstacle 1") && err.contains("50 m/s"), "{err}");
    let ok = r#", "dynamic_obstacles": [{"start_m": [0.2, 0.0], "velocity_mps": [30.0, 40.0], "radius_m": 0.01}]"#;
    assert!(setup(ok).is_ok(), "{:?}", setup(ok).err());
    // An origin so far out that every cell's world coordinates round to the same number.
    let err = setup(r#", "origin_m": [1e308, 0]"#).unwrap_err().to_string();
    assert!(err.contains("origin_m") && err.contains("out of range"), "{err}");
    assert!(setup(r#", "origin_m": [-1000000, 1000000]"#).is_ok());
}
