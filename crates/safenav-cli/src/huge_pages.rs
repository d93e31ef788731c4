//! The tool's global allocator: the system allocator, with every large buffer advised to the
//! kernel's transparent huge pages (Linux `madvise(MADV_HUGEPAGE)`; elsewhere the system
//! allocator alone).
//!
//! Why: a building-size map fills tens of MB of fresh arrays (clearance, risk, the search
//! graph and its workspace: 77 MB for `../shared/data/ros/warehouse.yaml`), and in a fresh
//! process each 4 KiB page of them costs a page fault on first touch. Debian's default THP
//! mode is `madvise`, so those arrays got small pages: 21k page faults, a third of the whole
//! `plan` command (0.14-0.23 s on warehouse). Advised, the same arrays take 2 MiB pages: about
//! 8k faults and mostly 0.09-0.15 s (`docs/performance.md`, 2026-12-23, second session). Small
//! allocations, which are most of them, are passed through untouched.

use std::alloc::{GlobalAlloc, Layout, System};

/// The system allocator, advising large blocks to huge pages.
pub struct HugePageAlloc;

/// Blocks from this size up are advised (bytes): a block of at least one huge page may hold a
/// whole aligned one.
#[cfg_attr(not(target_os = "linux"), allow(dead_code))]
const ADVISE_FROM_BYTES: usize = 2 << 20;

/// The x86-64 and aarch64 (4 KiB base page) transparent huge page size (bytes).
#[cfg(target_os = "linux")]
const HUGE_PAGE_BYTES: usize = 2 << 20;

/// Advises the whole huge pages inside `[ptr, ptr + size)` to transparent huge pages. A hint
/// only: the kernel may ignore it (THP off, no huge page free), and the block stays valid
/// either way, so its result is not checked.
#[inline]
fn advise(ptr: *mut u8, size: usize) {
    #[cfg(target_os = "linux")]
    if !ptr.is_null() && size >= ADVISE_FROM_BYTES {
        let start = (ptr as usize).next_multiple_of(HUGE_PAGE_BYTES);
        let end = (ptr as usize + size) & !(HUGE_PAGE_BYTES - 1);
        if end > start {
            // SAFETY: [start, end) lies inside the block the system allocator has just handed
            // out and nothing else owns; MADV_HUGEPAGE changes how its pages are backed, never
            // its contents or validity (the kernel keeps a zero-filled page zero-filled).
            unsafe {
                libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (ptr, size);
}

// SAFETY: every call is forwarded to `System` with the caller's arguments unchanged; `advise`
// only hints the kernel about memory the returned block owns.
unsafe impl GlobalAlloc for HugePageAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded under the caller's contract.
        let ptr = unsafe { System.alloc(layout) };
        advise(ptr, layout.size());
        ptr
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded under the caller's contract.
        let ptr = unsafe { System.alloc_zeroed(layout) };
        advise(ptr, layout.size());
        ptr
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded under the caller's contract.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: forwarded under the caller's contract.
        let new = unsafe { System.realloc(ptr, layout, new_size) };
        advise(new, new_size);
        new
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_and_small_blocks_stay_usable_and_zeroed() {
        for size in [16, ADVISE_FROM_BYTES - 1, ADVISE_FROM_BYTES, 9 << 20] {
            let layout = Layout::from_size_align(size, 64).unwrap();
            // SAFETY: a non-zero size and a valid alignment; freed below with the same layout.
            unsafe {
                let p = HugePageAlloc.alloc_zeroed(layout);
                assert!(!p.is_null());
                let block = std::slice::from_raw_parts_mut(p, size);
                assert!(block.iter().all(|&b| b == 0), "size {size}: not zeroed");
                block[0] = 7;
                block[size - 1] = 9;
                let q = HugePageAlloc.realloc(p, layout, size * 2);
                assert!(!q.is_null());
                assert_eq!(
                    (*q, *q.add(size - 1)),
                    (7, 9),
                    "size {size}: realloc lost data"
                );
                HugePageAlloc.dealloc(q, Layout::from_size_align(size * 2, 64).unwrap());
            }
        }
    }
}
