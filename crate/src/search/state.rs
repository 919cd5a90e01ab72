//! Reusable search scratch: per-cell costs and parents, reset between queries through the list
//! of cells the last query reached (so a new query costs what the last one touched, not the map
//! size), and a monotone radix queue as open list.
//!
//! A cell's cost word says everything the neighbour test needs: +∞ when not reached in this
//! query, g while open, −g (the sign bit set) once closed. One 8-byte read and one compare,
//! `ng < word`, then tell whether a move improves an open cell; a closed cell never passes since
//! ng ≥ 0 > −g (and ng < −0.0 is false too). Half the 16-byte stamped record used before, so a
//! query's working set takes half the cache lines: about 7 % faster on brc202d. The word is stored
//! with the bits of +∞ flipped ([`UNREACHED`] is then 0), so a context growing to a big map takes
//! zeroed memory that the system hands out untouched, page by page as the search reaches it,
//! instead of writing +∞ into every cell first (12 MB on a 1024² map).
//!
//! The open list is a radix heap (Ahuja, Mehlhorn, Orlin & Tarjan 1990): with a consistent
//! heuristic the popped keys never decrease, so a key only needs to be filed by where it first
//! differs from the last popped key; a bucket is redistributed when it becomes the lowest one.
//! Pushes and pops are O(1) amortised with no per-cell heap index. A cost decrease pushes the cell
//! again; the stale copy is skipped when popped (the cell is closed by then).
//!
//! Keys are compared in 4-bit digits: a key goes to the bucket of (the highest digit where it
//! differs from the last popped key, its value of that digit), 16 × 16 buckets plus one of keys
//! equal to the last. Each redistribution takes an entry down at least one digit, so an entry
//! moves at most once per digit between its key and the last popped one; through the 64 buckets of
//! single bits used before it moved about 4.5 times on average (counted on the stroke workload of
//! `cargo bench --bench astar_speed`). On the loaded 2-core machine of 2026-12-20 the change was
//! within the noise on the MovingAI queries (`amrplan bench search`, old and new binaries alternated).
//! Which bucket holds a key depends only on the key and the last popped key, and a bucket keeps
//! the order its entries came in, so the pop order is the same in both: smallest key first, equal
//! keys last-in first-out.
//!
//! The key is f alone, and equal keys pop last-in first-out: the node pushed most recently, a
//! child of the last expanded one, goes first, so on a plateau of equal f (large with the octile
//! heuristic, which is exact in open space) the search runs deep towards the goal. On the MovingAI
//! brc202d and den520d query sets this expands as few cells as an explicit "larger g first" rule
//! (within 0.4 %) and within 1–4 % of the cells with f < C* that every A* must expand. Putting h
//! into the key's low bits to break ties explicitly gives no fewer expansions but splits every f
//! level into many keys, each costing a bucket redistribution: it made A* 1.7× slower.
//!
//! Memory: 12 B per cell of state (cost word and parent), 4 B per reached cell for the reset list,
//! 16 B per queue entry (about one per reached cell on game maps; at most one per successful
//! relaxation), plus the prepared view (see [`super::SearchMap`]).

use super::view::GridView;
use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};

/// One open-list entry: the estimated total cost f in fixed point (2⁻²⁰ cells) and the cell.
///
/// Fixed point makes equal-cost paths tie: their f64 sums differ by rounding noise, and without a
/// common grid those "ties" would be ordered by that noise. Ties pop last-in first-out (see the
/// module docs). The popped goal is within 2⁻²⁰ cells of optimal, and its reported cost is the
/// exact f64 g.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Entry {
    key: u64,
    pub index: u32,
}

/// Keys stay below 2⁶² (f below 2⁴² cells), so a bucket number always fits the 64-bit mask.
const MAX_KEY: u64 = (1 << 62) - 1;

impl Entry {
    /// An entry of estimated total cost `f` (≥ 0, in cells).
    #[inline(always)]
    pub fn new(f: f64, index: u32) -> Self {
        Self { key: ((f * 1048576.0) as u64).min(MAX_KEY), index }
    }
}

/// One entry of the binary-heap open list that the engines with non-monotone keys use (greedy
/// best-first, weighted A*, Theta*, bidirectional A*), where the radix queue does not apply:
/// smallest key first, ties to the larger g (the deeper node).
#[derive(Clone, Copy, Debug)]
pub(crate) struct HeapEntry {
    /// The priority (f, f with inflated h, or h alone).
    pub key: f64,
    /// The cost so far when pushed (single precision: it only breaks ties, and keeps the entry at
    /// 16 bytes).
    pub g: f32,
    /// Row-major cell index.
    pub index: u32,
}

impl PartialEq for HeapEntry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for HeapEntry {}

