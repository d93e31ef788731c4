//! Passability as rows of bits, and the word-at-a-time straight scans of block-based jump point
//! search (Harabor & Grastien 2014): 64 cells per step instead of one.
//!
//! Layout: `lines` rows of `len` cells, stored with a one-cell blocked border (padded row `r + 1`,
//! padded bit `i + 1`), so that a scan always meets a blocked bit before it leaves the row and
//! the rows above and below always exist. A set bit is a free cell.

/// Free cells as bits, one padded row of `words` 64-bit words per line.
#[derive(Debug, Clone)]
pub(crate) struct BitRows {
    words: usize,
    bits: Vec<u64>,
}

/// Where a straight scan stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stop {
    /// At a free cell with a forced neighbour (padded bit index): a jump point.
    Jump(usize),
    /// At a blocked cell (padded bit index): nothing beyond.
    Wall(usize),
}

impl BitRows {
    /// `lines` rows of `len` cells; `free(line, i)` says whether cell `i` of `line` is free
    /// (the reference for [`BitRows::rows_and_columns`] in the tests).
    #[cfg(test)]
    pub fn new(lines: usize, len: usize, free: impl Fn(usize, usize) -> bool) -> Self {
        let words = (len + 2).div_ceil(64);
        let mut bits = vec![0u64; words * (lines + 2)];
        for line in 0..lines {
            let row = &mut bits[(line + 1) * words..(line + 2) * words];
            for i in 0..len {
                if free(line, i) {
                    let b = i + 1;
                    row[b / 64] |= 1 << (b % 64);
                }
            }
        }
        Self { words, bits }
    }

    /// The free cells of a `width` x `height` row-major grid (`cells`, free where `free(cell)`),
    /// as rows (line = y,
    /// bit = x) and as columns (line = x, bit = y). The rows are packed 64 cells at a time; the
    /// columns are the rows transposed in 64 x 64 bit blocks (six rounds of masked swaps per
    /// block), not scattered bit by bit, so that the set-up costs well under a nanosecond a
    /// cell.
    pub fn rows_and_columns<T>(
        width: usize,
        height: usize,
        cells: &[T],
        free: impl Fn(&T) -> bool,
    ) -> (Self, Self) {
        debug_assert_eq!(cells.len(), width * height, "one cell per grid position");
        let (row_words, col_words) = ((width + 2).div_ceil(64), (height + 2).div_ceil(64));
        let mut rows = vec![0u64; row_words * (height + 2)];
        for y in 0..height {
            let row = &mut rows[(y + 1) * row_words..(y + 2) * row_words];
            for (k, chunk) in cells[y * width..(y + 1) * width].chunks(64).enumerate() {
                // One byte per cell first (a loop the compiler vectorises), then eight bytes
                // of 0 / 1 to eight bits by one multiply: byte i lands on bit 56 + i, no carries.
                let mut bytes = [0u8; 64];
                for (b, c) in bytes.iter_mut().zip(chunk) {
                    *b = free(c) as u8;
                }
                let mut word = 0u64;
                for (i, eight) in bytes.chunks_exact(8).enumerate() {
                    let x = u64::from_le_bytes(eight.try_into().unwrap_or_default());
                    word |= (x.wrapping_mul(0x0102_0408_1020_4080) >> 56) << (8 * i);
                }
                // Cell x is padded bit x + 1.
                row[k] |= word << 1;
                if k + 1 < row_words {
                    row[k + 1] |= word >> 63;
                }
            }
        }
        let lines = height + 2;
        let mut cols = vec![0u64; col_words * (width + 2)];
        let mut block = [0u64; 64];
        for rb in 0..col_words {
            for k in 0..row_words {
                for (i, w) in block.iter_mut().enumerate() {
                    let r = rb * 64 + i;
                    *w = if r < lines {
                        rows[r * row_words + k]
                    } else {
                        0
                    };
                }
                transpose64(&mut block);
                for (j, &w) in block.iter().enumerate() {
                    let x = k * 64 + j;
                    if x < width + 2 {
                        cols[x * col_words + rb] = w;
                    }
                }
            }
        }
        (
            Self {
                words: row_words,
                bits: rows,
            },
            Self {
                words: col_words,
                bits: cols,
            },
        )
    }

    /// The padded rows, `words()` words each.
    pub fn bits(&self) -> &[u64] {
        &self.bits
    }

    /// Words per padded row.
    pub fn words(&self) -> usize {
        self.words
    }

    /// Whether padded bit `b` of padded row `r` is free.
    #[inline]
    pub fn free(&self, r: usize, b: usize) -> bool {
        self.bits[r * self.words + b / 64] >> (b % 64) & 1 == 1
    }

    #[inline]
    fn row(&self, r: usize) -> &[u64] {
        &self.bits[r * self.words..(r + 1) * self.words]
    }

    /// Scans padded row `r` towards larger bits from bit `b` (inclusive): the first bit that is
    /// blocked, or free with a forced neighbour (a free cell above or below whose predecessor
    /// along the scan is blocked).
    #[inline]
    pub fn scan_forward(&self, r: usize, b: usize) -> Stop {
        let (cur, above, below) = (self.row(r), self.row(r + 1), self.row(r - 1));
        let mut k = b / 64;
        let mut mask = !0u64 << (b % 64);
        loop {
            let carry = |row: &[u64]| if k > 0 { row[k - 1] >> 63 } else { 0 };
            let prev_a = (above[k] << 1) | carry(above);
            let prev_b = (below[k] << 1) | carry(below);
            let forced = (above[k] & !prev_a) | (below[k] & !prev_b);
            let hits = (forced | !cur[k]) & mask;
            if hits != 0 {
                let q = k * 64 + hits.trailing_zeros() as usize;
                return if cur[k] >> (q % 64) & 1 == 1 {
                    Stop::Jump(q)
                } else {
                    Stop::Wall(q)
                };
            }
            // The padding bit after the last cell is blocked: the loop ends inside the row.
            k += 1;
            mask = !0;
        }
    }

