//! Prints the wall time of each phase of `fewlines image` at the defaults
//! (contour linking, colour gradient) for one file, for finding where a
//! whole-process run spends its time:
//! `cargo run --release --example phase_times -- IMAGE [REPEATS]`.
//! Each phase is run REPEATS times (default 5); the median is printed, and
//! the first run's time (cold: fresh allocations fault their pages in, as
//! in a whole process) beside it.

use fewlines::raster::colour::{GradientKind, Planes};
use fewlines::raster::{fields, link, load, ridge, stages, ImageOptions};
use std::time::Instant;

thread_local! {
    static FIRST: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
}

fn median_ms<T>(repeats: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats {
        let t = Instant::now();
        let out = f();
        times.push(t.elapsed().as_secs_f64() * 1e3);
        last = Some(out);
    }
    FIRST.with(|c| c.set(times[0]));
    times.sort_by(f64::total_cmp);
    (times[repeats / 2], last.expect("at least one repeat"))
}

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: phase_times IMAGE [REPEATS]");
    let repeats: usize = args.next().map_or(5, |r| r.parse().expect("REPEATS"));
    let opts = ImageOptions::default();
    let mut total = 0.0;
    let mut lap = |name: &str, ms: f64| {
        total += ms;
        let first = FIRST.with(|c| c.get());
        println!("{name:>12}: {ms:7.1} ms   (first {first:6.1} ms)");
    };
    let (ms, loaded) = median_ms(repeats, || {
        load::load_image(path.as_ref(), &opts.limits()).expect("load")
    });
    lap("decode", ms);
    let image = &loaded.image;
    let (w, h) = (image.width() as usize, image.height() as usize);
    let (ms, planes) = median_ms(repeats, || Planes::of(image, GradientKind::Colour));
    lap("planes", ms);
    let (ms, grad) = median_ms(repeats, || planes.gradient(w, h));
    lap("gradient", ms);
    let (ms, f) = median_ms(repeats, || {
        fields::compute_fields(&grad, &opts.field_params())
    });
    lap("fields", ms);
    let (ms, r) = median_ms(repeats, || {
        ridge::find_ridges(&f.likelihood, w, h, opts.ridge_low)
    });
    lap("ridges", ms);
    let colour: Vec<&[f32]> = planes
        .lab
        .as_ref()
        .expect("colour planes")
        .iter()
        .map(Vec::as_slice)
        .collect();
    let (ms, sides) = median_ms(repeats, || {
        link::sides::side_factors(&r, &colour, opts.small_kernel, None)
    });
    lap("sides", ms);
    let (ms, surround) = median_ms(repeats, || {
        link::salience::surround(&r, &f.likelihood, opts.large_kernel)
    });
    println!("{:>12}: {ms:7.1} ms (within linking)", "surround");
    let trace = link::trace::TraceParams {
        floor: opts.ridge_low,
        continuation: link::CONTINUATION,
        bridge: opts.large_kernel,
    };
    let (ms, chains) = median_ms(repeats, || {
        link::trace::trace_chains(&r, &f.likelihood, &trace)
    });
    println!("{:>12}: {ms:7.1} ms (within linking)", "tracing");
    let (ms, _) = median_ms(repeats, || {
        chains
            .iter()
            .map(|c| link::salience::salience(&c.pixels, &f.likelihood, &surround, Some(&sides)))
            .sum::<f32>()
    });
    println!("{:>12}: {ms:7.1} ms (within linking)", "salience");
    let (ms, linked) = median_ms(repeats, || {
        link::link(&r, &f.likelihood, Some(&sides), &stages::link_key(&opts))
    });
    lap("linking", ms);
    let cut = stages::cut(&linked, &opts).expect("contour linking");
    let (ms, strokes) = median_ms(repeats, || stages::strokes(&cut, &r, &f, &opts));
    lap("strokes", ms);
    println!("{:>12}: {total:7.1} ms", "sum");
    let mut pipeline = fewlines::pipeline::ImagePipeline::from_loaded(loaded, "", opts.clone());
    let drawing = pipeline.drawing().expect("CPU backend");
    let (ms, svg) = median_ms(repeats, || fewlines::render::svg::to_string(&drawing));
    println!("{:>12}: {ms:7.1} ms", "svg");
    let (ms, ()) = median_ms(repeats, || {
        fewlines::render::write_atomic("/tmp/phase_times.svg".as_ref(), svg.as_bytes()).unwrap()
    });
    println!("{:>12}: {ms:7.1} ms", "write");
    println!(
        "{} paths, {} strokes ({} in the drawing)",
        linked.paths.len(),
        strokes.len(),
        drawing.strokes.len()
    );
}
