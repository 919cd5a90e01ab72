//! The prepared, read-only view of a cost map that the search engines run on, and
//! [`SearchMap`], the owned form of it for callers who query one map many times.
//!
//! Preparing costs one pass over the map; it turns every cell's eight neighbours into one byte
//! and, for the engines that scan lines (JPS, Theta*), the free cells into row and column bitsets,
//! so the inner loops never test bounds or decode zones.
//!
//! The page and the planner search a map again after every edit, and an edit changes a few cells:
//! [`GridView::sync`] compares the map with its copy row by row and recomputes the neighbour bytes
//! only around the cells that changed, and the bitsets, which A* never reads, are built only when
//! an engine asks for them ([`GridView::ensure_lines`]). Before, every changed map was prepared in
//! full, bitsets included: about 30 ms of a 75 ms A* query after a brush stroke on a 1024² map
//! (`cargo bench --bench astar_speed`).

use super::boundary::Boundary;
use super::lines::Lines;
use crate::geom::Cell;
use crate::grid::CornerRule;
use crate::risk::{CostMap, Zone};
use std::sync::OnceLock;

/// What the engines read of a map: per-cell free-neighbour bytes (A*, Dijkstra) and the four bit
/// layouts (JPS), with a copy of the zones it was built from so a changed map is detected.
#[derive(Default)]
pub(crate) struct GridView {
    pub(crate) w: i32,
    pub(crate) h: i32,
    pub(crate) zones: Vec<u8>,
    /// Per cell, the byte of free neighbours (bit b = MOVES[b]), for the A* engine.
    pub(crate) masks: Vec<u8>,
    rows: Lines,
    rows_mirrored: Lines,
    cols: Lines,
    cols_mirrored: Lines,
    /// True when the four line layouts describe `zones` (they are built on first need).
    lines_built: bool,
    /// Per row, the columns whose zone changed in the last [`GridView::sync`] (scratch).
    dirty: Vec<(u32, u32)>,
    /// Where k changes, for risk-aware JPS under one corner rule; built on first need.
    pub(crate) boundary: Option<Boundary>,
}

impl GridView {
    /// Bytes held for a map.
    pub(crate) fn bytes(&self) -> usize {
        self.zones.capacity()
            + self.masks.capacity()
            + 8 * (self.rows.data.capacity()
                + self.rows_mirrored.data.capacity()
                + self.cols.data.capacity()
                + self.cols_mirrored.data.capacity())
            + self.boundary.as_ref().map_or(0, Boundary::bytes)
    }

    /// Makes the view describe `map`: rebuilt in full for a new size, else only the neighbour
    /// bytes around the cells whose zone changed (the line layouts and the boundary layer are
    /// dropped when anything changed, and built again on first need).
    pub(crate) fn sync(&mut self, map: &CostMap) {
        let (w, h) = (map.width() as usize, map.height() as usize);
        if self.w as usize != w || self.h as usize != h || self.zones.len() != w * h || self.masks.len() != w * h {
            self.rebuild(map);
            return;
        }
        self.dirty.clear();
        let mut changed = 0usize;
        for (y, (new, old)) in map.zones().chunks_exact(w).zip(self.zones.chunks_exact_mut(w)).enumerate() {
            // Branch-free fold so the compare vectorises; the rare changed row is then scanned.
            if new.iter().zip(old.iter()).fold(0u8, |acc, (z, s)| acc | ((*z as u8) ^ s)) == 0 {
                continue;
            }
            let first = new.iter().zip(old.iter()).position(|(z, s)| *z as u8 != *s).unwrap_or(0);
            let last = w - 1 - new.iter().rev().zip(old.iter().rev()).position(|(z, s)| *z as u8 != *s).unwrap_or(0);
            for (s, z) in old[first..=last].iter_mut().zip(&new[first..=last]) {
                *s = *z as u8;
            }
            if self.dirty.is_empty() {
                self.dirty.resize(h, (u32::MAX, 0));
            }
            self.dirty[y] = (first as u32, last as u32);
            changed += last + 1 - first;
        }
        if changed == 0 {
            return;
        }
        self.lines_built = false;
        self.boundary = None;
        if changed > w * h / 8 {
            build_masks(&self.zones, w, h, &mut self.masks);
            return;
        }
        // A cell's byte reads the 3×3 patch around it: redo rows y − 1 ..= y + 1 of a changed row,
        // one column either side of its changed span.
        for y in 0..h {
            let mut span = (u32::MAX, 0u32);
            for yy in y.saturating_sub(1)..(y + 2).min(h) {
                let (a, b) = self.dirty[yy];
                if a != u32::MAX {
                    span = (span.0.min(a), span.1.max(b));
                }
            }
            if span.0 == u32::MAX {
                continue;
            }
            let (x0, x1) = ((span.0 as usize).saturating_sub(1), (span.1 as usize + 1).min(w - 1));
            for x in x0..=x1 {
                self.masks[y * w + x] = mask_of(&self.zones, w, h, x, y);
            }
        }
    }

