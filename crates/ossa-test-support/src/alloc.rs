//! The one tracking allocator of the tests: it wraps the system allocator and notes, per
//! thread, how many allocations were made and the largest single request, so tests running in
//! parallel threads do not see each other's allocations.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting per thread. Install it with `#[global_allocator]`.
pub struct Tracking;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

/// Notes one request of `size` bytes on this thread (`try_with`: never during thread teardown).
fn note(size: usize) {
    let _ = COUNT.try_with(|c| c.set(c.get() + 1));
    let _ = LARGEST.try_with(|l| l.set(l.get().max(size)));
}

// SAFETY: every method forwards to the system allocator with the caller's arguments unchanged,
// so `Tracking` upholds `GlobalAlloc`'s contract exactly as `System` does; it only notes sizes
// in const-initialized thread-local `Cell`s (which never allocate).
unsafe impl GlobalAlloc for Tracking {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        // SAFETY: the caller's `layout` meets `GlobalAlloc::alloc`'s contract; passed through.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` (through `alloc`/`realloc` here) with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        // SAFETY: `ptr` came from `System` with `layout`; the caller guarantees `new_size`'s
        // contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// How many allocations (and reallocations) `f` makes on this thread, and its result. Counts
/// only when [`Tracking`] is the global allocator (otherwise always 0).
pub fn allocations<T>(f: impl FnOnce() -> T) -> (usize, T) {
    let before = COUNT.with(Cell::get);
    let out = f();
    (COUNT.with(Cell::get) - before, out)
}

/// The largest single allocation `f` makes on this thread, in bytes, and its result.
pub fn largest_allocation<T>(f: impl FnOnce() -> T) -> (usize, T) {
    LARGEST.with(|l| l.set(0));
    let out = f();
    (LARGEST.with(Cell::get), out)
}

/// Whether [`Tracking`] counts in this process (a test that asserts "no allocation" first
/// checks that a `Vec` push is counted, so it cannot pass by measuring nothing).
#[must_use]
pub fn is_counting() -> bool {
    let (n, _) = allocations(|| std::hint::black_box(vec![1u8; 16]));
    n > 0
}
