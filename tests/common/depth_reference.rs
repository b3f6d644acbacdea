//! An independent depth-buffer reference for silhouettes and boundaries
//! (issue 12, item 7), written for the tests only: it shares no code with
//! `src/mesh/` (its own OBJ reader, camera, rasteriser and tests), so it
//! can judge what the pipeline draws.
//!
//! The mesh is seen through the README camera (docs/ARCHITECTURE.md,
//! "Camera") and rasterised at `SCALE`× the canvas, keeping per sample the
//! nearest camera depth and the face seen. A sample is a reference outline
//! sample when, looking at its four neighbours, one of these holds:
//!
//! 1. the neighbour sees nothing (the mesh ends against the background);
//! 2. the neighbour sees a face that shares no vertex with this sample's
//!    face and lies more than `GAP`·R behind it (a depth discontinuity:
//!    this surface ends in front of another);
//! 3. the two faces share an edge that exactly these two faces use, in
//!    opposite directions (consistently oriented), and one faces the eye
//!    while the other does not (a fold seen without a gap);
//!
//! and, besides, every sample cell that an open boundary edge (an edge of
//! exactly one face) crosses where the buffer does not hide it: some
//! sample within one sample of it is no nearer than the edge's own depth
//! less `GAP`·R. Each marked sample cell is one reference point, at its
//! centre.
//!
//! Recall and precision compare these points with drawn centre lines
//! within a tolerance in canvas pixels.

use kurbo::{BezPath, ParamCurve, Point};
use std::collections::HashMap;

/// Samples per canvas pixel along each axis.
pub const SCALE: usize = 2;

/// Depth gap of a discontinuity, in units of R.
pub const GAP: f64 = 0.004;

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: V3) -> V3 {
    let l = dot(a, a).sqrt();
    a.map(|c| c / l)
}

/// A triangle mesh as a plain OBJ gives it: `v x y z` and `f a b c …`
/// (polygons as fans from their first corner, `a/b/c` corners by their
/// first index), positions welded when their bits are equal.
pub struct RefMesh {
    /// Welded positions.
    pub positions: Vec<V3>,
    /// Triangles by welded index, in the file's corner order.
    pub triangles: Vec<[usize; 3]>,
}

impl RefMesh {
    /// Reads an OBJ text.
    pub fn from_obj(text: &str) -> RefMesh {
        let mut raw = Vec::new();
        let mut faces = Vec::new();
        for line in text.lines() {
            let mut it = line.split_whitespace();
            match it.next() {
                Some("v") => {
                    let c: Vec<f32> = it.take(3).map(|x| x.parse().unwrap()).collect();
                    raw.push([c[0], c[1], c[2]]);
                }
                Some("f") => {
                    let idx: Vec<usize> = it
                        .map(|w| {
                            let i: i64 = w.split('/').next().unwrap().parse().unwrap();
                            if i < 0 {
                                (raw.len() as i64 + i) as usize
                            } else {
                                i as usize - 1
                            }
                        })
                        .collect();
                    for k in 1..idx.len() - 1 {
                        faces.push([idx[0], idx[k], idx[k + 1]]);
                    }
                }
                _ => {}
            }
        }
        let mut id: HashMap<[u32; 3], usize> = HashMap::new();
        let mut positions = Vec::new();
        let remap: Vec<usize> = raw
            .iter()
            .map(|p: &[f32; 3]| {
                let key = p.map(|c| if c == 0.0 { 0 } else { c.to_bits() });
                *id.entry(key).or_insert_with(|| {
                    positions.push(p.map(f64::from));
                    positions.len() - 1
                })
            })
            .collect();
        let triangles = faces
            .into_iter()
            .map(|t| t.map(|v| remap[v]))
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            .collect();
        RefMesh {
            positions,
            triangles,
        }
    }
}

/// The README camera for view (AZ, EL) in degrees, vertical field of view
/// `fov` and a `width`×`height` canvas.
pub struct RefCamera {
    eye: V3,
    right: V3,
    up: V3,
    forward: V3,
    k: f64,
    width: f64,
    height: f64,
    /// R: the farthest used vertex from the bounding-box centre.
    pub radius: f64,
}

