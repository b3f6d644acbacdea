//! Tracing ridge pixels into chains that each follow one contour.
//!
//! The paper's clustering (§4.2.1) joins every ridge pixel that touches
//! another; in a textured photograph that makes one cluster of nearly the
//! whole picture. Here a chain grows from its strongest unclaimed pixel in
//! both directions, one pixel at a time, always to the neighbour that
//! continues it best under eq. (5), and never turns back on itself:
//!
//! * where no neighbour continues it, it jumps a gap of up to h_b pixels to
//!   a ridge pixel with a like normal ahead, when the eq. (5) cost of the jump
//!   is below h_b (the paper's bridging rule, §4.2.1);
//! * where the pixels ahead already belong to another chain (a crossing), it
//!   passes through them when the ridge goes on beyond with the chain's own
//!   direction, so two crossing contours stay two straight strokes; where it
//!   does not (a T-junction), it stops on the other chain;
//! * where it comes back to its own start, it closes into a loop;
//! * it stops where L falls below ρ times the L of its seed (hysteresis
//!   relative to the chain's own strength: a strong contour does not run on
//!   into the weak texture beside it, and the chains do not depend on T_h).
//!
//! Seeds are taken in order of falling L (ties by pixel index) and the
//! tracing is sequential, so the chains are the same on every run.

use super::super::cost::link_cost;
use super::super::ridge::Ridges;

/// What a traced chain is made of.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Pixel indices (row-major) in order, bridge pixels included.
    pub pixels: Vec<usize>,
    /// Whether the last pixel joins the first.
    pub closed: bool,
}

/// Thresholds of the tracing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceParams {
    /// T_l: ridge pixels at or below this are never traced.
    pub floor: f32,
    /// ρ: a chain stops at pixels with L below ρ · L(seed).
    pub continuation: f32,
    /// Radius of the gap search and largest eq. (5) cost of a jump (h_b).
    pub bridge: f32,
}

/// Cosine of the largest angle between a tracing step and the chain's
/// direction (60°): a chain may bend, never double back.
const STEP_CONE_COS: f32 = 0.5;
/// Cosine of the half-angle of the cone searched for a gap's far side (30°).
const BRIDGE_CONE_COS: f32 = 0.866;
/// Least |n_i·n_j| of two pixels on one contour, for a step or a jump (30°).
const LIKE_NORMALS: f32 = 0.866;
/// How many pixels of another chain a crossing may pass over.
const CROSSING_REACH: usize = 3;
/// How many pixels back the chain's direction is measured over.
const DIRECTION_SPAN: usize = 4;

/// Marks pixels as not yet claimed by a chain.
const FREE: u32 = u32::MAX;

/// Traces every ridge pixel with L > `floor` into chains (see the module).
pub fn trace_chains(ridges: &Ridges, likelihood: &[f32], params: &TraceParams) -> Vec<Chain> {
    let n = ridges.width * ridges.height;
    let usable: Vec<bool> = (0..n)
        .map(|i| ridges.is_ridge[i] && likelihood[i] > params.floor)
        .collect();
    let mut seeds: Vec<usize> = (0..n).filter(|&i| usable[i]).collect();
    seeds.sort_by(|&a, &b| likelihood[b].total_cmp(&likelihood[a]).then(a.cmp(&b)));
    let mut tracer = Tracer {
        ridges,
        likelihood,
        usable,
        owner: vec![FREE; n],
        params: *params,
    };
    let mut chains = Vec::new();
    for seed in seeds {
        if tracer.owner[seed] != FREE {
            continue;
        }
        let id = chains.len() as u32;
        chains.push(tracer.trace_from(seed, id));
    }
    chains
}

/// The tracing state: which chain owns each pixel.
struct Tracer<'a> {
    ridges: &'a Ridges,
    likelihood: &'a [f32],
    usable: Vec<bool>,
    owner: Vec<u32>,
    params: TraceParams,
}

/// How one direction of a trace ended.
enum End {
    /// Nothing continues it.
    Open,
    /// It came back to the chain's first pixel.
    Loop,
}

