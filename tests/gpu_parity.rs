//! The GPU stage against the CPU reference on every fixture image: fields
//! within 1e-4 after normalisation, ridge maps equal except at ties, the
//! same strokes within 1 %, and guidance (eqs. (12)–(13)) alike.
//!
//! Without any adapter these tests skip with a message; with
//! `FEWLINES_REQUIRE_GPU=1` (CI, which installs lavapipe) they fail instead.
#![cfg(feature = "gpu")]

use fewlines::gpu::{AdapterPolicy, Gpu, GpuOutput};
use fewlines::pipeline::backend::Backend;
use fewlines::pipeline::ImagePipeline;
use fewlines::raster::colour::{colour_gradient, GradientKind, Planes};
use fewlines::raster::fields::{compute_fields, FieldParams, Fields};
use fewlines::raster::gradient::{sobel, Gradient};
use fewlines::raster::guidance;
use fewlines::raster::ridge::{find_ridges, Ridges};
use fewlines::raster::{load, ImageLimits, ImageOptions};
use kurbo::Point;
use std::path::PathBuf;

/// Absolute tolerance on the normalised fields.
const FIELD_TOL: f32 = 1e-4;

fn gpu() -> Option<&'static Gpu> {
    match Gpu::shared(AdapterPolicy::Any) {
        Ok(g) => Some(g),
        Err(e) if std::env::var("FEWLINES_REQUIRE_GPU").as_deref() == Ok("1") => {
            panic!("FEWLINES_REQUIRE_GPU=1 but no GPU adapter works: {e}")
        }
        Err(e) => {
            eprintln!("skipping GPU parity: {e} (set FEWLINES_REQUIRE_GPU=1 to fail instead)");
            None
        }
    }
}

fn fixtures() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/images");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    assert!(v.len() >= 10, "fixtures missing");
    v
}

fn luminance(path: &std::path::Path) -> (Vec<f32>, usize, usize) {
    let img = load::load_image(path, &ImageLimits::default())
        .unwrap()
        .image;
    let (w, h) = (img.width() as usize, img.height() as usize);
    (load::luminance(&img), w, h)
}

/// The luminance of `fixtures/images/text.png` and its size.
fn text_luminance() -> (Vec<f32>, usize, usize) {
    luminance(
        &fixtures()
            .into_iter()
            .find(|p| p.ends_with("text.png"))
            .unwrap(),
    )
}

/// The largest absolute difference of two fields and where it is.
fn worst(a: &[f32], b: &[f32]) -> (f32, usize) {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (x, y))| ((x - y).abs(), i))
        .fold((0.0, 0), |m, d| if d.0 > m.0 { d } else { m })
}

fn assert_close(name: &str, what: &str, a: &[f32], b: &[f32], tol: f32) {
    let (d, i) = worst(a, b);
    assert!(
        d <= tol,
        "{name}: {what} differs by {d} at pixel {i} (cpu {}, gpu {})",
        a[i],
        b[i]
    );
}

fn assert_gradients_close(name: &str, cpu: &Gradient, gpu: &Gradient) {
    assert_close(name, "ĝ", &cpu.mag, &gpu.mag, 1e-5);
    let flat = |g: &Gradient| g.dir.iter().flatten().copied().collect::<Vec<f32>>();
    assert_close(name, "g/|g|", &flat(cpu), &flat(gpu), 1e-4);
}

fn assert_fields_close(name: &str, cpu: &Fields, gpu: &Fields) {
    assert_eq!((cpu.width, cpu.height), (gpu.width, gpu.height));
    assert_close(
        name,
        "E(h_d)",
        &cpu.error_small,
        &gpu.error_small,
        FIELD_TOL,
    );
    assert_close(
        name,
        "E(h_b)",
        &cpu.error_large,
        &gpu.error_large,
        FIELD_TOL,
    );
    assert_close(name, "L", &cpu.likelihood, &gpu.likelihood, FIELD_TOL);
    assert_close(name, "b", &cpu.blurriness, &gpu.blurriness, FIELD_TOL);
    assert_close(name, "f", &cpu.feature_scale, &gpu.feature_scale, FIELD_TOL);
}

