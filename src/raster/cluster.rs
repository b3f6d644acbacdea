//! Ridge point clustering by hysteresis with gap bridging (§4.2.1).

use super::cost::link_cost;
use super::ridge::Ridges;
use rayon::prelude::*;

/// Clustering thresholds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClusterParams {
    /// T_h: a cluster must hold a ridge pixel with L at least this (default 0.1).
    pub high: f32,
    /// T_l: tracing stops at ridge pixels with L at or below this (default 0).
    pub low: f32,
    /// Radius of the gap-bridging search, in pixels (the large kernel h_b).
    pub bridge_radius: f32,
    /// Largest eq. (5) cost of a bridge (the kernel size, §4.2.1).
    pub bridge_cost: f32,
}

/// One cluster: ridge pixel indices (row-major), including bridge pixels.
pub type Cluster = Vec<usize>;

/// Half-angle of the cone ahead of a trace's end in which bridges are
/// searched, as its cosine (45°). Without it, a pixel of a parallel line
/// beside the end would be as cheap as one straight ahead, and neighbouring
/// parallel lines would merge.
const BRIDGE_CONE_COS: f32 = std::f32::consts::FRAC_1_SQRT_2;

/// Groups ridge pixels into clusters. Ridge pixels with L > T_l that touch
/// (8-neighbourhood) are traced together; where a trace ends, the ridge pixel
/// of another trace with the lowest eq. (5) cost within `bridge_radius` ahead
/// of the end is joined to it, with the pixels between, if that cost is below
/// `bridge_cost`. A cluster is kept if it holds a pixel with L ≥ T_h.
pub fn cluster_ridges(ridges: &Ridges, likelihood: &[f32], params: &ClusterParams) -> Vec<Cluster> {
    let (w, h) = (ridges.width, ridges.height);
    let usable = |i: usize| ridges.is_ridge[i] && likelihood[i] > params.low;
    let mut label = vec![u32::MAX; w * h];
    let mut components: Vec<Vec<usize>> = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if !usable(start) || label[start] != u32::MAX {
            continue;
        }
        let id = components.len() as u32;
        let mut members = Vec::new();
        label[start] = id;
        stack.push(start);
        while let Some(i) = stack.pop() {
            members.push(i);
            for j in neighbours(i, w, h) {
                if usable(j) && label[j] == u32::MAX && along_ridge(ridges, i, j) {
                    label[j] = id;
                    stack.push(j);
                }
            }
        }
        members.sort_unstable();
        components.push(members);
    }

    // Search every trace end for a bridge, in parallel; apply the bridges in
    // component order so the result does not depend on the thread count.
    let r = params.bridge_radius.floor() as isize;
    let label = &label;
    let bridges: Vec<(usize, usize, usize)> = components
        .par_iter()
        .enumerate()
        .flat_map_iter(|(id, members)| {
            members.iter().filter_map(move |&end| {
                let ahead = end_direction(end, id as u32, label, w, h)?;
                let (ex, ey) = ((end % w) as isize, (end / w) as isize);
                let pe = [ex as f32, ey as f32];
                let mut best: Option<(f32, usize)> = None;
                for dy in -r..=r {
                    for dx in -r..=r {
                        let (x, y) = (ex + dx, ey + dy);
                        if x < 0 || y < 0 || x >= w as isize || y >= h as isize {
                            continue;
                        }
                        let d2 = (dx * dx + dy * dy) as f32;
                        if d2 > params.bridge_radius * params.bridge_radius || d2 == 0.0 {
                            continue;
                        }
                        let q = y as usize * w + x as usize;
                        if label[q] == u32::MAX || label[q] == id as u32 {
                            continue;
                        }
                        let d = d2.sqrt();
                        if (dx as f32 * ahead[0] + dy as f32 * ahead[1]) / d < BRIDGE_CONE_COS {
                            continue;
                        }
                        let cost = link_cost(
                            pe,
                            ridges.normal[end],
                            [x as f32, y as f32],
                            ridges.normal[q],
                        );
                        if cost < params.bridge_cost && best.is_none_or(|(c, _)| cost < c) {
                            best = Some((cost, q));
                        }
                    }
                }
                best.map(|(_, q)| (id, end, q))
            })
        })
        .collect();
    let mut sets = UnionFind::new(components.len());
    let mut bridge_pixels: Vec<(usize, Vec<usize>)> = Vec::with_capacity(bridges.len());
    for (id, end, q) in bridges {
        sets.union(id, label[q] as usize);
        bridge_pixels.push((id, line_pixels(end, q, w)));
    }

    let mut groups: Vec<Vec<usize>> = vec![Vec::new(); components.len()];
    for (id, members) in components.iter().enumerate() {
        groups[sets.find(id)].extend_from_slice(members);
    }
    for (id, pixels) in bridge_pixels {
        groups[sets.find(id)].extend(pixels);
    }
    groups
        .into_iter()
        .filter(|g| g.iter().any(|&i| likelihood[i] >= params.high))
        .map(|mut g| {
            g.sort_unstable();
            g.dedup();
            g
        })
        .collect()
}