impl PartialOrd for HeapEntry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for HeapEntry {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap pops the greatest: the smallest key, then the largest g.
        other.key.total_cmp(&self.key).then(self.g.total_cmp(&other.g))
    }
}

/// Costs and parents of the backward half of a bidirectional search, reset like the forward ones.
#[derive(Default)]
pub(crate) struct BackState {
    /// Per cell: +∞ (not reached), g (open) or −g (closed), as in [`SearchCtx`].
    pub cost: Vec<f64>,
    /// Per cell: the next cell towards the goal, valid once reached.
    pub parent: Vec<u32>,
    touched: Vec<u32>,
}

impl BackState {
    fn begin(&mut self, n: usize) {
        for &i in &self.touched {
            self.cost[i as usize] = f64::INFINITY;
        }
        self.touched.clear();
        if self.cost.len() < n {
            self.cost.resize(n, f64::INFINITY);
            self.parent.resize(n, 0);
        }
    }

    /// Sets a cell's backward cost and next cell.
    #[inline(always)]
    pub fn set(&mut self, i: usize, g: f64, next: u32) {
        if self.cost[i] == f64::INFINITY {
            self.touched.push(i as u32);
        }
        self.cost[i] = g;
        self.parent[i] = next;
    }

    fn bytes(&self) -> usize {
        self.cost.capacity() * 8 + self.parent.capacity() * 4 + self.touched.capacity() * 4
    }
}

/// Reusable, pre-allocated scratch for [`super::find_path_with`] and [`super::find_path_in`]; keep
/// one per thread and pass it to every query. It grows to the largest map it has seen and keeps
/// the prepared view of the last map given to [`super::find_path_with`], re-checked on every call
/// so a changed map is never searched stale.
pub struct SearchCtx {
    /// Per cell: the bits of +∞ (not reached), g (open) or −g (closed), xor [`UNREACHED`]; see
    /// the module docs.
    cost: Vec<u64>,
    /// Per cell: the cell it was reached from, valid once reached.
    parent: Vec<u32>,
    /// Cells reached in the current query, set back to +∞ when the next one begins.
    touched: Vec<u32>,
    /// Bucket 0: keys equal to `last`; bucket 1 + 16 l + d: keys whose highest digit differing
    /// from `last` is digit l, of value d.
    buckets: Box<[Vec<Entry>]>,
    /// Bit l set when some bucket of digit l is non-empty, so the lowest bucket is two
    /// trailing-zero counts away.
    levels: u16,
    /// Per digit l, bit d set when bucket 1 + 16 l + d is non-empty.
    digits: [u16; LEVELS],
    /// The last popped key.
    last: u64,
    pub(crate) view: Option<GridView>,
    /// Open list of the engines with non-monotone keys (and the forward half of bidirectional A*).
    pub(crate) heap: BinaryHeap<HeapEntry>,
    /// Open list of the backward half of bidirectional A*.
    pub(crate) heap_back: BinaryHeap<HeapEntry>,
    /// Queue of breadth-first search.
    pub(crate) fifo: VecDeque<u32>,
    /// The backward half of bidirectional A* (allocated on its first use).
    pub(crate) back: BackState,
}

impl Default for SearchCtx {
    fn default() -> Self {
        Self {
            cost: Vec::new(),
            parent: Vec::new(),
            touched: Vec::new(),
            buckets: (0..1 + 16 * LEVELS).map(|_| Vec::new()).collect(),
            levels: 0,
            digits: [0; LEVELS],
            last: 0,
            view: None,
            heap: BinaryHeap::new(),
            heap_back: BinaryHeap::new(),
            fifo: VecDeque::new(),
            back: BackState::default(),
        }
    }
}

/// The bits of +∞: xor-ed into every stored cost word, so that "not reached" is stored as 0.
const UNREACHED: u64 = 0x7FF0_0000_0000_0000;

/// Number of 4-bit digits of a key.
const LEVELS: usize = 16;

/// The bucket of `key` ≥ `last` (see [`SearchCtx::buckets`]).
#[inline(always)]
fn bucket_of(key: u64, last: u64) -> usize {
    let x = key ^ last;
    if x == 0 {
        return 0;
    }
    let level = (63 - x.leading_zeros() as usize) >> 2;
    1 + 16 * level + ((key >> (4 * level)) & 15) as usize
}

impl SearchCtx {
    /// An empty context; it allocates on first use.
    pub fn new() -> Self {
        Self::default()
    }