impl Tracer<'_> {
    fn trace_from(&mut self, seed: usize, id: u32) -> Chain {
        self.owner[seed] = id;
        let n = self.ridges.normal[seed];
        let tangent = [-n[1], n[0]];
        let stop = self.params.continuation * self.likelihood[seed];
        let mut forward = vec![seed];
        if let End::Loop = self.extend(&mut forward, tangent, id, stop) {
            return Chain {
                pixels: forward,
                closed: true,
            };
        }
        let mut backward = vec![seed];
        self.extend(&mut backward, [-tangent[0], -tangent[1]], id, stop);
        backward.reverse();
        backward.pop();
        backward.extend(forward);
        Chain {
            pixels: backward,
            closed: false,
        }
    }

    fn pos(&self, i: usize) -> [f32; 2] {
        let w = self.ridges.width;
        [(i % w) as f32, (i / w) as f32]
    }

    /// Whether pixel `i` may join a chain stopping below `stop`.
    fn free(&self, i: usize, stop: f32) -> bool {
        self.usable[i] && self.owner[i] == FREE && self.likelihood[i] >= stop
    }

    /// The chain's direction at its end: the tangent at the last pixel,
    /// oriented like the step over the last few pixels (or like `initial`).
    fn direction(&self, path: &[usize], initial: [f32; 2]) -> [f32; 2] {
        let last = *path.last().expect("a chain has a pixel");
        let back = path[path.len().saturating_sub(DIRECTION_SPAN + 1)];
        let (a, b) = (self.pos(back), self.pos(last));
        let step = [b[0] - a[0], b[1] - a[1]];
        let len = step[0].hypot(step[1]);
        let reference = if len > 0.0 {
            [step[0] / len, step[1] / len]
        } else {
            initial
        };
        let n = self.ridges.normal[last];
        let t = [-n[1], n[0]];
        let t = if t[0] * reference[0] + t[1] * reference[1] < 0.0 {
            [-t[0], -t[1]]
        } else {
            t
        };
        // Half the pixel steps, half the ridge's own tangent: the steps alone
        // zig-zag on the grid, the tangent alone drifts on a curve.
        let d = [t[0] + reference[0], t[1] + reference[1]];
        let dl = d[0].hypot(d[1]);
        if dl > 0.0 {
            [d[0] / dl, d[1] / dl]
        } else {
            reference
        }
    }

    /// Grows `path` from its last pixel along `initial` until it ends.
    fn extend(&mut self, path: &mut Vec<usize>, initial: [f32; 2], id: u32, stop: f32) -> End {
        loop {
            let d = self.direction(path, initial);
            let p = *path.last().expect("a chain has a pixel");
            if let Some(q) = self.best_step(p, d, stop) {
                self.owner[q] = id;
                path.push(q);
                continue;
            }
            if path.len() > 2 * DIRECTION_SPAN && self.reaches_start(p, path[0], d) {
                return End::Loop;
            }
            if let Some(through) = self.crossing(p, d, id, stop) {
                for &q in &through[..through.len() - 1] {
                    path.push(q);
                }
                let q = *through.last().expect("a crossing ends on a free pixel");
                self.owner[q] = id;
                path.push(q);
                continue;
            }
            if let Some(q) = self.bridge(p, d, stop) {
                for q in line_pixels(p, q, self.ridges.width).into_iter().skip(1) {
                    if self.owner[q] == FREE {
                        self.owner[q] = id;
                    }
                    path.push(q);
                }
                continue;
            }
            return End::Open;
        }
    }

    /// The free neighbour of `p` that continues direction `d` most cheaply.
    fn best_step(&self, p: usize, d: [f32; 2], stop: f32) -> Option<usize> {
        let (w, h) = (self.ridges.width, self.ridges.height);
        let np = self.ridges.normal[p];
        let pp = self.pos(p);
        let mut best: Option<(f32, usize)> = None;
        for q in neighbours(p, w, h) {
            if !self.free(q, stop) {
                continue;
            }
            let pq = self.pos(q);
            let s = [pq[0] - pp[0], pq[1] - pp[1]];
            let len = s[0].hypot(s[1]);
            let along = (s[0] * d[0] + s[1] * d[1]) / len;
            let nq = self.ridges.normal[q];
            if along < STEP_CONE_COS || (np[0] * nq[0] + np[1] * nq[1]).abs() < 0.5 {
                continue;
            }
            // eq. (5), plus a turn term so that of two equally cheap steps
            // the straighter one wins.
            let cost = link_cost(pp, np, pq, nq) + (1.0 - along);
            if best.is_none_or(|(c, _)| cost < c) {
                best = Some((cost, q));
            }
        }
        best.map(|(_, q)| q)
    }

    /// Whether the chain's first pixel lies within two pixels ahead of `p`.
    fn reaches_start(&self, p: usize, start: usize, d: [f32; 2]) -> bool {
        let (a, b) = (self.pos(p), self.pos(start));
        let s = [b[0] - a[0], b[1] - a[1]];
        let len = s[0].hypot(s[1]);
        len <= 2.0 * std::f32::consts::SQRT_2 && (len == 0.0 || s[0] * d[0] + s[1] * d[1] > 0.0)
    }

    /// At a crossing: the pixels straight ahead of `p`, over at most
    /// [`CROSSING_REACH`] pixels of other chains, to a free ridge pixel whose
    /// normal is like `p`'s. `None` if the way ahead is not another chain, or
    /// if the ridge does not go on beyond it.
    fn crossing(&self, p: usize, d: [f32; 2], id: u32, stop: f32) -> Option<Vec<usize>> {
        let (w, h) = (self.ridges.width, self.ridges.height);
        let np = self.ridges.normal[p];
        let pp = self.pos(p);
        let mut through = Vec::new();
        for k in 1..=CROSSING_REACH + 2 {
            let x = (pp[0] + d[0] * k as f32).round();
            let y = (pp[1] + d[1] * k as f32).round();
            if x < 0.0 || y < 0.0 || x >= w as f32 || y >= h as f32 {
                return None;
            }
            let q = y as usize * w + x as usize;
            if through.last() == Some(&q) || q == p {
                continue;
            }
            // A free pixel beyond: look at it and its neighbours for the way on.
            let on = std::iter::once(q)
                .chain(neighbours(q, w, h))
                .filter(|&r| self.free(r, stop))
                .filter(|&r| {
                    let nr = self.ridges.normal[r];
                    (np[0] * nr[0] + np[1] * nr[1]).abs() >= LIKE_NORMALS
                })
                .min_by(|&a, &b| {
                    let (pa, pb) = (self.pos(a), self.pos(b));
                    let da = (pa[0] - x).hypot(pa[1] - y);
                    let db = (pb[0] - x).hypot(pb[1] - y);
                    da.total_cmp(&db).then(a.cmp(&b))
                });
            if !through.is_empty() {
                if let Some(r) = on {
                    through.push(r);
                    return Some(through);
                }
            }
            let other = self.owner[q] != FREE && self.owner[q] != id;
            if !other || through.len() >= CROSSING_REACH {
                return None;
            }
            through.push(q);
        }
        None
    }

    /// The far side of a gap: the free ridge pixel within h_b ahead of `p`
    /// (a 30° cone) with a like normal and the lowest eq. (5) cost, if that
    /// cost is below h_b (§4.2.1).
    fn bridge(&self, p: usize, d: [f32; 2], stop: f32) -> Option<usize> {
        let (w, h) = (self.ridges.width, self.ridges.height);
        let radius = self.params.bridge;
        let r = radius.floor() as isize;
        let np = self.ridges.normal[p];
        let pp = self.pos(p);
        let (px, py) = ((p % w) as isize, (p / w) as isize);
        let mut best: Option<(f32, usize)> = None;
        for dy in -r..=r {
            for dx in -r..=r {
                let (x, y) = (px + dx, py + dy);
                if x < 0 || y < 0 || x >= w as isize || y >= h as isize {
                    continue;
                }
                let dist2 = (dx * dx + dy * dy) as f32;
                // Gaps of one pixel are steps, not bridges.
                if dist2 <= 2.0 || dist2 > radius * radius {
                    continue;
                }
                let q = y as usize * w + x as usize;
                if !self.free(q, stop) {
                    continue;
                }
                let dist = dist2.sqrt();
                if (dx as f32 * d[0] + dy as f32 * d[1]) / dist < BRIDGE_CONE_COS {
                    continue;
                }
                let nq = self.ridges.normal[q];
                if (np[0] * nq[0] + np[1] * nq[1]).abs() < LIKE_NORMALS {
                    continue;
                }
                let cost = link_cost(pp, np, self.pos(q), nq); // eq. (5)
                if cost < radius && best.is_none_or(|(c, _)| cost < c) {
                    best = Some((cost, q));
                }
            }
        }
        best.map(|(_, q)| q)
    }
}

/// The 8-neighbours of pixel `i` inside a `w`×`h` image.
pub fn neighbours(i: usize, w: usize, h: usize) -> impl Iterator<Item = usize> {
    let (x, y) = ((i % w) as isize, (i / w) as isize);
    (-1..=1isize)
        .flat_map(move |dy| (-1..=1isize).map(move |dx| (dx, dy)))
        .filter(|&(dx, dy)| dx != 0 || dy != 0)
        .filter_map(move |(dx, dy)| {
            let (nx, ny) = (x + dx, y + dy);
            (nx >= 0 && ny >= 0 && nx < w as isize && ny < h as isize)
                .then(|| ny as usize * w + nx as usize)
        })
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