/// Whether the ridge test of pixel `i` is a tie on the CPU's likelihood `l`:
/// one of its comparisons (threshold, Hessian sign, either neighbour along
/// the normal) is decided by less than `tol`, so a rounding difference
/// within the field tolerance may decide it the other way.
fn is_tie(l: &[f32], w: usize, h: usize, i: usize, low: f32, tol: f32) -> bool {
    use fewlines::raster::ridge::{along_normal, hessian_normal, RIDGE_NOISE_FLOOR};
    let v = l[i];
    if (v - low.max(RIDGE_NOISE_FLOOR)).abs() < tol {
        return true;
    }
    let (x, y) = (i % w, i / w);
    let (lambda, n) = hessian_normal(l, w, h, x, y);
    if lambda.abs() < 4.0 * tol {
        return true;
    }
    let (ahead, behind) = along_normal(l, w, h, x, y, n);
    (v - ahead).abs() < tol || (v - behind).abs() < tol
}

/// Ridge maps equal except at ties; returns the number of tie differences.
fn assert_ridges_match(name: &str, l: &[f32], cpu: &Ridges, gpu: &Ridges, low: f32) -> usize {
    let (w, h) = (cpu.width, cpu.height);
    let mut ties = 0;
    for i in 0..w * h {
        if cpu.is_ridge[i] == gpu.is_ridge[i] {
            if cpu.is_ridge[i] {
                let dot = cpu.normal[i][0] * gpu.normal[i][0] + cpu.normal[i][1] * gpu.normal[i][1];
                assert!(dot.abs() > 0.99, "{name}: ridge normal differs at {i}");
            }
            continue;
        }
        assert!(
            is_tie(l, w, h, i, low, 2.0 * FIELD_TOL),
            "{name}: pixel ({}, {}) is a ridge on the {} only, and not at a tie",
            i % w,
            i / w,
            if cpu.is_ridge[i] { "CPU" } else { "GPU" }
        );
        ties += 1;
    }
    ties
}

#[test]
fn gpu_fields_and_ridges_match_the_cpu_on_every_fixture() {
    let Some(gpu) = gpu() else { return };
    let params = FieldParams::default();
    for path in fixtures() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let (lum, w, h) = luminance(&path);
        let grad = sobel(&lum, w, h);
        let cpu = compute_fields(&grad, &params);
        let cpu_ridges = find_ridges(&cpu.likelihood, w, h, 0.0);
        let out: GpuOutput = gpu
            .compute(&Planes::from(lum), w, h, &params, None, Some(0.0))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_gradients_close(&name, &grad, &out.gradient);
        assert_fields_close(&name, &cpu, &out.fields);
        let ties = assert_ridges_match(
            &name,
            &cpu.likelihood,
            &cpu_ridges,
            out.ridges.as_ref().unwrap(),
            0.0,
        );
        let count = cpu_ridges.is_ridge.iter().filter(|&&r| r).count();
        eprintln!("{name}: {w}×{h}, {count} ridge pixels, {ties} differ at ties");
    }
}

#[test]
fn other_kernels_match_too() {
    let Some(gpu) = gpu() else { return };
    let (lum, w, h) = text_luminance();
    for (small, large) in [(2.0, 2.0), (1.5, 4.5), (4.0, 11.0)] {
        let params = FieldParams {
            small_kernel: small,
            large_kernel: large,
        };
        let cpu = compute_fields(&sobel(&lum, w, h), &params);
        let out = gpu
            .compute(&Planes::from(lum.clone()), w, h, &params, None, None)
            .unwrap();
        assert!(out.ridges.is_none());
        assert_fields_close(
            &format!("text.png h_d={small} h_b={large}"),
            &cpu,
            &out.fields,
        );
    }
}