    /// Bytes of search state held per cell of the largest map seen so far (0 before the first
    /// query): cell records, open-list capacity and the cached prepared view.
    ///
    /// # Units
    /// Bytes per cell.
    pub fn bytes_per_cell(&self) -> f64 {
        let n = self.cost.len();
        if n == 0 {
            return 0.0;
        }
        let per = self.cost.capacity() * 8 + self.parent.capacity() * 4 + self.touched.capacity() * 4;
        let queue: usize = self.buckets.iter().map(|b| b.capacity() * std::mem::size_of::<Entry>()).sum();
        let view = self.view.as_ref().map_or(0, GridView::bytes);
        let others = (self.heap.capacity() + self.heap_back.capacity()) * std::mem::size_of::<HeapEntry>()
            + self.fifo.capacity() * 4
            + self.back.bytes();
        (per + queue + view + others) as f64 / n as f64
    }

    /// Starts a query on a map of `n` cells.
    pub(crate) fn begin(&mut self, n: usize) {
        for &i in &self.touched {
            self.cost[i as usize] = 0;
        }
        self.touched.clear();
        if self.cost.len() < n {
            // Every word is 0 again: fresh zeroed memory holds the same, and is not written now.
            self.cost = vec![0; n];
            self.parent = vec![0; n];
        }
        self.buckets.iter_mut().for_each(Vec::clear);
        self.levels = 0;
        self.digits = [0; LEVELS];
        self.last = 0;
        self.heap.clear();
        self.heap_back.clear();
        self.fifo.clear();
    }

    /// Starts a bidirectional query on a map of `n` cells: [`SearchCtx::begin`] and the backward
    /// half.
    pub(crate) fn begin_both(&mut self, n: usize) {
        self.begin(n);
        self.back.begin(n);
    }

    /// Sets a cell's cost and parent without touching the radix queue (for the engines that keep
    /// their own open list).
    #[inline(always)]
    pub(crate) fn set(&mut self, i: usize, g: f64, parent: u32) {
        if self.cost[i] == 0 {
            self.touched.push(i as u32);
        }
        self.cost[i] = g.to_bits() ^ UNREACHED;
        self.parent[i] = parent;
    }

    /// Points cell `i`'s parent at `parent` (used to splice the backward half of a bidirectional
    /// path onto the forward parents).
    #[inline(always)]
    pub(crate) fn set_parent(&mut self, i: usize, parent: u32) {
        self.parent[i] = parent;
    }

    /// True when the cell has been reached in this query (open or closed).
    #[cfg(test)]
    pub(crate) fn seen(&self, i: usize) -> bool {
        self.cost[i] != 0
    }

    /// The cost so far of a cell reached in this query (open or closed).
    #[inline(always)]
    pub(crate) fn g(&self, i: usize) -> f64 {
        self.word(i).abs()
    }

    /// The parent of a cell reached in this query (the start is its own parent).
    #[inline(always)]
    pub(crate) fn parent(&self, i: usize) -> usize {
        self.parent[i] as usize
    }

    /// The cost word of a cell: a new cost `ng ≥ 0` improves the cell exactly when `ng < word`
    /// (closed cells hold −g, unreached ones +∞).
    #[inline(always)]
    pub(crate) fn word(&self, i: usize) -> f64 {
        f64::from_bits(self.cost[i] ^ UNREACHED)
    }

    /// The cost so far of a cell if it is still open and improvable: `None` when closed,
    /// infinity when not reached yet.
    #[inline(always)]
    pub(crate) fn open_g(&self, i: usize) -> Option<f64> {
        let c = self.word(i);
        if c.is_sign_negative() { None } else { Some(c) }
    }

    /// True when the cell has been expanded in this query.
    #[inline(always)]
    pub(crate) fn closed(&self, i: usize) -> bool {
        // UNREACHED leaves the sign bit alone.
        self.cost[i] >> 63 != 0
    }

    #[inline(always)]
    pub(crate) fn close(&mut self, i: usize) {
        // g → −g: the sign bit, untouched by the xor.
        self.cost[i] ^= 1 << 63;
    }

    /// Sets a cell's cost and parent and puts it on the open list (again, if its cost dropped).
    #[inline(always)]
    pub(crate) fn relax(&mut self, i: usize, g: f64, parent: u32, mut e: Entry) {
        if self.cost[i] == 0 {
            self.touched.push(i as u32);
        }
        self.cost[i] = g.to_bits() ^ UNREACHED;
        self.parent[i] = parent;
        // Rounding can put a child a hair below its parent's key; filing it at the last popped key
        // keeps the queue monotone and changes nothing but tie order.
        e.key = e.key.max(self.last);
        self.file(e);
    }

