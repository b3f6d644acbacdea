//! The allocator's settings for one run of the command (glibc only).
//!
//! A drawing's per-pixel stages allocate and free planes of one to a few
//! megabytes, one after another. glibc serves each block above its mmap
//! threshold (128 kB at first, rising to at most 32 MB as blocks are
//! freed) with a fresh mapping, so every plane's pages fault in anew: a
//! third of the page faults of a 512² drawing. With the threshold fixed at
//! [`RECYCLED_UP_TO`], and the heap keeping up to [`KEPT_FREE`] of freed
//! memory, such planes reuse the heap's memory instead; blocks above it
//! (the planes of a 2048² photograph) are still mapped and returned at
//! once. The price is the memory kept: about 1.5 MB more at the peak of a
//! 512² drawing, 5 MB less at 2048² (BENCHMARKS.md, "CPU speed").

/// Blocks up to this size come from (and return to) the heap.
pub const RECYCLED_UP_TO: usize = 8 << 20;

/// Free memory the heap keeps at its top before returning it.
pub const KEPT_FREE: usize = 4 << 20;

/// Applies the settings; call once, first thing, before the threads start.
pub fn tune() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        let (recycled, kept) = (RECYCLED_UP_TO as libc::c_int, KEPT_FREE as libc::c_int);
        // SAFETY: mallopt only sets allocator parameters; it is called
        // before any other thread exists, and its result (0 where a value
        // is refused) leaves glibc's defaults, which are correct too.
        #[allow(unsafe_code)]
        unsafe {
            libc::mallopt(libc::M_MMAP_THRESHOLD, recycled);
            libc::mallopt(libc::M_TRIM_THRESHOLD, kept);
        }
    }
}