    /// Prepares the whole view from `map` (the line layouts on first need).
    pub(crate) fn rebuild(&mut self, map: &CostMap) {
        let (w, h) = (map.width() as i32, map.height() as i32);
        self.w = w;
        self.h = h;
        self.zones.clear();
        self.zones.extend(map.zones().iter().map(|&z| z as u8));
        self.boundary = None;
        self.lines_built = false;
        build_masks(&self.zones, w as usize, h as usize, &mut self.masks);
    }

    /// Builds the four line layouts of JPS and Theta* if the zones changed since they were built.
    pub(crate) fn ensure_lines(&mut self) {
        if self.lines_built {
            return;
        }
        let (w, h) = (self.w, self.h);
        self.rows.reset(h as usize, w as usize);
        self.rows_mirrored.reset(h as usize, w as usize);
        self.cols.reset(w as usize, h as usize);
        self.cols_mirrored.reset(w as usize, h as usize);
        for y in 0..h {
            for x in 0..w {
                if self.zones[(y * w + x) as usize] < 2 {
                    self.rows.set(y, x);
                    self.rows_mirrored.set(y, w - 1 - x);
                    self.cols.set(x, y);
                    self.cols_mirrored.set(x, h - 1 - y);
                }
            }
        }
        self.lines_built = true;
    }

    /// True when the cell is on the map and neither obstacle nor inner zone.
    #[inline(always)]
    pub(crate) fn free(&self, x: i32, y: i32) -> bool {
        debug_assert!(self.lines_built, "the line layouts are read before ensure_lines");
        if x < -1 || y < -1 || x > self.w || y > self.h {
            return false;
        }
        self.rows.read(y, x) & 1 != 0
    }

    /// The byte of free neighbours (bit b = MOVES[b]); `x`, `y` must be on the map.
    #[inline(always)]
    pub(crate) fn mask(&self, x: i32, y: i32) -> u8 {
        let up = self.rows.read(y - 1, x - 1);
        let mid = self.rows.read(y, x - 1);
        let dn = self.rows.read(y + 1, x - 1);
        let bit = |v: u64, i: u32| ((v >> i) & 1) as u8;
        bit(mid, 2)
            | bit(dn, 1) << 1
            | bit(mid, 0) << 2
            | bit(up, 1) << 3
            | bit(dn, 2) << 4
            | bit(dn, 0) << 5
            | bit(up, 0) << 6
            | bit(up, 2) << 7
    }

    /// The lines, line number and position of cell (`x`, `y`) for a forward scan in straight
    /// direction `d` (0 east, 1 south, 2 west, 3 north).
    #[inline(always)]
    pub(crate) fn orient(&self, d: usize, x: i32, y: i32) -> (&Lines, i32, i32) {
        debug_assert!(self.lines_built, "the line layouts are read before ensure_lines");
        match d {
            0 => (&self.rows, y, x),
            1 => (&self.cols, x, y),
            2 => (&self.rows_mirrored, y, self.w - 1 - x),
            _ => (&self.cols_mirrored, x, self.h - 1 - y),
        }
    }

    /// Builds (or keeps, when built from the same `k` and rule) the boundary layer of this view
    /// for the per-cell extra costs `k` under `corner`.
    pub(crate) fn ensure_boundary(&mut self, k: &[f32], corner: CornerRule) {
        if self.boundary.as_ref().is_some_and(|b| b.matches(k, corner)) {
            return;
        }
        self.boundary = Some(Boundary::build(self.w, self.h, &self.zones, &self.masks, k, corner, true));
    }