/// Whether neighbouring ridge pixels `i` and `j` trace along one ridge: the
/// step between them runs within 45° of both ridges' directions and the
/// ridges turn by less than 60°. Tracing "along the ridge directions"
/// (§4.2.1) this way keeps a trace from leaking into a crossing ridge.
fn along_ridge(ridges: &Ridges, i: usize, j: usize) -> bool {
    let w = ridges.width;
    let (dx, dy) = (
        (j % w) as f32 - (i % w) as f32,
        (j / w) as f32 - (i / w) as f32,
    );
    let len = dx.hypot(dy);
    let (ni, nj) = (ridges.normal[i], ridges.normal[j]);
    let across = |n: [f32; 2]| (n[0] * dx + n[1] * dy).abs() / len;
    across(ni) <= TRACE_ACROSS_MAX
        && across(nj) <= TRACE_ACROSS_MAX
        && (ni[0] * nj[0] + ni[1] * nj[1]).abs() >= 0.5
}

/// Largest |n·s| of a tracing step: the sine of 45° plus a little, so that
/// diagonal steps along a ridge at 0° or 90° still count as along it.
const TRACE_ACROSS_MAX: f32 = 0.75;

/// The 8-neighbours of pixel `i` inside the image.
pub fn neighbours(i: usize, w: usize, h: usize) -> impl Iterator<Item = usize> {
    neighbour_steps(i, w, h).map(|(j, _)| j)
}

