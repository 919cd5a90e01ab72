//! Exact clearance against brute force: every query of `amrplan::clearance` (point, segment,
//! polyline, minimum over points, "below a limit") equals the distance to the nearest of *all*
//! obstacle-cell centres, on random maps from a single far obstacle to dense clutter.
// Native-only: these tests use proptest; the browser runs tests/wasm.rs.
#![cfg(not(target_arch = "wasm32"))]

use amrplan::clearance::{
    ObstacleClearance, cell_point, clearance_below_cells, clearance_bounds_cells, clearance_cells,
    min_clearance_of_points_cells, nearest_obstacle, point_segment_distance, polyline_clearance_cells,
    segment_clearance_cells,
};
use amrplan::distance::{ClearanceField, min_clearance_m};
use amrplan::geom::{Cell, Point, Vec2};
use amrplan::grid::{GridFrame, OccupancyGrid};
use amrplan::risk::CostMap;
use proptest::prelude::*;

/// A random map: `w × h` cells, each blocked with probability `density` (at least one obstacle
/// when `force_one`), from a seeded generator.
fn random_map(w: u32, h: u32, density: f64, seed: u64, force_one: bool) -> (CostMap, Vec<Vec2>) {
    let mut s = seed | 1;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut blocked: Vec<bool> = (0..w * h).map(|_| next() < density).collect();
    if force_one {
        let i = ((next() * (w * h) as f64) as usize).min((w * h) as usize - 1);
        blocked[i] = true;
    }
    let grid = OccupancyGrid::from_blocked(w, h, blocked).unwrap();
    let centres =
        (0..grid.len()).filter(|&i| grid.blocked()[i]).map(|i| cell_point(grid.cell_at(i))).collect::<Vec<_>>();
    (CostMap::uniform(&grid), centres)
}

fn brute_point(obstacles: &[Vec2], p: Vec2) -> f64 {
    obstacles.iter().map(|o| (*o - p).length()).fold(f64::INFINITY, f64::min)
}

fn brute_segment(obstacles: &[Vec2], a: Vec2, b: Vec2) -> f64 {
    obstacles.iter().map(|o| point_segment_distance(*o, a, b)).fold(f64::INFINITY, f64::min)
}

fn close(a: f64, b: f64) -> bool {
    (a == b) || (a - b).abs() < 1e-9
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn point_and_segment_queries_equal_brute_force(
        w in 1u32..40, h in 1u32..40,
        density in prop_oneof![Just(0.0), 0.0..0.02f64, 0.0..0.4f64],
        force_one in any::<bool>(),
        seed in any::<u64>(),
        pts in prop::collection::vec((-5.0..45.0f64, -5.0..45.0f64), 2..6),
        limit in 0.0..6.0f64,
    ) {
        let (map, obstacles) = random_map(w, h, density, seed, force_one);
        let pts: Vec<Vec2> = pts.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
        for &p in &pts {
            let brute = brute_point(&obstacles, p);
            prop_assert!(close(clearance_cells(&map, p), brute), "{p:?}: {} vs {brute}", clearance_cells(&map, p));
            let (lo, up) = clearance_bounds_cells(&map, p);
            prop_assert!(lo <= brute + 1e-9 && brute <= up + 1e-9, "bounds {lo}..{up} vs {brute}");
            let below = clearance_below_cells(&map, p, limit);
            if brute < limit {
                prop_assert!(close(below, brute), "below {limit}: {below} vs {brute}");
            } else {
                prop_assert!(below >= limit - 1e-9, "below {limit}: {below} vs {brute}");
            }
            if let Some((c, d)) = nearest_obstacle(&map, p) {
                prop_assert!(close(d, brute));
                prop_assert!(close((cell_point(c) - p).length(), d));
            } else {
                prop_assert!(obstacles.is_empty());
            }
        }
        for wdw in pts.windows(2) {
            let brute = brute_segment(&obstacles, wdw[0], wdw[1]);
            let got = segment_clearance_cells(&map, wdw[0], wdw[1]);
            prop_assert!(close(got, brute), "{wdw:?}: {got} vs {brute}");
        }
        let brute_poly = pts.windows(2).map(|s| brute_segment(&obstacles, s[0], s[1])).fold(f64::INFINITY, f64::min);
        prop_assert!(close(polyline_clearance_cells(&map, &pts), brute_poly));
        let brute_min = pts.iter().map(|&p| brute_point(&obstacles, p)).fold(f64::INFINITY, f64::min);
        prop_assert!(close(min_clearance_of_points_cells(&map, &pts), brute_min));
    }

    #[test]
    fn the_field_in_metres_equals_brute_force(
        w in 1u32..30, h in 1u32..30,
        density in 0.0..0.1f64,
        seed in any::<u64>(),
        pts in prop::collection::vec((-2.0..32.0f64, -2.0..32.0f64), 1..8),
        limit_cells in 0.0..5.0f64,
    ) {
        let (map, obstacles) = random_map(w, h, density, seed, true);
        let frame = GridFrame::new(0.05, h);
        let field = ObstacleClearance { map: &map, frame };
        let world: Vec<Point> = pts.iter().map(|&(x, y)| frame.grid_to_world(x, y)).collect();
        for (&p, &(x, y)) in world.iter().zip(&pts) {
            let brute_m = brute_point(&obstacles, Vec2::new(x, y)) * 0.05;
            prop_assert!((field.clearance_m(p) - brute_m).abs() < 1e-9);
            prop_assert!(field.clearance_lower_bound_m(p) <= brute_m + 1e-9);
            let (below, _) = field.clearance_and_gradient_below(p, limit_cells * 0.05);
            if brute_m < limit_cells * 0.05 {
                prop_assert!((below - brute_m).abs() < 1e-9);
            } else {
                prop_assert!(below >= limit_cells * 0.05 - 1e-9);
            }
        }
        let brute_min = pts.iter().map(|&(x, y)| brute_point(&obstacles, Vec2::new(x, y))).fold(f64::INFINITY, f64::min);
        prop_assert!((min_clearance_m(&field, world.iter().copied()) - brute_min * 0.05).abs() < 1e-9);
        // The field's own one-pass minimum: the generic branch and bound's value, bit for bit.
        let generic = min_clearance_m(&field as &dyn ClearanceField, world.iter().copied());
        prop_assert_eq!(field.min_clearance_over_m(&world).to_bits(), generic.to_bits());
    }
}

