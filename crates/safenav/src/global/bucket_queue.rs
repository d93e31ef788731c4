//! The A* open list in front of the heap: buckets on `f`, so the heap only ever holds the
//! entries of the lowest bucket.
//!
//! On a large map the frontier holds tens of thousands of entries and a heap pop walks
//! `log4(n)` levels of unpredictable comparisons. A* pops keys in nearly increasing order
//! (exactly increasing with a consistent heuristic, up to rounding), so almost every push lands
//! in a bucket above the current one: an O(1) append to a vector. When the current bucket is
//! used up, the next non-empty one is sorted once (a branch-predictable sort of a contiguous
//! run) and then read in order; a push into the current bucket or below it (rounding, or the
//! paper's priority-only safety term, whose `f` is not monotone) goes into a small heap beside
//! the run, and each pop takes the smaller of the two heads.
//!
//! The pop order is *exactly* the plain heap's: the bucket number `floor(f / width)` never
//! decreases as the key grows, so every entry of the current run and heap is smaller than every
//! entry outside them, and among them the full 128-bit key (`f`, larger `g`, index) decides, as
//! before. Paths and tie-breaking are therefore identical to a plain heap (property-tested
//! against it).

use crate::global::open_list::{OpenEntry, OpenList};

/// Buckets per cell of `f`: narrow enough that a bucket holds a small slice of the frontier.
const BUCKETS_PER_CELL: f64 = 8.0;

/// Buckets in the ring above the current one (a power of two); entries farther up wait in an
/// unsorted overflow list, redistributed when the ring runs empty.
const RING: usize = 1024;

/// A min-priority queue of [`OpenEntry`] with the same pop order as [`OpenList`].
#[derive(Debug, Clone)]
pub(crate) struct BucketQueue {
    /// The current bucket, sorted; `run[run_pos..]` are still queued.
    run: Vec<OpenEntry>,
    run_pos: usize,
    /// Every other entry whose bucket is at most `current` (pushed after its run was sorted).
    heap: OpenList,
    /// Bucket `b` in `current + 1 ..= window_end` lives at `ring[b % RING]`.
    ring: Vec<Vec<OpenEntry>>,
    /// Entries in the ring.
    in_ring: usize,
    /// Entries whose bucket is above `window_end`.
    overflow: Vec<OpenEntry>,
    /// Scratch for the overflow while it is redistributed.
    spare: Vec<OpenEntry>,
    /// The heap's bucket.
    current: u64,
    /// The ring's last bucket, fixed while the ring holds entries (at most `current + RING`
    /// when set): every overflow entry is above every ring entry.
    window_end: u64,
}

impl Default for BucketQueue {
    fn default() -> Self {
        Self {
            run: Vec::new(),
            run_pos: 0,
            heap: OpenList::default(),
            ring: vec![Vec::new(); RING],
            in_ring: 0,
            overflow: Vec::new(),
            spare: Vec::new(),
            current: 0,
            window_end: 0,
        }
    }
}

/// The bucket of priority `f` (>= 0): monotone in `f`, saturating for huge values (through
/// i64, whose saturating conversion is a few instructions shorter than u64's).
#[inline]
fn bucket(f: f64) -> u64 {
    (f * BUCKETS_PER_CELL) as i64 as u64
}

impl BucketQueue {
    /// Empties the queue, keeping its buffers.
    pub fn clear(&mut self) {
        self.run.clear();
        self.run_pos = 0;
        self.heap.clear();
        if self.in_ring > 0 {
            for b in &mut self.ring {
                b.clear();
            }
            self.in_ring = 0;
        }
        self.overflow.clear();
        // The next first push sets the window.
        self.current = 0;
        self.window_end = 0;
    }

    fn is_empty(&self) -> bool {
        self.run_pos >= self.run.len()
            && self.heap.is_empty()
            && self.in_ring == 0
            && self.overflow.is_empty()
    }

    /// Inlined into the search loop: the common case is an append to a ring bucket.
    #[inline(always)]
    pub fn push(&mut self, e: OpenEntry) {
        let b = bucket(e.f());
        if b > self.current && b <= self.window_end {
            self.ring[(b as usize) & (RING - 1)].push(e);
            self.in_ring += 1;
        } else {
            self.push_other(e, b);
        }
    }

    /// A push into the current bucket (the heap), or above the window.
    #[inline(never)]
    fn push_other(&mut self, e: OpenEntry, b: u64) {
        if b <= self.current {
            self.heap.push(e);
        } else if self.is_empty() {
            // The first entry (or the first after the queue ran dry) sets the window.
            self.current = b;
            self.window_end = b.saturating_add(RING as u64);
            self.heap.push(e);
        } else {
            self.overflow.push(e);
        }
    }

    /// The smallest entry.
    #[cfg(test)]
    pub fn pop(&mut self) -> Option<OpenEntry> {
        self.pop_live(|_| false)
    }

    /// The smallest entry, except that entries whose index `dead` reports (closed nodes: the
    /// search would pop and skip them) may be dropped instead when their bucket is sorted.
    /// `dead` must stay true for an index once true (a closed node stays closed), so the
    /// entries returned are exactly the live ones of [`BucketQueue::pop`]'s sequence, in order.
    #[inline]
    pub fn pop_live(&mut self, dead: impl Fn(u32) -> bool) -> Option<OpenEntry> {
        loop {
            match (self.run.get(self.run_pos), self.heap.peek()) {
                (Some(&r), Some(h)) if h < r => return self.heap.pop(),
                (Some(&r), _) => {
                    self.run_pos += 1;
                    return Some(r);
                }
                (None, Some(_)) => return self.heap.pop(),
                (None, None) => {
                    if !self.refill(&dead) {
                        return None;
                    }
                }
            }
        }
    }

