//! Test support (feature `testing`, for the workspace's tests only): a global allocator that
//! counts the heap allocations of the current thread, so tests can assert that the hot path
//! (`fmi2DoStep`, `fmi2SetReal`, `fmi2GetReal`, a model's `do_step`) allocates nothing.
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: fmi_cs::testing::CountingAlloc = fmi_cs::testing::CountingAlloc;
//! let before = fmi_cs::testing::allocs();
//! // ... the code under test ...
//! assert_eq!(fmi_cs::testing::allocs() - before, 0);
//! ```

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Forwards to the system allocator and counts allocations per thread.
pub struct CountingAlloc;

thread_local! {
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded to the system allocator unchanged; the counter is a
// const-initialized thread-local Cell, which does not allocate.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Heap allocations made by the current thread so far (when [`CountingAlloc`] is the
/// global allocator).
pub fn allocs() -> u64 {
    ALLOCS.with(|c| c.get())
}
