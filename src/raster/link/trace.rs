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
//! * where another chain crosses it, the same jump carries it over the
//!   crossing to where its ridge goes on, so two crossing contours stay two
//!   straight strokes; at a T-junction nothing goes on beyond the bar, and
//!   the stem stops on it;
//! * where it comes back to its own start, it closes into a loop;
//! * it stops where L falls below ρ times the mean L of its last few
//!   pixels (hysteresis relative to the chain's own strength: a strong
//!   contour does not run on into the weak texture beside it, while its
//!   strength may change gradually along it; and the chains do not depend
//!   on T_h).
//!
//! Seeds are taken in order of falling L (ties by pixel index) and the
//! tracing is sequential, so the chains are the same on every run.

use super::super::bit_plane::BitPlane;
use super::super::cluster::{line_pixels, neighbour_steps};
use super::super::cost::link_cost;
use super::super::gradient::norm;
use super::super::ridge::Ridges;
use super::join::join_ends;
use super::Chain;
use rayon::prelude::*;

/// Thresholds of the tracing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceParams {
    /// T_l: ridge pixels at or below this are never traced.
    pub floor: f32,
    /// ρ: a chain stops at pixels with L below ρ times the mean L of its
    /// last [`RECENT`] pixels.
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
/// How many pixels back the chain's strength is measured over.
const RECENT: usize = 8;
/// How many pixels back the chain's direction is measured over.
const DIRECTION_SPAN: usize = 4;

/// The length of a step `s` to one of the eight neighbours: 1, or √2 on a
/// diagonal (what `hypot` gives, without its cost).
fn step_length(s: [f32; 2]) -> f32 {
    if s[0] != 0.0 && s[1] != 0.0 {
        std::f32::consts::SQRT_2
    } else {
        1.0
    }
}

/// Traces every ridge pixel with L > `floor` into chains (see the module).
pub fn trace_chains(ridges: &Ridges, likelihood: &[f32], params: &TraceParams) -> Vec<Chain> {
    let n = ridges.width * ridges.height;
    // Usable pixels (ridge pixels with L above the floor) hold their L;
    // L is finite, so −∞ marks every other pixel.
    let open: Vec<f32> = (0..n)
        .into_par_iter()
        .map(|i| {
            if ridges.is_ridge[i] && likelihood[i] > params.floor {
                likelihood[i]
            } else {
                f32::NEG_INFINITY
            }
        })
        .collect();
    let seeds = seed_order(&open);
    let mut tracer = Tracer {
        ridges,
        likelihood,
        unclaimed: BitPlane::from_fn(n, |i| open[i] > f32::NEG_INFINITY),
        open,
        claimed: BitPlane::new(n),
        strengths: Vec::new(),
        params: *params,
        gap_offsets: GapOffsets::new(params.bridge),
    };
    let mut chains = Vec::new();
    for seed in seeds {
        let (pixel, strength) = (seed_pixel(seed), seed_strength(seed));
        if tracer.claimed.get(pixel) {
            continue;
        }
        chains.push(tracer.trace_from(pixel, strength));
    }
    join_ends(chains, ridges, params.bridge)
}

/// The usable pixels (those of `open` above −∞, which hold their L) in the
/// order chains grow from them: by falling L, ties by index. Each seed is
/// its pixel's order key (high 32 bits) and index (low 32 bits; see
/// [`seed_pixel`]), in the eight bytes a pixel index took alone, so that
/// the sort reads nothing else: a key made again from L at each read was a
/// cache miss a read, a third of the tracing's misses.
fn seed_order(open: &[f32]) -> Vec<u64> {
    // Found in index order; a stable sort by L's order key (reversed) then
    // keeps equal keys in index order.
    let usable: Vec<u64> = (0..open.len())
        .filter(|&i| open[i] > f32::NEG_INFINITY)
        .map(|i| {
            // Assumed: fewer than 2³² pixels (a loaded image has at most
            // 16384², ImageLimits).
            let index = u32::try_from(i).expect("fewer than 2³² pixels");
            u64::from(!total_order_key(open[i])) << 32 | u64::from(index)
        })
        .collect();
    radix_sort_by_key(usable, |seed| (seed >> 32) as u32)
}

/// The pixel index of a seed of [`seed_order`].
fn seed_pixel(seed: u64) -> usize {
    (seed & u64::from(u32::MAX)) as usize
}

