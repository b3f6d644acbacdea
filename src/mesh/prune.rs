//! Pruning chains by length and strength (issue 12, "a few good lines"):
//! the paper controls the level of detail "by feature thresholding and by
//! the length of curves" (§3); on a scanned mesh a threshold alone leaves
//! specks — chains of one or two edges around single noisy vertices.
//!
//! Applied to the region kinds (cap, pit, suggestive) only: silhouettes,
//! boundaries and creases are exact and drawn whole. A chain is dropped
//! when its extent — the diagonal of its bounding box in model space, so
//! that a chain tangled in a speck counts as small as the speck — is under
//! `min_length`·R; when it is tangled — its path is more than
//! [`MAX_TANGLE`] times its extent, a random walk through a region of
//! feature edges (the dark scribbles on a dense scan's nose and paws)
//! rather than a line; or when its
//! strength — the mean over its vertices of how far each exceeds the
//! threshold that selected it (|w|/τ for caps and pits, s/t_d for
//! suggestive contours; 1 at the threshold) — is under `min_strength`.
//! A `min_length` of 0 turns the extent and tangle tests off.

use super::chain::Chain;

/// The longest path, in multiples of its extent, that a kept chain may
/// walk: a straight chain has 1, a half circle π/2, a closed circle π.
pub const MAX_TANGLE: f64 = 4.0;

/// `chains` less the pruned ones, and how many were pruned. `pos` gives a
/// chain vertex's position, `strength` its ratio to the threshold.
pub fn prune(
    chains: Vec<Chain>,
    pos: impl Fn(u32) -> [f32; 3],
    strength: impl Fn(u32) -> f32,
    min_length: f64,
    min_strength: f32,
) -> (Vec<Chain>, usize) {
    let before = chains.len();
    let kept: Vec<Chain> = chains
        .into_iter()
        .filter(|c| {
            let e = extent(c, &pos);
            let shaped =
                min_length <= 0.0 || (e >= min_length && length(c, &pos) <= MAX_TANGLE * e);
            shaped && mean_strength(c, &strength) >= min_strength
        })
        .collect();
    let pruned = before - kept.len();
    (kept, pruned)
}

/// The model-space length of a chain (with its closing edge when closed).
pub fn length(c: &Chain, pos: impl Fn(u32) -> [f32; 3]) -> f64 {
    let v = &c.vertices;
    let seg = |a: u32, b: u32| {
        let (p, q) = (pos(a), pos(b));
        let d = [0, 1, 2].map(|i| f64::from(p[i] - q[i]));
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    };
    let open: f64 = v.windows(2).map(|w| seg(w[0], w[1])).sum();
    match (c.closed, v.first(), v.last()) {
        (true, Some(&a), Some(&b)) => open + seg(b, a),
        _ => open,
    }
}

/// The diagonal of the model-space bounding box of a chain's vertices.
pub fn extent(c: &Chain, pos: impl Fn(u32) -> [f32; 3]) -> f64 {
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for &v in &c.vertices {
        let p = pos(v);
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    if c.vertices.is_empty() {
        return 0.0;
    }
    let d = [0, 1, 2].map(|i| f64::from(hi[i] - lo[i]));
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

fn mean_strength(c: &Chain, strength: impl Fn(u32) -> f32) -> f32 {
    if c.vertices.is_empty() {
        return 0.0;
    }
    c.vertices.iter().map(|&v| strength(v)).sum::<f32>() / c.vertices.len() as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_and_weak_chains_go_long_strong_ones_stay() {
        let pos = |v: u32| [v as f32, 0.0, 0.0];
        let strength = |v: u32| if v >= 100 { 3.0 } else { 1.1 };
        let chain = |a: u32, n: u32| Chain {
            vertices: (a..a + n).collect(),
            closed: false,
        };
        let chains = vec![chain(0, 2), chain(10, 10), chain(100, 10), chain(200, 1)];
        let (kept, pruned) = prune(chains.clone(), pos, strength, 5.0, 1.0);
        assert_eq!(pruned, 2, "the one-edge chain and the lone vertex");
        assert_eq!(kept, vec![chains[1].clone(), chains[2].clone()]);
        let (kept, _) = prune(chains, pos, strength, 5.0, 2.0);
        assert_eq!(kept.len(), 1, "only the strong chain");
        assert_eq!(kept[0].vertices[0], 100);
    }

    #[test]
    fn a_chain_tangled_in_a_speck_is_as_small_as_the_speck() {
        // 40 vertices zigzagging inside a unit square: long, but small.
        let pos = |v: u32| [(v % 2) as f32, ((v / 2) % 2) as f32, 0.0];
        let c = Chain {
            vertices: (0..40).collect(),
            closed: false,
        };
        assert!((extent(&c, pos) - 2f64.sqrt()).abs() < 1e-6);
        let (kept, pruned) = prune(vec![c.clone()], pos, |_| 2.0, 1.0, 1.0);
        assert!(
            kept.is_empty() && pruned == 1,
            "tangled: path 39 ≫ extent √2"
        );
        let straight = Chain {
            vertices: (0..4).collect(),
            closed: false,
        };
        let line = |v: u32| [v as f32, 0.0, 0.0];
        assert!((length(&straight, line) - 3.0).abs() < 1e-9);
        assert_eq!(prune(vec![straight], line, |_| 2.0, 1.0, 1.0).0.len(), 1);
        assert_eq!(
            prune(vec![c], pos, |_| 2.0, 0.0, 1.0).0.len(),
            1,
            "off at 0"
        );
    }
}