#[test]
fn degenerate_ladder() {
    // No obstacle: infinite everywhere, on and off the map.
    let (open, _) = random_map(5, 5, 0.0, 1, false);
    assert_eq!(clearance_cells(&open, Vec2::new(2.5, 2.5)), f64::INFINITY);
    assert_eq!(segment_clearance_cells(&open, Vec2::new(0.5, 0.5), Vec2::new(4.5, 4.5)), f64::INFINITY);
    assert_eq!(polyline_clearance_cells(&open, &[]), f64::INFINITY);
    assert_eq!(min_clearance_of_points_cells(&open, &[]), f64::INFINITY);
    // A 1×1 map that is one obstacle: its centre has clearance 0, a point far off the map the
    // distance to it.
    let one = CostMap::uniform(&OccupancyGrid::from_blocked(1, 1, vec![true]).unwrap());
    assert_eq!(clearance_cells(&one, Vec2::new(0.5, 0.5)), 0.0);
    assert!((clearance_cells(&one, Vec2::new(3.5, 4.5)) - 5.0).abs() < 1e-12);
    // Zero-length segment = its point; a non-finite point is treated as unknown (infinite).
    let p = Vec2::new(0.5, 2.5);
    assert_eq!(segment_clearance_cells(&one, p, p), clearance_cells(&one, p));
    assert_eq!(polyline_clearance_cells(&one, &[p]), clearance_cells(&one, p));
    assert_eq!(nearest_obstacle(&one, Vec2::new(f64::NAN, 0.0)), None);
}

#[test]
fn far_from_a_lone_obstacle_on_a_big_map() {
    // One obstacle in the corner of a 2000² map: the far field is where the old ring search was
    // quadratic; the answer must still be exact.
    let mut blocked = vec![false; 2000 * 2000];
    blocked[0] = true;
    let map = CostMap::uniform(&OccupancyGrid::from_blocked(2000, 2000, blocked).unwrap());
    let o = cell_point(Cell::new(0, 0));
    for p in [Vec2::new(1999.5, 1999.5), Vec2::new(1000.25, 3.75), Vec2::new(-10.0, 2500.0)] {
        assert!((clearance_cells(&map, p) - (p - o).length()).abs() < 1e-9, "{p:?}");
    }
    let (a, b) = (Vec2::new(1999.5, 0.5), Vec2::new(0.5, 1999.5));
    assert!((segment_clearance_cells(&map, a, b) - point_segment_distance(o, a, b)).abs() < 1e-9);
}