/// The L of a seed of [`seed_order`], from its key: the seed's pixel is
/// not read again (a cache miss a chain, seeds being in no order of place).
fn seed_strength(seed: u64) -> f32 {
    from_total_order_key(!((seed >> 32) as u32))
}

/// `items`, stably sorted by `key`: four passes of a least-significant-
/// digit radix sort, a byte of the key each (a pass in which every key has
/// the same byte changes nothing and is skipped). Linear in the number of
/// items, where a comparison sort of the seeds took a fifth of the
/// tracing; one spare list of the same size.
fn radix_sort_by_key<T: Copy + Default>(mut items: Vec<T>, key: impl Fn(T) -> u32) -> Vec<T> {
    let mut spare = vec![T::default(); items.len()];
    for shift in [0u32, 8, 16, 24] {
        let digit = |i: T| ((key(i) >> shift) & 0xff) as usize;
        let mut starts = [0usize; 257];
        for &i in &items {
            starts[digit(i) + 1] += 1;
        }
        if starts.contains(&items.len()) {
            continue;
        }
        for d in 0..256 {
            starts[d + 1] += starts[d];
        }
        for &i in &items {
            let at = &mut starts[digit(i)];
            spare[*at] = i;
            *at += 1;
        }
        std::mem::swap(&mut items, &mut spare);
    }
    items
}

/// An integer that orders like `f32::total_cmp` orders the floats.
fn total_order_key(v: f32) -> u32 {
    let bits = v.to_bits();
    if bits >> 31 == 1 {
        !bits
    } else {
        bits | 1 << 31
    }
}

/// The float whose [`total_order_key`] is `key`.
fn from_total_order_key(key: u32) -> f32 {
    f32::from_bits(if key >> 31 == 1 {
        key & !(1 << 31)
    } else {
        !key
    })
}

/// The tracing state: which pixels chains have claimed. (Which chain
/// claimed a pixel is never asked, so one flag a pixel is kept.) The
/// tracing reads these at random (seeds go by strength, not by place), so
/// its flags are bits: most pixels a step or a gap search looks at are not
/// usable, and their bit, in the cache, says so without a read of `open`.
struct Tracer<'a> {
    ridges: &'a Ridges,
    likelihood: &'a [f32],
    claimed: BitPlane,
    /// L where a pixel is usable and unclaimed, else −∞: [`Tracer::free`]
    /// in one read.
    open: Vec<f32>,
    /// Where `open` is above −∞.
    unclaimed: BitPlane,
    /// The L of each pixel of the path being extended, in its order (the
    /// chain's strength is the mean L of its last pixels: kept beside the
    /// path, it is not read again from the image-sized plane each step).
    strengths: Vec<f32>,
    params: TraceParams,
    /// [`GapOffsets`] of the bridge radius.
    gap_offsets: GapOffsets,
}

/// One offset (dx, dy) a gap may be jumped by, with what the cone test and
/// the jump read.
#[derive(Clone, Copy, Debug)]
struct Gap {
    step: (isize, isize),
    /// The step as floats.
    dx: f32,
    dy: f32,
    /// Its length.
    dist: f32,
}

/// The offsets a gap may be jumped by: farther than one pixel step
/// (dx² + dy² > 2) and at most the radius; and the same offsets by
/// direction, so that a bridge looks only at those near its cone.
struct GapOffsets {
    /// Every offset, in scan order (rows, then columns): of two equally
    /// cheap jumps the one of lower index here wins.
    all: Vec<Gap>,
    /// 0, 1, … : every offset's index in `all`.
    every: Vec<u32>,
    /// For each of [`SECTORS`] equal sectors of the circle, the indices in
    /// `all` of the offsets whose angle falls in it or in the
    /// [`SECTOR_SPAN`] sectors after it. Indices, not copies: the copies
    /// (73 kB at h_b = 7) did not stay in the first-level cache, the
    /// indices and `all` (13 kB) do.
    around: Vec<Vec<u32>>,
}

/// Sectors of the circle (5.6° each).
const SECTORS: usize = 64;

/// Half the angle of the sectors a bridge looks in: the cone's 30°, and a
/// margin for a direction that is not exactly of unit length.
const SECTOR_REACH: f32 = 31.0 * std::f32::consts::PI / 180.0;

/// Sectors after the first that 2 × [`SECTOR_REACH`] (11.02 sectors) can
/// reach into.
const SECTOR_SPAN: usize = 12;

