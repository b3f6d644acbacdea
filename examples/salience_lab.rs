//! Experiment: per-chain features and salience formulas as soft maps.
//! `salience_lab OUT IMAGE...` writes OUT/<formula>/ID.png.
use fewlines::pipeline::{backend::Backend, ImagePipeline};
use fewlines::raster::ImageOptions;
use image::{GrayImage, Luma};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

const FORMULAS: &[&str] = &["fk10", "fk5", "fk3", "fk2", "fk3b"];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (out, images) = args.split_first().unwrap();
    let out = PathBuf::from(out);
    for f in FORMULAS {
        std::fs::create_dir_all(out.join(f)).unwrap();
    }
    images.par_iter().for_each(|img| draw(Path::new(img), &out));
}

fn fields_of(img: &image::DynamicImage) -> (ImagePipeline, usize, usize) {
    let mut p = ImagePipeline::new(img, Backend::Cpu);
    p.set_options(ImageOptions { ridge_high: 0.0, keep_details: true, focus: (0.2, 2.0), ..ImageOptions::default() });
    p.run().unwrap();
    (p, img.width() as usize, img.height() as usize)
}

fn draw(path: &Path, out: &Path) {
    let img = image::open(path).unwrap();
    let (p, w, h) = fields_of(&img);
    let small = img.resize_exact((w / 2) as u32, (h / 2) as u32, image::imageops::FilterType::Triangle);
    let (pc, wc, hc) = fields_of(&small);
    let sc = pc.stages().unwrap();
    let lc = &sc.fields.likelihood;
    let st = p.stages().unwrap();
    let l = &st.fields.likelihood;
    // density of ridge likelihood in a box of radius R (surround)
    let rr = 10i32;
    let dens15 = density(st.ridges, l, w, h, 15);
    let fq = quant(st.ridges, &st.fields.feature_scale);
    let bq = quant(st.ridges, &st.fields.blurriness);
    let mut dens = vec![0f32; w * h];
    {
        let mut ridge_l = vec![0f32; w * h];
        for i in 0..w * h { if st.ridges.is_ridge[i] { ridge_l[i] = l[i]; } }
        // integral image
        let mut ii = vec![0f64; (w + 1) * (h + 1)];
        for y in 0..h { for x in 0..w {
            ii[(y + 1) * (w + 1) + x + 1] = ridge_l[y * w + x] as f64 + ii[y * (w + 1) + x + 1] + ii[(y + 1) * (w + 1) + x] - ii[y * (w + 1) + x];
        }}
        for y in 0..h as i32 { for x in 0..w as i32 {
            let (x0, y0, x1, y1) = ((x - rr).max(0) as usize, (y - rr).max(0) as usize, ((x + rr + 1) as usize).min(w), ((y + rr + 1) as usize).min(h));
            let s = ii[y1 * (w + 1) + x1] - ii[y0 * (w + 1) + x1] - ii[y1 * (w + 1) + x0] + ii[y0 * (w + 1) + x0];
            let area = ((x1 - x0) * (y1 - y0)) as f64;
            dens[(y as usize) * w + x as usize] = (s / area) as f32;
        }}
    }
    let coarse_at = |i: usize| {
        let (x, y) = ((i % w) as i32 / 2, (i / w) as i32 / 2);
        let mut m = 0f32;
        for dy in -1..=1 { for dx in -1..=1 {
            let (xx, yy) = (x + dx, y + dy);
            if xx >= 0 && yy >= 0 && (xx as usize) < wc && (yy as usize) < hc { m = m.max(lc[yy as usize * wc + xx as usize]); }
        }}
        m
    };
    let id = path.file_stem().unwrap().to_string_lossy().to_string();
    let mut maps: Vec<Vec<f32>> = vec![vec![0.0; w * h]; FORMULAS.len()];
    for path in st.paths {
        let n = path.pixels.len() as f32;
        if n < 12.0 { continue; }
        let ml = path.pixels.iter().map(|&i| l[i]).sum::<f32>() / n;
        let mc = path.pixels.iter().map(|&i| coarse_at(i)).sum::<f32>() / n;
        let md = path.pixels.iter().map(|&i| dens[i]).sum::<f32>() / n;
        let len = |k: f32| 1.0 - (-n / k).exp();
        // surround: chain strength relative to the mean ridge density around it
        let sup = ml / (1.0 + 8.0 * md / ml.max(1e-6) * md);
        let _ = sup;
        let md15 = path.pixels.iter().map(|&i| dens15[i]).sum::<f32>() / n;
        let mlc = (ml * mc).sqrt();
        let _ = (md15, mlc);
        let k3 = (ml - 3.0 * md).max(0.0) * len(60.0);
        let mf = path.pixels.iter().map(|&i| st.fields.feature_scale[i]).sum::<f32>() / n;
        let mb = path.pixels.iter().map(|&i| st.fields.blurriness[i]).sum::<f32>() / n;
        let pf = path.pixels.iter().map(|&i| rel(st.fields.feature_scale[i], fq)).sum::<f32>() / n;
        let pb = path.pixels.iter().map(|&i| rel(st.fields.blurriness[i], bq)).sum::<f32>() / n;
        let _ = (mf, pf, pb);
        let fk = |k: f32| path.pixels.iter().map(|&i| {
            let (ed, eb) = (st.fields.error_small[i], st.fields.error_large[i]);
            0.5 * (1.0 - std::f32::consts::FRAC_2_PI * (k * (eb - ed)).atan())
        }).sum::<f32>() / n;
        let vals = [
            if fk(10.0) < 0.45 { 0.0 } else { k3 },
            if fk(5.0) < 0.45 { 0.0 } else { k3 },
            if fk(3.0) < 0.45 { 0.0 } else { k3 },
            if fk(2.0) < 0.45 { 0.0 } else { k3 },
            if fk(3.0) < 0.45 || mb >= 0.6 { 0.0 } else { k3 },
        ];
        for (k, v) in vals.iter().enumerate() {
            for &i in &path.pixels { maps[k][i] = maps[k][i].max(*v); }
        }
    }
    for (k, f) in FORMULAS.iter().enumerate() {
        let mut g = GrayImage::new(w as u32, h as u32);
        for i in 0..w * h {
            let s = maps[k][i];
            if s > 0.0 {
                let v = (255.0 * s / (s + 0.1)).round().clamp(1.0, 255.0) as u8;
                g.put_pixel((i % w) as u32, (i / w) as u32, Luma([v]));
            }
        }
        g.save(out.join(f).join(format!("{id}.png"))).unwrap();
    }
}

