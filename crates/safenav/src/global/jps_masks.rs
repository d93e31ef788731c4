//! Goal-independent answers of jump point search, precomputed once per map as bit rows, so that
//! a query only scans when a jump really ends somewhere.
//!
//! Two facts of JPS without corner cutting depend on the map alone, not on the goal:
//!
//! - whether a straight scan from a cell ends at a jump point (a free cell with a forced
//!   neighbour) rather than at a wall: [`JumpMasks::jump_ahead`];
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
//! `x + 1`), `words` 64-bit words per row; 16 bits per cell, plus 2 for the columns.

/// Straight directions in the order of `jps::DIRS`: +x, -x, +y, -y.
/// Diagonal directions in the order of `jps::DIRS[4..]`: (+1,+1), (-1,+1), (+1,-1), (-1,-1).
pub(crate) const DIAGONALS: [(isize, isize); 4] = [(1, 1), (-1, 1), (1, -1), (-1, -1)];

/// Everything about 32 consecutive cells of a padded row in one 64-byte cache line, so that a
/// query reads all it needs about a cell with one miss at most, instead of one per field from
/// separate arrays. Field `f[F]` holds bit `b % 32` of cell `b`; the fields are the consts below.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
struct Block {
    f: [u32; 16],
}

/// `f[JUMP + d]`, per straight direction `d`: a straight jump from the cell along `d` (the scan
/// starts at its neighbour) ends at a jump point rather than a wall (goal aside).
const JUMP: usize = 0;
/// `f[STOP + i]`, per diagonal: the step is blocked, or the cell it reaches stops the jump (one
/// of its two straight jumps along the components finds a jump point).
const STOP: usize = 4;
/// `f[STEP + i]`, per diagonal: the step is allowed (both orthogonal neighbours and the
/// diagonal one free).
const STEP: usize = 8;
/// `f[FORCED + d]`: jump points of scans along +x / -x (free cells with a forced neighbour),
/// to locate a jump point known to exist.
const FORCED: usize = 12;

/// The precomputed bits of one map.
#[derive(Debug, Clone)]
pub(crate) struct JumpMasks {
    /// 64-bit words per padded row (two blocks each).
    words: usize,
    blocks: Vec<Block>,
    /// Column-major (line = padded x, bit = padded y), `col_words` words per line: the jump
    /// points of scans along +y / -y, to locate a vertical jump point known to exist.
    col_words: usize,
    col_forced: Vec<[u64; 2]>,
}

/// Into `out`: the jump points of line `r` of `free` (`words` words per line, border blocked)
/// for a scan toward higher bits (`up`) or lower bits: free cells whose neighbour in the next
/// or previous line is free while that neighbour's predecessor along the scan is blocked.
/// `t` and `u` are scratch.
fn forced_in_line(
    free: &[u64],
    words: usize,
    r: usize,
    up: bool,
    t: &mut [u64],
    u: &mut [u64],
    out: &mut [u64],
) {
    let row = |r: usize| &free[r * words..(r + 1) * words];
    let (cur, above, below) = (row(r), row(r + 1), row(r - 1));
    // Bits of `above` / `below` one cell back along the scan.
    let back = if up { -1 } else { 1 };
    shifted(above, back, t);
    shifted(below, back, u);
    for k in 0..words {
        out[k] = cur[k] & ((above[k] & !t[k]) | (below[k] & !u[k]));
    }
}

/// Per line of `free` (`words` words each, border blocked), [`forced_in_line`] toward higher
/// bits (`[0]`) and lower bits (`[1]`).
fn forced_along_lines(free: &[u64], words: usize) -> [Vec<u64>; 2] {
    let lines = free.len() / words;
    let mut out = [vec![0u64; free.len()], vec![0u64; free.len()]];
    let (mut t, mut u) = (vec![0u64; words], vec![0u64; words]);
    for r in 1..lines.saturating_sub(1) {
        for (d, up) in [(0usize, true), (1, false)] {
            let line = &mut out[d][r * words..(r + 1) * words];
            forced_in_line(free, words, r, up, &mut t, &mut u, line);
        }
    }
    out
}

/// The first set bit of a line from bit `b` (inclusive) toward higher bits (`up`) or lower
/// bits; `word(k)` reads 32-bit word `k` of the line. There must be one.
#[inline]
fn first_set32(word: impl Fn(usize) -> u32, b: usize, up: bool) -> usize {
    let mut k = b / 32;
    if up {
        let mut m = word(k) & (!0u32 << (b % 32));
        while m == 0 {
            k += 1;
            m = word(k);
        }
        k * 32 + m.trailing_zeros() as usize
    } else {
        let mut m = word(k) & (!0u32 >> (31 - b % 32));
        while m == 0 {
            k -= 1;
            m = word(k);
        }
        k * 32 + 31 - m.leading_zeros() as usize
    }
}