    #[inline(always)]
    pub(crate) fn unorient(&self, d: usize, line: i32, pos: i32) -> (i32, i32) {
        match d {
            0 => (pos, line),
            1 => (line, pos),
            2 => (self.w - 1 - pos, line),
            _ => (line, self.h - 1 - pos),
        }
    }
}

/// A cost map prepared for searching, owned, so that many queries on one map pay neither the
/// preparation nor the change check of [`super::find_path_with`]. Build it again when the map
/// changes. Holds 6.5 bytes per cell (zones, neighbour bytes, bit layouts, k), plus, per corner
/// rule that risk-aware JPS has run under on a map with outer-zone costs, its boundary layer
/// (about 1.6) and its precomputed jumps (96), built on first use or by [`SearchMap::prepare`].
pub struct SearchMap {
    pub(crate) view: GridView,
    /// The boundary layer per corner rule (risk-aware JPS), built on first use.
    boundaries: [OnceLock<Boundary>; 3],
    pub(crate) k: Vec<f32>,
    /// False when every k is 0 (a uniform map), so the engines need not read k.
    pub(crate) has_k: bool,
}

impl SearchMap {
    /// Prepares `map` for searching.
    pub fn new(map: &CostMap) -> Self {
        let mut view = GridView::default();
        view.rebuild(map);
        view.ensure_lines();
        Self { view, boundaries: Default::default(), k: map.costs().to_vec(), has_k: !map.is_uniform() }
    }

    /// The boundary layer under `corner`, built on the first call for that rule.
    pub(crate) fn boundary(&self, corner: CornerRule) -> &Boundary {
        let v = &self.view;
        self.boundaries[super::neighbours::corner_index(corner)]
            .get_or_init(|| Boundary::build(v.w, v.h, &v.zones, &v.masks, &self.k, corner, false))
    }

    /// Width in cells.
    pub fn width(&self) -> u32 {
        self.view.w as u32
    }

    /// Height in cells.
    pub fn height(&self) -> u32 {
        self.view.h as u32
    }

    /// The zone of an on-map cell.
    pub(crate) fn zone_at(&self, i: usize) -> Zone {
        zone_of_byte(self.view.zones[i])
    }

    /// The extra cost k of a cell (0 off the map).
    ///
    /// # Units
    /// Cells.
    pub fn k(&self, c: Cell) -> f64 {
        if c.x >= 0 && c.y >= 0 && c.x < self.view.w && c.y < self.view.h {
            self.k[(c.y * self.view.w + c.x) as usize] as f64
        } else {
            0.0
        }
    }
}

/// Fills `masks` with the byte of free neighbours of every cell of a `w`×`h` map of zone bytes
/// (bit b set when `MOVES[b]` leads to an on-map cell with a zone byte < 2), three rows of free
/// flags at a time with a blocked border, so the inner loop has no branch and vectorises.
fn build_masks(zones: &[u8], w: usize, h: usize, masks: &mut Vec<u8>) {
    masks.clear();
    masks.resize(w * h, 0);
    let free_row = |row: &mut [u8], y: usize| {
        for (f, z) in row[1..=w].iter_mut().zip(&zones[y * w..(y + 1) * w]) {
            *f = (*z < 2) as u8;
        }
    };
    let (mut up, mut mid, mut dn) = (vec![0u8; w + 2], vec![0u8; w + 2], vec![0u8; w + 2]);
    if h > 0 {
        free_row(&mut mid, 0);
    }
    for (y, out) in masks.chunks_exact_mut(w.max(1)).enumerate().take(h) {
        if y + 1 < h {
            free_row(&mut dn, y + 1);
        } else {
            dn.fill(0);
        }
        let (u, m, d) = (&up[..w + 2], &mid[..w + 2], &dn[..w + 2]);
        for (x, o) in out.iter_mut().enumerate() {
            *o = m[x + 2]
                | d[x + 1] << 1
                | m[x] << 2
                | u[x + 1] << 3
                | d[x + 2] << 4
                | d[x] << 5
                | u[x] << 6
                | u[x + 2] << 7;
        }
        // Shift the window down a row: the old top row becomes the next bottom one.
        std::mem::swap(&mut up, &mut mid);
        std::mem::swap(&mut mid, &mut dn);
    }
}

