//! cargo-fuzz target: the `style` body of `fewlines::fuzzing` (docs/fuzzing.md).
#![no_main]

#[global_allocator]
static ALLOC: fewlines_fuzz::Capped = fewlines_fuzz::Capped;

libfuzzer_sys::fuzz_target!(|data: &[u8]| fewlines::fuzzing::style(data));
