//! The A* open list: a 4-ary min-heap of 16-byte entries with integer keys.
//!
//! `f` is stored as its IEEE bits, which order like the numbers for the non-negative values A*
//! uses, so comparisons are plain integer compares; ties break toward larger `g` (kept in single
//! precision, which only affects the order among equal `f`, never which paths are optimal).

/// One open-list entry, packed into one 128-bit key so that comparisons are single branch-free
/// integer compares: `[f bits: 64][!(g as f32) bits: 32][index: 32]`. The index makes the order
/// total (and deterministic).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct OpenEntry(u128);

impl OpenEntry {
    /// An entry for `index` with priority `f` (>= 0) and path cost `g` (>= 0).
    #[inline]
    pub fn new(f: f64, g: f64, index: u32) -> Self {
        let tie = !(g as f32).to_bits();
        Self(((f.to_bits() as u128) << 64) | ((tie as u128) << 32) | index as u128)
    }

    /// The padded cell index.
    #[inline]
    pub fn index(self) -> u32 {
        self.0 as u32
    }

    /// The priority `f`.
    #[inline]
    pub fn f(self) -> f64 {
        f64::from_bits((self.0 >> 64) as u64)
    }

    #[inline]
    fn key(&self) -> u128 {
        self.0
    }
}

/// A 4-ary min-heap keyed on `(f, larger g first)`.
#[derive(Debug, Clone, Default)]
pub(crate) struct OpenList {
    heap: Vec<OpenEntry>,
}

impl OpenList {
    pub fn clear(&mut self) {
        self.heap.clear();
    }

    #[inline]
    pub fn push(&mut self, e: OpenEntry) {
        let mut i = self.heap.len();
        self.heap.push(e);
        let key = e.key();
        while i > 0 {
            let parent = (i - 1) / 4;
            if self.heap[parent].key() <= key {
                break;
            }
            self.heap[i] = self.heap[parent];
            i = parent;
        }
        self.heap[i] = e;
    }

    #[inline]
    pub fn pop(&mut self) -> Option<OpenEntry> {
        let last = self.heap.pop()?;
        if self.heap.is_empty() {
            return Some(last);
        }
        let top = self.heap[0];
        let n = self.heap.len();
        let key = last.key();
        let mut i = 0;
        loop {
            let first = 4 * i + 1;
            if first >= n {
                break;
            }
            let end = (first + 4).min(n);
            let mut best = first;
            let mut best_key = self.heap[first].key();
            for c in first + 1..end {
                let k = self.heap[c].key();
                if k < best_key {
                    best = c;
                    best_key = k;
                }
            }
            if best_key >= key {
                break;
            }
            self.heap[i] = self.heap[best];
            i = best;
        }
        self.heap[i] = last;
        Some(top)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_order_with_ties_to_larger_g() {
        let mut o = OpenList::default();
        let items = [
            (5.0, 1.0, 0),
            (3.0, 2.0, 1),
            (3.0, 2.5, 2),
            (7.0, 0.0, 3),
            (0.5, 0.0, 4),
        ];
        for (f, g, i) in items {
            o.push(OpenEntry::new(f, g, i));
        }
        for k in 0..50u32 {
            o.push(OpenEntry::new(10.0 + (k * 7 % 13) as f64, 0.0, 100 + k));
        }
        let order: Vec<u32> = std::iter::from_fn(|| o.pop()).map(|e| e.index()).collect();
        assert_eq!(&order[..5], &[4, 2, 1, 0, 3]);
        assert_eq!(order.len(), 55);
    }
}