/// Where angle `theta` (radians, in [−π, π]) lies along the sectors, in
/// units of one sector: its floor is the sector.
fn sector_position(theta: f32) -> f32 {
    (theta + std::f32::consts::PI) / std::f32::consts::TAU * SECTORS as f32
}

impl GapOffsets {
    fn new(radius: f32) -> GapOffsets {
        let r = radius.floor() as isize;
        let all: Vec<Gap> = (-r..=r)
            .flat_map(|dy| (-r..=r).map(move |dx| (dx, dy)))
            .filter(|&(dx, dy)| {
                let dist2 = (dx * dx + dy * dy) as f32;
                // Gaps of one pixel are steps, not bridges.
                dist2 > 2.0 && dist2 <= radius * radius
            })
            .map(|(dx, dy)| Gap {
                step: (dx, dy),
                dx: dx as f32,
                dy: dy as f32,
                dist: ((dx * dx + dy * dy) as f32).sqrt(),
            })
            .collect();
        let sector_of = |g: &Gap| {
            let at = sector_position(g.dy.atan2(g.dx)).floor() as usize;
            at.min(SECTORS - 1)
        };
        // A radius of 26,000 pixels would be needed for 2³² offsets.
        let every: Vec<u32> = (0..all.len())
            .map(|k| u32::try_from(k).expect("fewer than 2³² gap offsets"))
            .collect();
        let around = (0..SECTORS)
            .map(|first| {
                every
                    .iter()
                    .copied()
                    .filter(|&k| {
                        (sector_of(&all[k as usize]) + SECTORS - first) % SECTORS <= SECTOR_SPAN
                    })
                    .collect()
            })
            .collect();
        GapOffsets { all, every, around }
    }

    /// Indices in `all` of offsets, in scan order, that include every
    /// offset with (dx, dy)·d / dist ≥ cos 30°: for a direction of length 1
    /// (to within 0.1 %) those of the sectors within [`SECTOR_REACH`] of it
    /// (the cone is at most 30.1° wide then), for any other all of them.
    fn near(&self, d: [f32; 2]) -> &[u32] {
        let len2 = d[0] * d[0] + d[1] * d[1];
        if !(0.998..=1.002).contains(&len2) {
            return &self.every;
        }
        let phi = d[1].atan2(d[0]);
        let from = sector_position(phi - SECTOR_REACH).floor() as isize;
        let to = sector_position(phi + SECTOR_REACH).floor() as isize;
        if to - from > SECTOR_SPAN as isize {
            return &self.every;
        }
        &self.around[from.rem_euclid(SECTORS as isize) as usize]
    }
}

/// How one direction of a trace ended.
enum End {
    /// Nothing continues it.
    Open,
    /// It came back to the chain's first pixel.
    Loop,
}