/// The fixtures with colour (some pixel's a* or b* at least 0.05 from
/// grey), their CIELAB planes and size.
fn colour_fixtures() -> Vec<(String, Planes, usize, usize)> {
    let found: Vec<(String, Planes, usize, usize)> = fixtures()
        .into_iter()
        .filter_map(|path| {
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            let img = load::load_image(&path, &ImageLimits::default())
                .unwrap()
                .image;
            let (w, h) = (img.width() as usize, img.height() as usize);
            let planes = Planes::of(&img, GradientKind::Colour);
            let lab = planes.lab.as_ref().unwrap();
            let chroma = lab[1]
                .iter()
                .chain(&lab[2])
                .fold(0.0f32, |m, v| m.max(v.abs()));
            (chroma >= 0.05).then_some((name, planes, w, h))
        })
        .collect();
    let names: Vec<&str> = found.iter().map(|f| f.0.as_str()).collect();
    assert!(
        names.contains(&"coffee.png") && names.len() >= 2,
        "colour fixtures: {names:?}"
    );
    found
}

#[test]
fn the_colour_gradient_and_fields_match_the_cpu_on_colour_fixtures() {
    let Some(gpu) = gpu() else { return };
    let params = FieldParams::default();
    for (name, planes, w, h) in colour_fixtures() {
        let name = format!("{name} (colour)");
        let grad = colour_gradient(planes.lab.as_ref().unwrap(), w, h);
        let cpu = compute_fields(&grad, &params);
        let cpu_ridges = find_ridges(&cpu.likelihood, w, h, 0.0);
        let out = gpu
            .compute(&planes, w, h, &params, None, Some(0.0))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_gradients_close(&name, &grad, &out.gradient);
        assert_fields_close(&name, &cpu, &out.fields);
        let ties = assert_ridges_match(
            &name,
            &cpu.likelihood,
            &cpu_ridges,
            out.ridges.as_ref().unwrap(),
            0.0,
        );
        let count = cpu_ridges.is_ridge.iter().filter(|&&r| r).count();
        eprintln!("{name}: {w}×{h}, {count} ridge pixels, {ties} differ at ties");
        // The same frame again with luminance only: the colour does not stick.
        let plain = gpu
            .compute(
                &Planes::from(planes.luminance.clone()),
                w,
                h,
                &params,
                None,
                None,
            )
            .unwrap();
        assert_gradients_close(
            &format!("{name}, then luminance"),
            &sobel(&planes.luminance, w, h),
            &plain.gradient,
        );
    }
}

#[test]
fn colour_runs_on_the_gpu_through_the_library() {
    if gpu().is_none() {
        return;
    }
    assert_eq!(ImageOptions::default().gradient, GradientKind::Colour);
    for (name, _, w, h) in colour_fixtures() {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("fixtures/images")
            .join(&name);
        let img = load::load_image(&path, &ImageLimits::default())
            .unwrap()
            .image;
        let mut on_gpu = ImagePipeline::new(&img, Backend::Gpu);
        let gpu = on_gpu.drawing().unwrap();
        assert_eq!(on_gpu.backend_report().used(), "gpu", "{name}");
        let mut on_cpu = ImagePipeline::new(&img, Backend::Cpu);
        let cpu = on_cpu.drawing().unwrap();
        assert_eq!(on_cpu.backend_report().used(), "cpu", "{name}");
        let fields = |p: &ImagePipeline| p.stages().unwrap().fields.clone();
        assert_fields_close(&name, &fields(&on_cpu), &fields(&on_gpu));
        let (nc, ng) = (cpu.strokes.len(), gpu.strokes.len());
        assert!(
            nc.abs_diff(ng) <= nc / 100,
            "{name}: {nc} strokes on the CPU, {ng} on the GPU"
        );
        let (lc, lg) = (total_length(&cpu), total_length(&gpu));
        assert!(
            (lc - lg).abs() <= 0.01 * lc.max(1.0),
            "{name}: stroke length {lc:.1} px on the CPU, {lg:.1} on the GPU"
        );
        eprintln!("{name} (colour): {nc} / {ng} strokes, {lc:.1} / {lg:.1} px");
        // Guided, renormalisation included.
        let curves = vec![vec![
            Point::new(0.1 * w as f64, 0.2 * h as f64),
            Point::new(0.5 * w as f64, 0.6 * h as f64),
            Point::new(0.9 * w as f64, 0.4 * h as f64),
        ]];
        let guided = |backend| {
            let mut p = ImagePipeline::new(&img, backend);
            p.set_guidance(Some(curves.clone()));
            p.run().unwrap();
            p
        };
        let (g, c) = (guided(Backend::Gpu), guided(Backend::Cpu));
        let used = |p: &ImagePipeline| p.backend_report().used();
        assert_eq!((used(&g), used(&c)), ("gpu", "cpu"));
        let gradient = |p: &ImagePipeline| p.stages().unwrap().gradient.clone();
        assert_gradients_close(&format!("guided {name}"), &gradient(&c), &gradient(&g));
        assert_fields_close(&format!("guided {name}"), &fields(&c), &fields(&g));
    }
}

