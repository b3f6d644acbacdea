//! Writes the render bench's 5,000 synthetic strokes as PDF a number of
//! times and prints the file's size, a hash of its bytes and the minimum
//! and median time (for callgrind's instruction counts and quick timings):
//! `cargo run --release --example pdf_encode -- [STYLE] [REPEATS]`.

#[path = "../benches/common/synthetic.rs"]
mod synthetic;

use fewlines::render::{encode, Format, OutputOptions};
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let style = args.next().unwrap_or_else(|| "ink".into());
    let repeats: usize = args.next().map_or(20, |r| r.parse().expect("REPEATS"));
    let drawing = synthetic::synthetic(5000);
    let options = OutputOptions::new(fewlines::style::preset(&style).expect("a style preset"));
    let mut times = Vec::with_capacity(repeats);
    let mut pdf = Vec::new();
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        pdf = encode(&drawing, Format::Pdf, &options).expect("encode").0;
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    // FNV-1a: enough to tell two outputs apart.
    let hash = pdf.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    println!(
        "{style}: {} bytes, hash {hash:016x}, min {:.2} ms, median {:.2} ms",
        pdf.len(),
        times[0],
        times[times.len() / 2]
    );
}