impl RefCamera {
    /// Frames `mesh` as the README says.
    pub fn frame(mesh: &RefMesh, az: f64, el: f64, fov: f64, width: u32, height: u32) -> Self {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let used: Vec<usize> = mesh.triangles.iter().flatten().copied().collect();
        for &v in &used {
            for i in 0..3 {
                lo[i] = lo[i].min(mesh.positions[v][i]);
                hi[i] = hi[i].max(mesh.positions[v][i]);
            }
        }
        let c = [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i]));
        let r = used
            .iter()
            .map(|&v| dot(sub(mesh.positions[v], c), sub(mesh.positions[v], c)).sqrt())
            .fold(0.0, f64::max);
        let half = (fov / 2.0).to_radians();
        let d = 1.05 * r / half.sin();
        let (a, e) = (az.to_radians(), el.to_radians());
        let eye = [
            c[0] + d * e.cos() * a.sin(),
            c[1] + d * e.sin(),
            c[2] + d * e.cos() * a.cos(),
        ];
        let forward = unit(sub(c, eye));
        let right = unit(cross(forward, [0.0, 1.0, 0.0]));
        let up = cross(right, forward);
        RefCamera {
            eye,
            right,
            up,
            forward,
            k: f64::from(height) / 2.0 / half.tan(),
            width: f64::from(width),
            height: f64::from(height),
            radius: r,
        }
    }

    /// Screen x, y (canvas px) and camera depth z of `p`.
    pub fn project(&self, p: V3) -> [f64; 3] {
        let q = sub(p, self.eye);
        let (x, y, z) = (dot(q, self.right), dot(q, self.up), dot(q, self.forward));
        [
            self.width / 2.0 + self.k * x / z,
            self.height / 2.0 - self.k * y / z,
            z,
        ]
    }

    /// Whether triangle `t` of `mesh` faces the eye, by its corner order.
    fn faces_eye(&self, mesh: &RefMesh, t: [usize; 3]) -> bool {
        let p = t.map(|v| mesh.positions[v]);
        let n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        dot(sub(self.eye, p[0]), n) > 0.0
    }
}

