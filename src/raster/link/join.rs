//! Joining traced chains end to end where one contour was traced as two
//! (§4.2.1's gap bridging between chains): a chain traced from a weaker
//! seed can meet a stronger chain's end head on, or two halves of a line
//! can stop on either side of a crossing line.

use super::super::cluster::line_pixels;
use super::super::cost::link_cost;
use super::super::ridge::Ridges;
use super::Chain;
use rayon::prelude::*;

/// Least |n_i·n_j| of two chain ends that may join (30°).
const LIKE_NORMALS: f32 = 0.866;
/// Cosine of the half-angle of the cone ahead of an end in which the other
/// end must lie (30°).
const CONE_COS: f32 = 0.866;
/// How many pixels back an end's outward direction is measured over.
const SPAN: usize = 5;
/// Ends closer than this join whatever their bearing (pixels).
const OVERLAP: f32 = 3.5;
/// Chains shorter than this are not joined: their direction means little.
const MIN_PIXELS: usize = 4;

/// One end of a chain: which chain, which end, where, facing where.
#[derive(Clone, Copy)]
struct End {
    chain: usize,
    /// The end pixel: the chain's first or last.
    pixel: usize,
    pos: [f32; 2],
    out: [f32; 2],
    normal: [f32; 2],
}

/// Joins chain ends that face each other within `radius` pixels, with like
/// normals and an eq. (5) cost below `radius`, cheapest first, each end at
/// most once; a chain whose two ends meet closes into a loop. The pixels
/// of each gap are added to the joined chain. Chain order is kept (a joined
/// chain sits where its first part was), so the result is deterministic.
pub fn join_ends(chains: Vec<Chain>, ridges: &Ridges, radius: f32) -> Vec<Chain> {
    let w = ridges.width;
    let pos = |i: usize| [(i % w) as f32, (i / w) as f32];
    let mut ends = Vec::new();
    for (k, c) in chains.iter().enumerate() {
        if c.closed || c.pixels.len() < MIN_PIXELS {
            continue;
        }
        for tail in [false, true] {
            let (end, back) = if tail {
                let n = c.pixels.len();
                (c.pixels[n - 1], c.pixels[n.saturating_sub(SPAN + 1)])
            } else {
                (c.pixels[0], c.pixels[SPAN.min(c.pixels.len() - 1)])
            };
            let (a, b) = (pos(back), pos(end));
            let d = [b[0] - a[0], b[1] - a[1]];
            let len = d[0].hypot(d[1]);
            if len == 0.0 {
                continue;
            }
            ends.push(End {
                chain: k,
                pixel: end,
                pos: b,
                out: [d[0] / len, d[1] / len],
                normal: [-d[1] / len, d[0] / len],
            });
        }
    }
    // Candidate joins, by cost; the grid of ends keeps the search local.
    let grid = EndGrid::new(&ends, radius.max(1.0), ridges.width, ridges.height);
    // Each end's candidates on their own, in parallel.
    let mut joins: Vec<(f32, usize, usize)> = ends
        .par_iter()
        .enumerate()
        .flat_map_iter(|(a, ea)| {
            let ends = &ends;
            grid.near(ea.pos)
                .filter(move |&b| b > a)
                .filter_map(move |b| join_cost(ea, &ends[b], radius).map(|cost| (cost, a, b)))
        })
        .collect();
    // (a, b) is unique, so this order is total: the order the candidates
    // were found in does not matter, nor does the sort's stability.
    joins.par_sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));

    // Apply them: each chain becomes a sequence of parts; union by list.
    let mut used = vec![false; ends.len()];
    let mut closed: Vec<bool> = chains.iter().map(|c| c.closed).collect();
    let mut pixels: Vec<Option<Vec<usize>>> = chains.into_iter().map(|c| Some(c.pixels)).collect();
    // Where each original chain's pixels now live, and whether reversed.
    let mut home: Vec<usize> = (0..pixels.len()).collect();
    let find = |home: &mut Vec<usize>, mut k: usize| {
        while home[k] != k {
            home[k] = home[home[k]];
            k = home[k];
        }
        k
    };
    for (_, a, b) in joins {
        if used[a] || used[b] {
            continue;
        }
        let (ea, eb) = (ends[a], ends[b]);
        let (ra, rb) = (find(&mut home, ea.chain), find(&mut home, eb.chain));
        let (Some(pa), Some(pb)) = (pixels[ra].as_ref(), pixels[rb].as_ref()) else {
            continue;
        };
        // The end pixels must still be ends of their (joined) chains.
        let at_end = |p: &Vec<usize>, q: usize| p.first() == Some(&q) || p.last() == Some(&q);
        let (qa, qb) = (ea.pixel, eb.pixel);
        if !at_end(pa, qa) || !at_end(pb, qb) {
            continue;
        }
        used[a] = true;
        used[b] = true;
        if ra == rb {
            closed[ra] = true;
            if let Some(p) = pixels[ra].as_mut() {
                let (first, last) = (p[0], p[p.len() - 1]);
                let gap = line_pixels(last, first, w);
                p.extend_from_slice(&gap[1..gap.len().saturating_sub(1)]);
            }
            continue;
        }
        let mut left = pixels[ra].take().expect("present");
        let mut right = pixels[rb].take().expect("present");
        // Orient: left ends at qa, right starts at qb.
        if left.first() == Some(&qa) && left.last() != Some(&qa) {
            left.reverse();
        }
        if right.last() == Some(&qb) && right.first() != Some(&qb) {
            right.reverse();
        }
        let gap = line_pixels(qa, qb, w);
        left.extend_from_slice(&gap[1..gap.len().saturating_sub(1)]);
        left.extend(right);
        let (keep, drop) = (ra.min(rb), ra.max(rb));
        pixels[keep] = Some(left);
        home[drop] = keep;
        closed[keep] = false;
    }
    pixels
        .into_iter()
        .zip(closed)
        .filter_map(|(p, closed)| p.map(|pixels| Chain { pixels, closed }))
        .collect()
}

