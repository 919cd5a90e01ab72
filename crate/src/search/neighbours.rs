//! The neighbour tables every engine shares: which of a cell's eight moves are legal under a
//! corner rule, decoded from one byte of "free" neighbour bits.
//!
//! A cell's eight neighbours are folded into one byte (bit b set when `MOVES[b]` leads to a cell
//! on the map that is neither obstacle nor inner zone); a 256-entry table per corner rule turns it
//! into the byte of legal moves. This module sits below the prepared view and every engine, so the
//! search modules import it and never each other in a circle.

use crate::grid::{CornerRule, MOVES};

/// Legal-move bytes for each corner rule, indexed by the byte of free neighbours (bit b = MOVES[b]).
pub(crate) static LEGAL: [[u8; 256]; 3] =
    [legal_table(CornerRule::NoCutting), legal_table(CornerRule::CutIfOneFree), legal_table(CornerRule::Always)];

const fn legal_table(corner: CornerRule) -> [u8; 256] {
    let mut out = [0u8; 256];
    let mut m = 0;
    while m < 256 {
        let free = m as u8;
        let mut legal = free & 0x0F;
        let mut d = 4;
        while d < 8 {
            // The straight moves beside diagonal d: (dx, 0) and (0, dy).
            let (dx, dy) = MOVES[d];
            let a = if dx > 0 { 0 } else { 2 };
            let b = if dy > 0 { 1 } else { 3 };
            let fa = free & (1 << a) != 0;
            let fb = free & (1 << b) != 0;
            let ok = match corner {
                CornerRule::NoCutting => fa && fb,
                CornerRule::CutIfOneFree => fa || fb,
                CornerRule::Always => true,
            };
            if ok && free & (1 << d) != 0 {
                legal |= 1 << d;
            }
            d += 1;
        }
        out[m] = legal;
        m += 1;
    }
    out
}

/// Index of a corner rule into [`LEGAL`].
pub(crate) fn corner_index(corner: CornerRule) -> usize {
    match corner {
        CornerRule::NoCutting => 0,
        CornerRule::CutIfOneFree => 1,
        CornerRule::Always => 2,
    }
}

/// Index of the `MOVES` entry (`dx`, `dy`) (0 for an offset that is not a move).
pub(crate) fn move_index(dx: i32, dy: i32) -> usize {
    MOVES.iter().position(|&m| m == (dx, dy)).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Connectivity, Neighbourhood};

    #[test]
    fn legal_table_agrees_with_the_grid_rule() {
        // Decode each free byte into a 3×3 patch and ask grid::Neighbourhood for every move.
        for corner in [CornerRule::NoCutting, CornerRule::CutIfOneFree, CornerRule::Always] {
            let rule = Neighbourhood { connectivity: Connectivity::Eight, corner };
            for (m, legal) in LEGAL[corner_index(corner)].iter().enumerate() {
                let blocked = |c: crate::geom::Cell| {
                    MOVES.iter().position(|&(dx, dy)| (dx, dy) == (c.x, c.y)).is_some_and(|b| m & (1 << b) == 0)
                };
                let o = crate::geom::Cell::new(0, 0);
                for (b, &(dx, dy)) in MOVES.iter().enumerate() {
                    let want = rule.move_cost(o, o.offset(dx, dy), blocked).is_some();
                    assert_eq!(legal & (1 << b) != 0, want, "{corner:?} mask {m:08b} move {b}");
                }
            }
        }
    }
}
