//! Stroke extraction (§4.2.2): the farthest pair of a cluster and the
//! cheapest path between them under eq. (5).

use super::cluster::neighbours;
use super::cost::link_cost;
use super::ridge::Ridges;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// An ordered path of ridge pixels (row-major indices).
#[derive(Clone, Debug, PartialEq)]
pub struct PixelPath {
    /// The pixels in order.
    pub pixels: Vec<usize>,
    /// Whether the path is a closed loop (its last pixel joins its first).
    pub closed: bool,
}

/// The stroke of one cluster as the paper extracts it (§4.2.2): the
/// cheapest path between its farthest pair, closed if a second, separate
/// path joins the pair. `None` for a cluster of one pixel.
pub fn main_path(part: &[usize], ridges: &Ridges, scratch: &mut Scratch) -> Option<PixelPath> {
    if part.len() < 2 {
        return None;
    }
    let w = ridges.width;
    let (a, b) = farthest_pair(part, w);
    scratch.mark(part, 1);
    let first = cheapest_path(a, b, ridges, scratch);
    let result = first.map(|first| {
        // Block the first path and the pixels beside it, except near the
        // pair itself, and look for a second, separate path.
        let near = |p: usize, q: usize| {
            let (px, py, qx, qy) = (p % w, p / w, q % w, q / w);
            px.abs_diff(qx).max(py.abs_diff(qy)) <= 2
        };
        for &p in &first[1..first.len() - 1] {
            for q in std::iter::once(p).chain(neighbours(p, w, ridges.height)) {
                if !near(q, a) && !near(q, b) {
                    scratch.mark_one(q, 0);
                }
            }
        }
        match cheapest_path(b, a, ridges, scratch) {
            Some(second) if first.len() > 4 && second.len() > 4 => {
                let mut pixels = first;
                pixels.extend_from_slice(&second[1..second.len() - 1]);
                PixelPath {
                    pixels,
                    closed: true,
                }
            }
            _ => PixelPath {
                pixels: first,
                closed: false,
            },
        }
    });
    scratch.clear(part);
    result
}

/// The two pixels of `part` farthest apart (exact: over its convex hull).
pub fn farthest_pair(part: &[usize], w: usize) -> (usize, usize) {
    let hull = convex_hull(part, w);
    let mut best = (0i64, hull[0], hull[0]);
    for (k, &p) in hull.iter().enumerate() {
        for &q in &hull[k + 1..] {
            let dx = (p % w) as i64 - (q % w) as i64;
            let dy = (p / w) as i64 - (q / w) as i64;
            let d = dx * dx + dy * dy;
            if d > best.0 {
                best = (d, p, q);
            }
        }
    }
    (best.1.min(best.2), best.1.max(best.2))
}

fn convex_hull(part: &[usize], w: usize) -> Vec<usize> {
    let mut pts: Vec<(i64, i64, usize)> = part
        .iter()
        .map(|&p| ((p % w) as i64, (p / w) as i64, p))
        .collect();
    pts.sort_unstable();
    pts.dedup();
    if pts.len() < 3 {
        return pts.iter().map(|p| p.2).collect();
    }
    let cross = |o: (i64, i64, usize), a: (i64, i64, usize), b: (i64, i64, usize)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(i64, i64, usize)> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(i64, i64, usize)>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull.iter().map(|p| p.2).collect()
}

/// Dijkstra over the marked pixels (8-neighbourhood) with eq. (5) as the
/// edge cost; ties are broken by pixel index so the result is deterministic.
fn cheapest_path(
    from: usize,
    to: usize,
    ridges: &Ridges,
    scratch: &mut Scratch,
) -> Option<Vec<usize>> {
    let w = ridges.width;
    let pos = |i: usize| [(i % w) as f32, (i / w) as f32];
    let mut heap = BinaryHeap::new();
    let mut touched = Vec::new();
    scratch.dist[from] = 0.0;
    touched.push(from);
    heap.push(Reverse((Ordered(0.0), from)));
    while let Some(Reverse((Ordered(d), i))) = heap.pop() {
        if i == to {
            break;
        }
        if d > scratch.dist[i] {
            continue;
        }
        for j in neighbours(i, w, ridges.height) {
            if scratch.mask[j] == 0 {
                continue;
            }
            // A tiny length term keeps zero-cost steps (exactly along the
            // line) from making paths wander.
            let step = link_cost(pos(i), ridges.normal[i], pos(j), ridges.normal[j]) + 1e-3;
            let nd = d + step;
            if nd < scratch.dist[j] {
                if scratch.dist[j] == f32::INFINITY {
                    touched.push(j);
                }
                scratch.dist[j] = nd;
                scratch.prev[j] = i as u32;
                heap.push(Reverse((Ordered(nd), j)));
            }
        }
    }
    let found = scratch.dist[to].is_finite();
    let path = found.then(|| {
        let mut path = vec![to];
        let mut i = to;
        while i != from {
            i = scratch.prev[i] as usize;
            path.push(i);
        }
        path.reverse();
        path
    });
    for i in touched {
        scratch.dist[i] = f32::INFINITY;
    }
    path
}