    /// Puts an entry of key ≥ `last` in its bucket.
    #[inline(always)]
    fn file(&mut self, e: Entry) {
        let b = bucket_of(e.key, self.last);
        if b != 0 {
            let l = (b - 1) >> 4;
            self.levels |= 1 << l;
            self.digits[l & (LEVELS - 1)] |= 1 << ((b - 1) & 15);
        }
        if let Some(bucket) = self.buckets.get_mut(b) {
            bucket.push(e);
        }
    }

    /// Takes the open entry with the smallest key (stale copies included; callers skip closed
    /// cells).
    #[inline(always)]
    pub(crate) fn pop(&mut self) -> Option<Entry> {
        if let Some(e) = self.buckets[0].pop() {
            return Some(e);
        }
        if self.levels == 0 {
            return None;
        }
        let l = self.levels.trailing_zeros() as usize & (LEVELS - 1);
        let d = self.digits[l].trailing_zeros() as usize & 15;
        self.digits[l] &= !(1 << d);
        if self.digits[l] == 0 {
            self.levels &= !(1 << l);
        }
        let i = 1 + 16 * l + d;
        let mut moved = std::mem::take(&mut self.buckets[i]);
        self.last = moved.iter().fold(u64::MAX, |m, e| m.min(e.key));
        // Every entry agrees with the new minimum down to digit l, so it lands in a bucket of a
        // lower digit; the minimum itself in bucket 0.
        for e in &moved {
            self.file(*e);
        }
        // Hand the emptied allocation back so the bucket keeps its capacity.
        moved.clear();
        self.buckets[i] = moved;
        self.buckets[0].pop()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn queue_pops_in_key_order_and_generations_forget() {
        let mut ctx = SearchCtx::new();
        ctx.begin(16);
        let fs = [5.0, 3.0, 9.0, 1.0, 7.0, 3.5, 8.0];
        for (i, &f) in fs.iter().enumerate() {
            ctx.relax(i, 0.0, 0, Entry::new(f, i as u32));
        }
        // A cost decrease re-files cell 2 at 0.5: it comes out first, its stale copy later.
        ctx.relax(2, 0.0, 0, Entry::new(0.5, 2));
        let mut out = Vec::new();
        while let Some(e) = ctx.pop() {
            out.push(e.index);
        }
        assert_eq!(out, vec![2, 3, 1, 5, 0, 4, 6, 2]);
        // Equal f: last in, first out, also after a redistribution.
        ctx.begin(16);
        ctx.relax(0, 0.0, 0, Entry::new(4.0, 0));
        ctx.relax(1, 0.0, 0, Entry::new(4.0, 1));
        ctx.relax(3, 0.0, 0, Entry::new(2.0, 3));
        assert_eq!(ctx.pop().map(|e| e.index), Some(3));
        ctx.relax(4, 0.0, 0, Entry::new(4.0, 4));
        let order: Vec<u32> = std::iter::from_fn(|| ctx.pop().map(|e| e.index)).collect();
        assert_eq!(order, vec![4, 1, 0]);
        assert!(ctx.seen(0));
        ctx.begin(16);
        assert!(!ctx.seen(0) && !ctx.closed(0));
    }

    #[test]
    fn queue_pops_like_a_sorted_list_smallest_key_then_last_in() {
        // Reference: every open entry in a list; pop the smallest key, among equal keys the one
        // pushed last. Pushes follow a search's pattern: keys at or above the last popped one,
        // many equal (plateaus), some far above (up to 2⁴⁰, several digits away), some below the
        // last (filed at it, as rounding can give).
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move |n: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % n
        };
        for round in 0..40 {
            let mut ctx = SearchCtx::new();
            ctx.begin(1 << 12);
            let mut model: Vec<(u64, usize, u32)> = Vec::new();
            let (mut last, mut seq) = (0u64, 0usize);
            for step in 0..3000 {
                let pushes = if model.is_empty() { 1 + next(4) } else { next(4) };
                for _ in 0..pushes {
                    let key = match next(6) {
                        0 => last,
                        1 => last.saturating_sub(next(3)),
                        2 => last + next(1 << 40),
                        _ => last + next(1 << (4 * (round % 8) + 2)),
                    };
                    let index = next(1 << 12) as u32;
                    let e = Entry { key, index };
                    ctx.relax(index as usize, 0.0, 0, e);
                    model.push((key.max(last), seq, index));
                    seq += 1;
                }
                let want = model
                    .iter()
                    .enumerate()
                    .min_by(|a, b| a.1.0.cmp(&b.1.0).then(b.1.1.cmp(&a.1.1)))
                    .map(|(i, _)| i)
                    .map(|i| model.swap_remove(i));
                let got = ctx.pop();
                assert_eq!(got.map(|e| (e.key, e.index)), want.map(|w| (w.0, w.2)), "round {round}, step {step}");
                if let Some(w) = want {
                    last = w.0;
                }
            }
        }
    }
}
