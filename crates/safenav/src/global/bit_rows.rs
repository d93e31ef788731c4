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

    /// The free cells of a `width` x `height` row-major grid (`free(index)`), as rows (line = y,
    /// bit = x) and as columns (line = x, bit = y), built in one row-major pass (the columns by
    /// transposing on the fly, so the grid is read once, in order).
    pub fn rows_and_columns(
        width: usize,
        height: usize,
        free: impl Fn(usize) -> bool,
    ) -> (Self, Self) {
        let (row_words, col_words) = ((width + 2).div_ceil(64), (height + 2).div_ceil(64));
        let mut rows = vec![0u64; row_words * (height + 2)];
        let mut cols = vec![0u64; col_words * (width + 2)];
        for y in 0..height {
            let row = &mut rows[(y + 1) * row_words..(y + 2) * row_words];
            let (col_word, col_bit) = ((y + 1) / 64, (y + 1) % 64);
            for x in 0..width {
                let f = free(y * width + x) as u64;
                let b = x + 1;
                row[b / 64] |= f << (b % 64);
                cols[(x + 1) * col_words + col_word] |= f << col_bit;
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
        #[test]
        fn scans_match_the_cell_by_cell_definition(
            lines in 1usize..5,
            len in 1usize..200,
            density in 0.0f64..0.6,
            seed in any::<u64>(),
        ) {
            let mut state = seed | 1;
            let cells: Vec<bool> = (0..lines * len)
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    ((state >> 11) as f64 / (1u64 << 53) as f64) >= density
                })
                .collect();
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
            let (by_rows, by_cols) = BitRows::rows_and_columns(len, lines, |i| cells[i]);
            let cols = BitRows::new(len, lines, |x, y| cells[y * len + x]);
            prop_assert_eq!(&by_rows.bits, &rows.bits);
            prop_assert_eq!(&by_cols.bits, &cols.bits);
        }
    }
}
