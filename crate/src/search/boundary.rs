//! Where k changes, prepared for risk-aware JPS: for every free cell whose 3×3 patch holds more
//! than one k, the arrival directions in which a jump must stop there, decided by the local
//! dominance test on the patch's own k values ([`super::forced`]).
//!
//! Everywhere else the patch has one k and the uniform rules apply unchanged (they do not depend
//! on that k), so the uniform scans need only this extra stop layer: one byte per cell for
//! cell-by-cell scans and diagonals, and the straight-direction bits in the four line layouts
//! that the bit-parallel scans read.

use super::forced::{succ_table, successors};
use super::jump_table::JumpTable;
use super::lines::Lines;
use super::neighbours::corner_index;
use crate::grid::{CornerRule, MOVES};

/// The stop layer of one map under one corner rule.
pub(crate) struct Boundary {
    /// The k it was built from, to tell a changed map (empty when the owner keeps k itself).
    k: Vec<f32>,
    /// The corner rule the stops were decided under.
    pub(crate) corner: CornerRule,
    /// True when every k is 0: the uniform engine serves.
    pub(crate) uniform: bool,
    /// Per cell: bit d set when a jump entering the cell in direction d (a `MOVES` index) stops.
    stop: Vec<u8>,
    /// Bit per cell (row layout): the patch holds more than one k, so the node's successors are
    /// decided from its own k values.
    mixed: Lines,
    /// Bit i of word i / 64 set when row-major cell i is mixed, and the number of mixed cells
    /// before each word: the rank of a mixed cell indexes `succ`.
    mixed_bits: Vec<u64>,
    mixed_rank: Vec<u32>,
    /// Per mixed cell, in row-major order: its successor directions per arrival direction (0..8 =
    /// `MOVES`, 8 = the start).
    succ: Vec<[u8; 9]>,
    /// Per straight direction d < 4, the cells whose stop bit d is set, in the layout that
    /// [`super::view::GridView::orient`] gives for d.
    straight: [Lines; 4],
    /// The jumps of risk-aware JPS from every free cell, precomputed (none for a uniform map).
    pub(crate) jumps: Option<JumpTable>,
}

impl Boundary {
    /// No stop anywhere.
    pub(crate) const EMPTY: Boundary = Boundary {
        k: Vec::new(),
        corner: CornerRule::NoCutting,
        uniform: true,
        stop: Vec::new(),
        mixed: Lines::EMPTY,
        mixed_bits: Vec::new(),
        mixed_rank: Vec::new(),
        succ: Vec::new(),
        straight: [Lines::EMPTY, Lines::EMPTY, Lines::EMPTY, Lines::EMPTY],
        jumps: None,
    };

