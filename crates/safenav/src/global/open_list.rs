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

/// Four entries on one 64-byte cache line: the four children of a heap node.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
struct Line([OpenEntry; 4]);

impl Default for OpenEntry {
    fn default() -> Self {
        Self(u128::MAX)
    }
}

/// Offset of the root in the line storage: logical node `i` lives at slot `i + ROOT_SLOT`, so
/// that its children `4i + 1 ..= 4i + 4` are exactly line `i + 1`, and a pop reads one cache
/// line per level instead of two (the heap itself, its shape and its order, is the plain
/// 4-ary heap).
const ROOT_SLOT: usize = 3;

/// A 4-ary min-heap keyed on `(f, larger g first)`, cache-line aligned (see [`ROOT_SLOT`]).
#[derive(Debug, Clone, Default)]
pub(crate) struct OpenList {
    lines: Vec<Line>,
    len: usize,
}

impl OpenList {
    pub fn clear(&mut self) {
        self.len = 0;
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The smallest entry, if any.
    #[inline]
    pub fn peek(&self) -> Option<OpenEntry> {
        (self.len > 0).then(|| self.get(0))
    }

    #[inline]
    fn get(&self, i: usize) -> OpenEntry {
        let s = i + ROOT_SLOT;
        self.lines[s / 4].0[s % 4]
    }

    #[inline]
    fn put(&mut self, i: usize, e: OpenEntry) {
        let s = i + ROOT_SLOT;
        self.lines[s / 4].0[s % 4] = e;
    }

    #[inline]
    pub fn push(&mut self, e: OpenEntry) {
        let mut i = self.len;
        let slots = i + ROOT_SLOT + 1;
        if slots > self.lines.len() * 4 {
            self.lines.push(Line::default());
        }
        self.len += 1;
        let key = e.key();
        while i > 0 {
            let parent = (i - 1) / 4;
            let p = self.get(parent);
            if p.key() <= key {
                break;
            }
            self.put(i, p);
            i = parent;
        }
        self.put(i, e);
    }

    #[inline]
    pub fn pop(&mut self) -> Option<OpenEntry> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        let n = self.len;
        let last = self.get(n);
        if n == 0 {
            return Some(last);
        }
        let top = self.get(0);
        let key = last.key();
        let mut i = 0;
        loop {
            let first = 4 * i + 1;
            if first >= n {
                break;
            }
            // The children are line `i + 1`; slots past the end are not compared.
            let kids = &self.lines[i + 1].0;
            let count = (n - first).min(4);
            let mut best = 0;
            let mut best_key = kids[0].key();
            for (c, kid) in kids.iter().enumerate().take(count).skip(1) {
                let k = kid.key();
                if k < best_key {
                    best = c;
                    best_key = k;
                }
            }
            if best_key >= key {
                break;
            }
            let moved = kids[best];
            self.put(i, moved);
            i = first + best;
        }
        self.put(i, last);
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
