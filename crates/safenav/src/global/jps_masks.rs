//! Goal-independent answers of jump point search, precomputed once per map as bit rows, so that
//! a query only scans when a jump really ends somewhere.
//!
//! Two facts of JPS without corner cutting depend on the map alone, not on the goal:
//!
//! - whether a straight scan from a cell ends at a jump point (a free cell with a forced
//!   neighbour) rather than at a wall: [`JumpMasks::straight_finds_jump`];
//! - whether a diagonal step is possible, and whether the cell it reaches would stop the
//!   diagonal jump because one of its two straight scans finds a jump point.
//!
//! A query then only runs the word scans of [`crate::global::bit_rows::BitRows`] to locate a
//! jump point it knows exists, or on the goal's row and column (the only places where the goal
//! changes the answer). A diagonal jump reads one bit per step (`stop_or_blocked`) instead of
//! running two straight scans per step.
//!
//! Everything is computed with word operations: the vertical answers row by row (a scan upward
//! ends at a jump iff the next cell is free and is one, or continues), the horizontal ones by a
//! parallel-prefix (Kogge-Stone) propagation inside each 64-bit word with a carry between words.
//! Layout: the padded rows of `BitRows` (a blocked border, padded row `y + 1`, padded bit
//! `x + 1`), `words` 64-bit words per row; about 13 bits per cell in all.

/// Straight directions in the order of `jps::DIRS`: +x, -x, +y, -y.
const STRAIGHT: usize = 4;
/// Diagonal directions in the order of `jps::DIRS[4..]`: (+1,+1), (-1,+1), (+1,-1), (-1,-1).
pub(crate) const DIAGONALS: [(isize, isize); 4] = [(1, 1), (-1, 1), (1, -1), (-1, -1)];

/// The precomputed bits of one map.
#[derive(Debug, Clone)]
pub(crate) struct JumpMasks {
    words: usize,
    /// Per straight direction `d`: bit `c` set iff a straight scan *starting at* `c` along `d`
    /// (the cell `c` included) stops at a free cell with a forced neighbour, before any wall.
    finds_jump: [Vec<u64>; STRAIGHT],
    /// Per diagonal direction: bit `c` set iff the diagonal step from `c` is allowed (the two
    /// orthogonal neighbours and the diagonal one free).
    step: [Vec<u64>; 4],
    /// Per diagonal direction: bit `c` set iff the step from `c` is blocked, or the cell it
    /// reaches has a straight scan (along either component) that finds a jump point.
    stop_or_blocked: [Vec<u64>; 4],
}

/// `out[b] = row[b + 1]` (the next bit up), zero beyond the last word.
fn from_next(row: &[u64], out: &mut [u64]) {
    let n = row.len();
    for k in 0..n {
        let carry = if k + 1 < n { row[k + 1] << 63 } else { 0 };
        out[k] = (row[k] >> 1) | carry;
    }
}

/// `out[b] = row[b - 1]` (the next bit down), zero below bit 0.
fn from_prev(row: &[u64], out: &mut [u64]) {
    for k in 0..row.len() {
        let carry = if k > 0 { row[k - 1] >> 63 } else { 0 };
        out[k] = (row[k] << 1) | carry;
    }
}

/// `out[b] = row[b + s]` for `s` in {-1, +1}.
fn shifted(row: &[u64], s: isize, out: &mut [u64]) {
    if s > 0 {
        from_next(row, out);
    } else {
        from_prev(row, out);
    }
}

/// Within each word, `k[n] = g[n] | (p[n] & k[n + 1])` closed over the word (toward lower bits),
/// with `k[64]` = `carry`: the parallel-prefix form of "a scan toward higher bits from `n`
/// finds a generating bit before leaving the propagating run".
#[inline]
fn propagate_down(g: u64, p: u64, carry: u64) -> u64 {
    let mut g = g | (p & (carry << 63));
    let mut p = p;
    for s in [1, 2, 4, 8, 16] {
        g |= p & (g >> s);
        p &= p >> s;
    }
    g | (p & (g >> 32))
}