/// The reference outline points of `mesh` seen by `cam`, in canvas px.
pub fn outline_points(mesh: &RefMesh, cam: &RefCamera) -> Vec<Point> {
    let (w, h) = (cam.width as usize * SCALE, cam.height as usize * SCALE);
    let s = SCALE as f64;
    let mut depth = vec![f64::INFINITY; w * h];
    let mut face = vec![usize::MAX; w * h];
    let screen: Vec<[f64; 3]> = mesh.positions.iter().map(|&p| cam.project(p)).collect();
    for (f, t) in mesh.triangles.iter().enumerate() {
        let q = t.map(|v| screen[v]);
        if q.iter().any(|p| p[2] <= 1e-9) {
            continue;
        }
        // Samples sit at ((i + ½)/s, (j + ½)/s).
        let xs = q.map(|p| p[0] * s - 0.5);
        let ys = q.map(|p| p[1] * s - 0.5);
        let x0 = xs
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min)
            .ceil()
            .max(0.0) as usize;
        let x1 = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max).floor();
        let y0 = ys
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min)
            .ceil()
            .max(0.0) as usize;
        let y1 = ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max).floor();
        if x1 < 0.0 || y1 < 0.0 {
            continue;
        }
        let (x1, y1) = ((x1 as usize).min(w - 1), (y1 as usize).min(h - 1));
        let area = (xs[1] - xs[0]) * (ys[2] - ys[0]) - (xs[2] - xs[0]) * (ys[1] - ys[0]);
        if area.abs() < 1e-12 {
            continue;
        }
        for j in y0..=y1 {
            for i in x0..=x1 {
                let (x, y) = (i as f64, j as f64);
                let b = [0, 1, 2].map(|k| {
                    let (a, c) = ((k + 1) % 3, (k + 2) % 3);
                    ((xs[c] - xs[a]) * (y - ys[a]) - (ys[c] - ys[a]) * (x - xs[a])) / area
                });
                if b.iter().any(|&v| v < -1e-9) {
                    continue;
                }
                // 1/z is linear on screen.
                let inv = b[0] / q[0][2] + b[1] / q[1][2] + b[2] / q[2][2];
                let z = 1.0 / inv;
                let at = j * w + i;
                if z < depth[at] || (z == depth[at] && f < face[at]) {
                    depth[at] = z;
                    face[at] = f;
                }
            }
        }
    }
    // Which faces use each vertex pair, and in which direction.
    let mut pairs: HashMap<(usize, usize), Vec<(usize, bool)>> = HashMap::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            pairs
                .entry((a.min(b), a.max(b)))
                .or_default()
                .push((f, a < b));
        }
    }
    let front: Vec<bool> = mesh
        .triangles
        .iter()
        .map(|&t| cam.faces_eye(mesh, t))
        .collect();
    let share_vertex = |f: usize, g: usize| {
        let (a, b) = (mesh.triangles[f], mesh.triangles[g]);
        a.iter().any(|v| b.contains(v))
    };
    let fold = |f: usize, g: usize| {
        if front[f] == front[g] {
            return false;
        }
        let (a, b) = (mesh.triangles[f], mesh.triangles[g]);
        (0..3).any(|k| {
            let (x, y) = (a[k], a[(k + 1) % 3]);
            b.contains(&x)
                && b.contains(&y)
                && pairs
                    .get(&(x.min(y), x.max(y)))
                    .is_some_and(|fs| fs.len() == 2 && fs[0].1 != fs[1].1)
        })
    };
    let gap = GAP * cam.radius;
    let mut out = Vec::new();
    for j in 0..h {
        for i in 0..w {
            let at = j * w + i;
            let f = face[at];
            if f == usize::MAX {
                continue;
            }
            let near = [(0i64, 1i64), (0, -1), (1, 0), (-1, 0)]
                .iter()
                .any(|&(di, dj)| {
                    let (ni, nj) = (i as i64 + di, j as i64 + dj);
                    if ni < 0 || nj < 0 || ni >= w as i64 || nj >= h as i64 {
                        return false;
                    }
                    let nb = nj as usize * w + ni as usize;
                    let g = face[nb];
                    g == usize::MAX
                        || (g != f
                            && ((depth[nb] - depth[at] > gap && !share_vertex(f, g)) || fold(f, g)))
                });
            if near {
                out.push(Point::new((i as f64 + 0.5) / s, (j as f64 + 0.5) / s));
            }
        }
    }
    // Open boundaries the buffer does not hide.
    for (&(a, b), fs) in &pairs {
        if fs.len() != 1 {
            continue;
        }
        let (p, q) = (screen[a], screen[b]);
        if p[2] <= 1e-9 || q[2] <= 1e-9 {
            continue;
        }
        let len = ((p[0] - q[0]).hypot(p[1] - q[1]) * s * 2.0).ceil().max(1.0) as usize;
        for k in 0..=len {
            let t = k as f64 / len as f64;
            let (x, y) = (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]));
            let z = 1.0 / (1.0 / p[2] + t * (1.0 / q[2] - 1.0 / p[2]));
            let (ci, cj) = ((x * s - 0.5).round() as i64, (y * s - 0.5).round() as i64);
            let seen = (-1..=1).any(|dj| {
                (-1..=1).any(|di| {
                    let (ni, nj) = (ci + di, cj + dj);
                    ni >= 0
                        && nj >= 0
                        && (ni as usize) < w
                        && (nj as usize) < h
                        && depth[nj as usize * w + ni as usize] >= z - gap
                })
            });
            if seen && x >= 0.0 && y >= 0.0 && x < cam.width && y < cam.height {
                out.push(Point::new(x, y));
            }
        }
    }
    // One point per sample cell, at its centre: the reference pixels.
    let mut cells: Vec<(i64, i64)> = out
        .iter()
        .map(|p| ((p.x * s).floor() as i64, (p.y * s).floor() as i64))
        .collect();
    cells.sort_unstable();
    cells.dedup();
    cells
        .into_iter()
        .map(|(i, j)| Point::new((i as f64 + 0.5) / s, (j as f64 + 0.5) / s))
        .collect()
}