    /// Builds the layer for a `w`×`h` map with zone bytes `zones` (free when < 2), free-neighbour
    /// bytes `masks` and extra costs `k`. `keep_k` keeps a copy of k for [`Boundary::matches`]
    /// (the per-call cache of [`super::SearchCtx`], which keeps its memory small and scans
    /// online); without it the layer belongs to a [`super::SearchMap`] and also holds the
    /// precomputed jumps ([`JumpTable`]).
    pub(crate) fn build(
        w: i32,
        h: i32,
        zones: &[u8],
        masks: &[u8],
        k: &[f32],
        corner: CornerRule,
        keep_k: bool,
    ) -> Self {
        let uniform = k.iter().all(|&v| v == 0.0);
        let mut b = Boundary {
            k: if keep_k { k.to_vec() } else { Vec::new() },
            corner,
            uniform,
            stop: vec![0; (w * h) as usize],
            mixed: Lines::default(),
            mixed_bits: vec![0; (w * h) as usize / 64 + 1],
            mixed_rank: Vec::new(),
            succ: Vec::new(),
            straight: Default::default(),
            jumps: None,
        };
        b.mixed.reset(h as usize, w as usize);
        b.straight[0].reset(h as usize, w as usize);
        b.straight[1].reset(w as usize, h as usize);
        b.straight[2].reset(h as usize, w as usize);
        b.straight[3].reset(w as usize, h as usize);
        if uniform {
            b.mixed_rank = vec![0; b.mixed_bits.len()];
            return b;
        }
        let table = &succ_table()[corner_index(corner)];
        let mut memo = PatchMemo::default();
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize;
                if zones[i] >= 2 {
                    continue;
                }
                let Some(patch) = patch_k(w, h, zones, k, x, y) else { continue };
                b.mixed.set(y, x);
                b.mixed_bits[i / 64] |= 1 << (i % 64);
                let succ = memo.successors(corner, masks[i], &patch);
                let mut stop = 0u8;
                for (d, s) in succ.iter().enumerate() {
                    if d < 8 && *s & !table[d][255] != 0 {
                        stop |= 1 << d;
                    }
                }
                b.succ.push(succ);
                b.stop[i] = stop;
                for d in 0..4 {
                    if stop & (1 << d) != 0 {
                        match d {
                            0 => b.straight[0].set(y, x),
                            1 => b.straight[1].set(x, y),
                            2 => b.straight[2].set(y, w - 1 - x),
                            _ => b.straight[3].set(x, h - 1 - y),
                        }
                    }
                }
            }
        }
        let mut rank = 0u32;
        b.mixed_rank = b
            .mixed_bits
            .iter()
            .map(|w| {
                let r = rank;
                rank += w.count_ones();
                r
            })
            .collect();
        let bref = &b;
        let succ = |i: usize, d: usize| {
            if bref.mixed_bits[i / 64] & (1 << (i % 64)) != 0 {
                bref.successors(i, d)
            } else {
                table[d][masks[i] as usize]
            }
        };
        // The table costs 96 bytes per cell: only owners of a prepared map ask for it.
        if !keep_k {
            b.jumps = Some(JumpTable::build(w, h, masks, k, corner, succ, zones));
        }
        b
    }

    /// The successor directions of mixed cell `i` entered in direction `arrival` (8 = the start).
    #[inline(always)]
    pub(crate) fn successors(&self, i: usize, arrival: usize) -> u8 {
        let word = self.mixed_bits[i / 64];
        let r = self.mixed_rank[i / 64] + (word & ((1u64 << (i % 64)) - 1)).count_ones();
        self.succ[r as usize][arrival]
    }

    /// True when this layer was built from `k` under `corner`.
    pub(crate) fn matches(&self, k: &[f32], corner: CornerRule) -> bool {
        self.corner == corner && self.k.as_slice() == k
    }

    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        4 * self.k.capacity()
            + self.stop.capacity()
            + 8 * self.mixed_bits.capacity()
            + 4 * self.mixed_rank.capacity()
            + 9 * self.succ.capacity()
            + self.jumps.as_ref().map_or(0, JumpTable::bytes)
            + 8 * (self.mixed.data.capacity() + self.straight.iter().map(|l| l.data.capacity()).sum::<usize>())
    }

    /// True when a jump entering on-map cell `i` = (`x`, `y`) in direction `d` stops there.
    #[inline(always)]
    pub(crate) fn stops(&self, i: usize, d: usize) -> bool {
        self.stop[i] & (1 << d) != 0
    }

    /// True when the on-map cell (`x`, `y`) has more than one k in its patch.
    #[inline(always)]
    pub(crate) fn mixed(&self, x: i32, y: i32) -> bool {
        self.mixed.read(y, x) & 1 != 0
    }

    /// The stop bits of straight direction `d` < 4 in the layout [`super::view::GridView::orient`]
    /// gives for `d`.
    #[inline(always)]
    pub(crate) fn straight(&self, d: usize) -> &Lines {
        &self.straight[d]
    }
}

/// The k of the patch of free cell (`x`, `y`) (index b = `MOVES[b]`, 8 = the cell; blocked cells
/// 0), or `None` when every free cell of the patch has the cell's own k.
pub(crate) fn patch_k(w: i32, h: i32, zones: &[u8], k: &[f32], x: i32, y: i32) -> Option<[f64; 9]> {
    let own = k[(y * w + x) as usize];
    let mut patch = [0.0f64; 9];
    patch[8] = own as f64;
    let mut mixed = false;
    for (b, &(dx, dy)) in MOVES.iter().enumerate() {
        let (nx, ny) = (x + dx, y + dy);
        if nx < 0 || ny < 0 || nx >= w || ny >= h {
            continue;
        }
        let j = (ny * w + nx) as usize;
        if zones[j] < 2 {
            patch[b] = k[j] as f64;
            mixed |= k[j] != own;
        }
    }
    mixed.then_some(patch)
}