fn density(r: &fewlines::raster::ridge::Ridges, l: &[f32], w: usize, h: usize, rr: i32) -> Vec<f32> {
    let mut ii = vec![0f64; (w + 1) * (h + 1)];
    for y in 0..h { for x in 0..w {
        let v = if r.is_ridge[y * w + x] { l[y * w + x] as f64 } else { 0.0 };
        ii[(y + 1) * (w + 1) + x + 1] = v + ii[y * (w + 1) + x + 1] + ii[(y + 1) * (w + 1) + x] - ii[y * (w + 1) + x];
    }}
    let mut d = vec![0f32; w * h];
    for y in 0..h as i32 { for x in 0..w as i32 {
        let (x0, y0, x1, y1) = ((x - rr).max(0) as usize, (y - rr).max(0) as usize, ((x + rr + 1) as usize).min(w), ((y + rr + 1) as usize).min(h));
        let s = ii[y1 * (w + 1) + x1] - ii[y0 * (w + 1) + x1] - ii[y1 * (w + 1) + x0] + ii[y0 * (w + 1) + x0];
        d[y as usize * w + x as usize] = (s / ((x1 - x0) * (y1 - y0)) as f64) as f32;
    }}
    d
}

fn quant(r: &fewlines::raster::ridge::Ridges, v: &[f32]) -> (f32, f32) {
    let mut x: Vec<f32> = (0..v.len()).filter(|&i| r.is_ridge[i]).map(|i| v[i]).collect();
    x.sort_by(|a, b| a.partial_cmp(b).unwrap());
    if x.is_empty() { return (0.0, 1.0); }
    (x[x.len() * 5 / 100], x[(x.len() * 95 / 100).min(x.len() - 1)])
}
fn rel(v: f32, q: (f32, f32)) -> f32 { ((v - q.0) / (q.1 - q.0).max(1e-6)).clamp(0.0, 1.0) }