/// Points every `step` px along the paths (flattened at 0.05 px).
pub fn sample_paths(paths: &[BezPath], step: f64) -> Vec<Point> {
    let mut out = Vec::new();
    for p in paths {
        let (mut last, mut first) = (Point::ZERO, Point::ZERO);
        let line_to = |a: Point, q: Point, out: &mut Vec<Point>| {
            let n = (a.distance(q) / step).ceil().max(1.0) as usize;
            for k in 1..=n {
                out.push(kurbo::Line::new(a, q).eval(k as f64 / n as f64));
            }
        };
        kurbo::flatten(p.iter(), 0.05, |el| match el {
            kurbo::PathEl::MoveTo(q) => {
                out.push(q);
                (last, first) = (q, q);
            }
            kurbo::PathEl::LineTo(q) => {
                line_to(last, q, &mut out);
                last = q;
            }
            kurbo::PathEl::ClosePath => {
                line_to(last, first, &mut out);
                last = first;
            }
            _ => {}
        });
    }
    out
}

/// Points bucketed in cells of `cell` px for near-neighbour queries.
struct Grid {
    cell: f64,
    cells: HashMap<(i64, i64), Vec<Point>>,
}

impl Grid {
    fn new(points: &[Point], cell: f64) -> Grid {
        let mut cells: HashMap<(i64, i64), Vec<Point>> = HashMap::new();
        for &p in points {
            let key = ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
            cells.entry(key).or_default().push(p);
        }
        Grid { cell, cells }
    }

    fn near(&self, p: Point, r: f64) -> bool {
        let (cx, cy) = (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
        );
        let span = (r / self.cell).ceil() as i64;
        (-span..=span).any(|dy| {
            (-span..=span).any(|dx| {
                self.cells
                    .get(&(cx + dx, cy + dy))
                    .is_some_and(|v| v.iter().any(|q| q.distance(p) <= r))
            })
        })
    }
}

/// The share of `of` points within `tol` px of some point of `among`.
pub fn within(of: &[Point], among: &[Point], tol: f64) -> f64 {
    if of.is_empty() {
        return 1.0;
    }
    let grid = Grid::new(among, tol.max(1.0));
    let hit = of.iter().filter(|&&p| grid.near(p, tol)).count();
    hit as f64 / of.len() as f64
}

/// Recall (reference points near a drawn line) and precision (drawn
/// points near a reference point) within `tol` px.
pub fn recall_precision(reference: &[Point], drawn: &[Point], tol: f64) -> (f64, f64) {
    (within(reference, drawn, tol), within(drawn, reference, tol))
}

/// Writes a picture of a comparison to `path` (for looking, with
/// `FEWLINES_REFERENCE_DUMP=DIR`): reference points grey when matched and
/// red when missed, drawn points blue when matched and orange when not.
pub fn dump(
    path: &std::path::Path,
    w: u32,
    h: u32,
    reference: &[Point],
    drawn: &[Point],
    tol: f64,
) {
    let mut img = image::RgbImage::from_pixel(w, h, image::Rgb([255, 255, 255]));
    let (gr, gd) = (
        Grid::new(drawn, tol.max(1.0)),
        Grid::new(reference, tol.max(1.0)),
    );
    let mut put = |p: &Point, c: [u8; 3]| {
        if p.x >= 0.0 && p.y >= 0.0 && (p.x as u32) < w && (p.y as u32) < h {
            img.put_pixel(p.x as u32, p.y as u32, image::Rgb(c));
        }
    };
    for p in reference.iter().filter(|p| gr.near(**p, tol)) {
        put(p, [170, 170, 170]);
    }
    for p in drawn.iter().filter(|p| gd.near(**p, tol)) {
        put(p, [0, 60, 220]);
    }
    // Misses last and larger, so that none hides.
    let big = |p: &Point| {
        let p = *p;
        (0..9).map(move |k| p + kurbo::Vec2::new((k % 3) as f64 - 1.0, (k / 3) as f64 - 1.0))
    };
    for p in reference
        .iter()
        .filter(|p| !gr.near(**p, tol))
        .flat_map(big)
    {
        put(&p, [230, 0, 0]);
    }
    for p in drawn.iter().filter(|p| !gd.near(**p, tol)).flat_map(big) {
        put(&p, [255, 140, 0]);
    }
    img.save(path).expect("write the picture");
}