    /// Scans padded row `r` towards smaller bits from bit `b` (inclusive), mirroring
    /// [`BitRows::scan_forward`].
    #[inline]
    pub fn scan_backward(&self, r: usize, b: usize) -> Stop {
        let (cur, above, below) = (self.row(r), self.row(r + 1), self.row(r - 1));
        let last = self.words - 1;
        let mut k = b / 64;
        let mut mask = !0u64 >> (63 - b % 64);
        loop {
            let carry = |row: &[u64]| if k < last { row[k + 1] << 63 } else { 0 };
            let next_a = (above[k] >> 1) | carry(above);
            let next_b = (below[k] >> 1) | carry(below);
            let forced = (above[k] & !next_a) | (below[k] & !next_b);
            let hits = (forced | !cur[k]) & mask;
            if hits != 0 {
                let q = k * 64 + 63 - hits.leading_zeros() as usize;
                return if cur[k] >> (q % 64) & 1 == 1 {
                    Stop::Jump(q)
                } else {
                    Stop::Wall(q)
                };
            }
            // Bit 0 (the padding before the first cell) is blocked: k never goes below 0.
            k -= 1;
            mask = !0;
        }
    }
}

/// Transposes a 64 x 64 bit matrix in place (`a[i]` bit `j` becomes `a[j]` bit `i`): swap the
/// off-diagonal 32 x 32 quadrants, then the 16 x 16 ones inside each, and so on down to single
/// bits, each round one masked exchange per pair of words.
fn transpose64(a: &mut [u64; 64]) {
    let mut j = 32;
    let mut m: u64 = 0x0000_0000_FFFF_FFFF;
    while j != 0 {
        let mut k = 0;
        while k < 64 {
            // Bits j.. of a[k] trade places with bits ..j of a[k + j] (within each 2j block).
            let t = ((a[k] >> j) ^ a[k + j]) & m;
            a[k + j] ^= t;
            a[k] ^= t << j;
            k = (k + j + 1) & !j;
        }
        j >>= 1;
        m ^= m << j;
    }
}

/// Test fixture: `n` cells, each free (`true`) unless an xorshift draw from `seed` falls below
/// `density`.
#[cfg(test)]
pub(crate) fn random_free_cells(n: usize, density: f64, seed: u64) -> Vec<bool> {
    let mut state = seed | 1;
    (0..n)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            ((state >> 11) as f64 / (1u64 << 53) as f64) >= density
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// The same scans, one cell at a time.
    fn naive(free: &dyn Fn(i64, i64) -> bool, r: i64, b: i64, step: i64) -> Stop {
        let mut q = b;
        loop {
            if !free(r, q) {
                return Stop::Wall(q as usize);
            }
            let forced = |dr: i64| free(r + dr, q) && !free(r + dr, q - step);
            if forced(1) || forced(-1) {
                return Stop::Jump(q as usize);
            }
            q += step;
        }
    }

    proptest! {
        /// Rows and columns of larger grids (several 64 x 64 transpose blocks, partial ones at
        /// the edges) against the cell-by-cell construction.
        #[test]
        fn rows_and_columns_match_cell_by_cell(
            w in 1usize..200,
            h in 1usize..200,
            density in 0.0f64..1.0,
            seed in any::<u64>(),
        ) {
            let cells = random_free_cells(w * h, density, seed);
            let (by_rows, by_cols) = BitRows::rows_and_columns(w, h, &cells, |&c| c);
            let rows = BitRows::new(h, w, |y, x| cells[y * w + x]);
            let cols = BitRows::new(w, h, |x, y| cells[y * w + x]);
            prop_assert_eq!(&by_rows.bits, &rows.bits);
            prop_assert_eq!(&by_cols.bits, &cols.bits);
        }

        #[test]
        fn scans_match_the_cell_by_cell_definition(
            lines in 1usize..5,
            len in 1usize..200,
            density in 0.0f64..0.6,
            seed in any::<u64>(),
        ) {
            let cells = random_free_cells(lines * len, density, seed);
            let rows = BitRows::new(lines, len, |l, i| cells[l * len + i]);
            let free = |r: i64, b: i64| {
                r >= 1 && b >= 1 && (r as usize) <= lines && (b as usize) <= len
                    && cells[(r as usize - 1) * len + b as usize - 1]
            };
            for r in 1..=lines {
                for b in 1..=len {
                    prop_assert_eq!(rows.scan_forward(r, b), naive(&free, r as i64, b as i64, 1));
                    prop_assert_eq!(rows.scan_backward(r, b), naive(&free, r as i64, b as i64, -1));
                    prop_assert_eq!(rows.free(r, b), free(r as i64, b as i64));
                }
            }
            let (by_rows, by_cols) = BitRows::rows_and_columns(len, lines, &cells, |&c| c);
            let cols = BitRows::new(len, lines, |x, y| cells[y * len + x]);
            prop_assert_eq!(&by_rows.bits, &rows.bits);
            prop_assert_eq!(&by_cols.bits, &cols.bits);
        }
    }
}