/// Total length of a drawing's stroke curves, in pixels.
fn total_length(d: &fewlines::Drawing) -> f64 {
    use kurbo::ParamCurveArclen;
    d.strokes
        .iter()
        .flat_map(|s| s.curve.segments())
        .map(|seg| seg.arclen(1e-3))
        .sum()
}

#[test]
fn the_same_strokes_within_one_percent() {
    if gpu().is_none() {
        return;
    }
    for path in fixtures() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let img = load::load_image(&path, &ImageLimits::default())
            .unwrap()
            .image;
        let mut on_gpu = ImagePipeline::new(&img, Backend::Gpu);
        let gpu = on_gpu.drawing().unwrap();
        assert_eq!(on_gpu.backend_report().used(), "gpu", "{name}");
        let cpu = ImagePipeline::new(&img, Backend::Cpu).drawing().unwrap();
        let (nc, ng) = (cpu.strokes.len(), gpu.strokes.len());
        let allowed = nc / 100;
        assert!(
            nc.abs_diff(ng) <= allowed,
            "{name}: {nc} strokes on the CPU, {ng} on the GPU"
        );
        let (lc, lg) = (total_length(&cpu), total_length(&gpu));
        assert!(
            (lc - lg).abs() <= 0.01 * lc.max(1.0),
            "{name}: stroke length {lc:.1} px on the CPU, {lg:.1} on the GPU"
        );
        assert_eq!(gpu.provenance.parameters["backend"], "gpu");
        assert_eq!(cpu.provenance.parameters["backend"], "cpu");
        eprintln!("{name}: {nc} / {ng} strokes, {lc:.1} / {lg:.1} px");
    }
}

#[test]
fn guidance_on_the_gpu_equals_guidance_on_the_cpu() {
    let Some(gpu) = gpu() else { return };
    let path = fixtures()
        .into_iter()
        .find(|p| p.ends_with("camera.png"))
        .unwrap();
    let (lum, w, h) = luminance(&path);
    let curves = vec![
        vec![
            Point::new(40.0, 60.5),
            Point::new(300.0, 90.0),
            Point::new(470.0, 400.0),
        ],
        vec![Point::new(256.0, 10.0), Point::new(250.0, 500.0)],
    ];
    let params = FieldParams::default();
    let guide = guidance::field(&curves, w, h, params.large_kernel);
    assert!(guide.weight.iter().any(|&x| x > 0.5));
    let mut grad = sobel(&lum, w, h);
    guidance::apply(&mut grad, &guide);
    let cpu = compute_fields(&grad, &params);
    let out = gpu
        .compute(
            &Planes::from(lum.clone()),
            w,
            h,
            &params,
            Some(&guide),
            None,
        )
        .unwrap();
    assert_gradients_close("guided camera.png", &grad, &out.gradient);
    assert_fields_close("guided camera.png", &cpu, &out.fields);
    // Through the library's guided run, renormalisation included.
    let img = load::load_image(&path, &ImageLimits::default())
        .unwrap()
        .image;
    let guided = |backend| {
        let mut p = ImagePipeline::new(&img, backend);
        p.set_guidance(Some(curves.clone()));
        p.run().unwrap();
        p
    };
    let (g, c) = (guided(Backend::Gpu), guided(Backend::Cpu));
    let used = |p: &ImagePipeline| p.backend_report().used();
    assert_eq!((used(&g), used(&c)), ("gpu", "cpu"));
    let fields = |p: &ImagePipeline| p.stages().unwrap().fields.clone();
    assert_fields_close("guided pipeline camera.png", &fields(&c), &fields(&g));
    // The same frame again, unguided: the guidance does not stick.
    let plain = gpu
        .compute(&Planes::from(luminance(&path).0), w, h, &params, None, None)
        .unwrap();
    assert_fields_close(
        "camera.png after guidance",
        &compute_fields(&sobel(&luminance(&path).0, w, h), &params),
        &plain.fields,
    );
}