/// The offsets (dx, dy) of the 8-neighbours, in scan order (rows, then
/// columns).
const NEIGHBOUR_OFFSETS: [(isize, isize); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// The 8-neighbours of pixel `i` inside the image, in scan order, each with
/// its step (dx, dy) from `i`: a caller that needs the step need not divide
/// the neighbour's index by the width again.
pub fn neighbour_steps(i: usize, w: usize, h: usize) -> impl Iterator<Item = (usize, [f32; 2])> {
    let (x, y) = ((i % w) as isize, (i / w) as isize);
    // Away from the border every neighbour is inside: one test, not eight.
    let inside = x > 0 && y > 0 && x + 1 < w as isize && y + 1 < h as isize;
    NEIGHBOUR_OFFSETS.into_iter().filter_map(move |(dx, dy)| {
        let (nx, ny) = (x + dx, y + dy);
        (inside || (nx >= 0 && ny >= 0 && nx < w as isize && ny < h as isize)).then(|| {
            (
                i.wrapping_add_signed(dy * w as isize + dx),
                [dx as f32, dy as f32],
            )
        })
    })
}

/// If pixel `i` ends its trace (one neighbour in its component, or two that
/// touch each other), the unit direction pointing out of the trace: from the
/// mean of the component's pixels within 3 px towards `i`.
fn end_direction(i: usize, id: u32, label: &[u32], w: usize, h: usize) -> Option<[f32; 2]> {
    let near: Vec<usize> = neighbours(i, w, h).filter(|&j| label[j] == id).collect();
    let is_end = match near.len() {
        0 | 1 => true,
        2 => {
            let (a, b) = (near[0], near[1]);
            let (ax, ay, bx, by) = (a % w, a / w, b % w, b / w);
            ax.abs_diff(bx) <= 1 && ay.abs_diff(by) <= 1
        }
        _ => false,
    };
    if !is_end || near.is_empty() {
        return None;
    }
    let (x, y) = ((i % w) as isize, (i / w) as isize);
    let (mut sx, mut sy, mut n) = (0.0f32, 0.0f32, 0.0f32);
    for dy in -3..=3isize {
        for dx in -3..=3isize {
            let (nx, ny) = (x + dx, y + dy);
            if nx < 0 || ny < 0 || nx >= w as isize || ny >= h as isize {
                continue;
            }
            if label[ny as usize * w + nx as usize] == id && (dx, dy) != (0, 0) {
                sx -= dx as f32;
                sy -= dy as f32;
                n += 1.0;
            }
        }
    }
    let len = sx.hypot(sy);
    (n > 0.0 && len > 0.0).then(|| [sx / len, sy / len])
}

/// The pixels on the straight line from `a` to `b` (both included).
pub fn line_pixels(a: usize, b: usize, w: usize) -> Vec<usize> {
    let (ax, ay) = ((a % w) as f32, (a / w) as f32);
    let (bx, by) = ((b % w) as f32, (b / w) as f32);
    let steps = (bx - ax).abs().max((by - ay).abs()).ceil() as usize;
    (0..=steps)
        .map(|k| {
            let t = if steps == 0 {
                0.0
            } else {
                k as f32 / steps as f32
            };
            let x = (ax + (bx - ax) * t).round() as usize;
            let y = (ay + (by - ay) * t).round() as usize;
            y * w + x
        })
        .collect()
}

/// Disjoint sets over component ids, for merging bridged traces.
struct UnionFind {
    parent: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n).collect(),
        }
    }

    fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        // The smaller root wins, so the result does not depend on the order.
        if ra != rb {
            self.parent[ra.max(rb)] = ra.min(rb);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ridges on the given pixels, all with a vertical normal (horizontal lines).
    fn ridges_at(w: usize, h: usize, pixels: &[(usize, usize)]) -> (Ridges, Vec<f32>) {
        let mut r = Ridges {
            width: w,
            height: h,
            is_ridge: vec![false; w * h],
            normal: vec![[0.0, 0.0]; w * h],
            offset: vec![0.0; w * h],
        };
        let mut l = vec![0.0; w * h];
        for &(x, y) in pixels {
            r.is_ridge[y * w + x] = true;
            r.normal[y * w + x] = [0.0, 1.0];
            l[y * w + x] = 0.5;
        }
        (r, l)
    }

    fn params() -> ClusterParams {
        ClusterParams {
            high: 0.1,
            low: 0.0,
            bridge_radius: 7.0,
            bridge_cost: 7.0,
        }
    }

    #[test]
    fn neighbour_steps_are_the_eight_neighbours_inside_in_scan_order() {
        // Every pixel of a 5 × 4 image, corners, edges and inside, against
        // the neighbours found by coordinates.
        let (w, h) = (5usize, 4usize);
        for i in 0..w * h {
            let (x, y) = ((i % w) as isize, (i / w) as isize);
            let mut expected = Vec::new();
            for dy in -1..=1isize {
                for dx in -1..=1isize {
                    let (nx, ny) = (x + dx, y + dy);
                    let inside = (0..w as isize).contains(&nx) && (0..h as isize).contains(&ny);
                    if (dx, dy) != (0, 0) && inside {
                        expected.push(((ny * w as isize + nx) as usize, [dx as f32, dy as f32]));
                    }
                }
            }
            let got: Vec<(usize, [f32; 2])> = neighbour_steps(i, w, h).collect();
            assert_eq!(got, expected, "pixel {i}");
        }
    }

    #[test]
    fn a_three_pixel_gap_is_bridged() {
        let pixels: Vec<(usize, usize)> = (2..15).chain(18..30).map(|x| (x, 10)).collect();
        let (r, l) = ridges_at(32, 20, &pixels);
        let clusters = cluster_ridges(&r, &l, &params());
        assert_eq!(clusters.len(), 1);
        assert!(clusters[0].contains(&(10 * 32 + 16)), "the gap is filled");
    }

    #[test]
    fn parallel_lines_three_pixels_apart_stay_apart() {
        let pixels: Vec<(usize, usize)> = (2..30).flat_map(|x| [(x, 8), (x, 11)]).collect();
        let (r, l) = ridges_at(32, 20, &pixels);
        assert_eq!(cluster_ridges(&r, &l, &params()).len(), 2);
    }

    #[test]
    fn clusters_without_a_strong_pixel_are_dropped() {
        let pixels: Vec<(usize, usize)> = (2..12).map(|x| (x, 5)).collect();
        let (r, mut l) = ridges_at(16, 10, &pixels);
        l.iter_mut().filter(|v| **v > 0.0).for_each(|v| *v = 0.05);
        assert!(cluster_ridges(&r, &l, &params()).is_empty());
        l[5 * 16 + 6] = 0.2;
        assert_eq!(cluster_ridges(&r, &l, &params()).len(), 1);
    }
}