/// The ends in square cells of a fixed size, for finding those near a
/// point: each cell's ends are a range of one list.
struct EndGrid {
    cell: f32,
    columns: usize,
    rows: usize,
    /// Where each cell's ends start in `ends`; one more entry at the end.
    starts: Vec<usize>,
    ends: Vec<usize>,
}

impl EndGrid {
    fn new(ends: &[End], cell: f32, width: usize, height: usize) -> EndGrid {
        let columns = (width as f32 / cell) as usize + 1;
        let rows = (height as f32 / cell) as usize + 1;
        let mut grid = EndGrid {
            cell,
            columns,
            rows,
            starts: vec![0; columns * rows + 1],
            ends: vec![0; ends.len()],
        };
        let cells: Vec<usize> = ends.iter().map(|e| grid.cell_of(e.pos)).collect();
        for &c in &cells {
            grid.starts[c + 1] += 1;
        }
        for c in 0..columns * rows {
            grid.starts[c + 1] += grid.starts[c];
        }
        let mut next = grid.starts.clone();
        for (e, &c) in cells.iter().enumerate() {
            grid.ends[next[c]] = e;
            next[c] += 1;
        }
        grid
    }

    /// The (column, row) of the cell holding `p`, clamped into the grid.
    fn column_row(&self, p: [f32; 2]) -> (usize, usize) {
        let at = |v: f32, n: usize| ((v / self.cell) as usize).min(n - 1);
        (at(p[0], self.columns), at(p[1], self.rows))
    }

    fn cell_of(&self, p: [f32; 2]) -> usize {
        let (x, y) = self.column_row(p);
        y * self.columns + x
    }

    /// The ends in the cell of `p` and the eight around it: every end
    /// within one cell size of `p`.
    fn near(&self, p: [f32; 2]) -> impl Iterator<Item = usize> + '_ {
        let (x, y) = self.column_row(p);
        let (x0, x1) = (x.saturating_sub(1), (x + 1).min(self.columns - 1));
        let (y0, y1) = (y.saturating_sub(1), (y + 1).min(self.rows - 1));
        (y0..=y1).flat_map(move |gy| {
            let row = gy * self.columns;
            let (from, to) = (self.starts[row + x0], self.starts[row + x1 + 1]);
            self.ends[from..to].iter().copied()
        })
    }
}

/// The eq. (5) cost of joining two ends, if they face each other closely.
fn join_cost(a: &End, b: &End, radius: f32) -> Option<f32> {
    let s = [b.pos[0] - a.pos[0], b.pos[1] - a.pos[1]];
    // A cheap part of the test below: hypot is never less than either leg.
    if s[0].abs() > radius || s[1].abs() > radius {
        return None;
    }
    let dist = s[0].hypot(s[1]);
    if dist > radius || a.out[0] * b.out[0] + a.out[1] * b.out[1] > -0.5 {
        return None;
    }
    if (a.normal[0] * b.normal[0] + a.normal[1] * b.normal[1]).abs() < LIKE_NORMALS {
        return None;
    }
    // Ends that overlap (both halves of a line stopped on a crossing) may
    // lie side by side; farther ones must lie ahead of each other.
    if dist > OVERLAP {
        let u = [s[0] / dist, s[1] / dist];
        let ahead_a = u[0] * a.out[0] + u[1] * a.out[1];
        let ahead_b = -(u[0] * b.out[0] + u[1] * b.out[1]);
        if ahead_a < CONE_COS || ahead_b < CONE_COS {
            return None;
        }
    }
    let cost = link_cost(a.pos, a.normal, b.pos, b.normal); // eq. (5)
    (cost < radius).then_some(cost)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_finds_every_end_within_a_cell_of_a_point() {
        // Ends scattered over a 50 × 30 image, on and off cell borders.
        let ends: Vec<End> = (0..200)
            .map(|k| End {
                chain: k,
                pixel: k,
                pos: [((k * 37) % 50) as f32, ((k * 11) % 30) as f32],
                out: [1.0, 0.0],
                normal: [0.0, 1.0],
            })
            .collect();
        let cell = 7.0;
        let grid = EndGrid::new(&ends, cell, 50, 30);
        for p in [
            [0.0, 0.0],
            [49.0, 29.0],
            [21.0, 14.0],
            [7.0, 7.0],
            [13.9, 0.5],
        ] {
            let mut near: Vec<usize> = grid.near(p).collect();
            near.sort_unstable();
            let before = near.len();
            near.dedup();
            assert_eq!(near.len(), before, "an end listed twice near {p:?}");
            for (e, end) in ends.iter().enumerate() {
                let close = (end.pos[0] - p[0]).abs() <= cell && (end.pos[1] - p[1]).abs() <= cell;
                assert!(!close || near.contains(&e), "end {e} near {p:?}");
            }
            assert!(
                near.len() < ends.len(),
                "the grid narrowed nothing near {p:?}"
            );
        }
    }
}