#[test]
fn a_frame_dispatched_again_gives_the_same_bits() {
    let Some(gpu) = gpu() else { return };
    let (lum, w, h) = text_luminance();
    let params = FieldParams::default();
    let mut frame = gpu.frame(w, h, &params).unwrap();
    gpu.upload(&mut frame, &Planes::from(lum), None, 0.0)
        .unwrap();
    gpu.dispatch(&frame, true).unwrap();
    let first = gpu.read(&frame, true).unwrap();
    gpu.dispatch(&frame, true).unwrap();
    let second = gpu.read(&frame, true).unwrap();
    // Integer accumulation: the same bits, whatever order the atomics ran in.
    assert_eq!(first.fields.likelihood, second.fields.likelihood);
    assert_eq!(
        first.ridges.unwrap().is_ridge,
        second.ridges.unwrap().is_ridge
    );
}

#[test]
fn images_over_the_limits_are_errors_not_panics() {
    let Some(gpu) = gpu() else { return };
    let side = (gpu.limits().max_compute_workgroups_per_dimension as usize + 1) * 16;
    let e = gpu.check_limits(side, 1).unwrap_err();
    assert!(e.to_string().contains("too large"), "{e}");
    let huge = gpu.check_limits(1 << 17, 1 << 17).unwrap_err();
    assert!(huge.to_string().contains("max_"), "{huge}");
    assert!(gpu.frame(0, 5, &FieldParams::default()).is_err());
    // And the work still goes on afterwards.
    let lum = Planes::from(vec![0.5f32; 64]);
    assert!(gpu
        .compute(&lum, 8, 8, &FieldParams::default(), None, None)
        .is_ok());
}

/// The shared device under load: 8 threads, each with its own frame,
/// dispatch and read 50 times while the others do the same (and poll the
/// one device); every read maps and gives the first read's bits. A read
/// once failed when another thread's poll fired its map callbacks late.
#[test]
fn frames_from_eight_threads_read_back_the_same_bits() {
    let Some(gpu) = gpu() else { return };
    let (lum, w, h) = text_luminance();
    // A 64×64 corner keeps 400 frames quick on a software adapter.
    let side = 64.min(w).min(h);
    let crop: Vec<f32> = (0..side * side)
        .map(|i| lum[(i / side) * w + i % side])
        .collect();
    let params = FieldParams::default();
    let run = |frame: &mut fewlines::gpu::Frame| -> GpuOutput {
        gpu.upload(frame, &Planes::from(crop.clone()), None, 0.0)
            .unwrap();
        gpu.dispatch(frame, true).unwrap();
        gpu.read(frame, true).unwrap()
    };
    let reference = run(&mut gpu.frame(side, side, &params).unwrap());
    let reference = &reference;
    std::thread::scope(|s| {
        for t in 0..8 {
            let run = &run;
            let params = &params;
            s.spawn(move || {
                let mut frame = gpu.frame(side, side, params).unwrap();
                for round in 0..50 {
                    let out = run(&mut frame);
                    assert_eq!(
                        out.fields.likelihood, reference.fields.likelihood,
                        "thread {t}, round {round}"
                    );
                    assert_eq!(
                        out.ridges.as_ref().unwrap().is_ridge,
                        reference.ridges.as_ref().unwrap().is_ridge,
                        "thread {t}, round {round}"
                    );
                }
            });
        }
    });
}