/// The mirror of [`propagate_down`]: `k[n] = g[n] | (p[n] & k[n - 1])`, `k[-1]` = `carry`.
#[inline]
fn propagate_up(g: u64, p: u64, carry: u64) -> u64 {
    let mut g = g | (p & carry);
    let mut p = p;
    for s in [1, 2, 4, 8, 16] {
        g |= p & (g << s);
        p &= p << s;
    }
    g | (p & (g << 32))
}

impl JumpMasks {
    /// The masks of the padded free rows `free` (`words` words per row, `lines` padded rows,
    /// border blocked), as built by `BitRows::rows_and_columns`.
    pub fn new(free: &[u64], words: usize) -> Self {
        let lines = free.len() / words;
        let row = |r: usize| &free[r * words..(r + 1) * words];
        let zero = || vec![0u64; free.len()];
        let mut finds_jump = [zero(), zero(), zero(), zero()];
        let mut t = vec![0u64; words];
        let mut u = vec![0u64; words];
        let mut v = vec![0u64; words];
        // Horizontal: a scan along +x (-x) stops with a jump at a free cell `q` whose cell above
        // or below is free while the one before it along the scan is blocked.
        for r in 1..lines.saturating_sub(1) {
            let (cur, above, below) = (row(r), row(r + 1), row(r - 1));
            for (d, dir) in [(0usize, 1isize), (1, -1)] {
                // Bits of `above` / `below` one cell back along the scan.
                shifted(above, -dir, &mut t);
                shifted(below, -dir, &mut u);
                for k in 0..words {
                    v[k] = cur[k] & ((above[k] & !t[k]) | (below[k] & !u[k]));
                }
                let out = &mut finds_jump[d][r * words..(r + 1) * words];
                if dir > 0 {
                    let mut carry = 0;
                    for k in (0..words).rev() {
                        out[k] = propagate_down(v[k], cur[k], carry);
                        carry = out[k] & 1;
                    }
                } else {
                    let mut carry = 0;
                    for k in 0..words {
                        out[k] = propagate_up(v[k], cur[k], carry);
                        carry = out[k] >> 63;
                    }
                }
            }
        }
        // Vertical: a scan along +y (-y) at cell (x, r) stops with a jump if (x - 1, r) or
        // (x + 1, r) is free and the cell before it (row r - dy) is blocked.
        for (d, dy) in [(2usize, 1isize), (3, -1)] {
            let order: Vec<usize> = if dy > 0 {
                (1..lines - 1).rev().collect()
            } else {
                (1..lines - 1).collect()
            };
            for r in order {
                let (cur, back) = (row(r), row((r as isize - dy) as usize));
                for k in 0..words {
                    t[k] = cur[k] & !back[k];
                }
                from_next(&t, &mut u);
                from_prev(&t, &mut v);
                let next_r = (r as isize + dy) as usize;
                for k in 0..words {
                    let ahead = finds_jump[d][next_r * words + k];
                    finds_jump[d][r * words + k] = cur[k] & ((u[k] | v[k]) | ahead);
                }
            }
        }
        let mut step = [zero(), zero(), zero(), zero()];
        let mut stop_or_blocked = [zero(), zero(), zero(), zero()];
        // The stop bit of the cell reached, before shifting it back to the cell stepped from.
        let mut stop_at = zero();
        for (i, &(dx, dy)) in DIAGONALS.iter().enumerate() {
            let (h, vdir) = (if dx > 0 { 0 } else { 1 }, if dy > 0 { 2 } else { 3 });
            // A cell stops the diagonal if its straight scans, which start at its neighbours,
            // find a jump: finds_jump[h] one cell along dx, finds_jump[v] one row along dy.
            for r in 1..lines - 1 {
                let kh = &finds_jump[h][r * words..(r + 1) * words];
                shifted(kh, dx, &mut t);
                let nr = (r as isize + dy) as usize;
                let kv = &finds_jump[vdir][nr * words..(nr + 1) * words];
                for k in 0..words {
                    stop_at[r * words + k] = t[k] | kv[k];
                }
            }
            for r in 1..lines - 1 {
                let nr = (r as isize + dy) as usize;
                let (cur, next) = (row(r), row(nr));
                // free(x + dx, r), free(x, r + dy) and free(x + dx, r + dy).
                shifted(cur, dx, &mut t);
                shifted(next, dx, &mut u);
                shifted(&stop_at[nr * words..(nr + 1) * words], dx, &mut v);
                for k in 0..words {
                    let s = t[k] & next[k] & u[k];
                    step[i][r * words + k] = s;
                    stop_or_blocked[i][r * words + k] = !s | v[k];
                }
            }
        }
        Self {
            words,
            finds_jump,
            step,
            stop_or_blocked,
        }
    }

