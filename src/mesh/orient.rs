//! Consistent orientation (issue 12, item 7; docs/ARCHITECTURE.md, "Mesh
//! input"): where two triangles share an edge and run it the same way,
//! one of them is turned over, so that each connected sheet has one
//! orientation and "faces the viewer" means the same side throughout.
//!
//! Triangles are linked across every edge that exactly two of them share
//! (the edges of a non-manifold fan link nothing: which of its sheets
//! continue which is a question of geometry, answered per view in
//! [`super::features`]). Each connected set is walked breadth-first from
//! its first triangle; a link asks its two triangles to agree, so a
//! triangle reached across a same-way edge takes the opposite turn of the
//! one it was reached from. The turn the most triangles of the set already
//! have is kept (ties keep the first triangle's), so a mesh with a few
//! flipped faces keeps the orientation of the rest. A non-orientable set
//! (a Möbius band) keeps the first turn found at each triangle, and its
//! one disagreeing edge stays inconsistent ([`super::halfedge`] counts it).

use super::halfedge::{by_max_vertex, half_edge_ends, half_edges_by_min_vertex};
use rayon::prelude::*;

/// Turns over the triangles of `triangles` (indexing `nv` vertices) that
/// disagree with the orientation of their connected sheet, by swapping
/// their last two corners. Returns how many were turned.
pub fn orient(nv: usize, triangles: &mut [[u32; 3]]) -> usize {
    let runs = links(nv, triangles);
    let links = || runs.iter().flatten();
    if links().all(|l| !l.2) {
        return 0;
    }
    let nt = triangles.len();
    // Links per triangle, compressed.
    let mut start = vec![0u32; nt + 1];
    for &(a, b, _) in links() {
        start[a as usize + 1] += 1;
        start[b as usize + 1] += 1;
    }
    for t in 0..nt {
        start[t + 1] += start[t];
    }
    let mut fill = start.clone();
    let mut adj = vec![(0u32, false); start[nt] as usize];
    for &(a, b, same) in links() {
        adj[fill[a as usize] as usize] = (b, same);
        fill[a as usize] += 1;
        adj[fill[b as usize] as usize] = (a, same);
        fill[b as usize] += 1;
    }
    let mut flip = vec![false; nt];
    let mut seen = vec![false; nt];
    let mut queue = Vec::new();
    let mut turned = 0;
    for seed in 0..nt {
        if seen[seed] {
            continue;
        }
        seen[seed] = true;
        queue.clear();
        queue.push(seed as u32);
        let mut k = 0;
        while k < queue.len() {
            let t = queue[k] as usize;
            k += 1;
            for &(u, same) in &adj[start[t] as usize..start[t + 1] as usize] {
                if !seen[u as usize] {
                    seen[u as usize] = true;
                    flip[u as usize] = flip[t] ^ same;
                    queue.push(u);
                }
            }
        }
        let flipped = queue.iter().filter(|&&t| flip[t as usize]).count();
        let keep_majority = 2 * flipped > queue.len();
        for &t in &queue {
            let t = t as usize;
            if flip[t] != keep_majority {
                let [a, b, c] = triangles[t];
                triangles[t] = [a, c, b];
                turned += 1;
            }
        }
    }
    turned
}

/// (triangle, triangle, runs the edge the same way) for every edge exactly
/// two triangles share, in runs of consecutive buckets. Half-edges are
/// bucketed by their smaller vertex (a counting sort,
/// [`half_edges_by_min_vertex`]) and each bucket grouped by the larger, as
/// in [`super::halfedge`].
fn links(nv: usize, triangles: &[[u32; 3]]) -> Vec<Vec<(u32, u32, bool)>> {
    let ends = |h: usize| half_edge_ends(triangles, h);
    let (start, bucket) = half_edges_by_min_vertex(nv, triangles);
    // Buckets are independent: runs of them are grouped in parallel; the
    // runs, in vertex order, hold the links as a serial walk finds them.
    (0..nv)
        .into_par_iter()
        .with_min_len(4096)
        .fold(Links::default, |mut acc, v| {
            by_max_vertex(
                triangles,
                &bucket[start[v] as usize..start[v + 1] as usize],
                &mut acc.group,
            );
            for pair in acc.group.chunk_by(|x, y| x.0 == y.0) {
                if let [(_, h0), (_, h1)] = *pair {
                    let (h0, h1) = (h0 as usize, h1 as usize);
                    acc.out
                        .push(((h0 / 3) as u32, (h1 / 3) as u32, ends(h0).0 == ends(h1).0));
                }
            }
            acc
        })
        .map(|r| r.out)
        .collect()
}

/// The links found in a run of buckets, and a scratch group.
#[derive(Default)]
struct Links {
    out: Vec<(u32, u32, bool)>,
    group: Vec<(u32, u32)>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A strip of `n` quads along x, two triangles each, all counter-
    /// clockwise seen from +z.
    fn strip(n: u32) -> Vec<[u32; 3]> {
        (0..n)
            .flat_map(|i| {
                let (a, b, c, d) = (2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1);
                [[a, b, c], [a, c, d]]
            })
            .collect()
    }

    fn turned_over(t: [u32; 3]) -> [u32; 3] {
        [t[0], t[2], t[1]]
    }

    #[test]
    fn a_consistent_sheet_is_left_alone() {
        let mut t = strip(4);
        let before = t.clone();
        assert_eq!(orient(10, &mut t), 0);
        assert_eq!(t, before);
    }

    #[test]
    fn the_few_flipped_triangles_are_turned_back() {
        let good = strip(4);
        let mut t = good.clone();
        t[3] = turned_over(t[3]);
        t[6] = turned_over(t[6]);
        assert_eq!(orient(10, &mut t), 2);
        assert_eq!(t, good);
        // When most are flipped, the few others are turned instead.
        let mut t: Vec<_> = good.iter().map(|&x| turned_over(x)).collect();
        t[0] = good[0];
        assert_eq!(orient(10, &mut t), 1);
        assert!(t.iter().zip(&good).all(|(&a, &b)| a == turned_over(b)));
    }

    #[test]
    fn a_fan_of_three_links_nothing_and_separate_sheets_keep_their_own_turn() {
        // Three triangles on edge 0–1, the third the same way as the first.
        let mut t = vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]];
        assert_eq!(orient(5, &mut t), 0);
        // Two separate sheets, one wholly turned: each is consistent.
        let mut t = strip(2);
        t.extend(strip(2).iter().map(|x| turned_over(x.map(|v| v + 6))));
        assert_eq!(orient(12, &mut t), 0);
    }
}