/// The successors of every arrival direction of a patch (free-neighbour byte and the nine k
/// values), remembered by the patch's exact bits: the local dominance test
/// ([`super::forced::successors`], a small Dijkstra per direction) is a function of them alone,
/// and a map repeats few patches. A 1024² maze whose every corridor cell lies in the outer zone
/// has ~6·10⁵ mixed cells but a few hundred distinct patches; deciding each cell afresh took
/// 1.7 s of a JPS plan there.
#[derive(Default)]
struct PatchMemo {
    /// Open addressing with linear probing over a power-of-two table, grown at half full: a few
    /// lines of code where the standard map would add its generic machinery to the page's module.
    slots: Vec<Option<(PatchKey, [u8; 9])>>,
    len: usize,
}

/// A patch by its exact bits: the free-neighbour byte and the nine k values (f32 widened to f64,
/// so their f32 bits are all there is).
type PatchKey = (u8, [u32; 9]);

impl PatchMemo {
    fn successors(&mut self, corner: CornerRule, free: u8, patch: &[f64; 9]) -> [u8; 9] {
        let key = (free, patch.map(|v| (v as f32).to_bits()));
        if self.slots.is_empty() {
            self.slots = vec![None; 64];
        }
        let mut at = self.slot_of(&key);
        if let Some((_, succ)) = self.slots[at] {
            return succ;
        }
        let succ = std::array::from_fn(|d| successors(corner, d, free, patch));
        if 2 * (self.len + 1) > self.slots.len() {
            let grown = vec![None; 2 * self.slots.len()];
            let old = std::mem::replace(&mut self.slots, grown);
            for (k, v) in old.into_iter().flatten() {
                let to = self.slot_of(&k);
                self.slots[to] = Some((k, v));
            }
            at = self.slot_of(&key);
        }
        self.slots[at] = Some((key, succ));
        self.len += 1;
        succ
    }

    /// The slot holding `key`, or the empty one where it belongs.
    fn slot_of(&self, key: &PatchKey) -> usize {
        let mask = self.slots.len() - 1;
        let mut h = key.0 as u64;
        for &v in &key.1 {
            // A multiply-rotate mix (keys are not chosen by an adversary).
            h = (h.rotate_left(5) ^ v as u64).wrapping_mul(0x517c_c1b7_2722_0a95);
        }
        let mut at = (h >> 32) as usize & mask;
        while let Some((k, _)) = &self.slots[at] {
            if k == key {
                break;
            }
            at = (at + 1) & mask;
        }
        at
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prune::test_maps::{Rng, blob_map};

    #[test]
    fn remembered_patches_decide_as_the_dominance_test_does() {
        // Random maps with zones: every mixed cell's successors, as the layer stores them,
        // against the local dominance test run on the cell's own patch.
        let mut rng = Rng(0x0dd_ba11);
        let mut checked = 0;
        for round in 0..30 {
            let (w, h) = (10 + rng.below(40) as u32, 10 + rng.below(40) as u32);
            let (percent, inner, outer) = (5 + rng.below(25), rng.below(2) as f64, 1.0 + rng.below(4) as f64);
            let map = blob_map(&mut rng, w, h, percent, inner, outer);
            let prepared = crate::search::SearchMap::new(&map);
            let (v, k) = (&prepared.view, &prepared.k);
            for corner in [CornerRule::NoCutting, CornerRule::CutIfOneFree, CornerRule::Always] {
                let b = Boundary::build(v.w, v.h, &v.zones, &v.masks, k, corner, true);
                for y in 0..v.h {
                    for x in 0..v.w {
                        let i = (y * v.w + x) as usize;
                        if v.zones[i] >= 2 {
                            continue;
                        }
                        let Some(patch) = patch_k(v.w, v.h, &v.zones, k, x, y) else { continue };
                        for d in 0..9 {
                            assert_eq!(
                                b.successors(i, d),
                                successors(corner, d, v.masks[i], &patch),
                                "round {round} cell ({x}, {y}) arrival {d}"
                            );
                        }
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 5_000, "only {checked} mixed cells");
    }
}
