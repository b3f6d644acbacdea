//! Prints the wall time of each phase of `fewlines image` for one file, for
//! finding where a whole-process run spends its time:
//! `cargo run --release --example phase_times -- IMAGE`.

use fewlines::pipeline::ImagePipeline;
use fewlines::raster::{cluster, extract, fields, gradient, load, ridge, ImageOptions};
use std::time::Instant;

fn main() {
    let path = std::env::args().nth(1).expect("usage: phase_times IMAGE");
    let opts = ImageOptions::default();
    let t = Instant::now();
    let mut last = 0.0;
    let mut lap = |name: &str| {
        let now = t.elapsed().as_secs_f64() * 1e3;
        println!("{name:>12}: {:7.1} ms", now - last);
        last = now;
    };
    let loaded = load::load_image(path.as_ref(), &opts.limits()).expect("load");
    lap("decode");
    let (w, h) = (
        loaded.image.width() as usize,
        loaded.image.height() as usize,
    );
    let lum = load::luminance(&loaded.image);
    lap("luminance");
    let grad = gradient::sobel(&lum, w, h);
    lap("gradient");
    let f = fields::compute_fields(&grad, &opts.field_params());
    lap("fields");
    let r = ridge::find_ridges(&f.likelihood, w, h, opts.ridge_low);
    lap("ridges");
    let params = opts.link_params().cluster_params();
    let c = cluster::cluster_ridges(&r, &f.likelihood, &params);
    lap("clusters");
    let mut scratch = extract::Scratch::new(w * h);
    let n: usize = c
        .iter()
        .map(|c| usize::from(extract::main_path(c, &r, &mut scratch).is_some()))
        .sum();
    lap("extract(1t)");
    let mut pipeline = ImagePipeline::from_loaded(loaded, "", opts.clone());
    pipeline.run().expect("CPU backend");
    lap("all stages");
    let drawing = pipeline.drawing().expect("CPU backend");
    lap("strokes");
    let svg = fewlines::render::svg::to_string(&drawing);
    lap("svg");
    fewlines::render::write_atomic("/tmp/phase_times.svg".as_ref(), svg.as_bytes()).unwrap();
    lap("write");
    println!("{n} paths, {} strokes", drawing.strokes.len());
}