/// [`first_set32`] on 64-bit words.
#[inline]
fn first_set(word: impl Fn(usize) -> u64, b: usize, up: bool) -> usize {
    let mut k = b / 64;
    if up {
        let mut m = word(k) & (!0u64 << (b % 64));
        while m == 0 {
            k += 1;
            m = word(k);
        }
        k * 64 + m.trailing_zeros() as usize
    } else {
        let mut m = word(k) & (!0u64 >> (63 - b % 64));
        while m == 0 {
            k -= 1;
            m = word(k);
        }
        k * 64 + 63 - m.leading_zeros() as usize
    }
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
    /// The masks of the padded free rows `free` (`words` words per row, border blocked) and of
    /// the same cells by columns (`col_free`, `col_words` words per column), as built by
    /// `BitRows::rows_and_columns`.
    pub fn new(free: &[u64], words: usize, col_free: &[u64], col_words: usize) -> Self {
        let lines = free.len() / words;
        let row = |r: usize| &free[r * words..(r + 1) * words];
        // Per straight direction (+x, -x, +y, -y): bit `c` set iff a scan *starting at* `c`
        // (that cell included) stops at a free cell with a forced neighbour before any wall.
        let mut finds_jump = [(); 4].map(|_| vec![0u64; free.len()]);
        let mut t = vec![0u64; words];
        let mut u = vec![0u64; words];
        let mut v = vec![0u64; words];
        // Horizontal: a scan along +x (-x) stops with a jump at a free cell `q` whose cell above
        // or below is free while the one before it along the scan is blocked; it goes on
        // through free cells: a carry along the row, word by word.
        for r in 1..lines.saturating_sub(1) {
            let cur = row(r);
            for (d, up) in [(0usize, true), (1, false)] {
                forced_in_line(free, words, r, up, &mut t, &mut u, &mut v);
                let out = &mut finds_jump[d][r * words..(r + 1) * words];
                let mut carry = 0;
                if up {
                    for k in (0..words).rev() {
                        out[k] = propagate_down(v[k], cur[k], carry);
                        carry = out[k] & 1;
                    }
                } else {
                    for k in 0..words {
                        out[k] = propagate_up(v[k], cur[k], carry);
                        carry = out[k] >> 63;
                    }
                }
            }
        }
        // Vertical: a scan along +y (-y) at cell (x, r) stops with a jump if (x - 1, r) or
        // (x + 1, r) is free and the cell before it (row r - dy) is blocked, and goes on
        // through a free cell: row by row from the far end.
        for (d, dy) in [(2usize, 1isize), (3, -1)] {
            for step in 1..lines - 1 {
                let r = if dy > 0 { lines - 1 - step } else { step };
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
        // Row by row, every field of the row's blocks, pushed once (no zeroed copy first).
        let mut blocks = Vec::with_capacity(2 * free.len());
        // `jump[d]`: the straight answers of a row moved from the neighbour where the scan
        // starts to the cell; `next_jump`: the same for the row a diagonal reaches.
        let mut jump = [(); 4].map(|_| vec![0u64; words]);
        let mut next_jump = [(); 4].map(|_| vec![0u64; words]);
        let mut fields = [(); 16].map(|_| vec![0u64; words]);
        let jump_of = |r: usize, out: &mut [Vec<u64>; 4]| {
            for (d, &(dx, dy)) in [(1isize, 0isize), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .enumerate()
            {
                let nr = (r as isize + dy) as usize;
                let src = &finds_jump[d][nr * words..(nr + 1) * words];
                if dx == 0 {
                    out[d].copy_from_slice(src);
                } else {
                    shifted(src, dx, &mut out[d]);
                }
            }
        };
        for r in 0..lines {
            if r == 0 || r == lines - 1 {
                blocks.extend(std::iter::repeat_n(Block::default(), 2 * words));
                continue;
            }
            jump_of(r, &mut jump);
            for d in 0..4 {
                fields[JUMP + d].copy_from_slice(&jump[d]);
            }
            for (i, &(dx, dy)) in DIAGONALS.iter().enumerate() {
                let (h, vdir) = (if dx > 0 { 0 } else { 1 }, if dy > 0 { 2 } else { 3 });
                let nr = (r as isize + dy) as usize;
                let (cur, next) = (row(r), row(nr));
                // free(x + dx, r), free(x, r + dy) and free(x + dx, r + dy).
                shifted(cur, dx, &mut t);
                shifted(next, dx, &mut u);
                // Whether the cell reached, (x + dx, r + dy), stops the jump (nothing to reach
                // on a border row: no step goes there).
                if nr > 0 && nr < lines - 1 {
                    jump_of(nr, &mut next_jump);
                    for k in 0..words {
                        v[k] = next_jump[h][k] | next_jump[vdir][k];
                    }
                } else {
                    v.fill(0);
                }
                shifted(&v, dx, &mut next_jump[0]);
                for k in 0..words {
                    let s = t[k] & next[k] & u[k];
                    fields[STEP + i][k] = s;
                    fields[STOP + i][k] = !s | next_jump[0][k];
                }
            }
            for (d, up) in [(0usize, true), (1, false)] {
                forced_in_line(free, words, r, up, &mut t, &mut u, &mut v);
                fields[FORCED + d].copy_from_slice(&v);
            }
            for k in 0..words {
                for half in 0..2 {
                    let mut blk = Block::default();
                    for (f, bits) in fields.iter().enumerate() {
                        blk.f[f] = (bits[k] >> (32 * half)) as u32;
                    }
                    blocks.push(blk);
                }
            }
        }
        let [up, down] = forced_along_lines(col_free, col_words);
        let col_forced = up.into_iter().zip(down).map(|(a, b)| [a, b]).collect();
        Self {
            words,
            blocks,
            col_words,
            col_forced,
        }
    }

    /// Bit `field` of padded cell `(b, r)`.
    #[inline]
    fn bit(&self, field: usize, b: usize, r: usize) -> bool {
        self.blocks[r * 2 * self.words + b / 32].f[field] >> (b % 32) & 1 == 1
    }

    /// Whether a straight jump from padded `(b, r)` along `DIRS[d]` (d < 4; the scan starts at
    /// the neighbour) ends at a jump point rather than a wall.
    #[inline]
    pub fn jump_ahead(&self, d: usize, b: usize, r: usize) -> bool {
        self.bit(JUMP + d, b, r)
    }

    /// Whether the diagonal step `DIAGONALS[i]` from padded `(b, r)` is allowed.
    #[inline]
    pub fn can_step(&self, i: usize, b: usize, r: usize) -> bool {
        self.bit(STEP + i, b, r)
    }

    /// Whether the diagonal step `DIAGONALS[i]` from padded `(b, r)` is blocked or reaches a
    /// cell that stops the jump (goal aside).
    #[inline]
    pub fn stop_or_blocked(&self, i: usize, b: usize, r: usize) -> bool {
        self.bit(STOP + i, b, r)
    }

    /// The padded bit of the first jump point of row `r` from bit `b` (inclusive) along +x
    /// (`d` = 0) or -x (`d` = 1). Only for a scan that [`JumpMasks::jump_ahead`] says ends at
    /// one: nothing stops it at a wall.
    #[inline]
    pub fn locate_horizontal(&self, d: usize, b: usize, r: usize) -> usize {
        let base = r * 2 * self.words;
        first_set32(|k| self.blocks[base + k].f[FORCED + d], b, d == 0)
    }

    /// The padded row of the first jump point of column `b` from row `r` (inclusive) along +y
    /// (`d` = 2) or -y (`d` = 3); as [`JumpMasks::locate_horizontal`], only for a scan known to
    /// end at one.
    #[inline]
    pub fn locate_vertical(&self, d: usize, b: usize, r: usize) -> usize {
        let base = b * self.col_words;
        first_set(|k| self.col_forced[base + k][d - 2], r, d == 2)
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
            let cells = crate::global::bit_rows::random_free_cells(w * h, density, seed);
            let (rows, cols) = BitRows::rows_and_columns(w, h, &cells, |&c| c);
            let m = JumpMasks::new(rows.bits(), rows.words(), cols.bits(), cols.words());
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
                    for (d, (dx, dy)) in [(1isize, 0isize), (-1, 0), (0, 1), (0, -1)].into_iter().enumerate() {
                        let (nb, nr) = ((b as isize + dx) as usize, (r as isize + dy) as usize);
                        prop_assert_eq!(m.jump_ahead(d, b, r), scan(d, nb, nr), "d {} at {},{}", d, x, y);
                        if m.jump_ahead(d, b, r) {
                            let (found, q) = match d {
                                0 => (rows.scan_forward(nr, nb), m.locate_horizontal(d, nb, nr)),
                                1 => (rows.scan_backward(nr, nb), m.locate_horizontal(d, nb, nr)),
                                2 => (cols.scan_forward(nb, nr), m.locate_vertical(d, nb, nr)),
                                _ => (cols.scan_backward(nb, nr), m.locate_vertical(d, nb, nr)),
                            };
                            prop_assert_eq!(Stop::Jump(q), found);
                        }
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