impl Tracer<'_> {
    /// Claims pixel `q` for the chain being traced, with the ridge pixels
    /// right beside it across the ridge: where a crest falls exactly between
    /// two rows of pixels both are ridge pixels, and the second row would
    /// otherwise be traced as a parallel double of the line.
    fn claim(&mut self, q: usize) {
        self.take(q);
        let nq = self.ridges.normal[q];
        for (r, s) in neighbour_steps(q, self.ridges.width, self.ridges.height) {
            // Not usable, or already claimed.
            if !self.unclaimed.get(r) {
                continue;
            }
            let across = (s[0] * nq[0] + s[1] * nq[1]).abs() / step_length(s);
            let nr = self.ridges.normal[r];
            if across > 0.9 && (nq[0] * nr[0] + nq[1] * nr[1]).abs() >= LIKE_NORMALS {
                self.take(r);
            }
        }
    }

    /// Marks pixel `q` claimed (and so no longer free).
    fn take(&mut self, q: usize) {
        self.claimed.set(q);
        self.open[q] = f32::NEG_INFINITY;
        self.unclaimed.clear(q);
    }

    /// The chain grown from pixel `seed`, whose L is `strength`.
    fn trace_from(&mut self, seed: usize, strength: f32) -> Chain {
        self.claim(seed);
        let n = self.ridges.normal[seed];
        let tangent = [-n[1], n[0]];
        let (mut forward, end) = self.extend(seed, strength, tangent);
        if let End::Loop = end {
            return Chain {
                pixels: forward,
                closed: true,
            };
        }
        let (mut backward, _) = self.extend(seed, strength, [-tangent[0], -tangent[1]]);
        backward.reverse();
        backward.pop();
        backward.append(&mut forward);
        Chain {
            pixels: backward,
            closed: false,
        }
    }

    fn pos(&self, i: usize) -> [f32; 2] {
        let w = self.ridges.width;
        [(i % w) as f32, (i / w) as f32]
    }

    /// Whether pixel `i` may join a chain stopping below `stop` (a finite
    /// `stop`: L is finite), and if so its L.
    fn free(&self, i: usize, stop: f32) -> Option<f32> {
        if !self.unclaimed.get(i) {
            return None;
        }
        let l = self.open[i];
        (l >= stop).then_some(l)
    }

    /// The chain's direction at its end: the tangent of its recent normal,
    /// oriented like the step over the last few pixels (or like `initial`).
    fn direction(&self, path: &[usize], initial: [f32; 2]) -> [f32; 2] {
        let last = *path.last().expect("a chain has a pixel");
        let back = path[path.len().saturating_sub(DIRECTION_SPAN + 1)];
        let (a, b) = (self.pos(back), self.pos(last));
        let step = [b[0] - a[0], b[1] - a[1]];
        let len = norm(step[0], step[1]);
        let reference = if len > 0.0 {
            [step[0] / len, step[1] / len]
        } else {
            initial
        };
        let n = self.recent_normal(path);
        let t = [-n[1], n[0]];
        let t = if t[0] * reference[0] + t[1] * reference[1] < 0.0 {
            [-t[0], -t[1]]
        } else {
            t
        };
        // Half the pixel steps, half the ridge's own tangent: the steps alone
        // zig-zag on the grid, the tangent alone drifts on a curve.
        let d = [t[0] + reference[0], t[1] + reference[1]];
        let dl = norm(d[0], d[1]);
        if dl > 0.0 {
            [d[0] / dl, d[1] / dl]
        } else {
            reference
        }
    }

    /// The path grown from pixel `seed` (whose L is `strength`) along
    /// `initial` until it ends, and how it ended.
    fn extend(&mut self, seed: usize, strength: f32, initial: [f32; 2]) -> (Vec<usize>, End) {
        let mut path = vec![seed];
        let mut strengths = std::mem::take(&mut self.strengths);
        strengths.clear();
        strengths.push(strength);
        let end = loop {
            let recent = &strengths[strengths.len().saturating_sub(RECENT)..];
            let mean = recent.iter().sum::<f32>() / recent.len() as f32;
            let stop = self.params.continuation * mean;
            let d = self.direction(&path, initial);
            let p = *path.last().expect("a chain has a pixel");
            if let Some((q, l)) = self.best_step(p, d, stop) {
                self.claim(q);
                path.push(q);
                strengths.push(l);
                continue;
            }
            if path.len() > 2 * DIRECTION_SPAN && self.reaches_start(p, path[0], d) {
                break End::Loop;
            }
            if let Some(q) = self.bridge(p, self.recent_normal(&path), d, stop) {
                for q in line_pixels(p, q, self.ridges.width).into_iter().skip(1) {
                    if !self.claimed.get(q) {
                        self.claim(q);
                    }
                    path.push(q);
                    strengths.push(self.likelihood[q]);
                }
                continue;
            }
            break End::Open;
        };
        self.strengths = strengths;
        (path, end)
    }

    /// The free neighbour of `p` that continues direction `d` most cheaply,
    /// with its L.
    fn best_step(&self, p: usize, d: [f32; 2], stop: f32) -> Option<(usize, f32)> {
        let (w, h) = (self.ridges.width, self.ridges.height);
        let np = self.ridges.normal[p];
        let pp = self.pos(p);
        let mut best: Option<(f32, usize, f32)> = None;
        for (q, s) in neighbour_steps(p, w, h) {
            let Some(l) = self.free(q, stop) else {
                continue;
            };
            // Exact: pixel coordinates are whole numbers far below 2²⁴.
            let pq = [pp[0] + s[0], pp[1] + s[1]];
            let len = step_length(s);
            let along = (s[0] * d[0] + s[1] * d[1]) / len;
            let nq = self.ridges.normal[q];
            if along < STEP_CONE_COS || (np[0] * nq[0] + np[1] * nq[1]).abs() < 0.5 {
                continue;
            }
            // eq. (5), plus a turn term so that of two equally cheap steps
            // the straighter one wins.
            let cost = link_cost(pp, np, pq, nq) + (1.0 - along);
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, q, l));
            }
        }
        best.map(|(_, q, l)| (q, l))
    }

    /// Whether the chain's first pixel lies within two pixels ahead of `p`.
    fn reaches_start(&self, p: usize, start: usize, d: [f32; 2]) -> bool {
        let (a, b) = (self.pos(p), self.pos(start));
        let s = [b[0] - a[0], b[1] - a[1]];
        let len = norm(s[0], s[1]);
        len <= 2.0 * std::f32::consts::SQRT_2 && (len == 0.0 || s[0] * d[0] + s[1] * d[1] > 0.0)
    }

    /// The mean normal of the last few ridge pixels of `path` (signs
    /// aligned): near a junction or crossing the last pixel's own normal is
    /// bent by the other edge, the chain's recent normal is not.
    fn recent_normal(&self, path: &[usize]) -> [f32; 2] {
        let last = self.ridges.normal[*path.last().expect("a chain has a pixel")];
        let mut sum = [0.0f32, 0.0f32];
        for &i in path.iter().rev().take(2 * DIRECTION_SPAN) {
            let n = self.ridges.normal[i];
            let sign = if n[0] * last[0] + n[1] * last[1] < 0.0 {
                -1.0
            } else {
                1.0
            };
            sum = [sum[0] + sign * n[0], sum[1] + sign * n[1]];
        }
        let len = norm(sum[0], sum[1]);
        if len > 0.0 {
            [sum[0] / len, sum[1] / len]
        } else {
            last
        }
    }

    /// The far side of a gap, or of another chain crossing this one: the
    /// free ridge pixel within h_b ahead of `p` (a 30° cone about `d`) with
    /// a normal like `np` and the lowest eq. (5) cost, if that cost is below
    /// h_b (§4.2.1). At a T-junction nothing lies beyond the bar, so a stem
    /// stops on it.
    fn bridge(&self, p: usize, np: [f32; 2], d: [f32; 2], stop: f32) -> Option<usize> {
        let (w, h) = (self.ridges.width as isize, self.ridges.height as isize);
        let radius = self.params.bridge;
        let pp = self.pos(p);
        let (px, py) = (p as isize % w, p as isize / w);
        // Of two equally cheap pixels the one first in scan order (the
        // lower offset index k) wins, as in a plain scan of the offsets.
        let mut best: Option<(f32, usize, usize)> = None;
        for &g in self.gap_offsets.near(d) {
            let gap = &self.gap_offsets.all[g as usize];
            // The cone (d and the offsets are finite, so `<` is the
            // negation of `>=`).
            if (gap.dx * d[0] + gap.dy * d[1]) / gap.dist < BRIDGE_CONE_COS {
                continue;
            }
            let (dx, dy) = gap.step;
            let (x, y) = (px + dx, py + dy);
            if x < 0 || y < 0 || x >= w || y >= h {
                continue;
            }
            let q = (y * w + x) as usize;
            if self.free(q, stop).is_none() {
                continue;
            }
            let nq = self.ridges.normal[q];
            if (np[0] * nq[0] + np[1] * nq[1]).abs() < LIKE_NORMALS {
                continue;
            }
            let pq = [pp[0] + gap.dx, pp[1] + gap.dy];
            let cost = link_cost(pp, np, pq, nq); // eq. (5)
            let k = g as usize;
            if cost < radius && best.is_none_or(|(c, j, _)| cost < c || (cost == c && k < j)) {
                best = Some((cost, k, q));
            }
        }
        best.map(|(_, _, q)| q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn total_order_keys_order_like_total_cmp() {
        let values = [
            f32::NEG_INFINITY,
            -2.5,
            -f32::MIN_POSITIVE,
            -0.0,
            0.0,
            1e-40,
            0.25,
            0.5,
            1.0,
            f32::INFINITY,
        ];
        for a in values {
            for b in values {
                assert_eq!(
                    total_order_key(a).cmp(&total_order_key(b)),
                    a.total_cmp(&b),
                    "{a} {b}"
                );
            }
        }
    }

    #[test]
    fn a_seed_gives_back_its_pixel_and_strength() {
        for v in [0.0f32, 1e-40, 0.25, 0.7, 1.0, f32::MAX, -0.5, -0.0] {
            assert_eq!(
                from_total_order_key(total_order_key(v)).to_bits(),
                v.to_bits()
            );
        }
        let open = [0.5, 0.9, f32::NEG_INFINITY, 0.125];
        let seeds = seed_order(&open);
        let back: Vec<(usize, f32)> = seeds
            .iter()
            .map(|&s| (seed_pixel(s), seed_strength(s)))
            .collect();
        assert_eq!(back, vec![(1, 0.9), (0, 0.5), (3, 0.125)]);
    }

    #[test]
    fn seeds_go_by_falling_likelihood_then_by_index() {
        let open = [0.5, 0.9, 0.5, f32::NEG_INFINITY, 0.9, 0.7];
        let seeds: Vec<usize> = seed_order(&open).into_iter().map(seed_pixel).collect();
        assert_eq!(seeds, vec![1, 4, 5, 0, 2]);
    }

    #[test]
    fn seeds_far_into_a_large_image_keep_their_index_and_order() {
        // Indices past 2¹⁶ and 2²⁴, ties among them and with a low index.
        let mut open = vec![f32::NEG_INFINITY; (1 << 24) + 16];
        for (i, l) in [
            (3usize, 0.5f32),
            (70_000, 0.9),
            (1 << 24, 0.5),
            ((1 << 24) + 9, 0.9),
        ] {
            open[i] = l;
        }
        let seeds: Vec<usize> = seed_order(&open).into_iter().map(seed_pixel).collect();
        assert_eq!(seeds, vec![70_000, (1 << 24) + 9, 3, 1 << 24]);
    }

    #[test]
    fn the_radix_sort_orders_as_a_sort_of_key_index_pairs() {
        // Keys that differ in every byte, many repeated, and one pass (the
        // top byte of the small keys) in which all would agree.
        let mut state = 12345u32;
        let mut next = || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            state
        };
        for spread in [u32::MAX, 0xffff, 7] {
            let keys: Vec<u32> = (0..5000).map(|_| next() % spread).collect();
            let mut expected: Vec<(u32, usize)> = keys.iter().copied().zip(0..).collect();
            expected.sort_unstable();
            let expected: Vec<usize> = expected.into_iter().map(|(_, i)| i).collect();
            let sorted = radix_sort_by_key((0..keys.len()).collect(), |i: usize| keys[i]);
            assert_eq!(sorted, expected, "spread {spread}");
        }
        assert!(radix_sort_by_key(Vec::<u64>::new(), |_| 0).is_empty());
    }

    #[test]
    fn step_lengths_are_what_hypot_gives() {
        for s in [
            [1.0f32, 0.0],
            [0.0, -1.0],
            [1.0, 1.0],
            [-1.0, 1.0],
            [-1.0, -1.0],
        ] {
            assert_eq!(
                step_length(s).to_bits(),
                s[0].hypot(s[1]).to_bits(),
                "{s:?}"
            );
        }
    }

    #[test]
    fn offsets_near_a_direction_hold_its_whole_cone_once() {
        let offsets = GapOffsets::new(7.0);
        for i in 0..720 {
            let a = i as f32 * std::f32::consts::TAU / 720.0;
            for len in [1.0f32, 1.0005, 0.9995, 1.5, 0.5] {
                let d = [len * a.cos(), len * a.sin()];
                let near: Vec<usize> = offsets.near(d).iter().map(|&k| k as usize).collect();
                let mut unique = near.clone();
                unique.sort_unstable();
                unique.dedup();
                assert_eq!(unique.len(), near.len(), "{d:?}");
                for (k, g) in offsets.all.iter().enumerate() {
                    let ahead = (g.dx * d[0] + g.dy * d[1]) / g.dist >= BRIDGE_CONE_COS;
                    assert!(!ahead || near.contains(&k), "{d:?} {g:?}");
                }
                if len == 1.0 {
                    assert!(near.len() < offsets.all.len() / 3, "{d:?}");
                }
            }
        }
    }

    #[test]
    fn gap_offsets_are_beyond_a_step_and_within_the_radius_in_scan_order() {
        let offsets = GapOffsets::new(7.0);
        assert!(offsets.all.iter().all(|g| {
            let (dx, dy) = g.step;
            (dx * dx + dy * dy) > 2 && g.dist <= 7.0
        }));
        assert!(offsets.all.windows(2).all(|w| {
            let (a, b) = (w[0].step, w[1].step);
            (a.1, a.0) < (b.1, b.0)
        }));
        // 149 pixels within 7, less the centre and its eight neighbours.
        assert_eq!(offsets.all.len(), 149 - 9);
        // The largest radius the options allow.
        let widest = GapOffsets::new(64.0);
        assert!(widest.all.len() > 12_000);
        assert!(widest.around.iter().all(|s| !s.is_empty()));
    }
}
