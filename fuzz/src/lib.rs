//! What the fuzz targets share: an allocator that turns an allocation over
//! the 1 GiB budget into a crash libFuzzer records, whatever
//! sanitizer the targets are built with (docs/fuzzing.md).

use std::alloc::{GlobalAlloc, Layout, System};
use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The most bytes one allocation, or all live allocations together, may take.
pub const LIMIT: usize = 1 << 30;

static LIVE: AtomicUsize = AtomicUsize::new(0);

/// The system allocator, aborting the process on going over [`LIMIT`].
pub struct Capped;

fn take(bytes: usize) {
    let live = LIVE.fetch_add(bytes, Ordering::Relaxed) + bytes;
    if bytes > LIMIT || live > LIMIT {
        // stderr is unbuffered: this writes without allocating.
        let _ = std::io::stderr().write_all(b"\n==fewlines-fuzz== allocation over 1 GiB\n");
        std::process::abort();
    }
}

fn give(bytes: usize) {
    LIVE.fetch_sub(bytes, Ordering::Relaxed);
}

// SAFETY: every call is passed on to `System` unchanged; the counter only
// observes sizes.
unsafe impl GlobalAlloc for Capped {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        take(layout.size());
        System.alloc(layout)
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        take(layout.size());
        System.alloc_zeroed(layout)
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        give(layout.size());
        System.dealloc(ptr, layout)
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        take(new_size);
        let p = System.realloc(ptr, layout, new_size);
        if p.is_null() {
            give(new_size);
        } else {
            give(layout.size());
        }
        p
    }
}