    /// Puts an entry above the current bucket into the ring or the overflow.
    fn place_above(&mut self, e: OpenEntry) {
        let b = bucket(e.f());
        if b <= self.window_end {
            self.ring[(b as usize) & (RING - 1)].push(e);
            self.in_ring += 1;
        } else {
            self.overflow.push(e);
        }
    }

    /// Makes the lowest non-empty bucket the run (the run and the heap being empty); false if
    /// nothing is left.
    #[cold]
    fn refill(&mut self, dead: &impl Fn(u32) -> bool) -> bool {
        if self.in_ring == 0 {
            let Some(lowest) = self.overflow.iter().map(|e| bucket(e.f())).min() else {
                return false;
            };
            // The window restarts just below the lowest waiting bucket.
            self.current = lowest - 1;
            self.window_end = self.current.saturating_add(RING as u64);
            // Copied, not swapped, so that each buffer only ever grows to its own largest use
            // and a warm planner repeating its queries allocates nothing.
            self.spare.clear();
            self.spare.extend_from_slice(&self.overflow);
            self.overflow.clear();
            let mut waiting = std::mem::take(&mut self.spare);
            for &e in &waiting {
                self.place_above(e);
            }
            waiting.clear();
            self.spare = waiting;
        }
        loop {
            self.current += 1;
            let slot = &mut self.ring[(self.current as usize) & (RING - 1)];
            if !slot.is_empty() {
                self.in_ring -= slot.len();
                // Copied into the run (each buffer keeps its own capacity: no allocation once
                // warm) without the entries of closed nodes (in open rooms about half: a node
                // reached again at a lower cost left its older entry behind), then sorted once.
                self.run.clear();
                self.run
                    .extend(slot.iter().copied().filter(|e| !dead(e.index())));
                slot.clear();
                self.run.sort_unstable();
                self.run_pos = 0;
                return true;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]
        /// Any interleaving of pushes and pops gives exactly the plain heap's pop sequence:
        /// keys near the last popped one (A*'s pattern), below it (priority mode, rounding),
        /// far above it (the overflow), equal `f` with different `g`, and repeated entries.
        #[test]
        fn pops_exactly_like_the_heap(
            ops in prop::collection::vec((0u8..11, 0u32..4000, 0u32..64, 0u32..50), 1..800),
        ) {
            let mut q = BucketQueue::default();
            let mut h = OpenList::default();
            let mut last_f = 0.0f64;
            for (kind, a, b, index) in ops {
                if kind < 4 {
                    let (x, y) = (q.pop(), h.pop());
                    prop_assert_eq!(x, y);
                    if let Some(e) = x {
                        last_f = e.f();
                    }
                    continue;
                }
                let f = match kind {
                    4..=6 => last_f + a as f64 * 0.01,            // just above
                    7 => (last_f - a as f64 * 0.01).max(0.0),      // below
                    8 => last_f + a as f64 * 0.05,                 // across the window's end
                    9 => last_f + a as f64 * 50.0,                 // far above: overflow
                    _ => (a / 100) as f64,                         // coarse: many equal f
                };
                let e = OpenEntry::new(f, b as f64 * 0.5, index);
                q.push(e);
                h.push(e);
            }
            loop {
                let (x, y) = (q.pop(), h.pop());
                prop_assert_eq!(x, y);
                if x.is_none() {
                    break;
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// With a `dead` predicate that only ever turns true (as closing nodes does), the live
        /// entries come out exactly as the heap's live entries.
        #[test]
        fn pop_live_skips_only_dead_entries(
            ops in prop::collection::vec((0u8..10, 0u32..4000, 0u32..64, 0u32..60), 1..800),
        ) {
            let mut q = BucketQueue::default();
            let mut h = OpenList::default();
            let closed = std::cell::RefCell::new(std::collections::HashSet::new());
            let mut last_f = 0.0f64;
            let mut heap_live = Vec::new();
            let mut queue_live = Vec::new();
            for (kind, a, b, index) in ops {
                if kind < 4 {
                    // Close one more index every few pops, like an expansion.
                    if a % 3 == 0 {
                        closed.borrow_mut().insert(a % 60);
                    }
                    let dead = |i: u32| closed.borrow().contains(&i);
                    if let Some(e) = q.pop_live(dead) {
                        last_f = e.f();
                        if !dead(e.index()) {
                            queue_live.push(e);
                        }
                    }
                    // The heap pops until it has returned as many live entries.
                    while heap_live.len() < queue_live.len() {
                        let Some(e) = h.pop() else { break };
                        if !dead(e.index()) {
                            heap_live.push(e);
                        }
                    }
                    continue;
                }
                let f = match kind {
                    4..=6 => last_f + a as f64 * 0.01,
                    7 => (last_f - a as f64 * 0.01).max(0.0),
                    8 => last_f + a as f64 * 0.05,
                    _ => last_f + a as f64 * 50.0,
                };
                let e = OpenEntry::new(f, b as f64 * 0.5, index);
                q.push(e);
                h.push(e);
            }
            prop_assert_eq!(&queue_live, &heap_live);
        }
    }

    #[test]
    fn clear_empties_and_reuses() {
        let mut q = BucketQueue::default();
        for i in 0..100u32 {
            q.push(OpenEntry::new(i as f64 * 3.7, 0.0, i));
        }
        assert_eq!(q.pop().map(|e| e.index()), Some(0));
        q.clear();
        assert_eq!(q.pop(), None);
        q.push(OpenEntry::new(5.0, 1.0, 7));
        q.push(OpenEntry::new(2.0, 1.0, 8));
        assert_eq!(q.pop().map(|e| e.index()), Some(8));
        assert_eq!(q.pop().map(|e| e.index()), Some(7));
        assert_eq!(q.pop(), None);
    }
}