/// Image-sized working buffers reused across clusters, so that extracting a
/// cluster costs time in its own size, not the image's.
pub struct Scratch {
    mask: Vec<u8>,
    dist: Vec<f32>,
    prev: Vec<u32>,
}

impl Scratch {
    /// Buffers for an image of `pixels` pixels.
    pub fn new(pixels: usize) -> Scratch {
        Scratch {
            mask: vec![0; pixels],
            dist: vec![f32::INFINITY; pixels],
            prev: vec![0; pixels],
        }
    }

    fn mark(&mut self, part: &[usize], v: u8) {
        part.iter().for_each(|&p| self.mask[p] = v);
    }

    fn mark_one(&mut self, p: usize, v: u8) {
        self.mask[p] = v;
    }

    fn clear(&mut self, part: &[usize]) {
        self.mark(part, 0);
    }
}

/// An f32 with a total order, for the priority queue.
#[derive(Clone, Copy, PartialEq)]
struct Ordered(f32);

impl Eq for Ordered {}

impl PartialOrd for Ordered {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Ordered {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ridges_with(
        w: usize,
        h: usize,
        pixels: &[usize],
        normal: impl Fn(usize) -> [f32; 2],
    ) -> Ridges {
        let mut r = Ridges {
            width: w,
            height: h,
            is_ridge: vec![false; w * h],
            normal: vec![[0.0, 0.0]; w * h],
            offset: vec![0.0; w * h],
        };
        for &p in pixels {
            r.is_ridge[p] = true;
            r.normal[p] = normal(p);
        }
        r
    }

    #[test]
    fn a_thick_line_gives_one_open_path_end_to_end() {
        let w = 30;
        let pixels: Vec<usize> = (2..28).flat_map(|x| [5 * w + x, 6 * w + x]).collect();
        let r = ridges_with(w, 12, &pixels, |_| [0.0, 1.0]);
        let mut s = Scratch::new(w * 12);
        let paths: Vec<PixelPath> = main_path(&pixels, &r, &mut s).into_iter().collect();
        assert_eq!(paths.len(), 1);
        assert!(!paths[0].closed);
        let xs: Vec<usize> = paths[0].pixels.iter().map(|p| p % w).collect();
        assert_eq!(
            (
                xs[0].min(*xs.last().unwrap()),
                xs[0].max(*xs.last().unwrap())
            ),
            (2, 27)
        );
        assert!(paths[0].pixels.len() <= 28, "about one pixel a column");
    }

    #[test]
    fn a_ring_gives_one_closed_path() {
        let (w, h) = (40, 40);
        let mut pixels: Vec<usize> = (0..w * h)
            .filter(|&i| {
                let (x, y) = ((i % w) as f32 - 20.0, (i / w) as f32 - 20.0);
                (x.hypot(y) - 12.0).abs() < 0.7
            })
            .collect();
        pixels.sort_unstable();
        let r = ridges_with(w, h, &pixels, |i| {
            let (x, y) = ((i % w) as f32 - 20.0, (i / w) as f32 - 20.0);
            let d = x.hypot(y);
            [x / d, y / d]
        });
        let mut s = Scratch::new(w * h);
        let paths: Vec<PixelPath> = main_path(&pixels, &r, &mut s).into_iter().collect();
        assert_eq!(paths.len(), 1);
        assert!(paths[0].closed);
        let p = &paths[0].pixels;
        let length: f32 = (0..p.len())
            .map(|k| {
                let (a, b) = (p[k], p[(k + 1) % p.len()]);
                ((a % w) as f32 - (b % w) as f32).hypot((a / w) as f32 - (b / w) as f32)
            })
            .sum();
        let circumference = 2.0 * std::f32::consts::PI * 12.0;
        assert!(
            (length - circumference).abs() < 0.1 * circumference,
            "{length}"
        );
    }
}
