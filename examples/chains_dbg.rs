//! Prints the traced chains of an image (a debugging aid for linking).
use fewlines::raster::{colour::Planes, link::trace::*, run_stages, ImageOptions};
fn main() {
    let p = std::env::args().nth(1).unwrap();
    let img = image::open(&p).unwrap();
    let (w, h) = (img.width() as usize, img.height() as usize);
    let opts = ImageOptions::default();
    let st = run_stages(Planes::of(&img, opts.gradient), w, h, &opts).unwrap();
    let chains = trace_chains(
        &st.ridges,
        &st.fields.likelihood,
        &TraceParams {
            floor: 0.0,
            continuation: 0.25,
            bridge: 7.0,
        },
    );
    for c in chains.iter().filter(|c| c.pixels.len() > 5) {
        let f = |i: usize| (i % w, i / w, st.fields.likelihood[i], st.ridges.normal[i]);
        println!(
            "{} px closed {} from {:?} to {:?}",
            c.pixels.len(),
            c.closed,
            f(c.pixels[0]),
            f(*c.pixels.last().unwrap())
        );
    }
}