/// The byte of free neighbours of on-map cell (`x`, `y`) of a `w`×`h` map of zone bytes (the
/// same as [`build_masks`] gives, one cell at a time).
fn mask_of(zones: &[u8], w: usize, h: usize, x: usize, y: usize) -> u8 {
    let mut m = 0u8;
    for (b, &(dx, dy)) in crate::grid::MOVES.iter().enumerate() {
        let (nx, ny) = (x as i64 + dx as i64, y as i64 + dy as i64);
        if nx >= 0 && ny >= 0 && (nx as usize) < w && (ny as usize) < h && zones[ny as usize * w + nx as usize] < 2 {
            m |= 1 << b;
        }
    }
    m
}

/// The zone a byte copy stands for.
pub(crate) fn zone_of_byte(b: u8) -> Zone {
    match b {
        0 => Zone::Free,
        1 => Zone::Outer,
        2 => Zone::Inner,
        _ => Zone::Obstacle,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic xorshift stream for the random maps and edits.
    struct Rng(u64);

    impl Rng {
        fn below(&mut self, n: u64) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0 % n
        }
    }

    fn random_map(rng: &mut Rng, w: u32, h: u32) -> Vec<Zone> {
        (0..w * h).map(|_| zone_of_byte(if rng.below(3) == 0 { rng.below(4) as u8 } else { 0 })).collect()
    }

    /// Everything a fresh view holds, line layouts included, to compare a synced view against.
    fn snapshot(v: &mut GridView) -> (Vec<u8>, Vec<u8>, Vec<Vec<u64>>) {
        v.ensure_lines();
        let lines = [&v.rows, &v.rows_mirrored, &v.cols, &v.cols_mirrored].map(|l| l.data.clone()).to_vec();
        (v.zones.clone(), v.masks.clone(), lines)
    }

    #[test]
    fn the_fast_neighbour_bytes_are_the_cell_by_cell_ones() {
        let mut rng = Rng(7);
        for (w, h) in [(1, 1), (1, 5), (5, 1), (2, 2), (9, 4), (33, 17)] {
            let zones: Vec<u8> = random_map(&mut rng, w, h).iter().map(|&z| z as u8).collect();
            let mut masks = Vec::new();
            build_masks(&zones, w as usize, h as usize, &mut masks);
            for y in 0..h as usize {
                for x in 0..w as usize {
                    assert_eq!(
                        masks[y * w as usize + x],
                        mask_of(&zones, w as usize, h as usize, x, y),
                        "{w}×{h} ({x}, {y})"
                    );
                }
            }
        }
    }

    #[test]
    fn a_synced_view_is_the_view_rebuilt_from_scratch() {
        let mut rng = Rng(11);
        for (w, h) in [(1, 1), (3, 1), (1, 4), (16, 9), (40, 40)] {
            let mut zones = random_map(&mut rng, w, h);
            let mut synced = GridView::default();
            synced.sync(&CostMap::from_parts(w, h, zones.clone(), vec![0.0; (w * h) as usize]));
            for round in 0..30 {
                // Small edits (a few cells, a short run, a row end), sometimes nothing, sometimes a
                // whole new map (the full-rebuild branch).
                let edits = match round % 5 {
                    0 => 0,
                    4 => (w * h) as u64,
                    _ => 1 + rng.below(6),
                };
                for _ in 0..edits {
                    let i = rng.below((w * h) as u64) as usize;
                    let run = 1 + rng.below(4) as usize;
                    let z = zone_of_byte(rng.below(4) as u8);
                    zones[i..(i + run).min((w * h) as usize)].fill(z);
                }
                let map = CostMap::from_parts(w, h, zones.clone(), vec![0.0; (w * h) as usize]);
                synced.sync(&map);
                let mut fresh = GridView::default();
                fresh.rebuild(&map);
                assert_eq!(snapshot(&mut synced), snapshot(&mut fresh), "{w}×{h}, round {round}");
            }
            // Another size is prepared afresh.
            let map = CostMap::from_parts(h, w, random_map(&mut rng, h, w), vec![0.0; (w * h) as usize]);
            synced.sync(&map);
            let mut fresh = GridView::default();
            fresh.rebuild(&map);
            assert_eq!(snapshot(&mut synced), snapshot(&mut fresh), "{h}×{w} after {w}×{h}");
        }
    }
}
