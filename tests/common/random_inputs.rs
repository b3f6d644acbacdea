//! Random small inputs for the property tests, from the seeded generator
//! of `mutate.rs`: pictures of disks and bars with noise, bumpy spheres as
//! OBJ text, and user content to put into an SVG.
#![allow(dead_code)] // each test file uses a part

use super::mutate::XorShift;

/// A number in `[lo, hi)`.
pub fn uniform(rng: &mut XorShift, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * (rng.next() >> 11) as f64 / (1u64 << 53) as f64
}

/// A `w`×`h` colour picture: a background, a few disks and bars of random
/// colours, and noise.
pub fn picture(rng: &mut XorShift, w: u32, h: u32) -> image::RgbImage {
    let bg = [rng.next() as u8, rng.next() as u8, rng.next() as u8];
    let shapes: Vec<(f64, f64, f64, bool, [u8; 3])> = (0..1 + rng.below(5))
        .map(|_| {
            (
                uniform(rng, 0.0, w as f64),
                uniform(rng, 0.0, h as f64),
                uniform(rng, 2.0, w.min(h) as f64 / 2.0),
                rng.below(2) == 0,
                [rng.next() as u8, rng.next() as u8, rng.next() as u8],
            )
        })
        .collect();
    let noise = rng.below(40) as i32;
    let mut img = image::RgbImage::from_fn(w, h, |x, y| {
        let (x, y) = (x as f64 + 0.5, y as f64 + 0.5);
        let mut c = bg;
        for &(cx, cy, r, disk, col) in &shapes {
            let inside = if disk {
                (x - cx).powi(2) + (y - cy).powi(2) < r * r
            } else {
                (x - cx).abs() < r && (y - cy).abs() < r / 3.0
            };
            if inside {
                c = col;
            }
        }
        image::Rgb(c)
    });
    if noise > 0 {
        for p in img.pixels_mut() {
            for ch in p.0.iter_mut() {
                let n = rng.below(2 * noise as usize + 1) as i32 - noise;
                *ch = (*ch as i32 + n).clamp(0, 255) as u8;
            }
        }
    }
    img
}

/// PNG bytes of `img`.
pub fn png(img: &image::RgbImage) -> Vec<u8> {
    let mut out = Vec::new();
    image::DynamicImage::ImageRgb8(img.clone())
        .write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
        .expect("encode PNG");
    out
}

/// A UV sphere of `rings` × `segments` whose radius varies at random
/// around 1, as OBJ text (poles as fans, quads split).
pub fn bumpy_sphere(rng: &mut XorShift, rings: usize, segments: usize) -> String {
    let bump = uniform(rng, 0.0, 0.3);
    let mut obj = String::new();
    obj.push_str("v 0 1 0\n");
    for i in 1..rings {
        for s in 0..segments {
            let t = std::f64::consts::PI * i as f64 / rings as f64;
            let p = 2.0 * std::f64::consts::PI * s as f64 / segments as f64;
            let r = 1.0 + uniform(rng, -bump, bump);
            obj.push_str(&format!(
                "v {} {} {}\n",
                r * t.sin() * p.cos(),
                r * t.cos(),
                -r * t.sin() * p.sin()
            ));
        }
    }
    obj.push_str("v 0 -1 0\n");
    let at = |i: usize, s: usize| 2 + (i - 1) * segments + s % segments;
    let last = 2 + (rings - 1) * segments;
    for s in 0..segments {
        obj.push_str(&format!("f 1 {} {}\n", at(1, s), at(1, s + 1)));
        obj.push_str(&format!(
            "f {last} {} {}\n",
            at(rings - 1, s + 1),
            at(rings - 1, s)
        ));
    }
    for i in 1..rings - 1 {
        for s in 0..segments {
            let (a, b, c, d) = (at(i, s), at(i + 1, s), at(i + 1, s + 1), at(i, s + 1));
            obj.push_str(&format!("f {a} {b} {c}\nf {a} {c} {d}\n"));
        }
    }
    obj
}

/// Characters user text is made of: markup that needs escaping, non-ASCII
/// letters, white space.
const TEXT: [&str; 12] = [
    "a", "Z", "0", " ", "\n", "\t", "&amp;", "&lt;", "&#x263A;", "é", "✓", "'",
];

/// Random text that is valid XML character data.
pub fn text(rng: &mut XorShift) -> String {
    (0..rng.below(12))
        .map(|_| TEXT[rng.below(TEXT.len())])
        .collect()
}

/// A random user element (with children up to `depth`), a comment, a
/// processing instruction or white space, as the user's editor might
/// write it: either quote, odd spacing, foreign namespaces, CDATA. Ids are
/// `u-N`, never one fewlines generates.
pub fn user_content(rng: &mut XorShift, depth: usize, next_id: &mut usize) -> String {
    *next_id += 1;
    let id = *next_id;
    let q = if rng.below(2) == 0 { '"' } else { '\'' };
    let sp = [" ", "  ", "\n   ", "\t"][rng.below(4)];
    match rng.below(if depth == 0 { 6 } else { 8 }) {
        0 => format!(
            "<path{sp}id={q}u-{id}{q} d={q}M{} {} L{} {}{q} style={q}stroke:#{:06x}{q}/>",
            rng.below(100),
            rng.below(100),
            rng.below(100),
            rng.below(100),
            rng.next() & 0xff_ffff
        ),
        1 => format!(
            "<rect x={q}{}{q}{sp}y={q}{}{q} width=\"3\" height='4' data-note={q}{}{q} />",
            rng.below(50),
            rng.below(50),
            text(rng).replace(q, "")
        ),
        2 => format!(
            "<!--{}-->",
            text(rng).replace("--", "- -").replace('&', "+")
        ),
        3 => format!(
            "<text id={q}u-{id}{q}>{}<![CDATA[<not markup> & ]]></text>",
            text(rng)
        ),
        4 => format!(
            "<x:note xmlns:x=\"urn:example:notes\" x:k={q}{}{q}/>",
            rng.below(1000)
        ),
        5 => ["\n", "  ", "\n\n\t", "<?user-pi keep me?>"][rng.below(4)].to_string(),
        _ => {
            let children: String = (0..rng.below(4))
                .map(|_| user_content(rng, depth - 1, next_id))
                .collect();
            format!("<g{sp}id={q}u-{id}{q} class={q}mine{q}>{children}</g>")
        }
    }
}