    #[inline]
    fn bit(bits: &[u64], words: usize, r: usize, b: usize) -> bool {
        bits[r * words + b / 64] >> (b % 64) & 1 == 1
    }

    /// Whether a straight scan along `DIRS[d]` (d < 4) starting at padded `(b, r)` (that cell
    /// included) ends at a jump point rather than a wall.
    #[inline]
    pub fn straight_finds_jump(&self, d: usize, b: usize, r: usize) -> bool {
        Self::bit(&self.finds_jump[d], self.words, r, b)
    }

    /// Whether the diagonal step `DIAGONALS[i]` from padded `(b, r)` is allowed.
    #[inline]
    pub fn can_step(&self, i: usize, b: usize, r: usize) -> bool {
        Self::bit(&self.step[i], self.words, r, b)
    }

    /// Whether the diagonal step `DIAGONALS[i]` from padded `(b, r)` is blocked or reaches a
    /// cell that stops the jump (goal aside).
    #[inline]
    pub fn stop_or_blocked(&self, i: usize, b: usize, r: usize) -> bool {
        Self::bit(&self.stop_or_blocked[i], self.words, r, b)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::global::bit_rows::{BitRows, Stop};

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// Every bit against its cell-by-cell definition (the word scans of `BitRows`, which
        /// are tested against single steps themselves).
        #[test]
        fn masks_match_their_definitions(
            w in 1usize..150,
            h in 1usize..40,
            density in 0.0f64..0.6,
            seed in any::<u64>(),
        ) {
            let mut state = seed | 1;
            let cells: Vec<bool> = (0..w * h)
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    ((state >> 11) as f64 / (1u64 << 53) as f64) >= density
                })
                .collect();
            let (rows, cols) = BitRows::rows_and_columns(w, h, |i| cells[i]);
            let m = JumpMasks::new(rows.bits(), rows.words());
            let free = |x: isize, y: isize| rows.free((y + 1) as usize, (x + 1) as usize);
            let jump = |s: Stop| matches!(s, Stop::Jump(_));
            // Scan from padded (b, r) along direction d, cell included.
            let scan = |d: usize, b: usize, r: usize| match d {
                0 => jump(rows.scan_forward(r, b)),
                1 => jump(rows.scan_backward(r, b)),
                2 => jump(cols.scan_forward(b, r)),
                _ => jump(cols.scan_backward(b, r)),
            };
            for y in 0..h {
                for x in 0..w {
                    let (b, r) = (x + 1, y + 1);
                    for d in 0..4 {
                        prop_assert_eq!(m.straight_finds_jump(d, b, r), scan(d, b, r), "d {} at {},{}", d, x, y);
                    }
                    for (i, &(dx, dy)) in DIAGONALS.iter().enumerate() {
                        let (x, y) = (x as isize, y as isize);
                        let ok = free(x + dx, y) && free(x, y + dy) && free(x + dx, y + dy);
                        prop_assert_eq!(m.can_step(i, b, r), ok);
                        let stops = ok && {
                            let (nb, nr) = ((b as isize + dx) as usize, (r as isize + dy) as usize);
                            let h = if dx > 0 { 0 } else { 1 };
                            let v = if dy > 0 { 2 } else { 3 };
                            scan(h, (nb as isize + dx) as usize, nr)
                                || scan(v, nb, (nr as isize + dy) as usize)
                        };
                        prop_assert_eq!(m.stop_or_blocked(i, b, r), !ok || stops, "diag {} at {},{}", i, x, y);
                    }
                }
            }
        }
    }
}
