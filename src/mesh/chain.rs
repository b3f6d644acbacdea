//! Chaining feature edges (§3.2): one graph per feature type, undirected or
//! with random edge directions, walked by BUILD-ALL-CHAINS and
//! BUILD-SINGLE-CHAIN as the paper writes them.
//!
//! The graph is the paper's adjacency list: for each feature vertex the
//! pairs (v_j, e_k), its indegree and its outdegree. Two details the paper
//! leaves open: FindSources returns, for a directed graph, the vertices with
//! indegree 0 and outdegree > 0, and when none is left but edges remain
//! (only directed cycles), every vertex with outdegree > 0; for an
//! undirected graph, where the paper chooses starts "arbitrarily", the
//! vertices of odd degree while there are any, then every vertex with
//! outdegree > 0. A walk from an odd vertex can only stop at another odd
//! vertex, so an open line (a boundary, a silhouette that ends) is one
//! chain from end to end rather than broken wherever a start was drawn
//! inside it (each break would cost two Fig. 9 end gaps, issue 12, item
//! 7); once only even degrees are left, what remains is loops, each one
//! closed chain. Lines 10–12 of BUILD-ALL-CHAINS (drop sources whose
//! outdegree fell to 0, or for the odd starts became even) are done
//! lazily: a drawn source that no longer qualifies is removed and another
//! drawn, which picks uniformly among the live sources just the same.

use super::rng::SplitMix64;
use serde::Serialize;

/// Undirected or directed feature graphs (`--graph`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GraphKind {
    /// Every edge usable both ways: fewer, longer chains ("tighter" drawing).
    Undirected,
    /// Every edge gets a random direction: more, shorter chains ("loose").
    Directed,
}

/// A chain of feature vertices of one type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chain {
    /// Mesh vertex indices in order. A closed chain does not repeat its first
    /// vertex at the end.
    pub vertices: Vec<u32>,
    /// The chain came back to its first vertex.
    pub closed: bool,
}

/// BUILD-ALL-CHAINS over the graph whose edges are `edges` (mesh vertex
/// pairs). All random choices (edge directions, sources, paths) come from
/// `rng`, in a fixed order.
pub fn build_all_chains(edges: &[[u32; 2]], kind: GraphKind, rng: &mut SplitMix64) -> Vec<Chain> {
    let mut g = Graph::new(edges, kind, rng);
    let mut chains = Vec::new();
    let mut sources = g.find_sources();
    loop {
        // Undirected: odd vertices first; a source stays live while odd.
        let odd = kind == GraphKind::Undirected && !sources.is_empty();
        if sources.is_empty() {
            sources = (0..g.n() as u32)
                .filter(|&v| g.outdeg[v as usize] > 0)
                .collect();
        }
        if sources.is_empty() {
            return chains;
        }
        while !sources.is_empty() {
            let i = rng.below(sources.len());
            let v = sources[i];
            let d = g.outdeg[v as usize];
            if d == 0 || (odd && d.is_multiple_of(2)) {
                sources.swap_remove(i);
                continue;
            }
            chains.push(g.build_single_chain(v, rng));
        }
        sources = match kind {
            GraphKind::Directed => g.new_sources(),
            GraphKind::Undirected => Vec::new(),
        };
    }
}

/// The adjacency-list graph on local vertex ids.
struct Graph {
    kind: GraphKind,
    /// Local id → mesh vertex.
    vertex: Vec<u32>,
    /// Adjacency of local vertex v: `adj[start[v]..start[v+1]]` as
    /// (neighbour, edge) pairs; only outgoing edges when directed.
    start: Vec<u32>,
    adj: Vec<(u32, u32)>,
    indeg: Vec<u32>,
    outdeg: Vec<u32>,
    visited: Vec<bool>,
    /// Vertices whose indegree fell to 0 (directed), for the next FindSources.
    pending: Vec<u32>,
}

impl Graph {
    fn new(edges: &[[u32; 2]], kind: GraphKind, rng: &mut SplitMix64) -> Graph {
        let mut vertex: Vec<u32> = edges.iter().flatten().copied().collect();
        vertex.sort_unstable();
        vertex.dedup();
        let local = |v: u32| vertex.binary_search(&v).unwrap_or(0) as u32;
        let directed: Vec<[u32; 2]> = edges
            .iter()
            .map(|&[a, b]| {
                let (a, b) = (local(a), local(b));
                if kind == GraphKind::Directed && rng.coin() {
                    [b, a]
                } else {
                    [a, b]
                }
            })
            .collect();
        let n = vertex.len();
        let mut start = vec![0u32; n + 1];
        let (mut indeg, mut outdeg) = (vec![0u32; n], vec![0u32; n]);
        for &[a, b] in &directed {
            start[a as usize + 1] += 1;
            outdeg[a as usize] += 1;
            indeg[b as usize] += 1;
            if kind == GraphKind::Undirected {
                start[b as usize + 1] += 1;
                outdeg[b as usize] += 1;
                indeg[a as usize] += 1;
            }
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut adj = vec![(0, 0); start[n] as usize];
        for (e, &[a, b]) in directed.iter().enumerate() {
            adj[fill[a as usize] as usize] = (b, e as u32);
            fill[a as usize] += 1;
            if kind == GraphKind::Undirected {
                adj[fill[b as usize] as usize] = (a, e as u32);
                fill[b as usize] += 1;
            }
        }
        Graph {
            kind,
            vertex,
            start,
            adj,
            indeg,
            outdeg,
            visited: vec![false; directed.len()],
            pending: Vec::new(),
        }
    }

    fn n(&self) -> usize {
        self.vertex.len()
    }

    /// FindSources on the initial graph (undirected: the odd vertices).
    fn find_sources(&self) -> Vec<u32> {
        (0..self.n() as u32)
            .filter(|&v| {
                let v = v as usize;
                match self.kind {
                    GraphKind::Undirected => !self.outdeg[v].is_multiple_of(2),
                    GraphKind::Directed => self.outdeg[v] > 0 && self.indeg[v] == 0,
                }
            })
            .collect()
    }

    /// FindSources after some chains: the vertices that became sources.
    fn new_sources(&mut self) -> Vec<u32> {
        let mut s: Vec<u32> = std::mem::take(&mut self.pending)
            .into_iter()
            .filter(|&v| self.outdeg[v as usize] > 0 && self.indeg[v as usize] == 0)
            .collect();
        s.sort_unstable();
        s.dedup();
        s
    }

    /// BUILD-SINGLE-CHAIN(v_s, G).
    fn build_single_chain(&mut self, vs: u32, rng: &mut SplitMix64) -> Chain {
        let mut chain = vec![self.vertex[vs as usize]];
        let mut vi = vs as usize;
        loop {
            // PickRandomPath: EMPTY at a sink, else a random unvisited (v_j, e_k).
            if self.outdeg[vi] == 0 {
                break;
            }
            let range = self.start[vi] as usize..self.start[vi + 1] as usize;
            let free = self.adj[range.clone()]
                .iter()
                .filter(|(_, e)| !self.visited[*e as usize])
                .count();
            let pick = rng.below(free);
            let (vj, ek) = *self.adj[range]
                .iter()
                .filter(|(_, e)| !self.visited[*e as usize])
                .nth(pick)
                .expect("outdegree counts unvisited edges");
            let vj = vj as usize;
            chain.push(self.vertex[vj]);
            // Line 7: update indegree and outdegree.
            self.outdeg[vi] -= 1;
            self.indeg[vj] -= 1;
            if self.kind == GraphKind::Undirected {
                self.indeg[vi] -= 1;
                self.outdeg[vj] -= 1;
            } else if self.indeg[vj] == 0 {
                self.pending.push(vj as u32);
            }
            self.visited[ek as usize] = true;
            vi = vj;
        }
        let closed = chain.len() >= 4 && chain.first() == chain.last();
        if closed {
            chain.pop();
        }
        Chain {
            vertices: chain,
            closed,
        }
    }
}

/// n_c and l_c of Fig. 11: the number of chains and their mean length in
/// vertices (a closed chain counts its first vertex once more, as walked).
pub fn chain_stats(chains: &[Chain]) -> (usize, f64) {
    if chains.is_empty() {
        return (0, 0.0);
    }
    let total: usize = chains
        .iter()
        .map(|c| c.vertices.len() + usize::from(c.closed))
        .sum();
    (chains.len(), total as f64 / chains.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edges_used(chains: &[Chain]) -> usize {
        chains
            .iter()
            .map(|c| c.vertices.len() - 1 + usize::from(c.closed))
            .sum()
    }

    /// The graph of the paper's Figs. 6 and 7 (edge set as drawn there).
    fn paper_graph() -> Vec<[u32; 2]> {
        vec![
            [1, 4],
            [2, 4],
            [4, 3],
            [3, 9],
            [4, 5],
            [5, 10],
            [10, 6],
            [5, 6],
            [5, 7],
            [7, 8],
        ]
    }

    #[test]
    fn every_edge_is_used_exactly_once() {
        for kind in [GraphKind::Undirected, GraphKind::Directed] {
            for seed in 0..20 {
                let mut rng = SplitMix64::new(seed);
                let c = build_all_chains(&paper_graph(), kind, &mut rng);
                assert_eq!(edges_used(&c), 10, "{kind:?} seed {seed}");
            }
        }
    }

    #[test]
    fn a_loop_is_one_closed_chain_when_undirected() {
        let ring: Vec<[u32; 2]> = (0..12).map(|i| [i, (i + 1) % 12]).collect();
        for seed in 0..10 {
            let c = build_all_chains(&ring, GraphKind::Undirected, &mut SplitMix64::new(seed));
            assert_eq!(c.len(), 1);
            assert!(c[0].closed);
            assert_eq!(c[0].vertices.len(), 12);
        }
    }

    #[test]
    fn directed_chains_follow_directions_so_a_loop_breaks_up() {
        let ring: Vec<[u32; 2]> = (0..40).map(|i| [i, (i + 1) % 40]).collect();
        let c = build_all_chains(&ring, GraphKind::Directed, &mut SplitMix64::new(3));
        assert!(c.len() > 1);
        assert_eq!(edges_used(&c), 40);
    }

    #[test]
    fn a_directed_cycle_is_still_chained() {
        // Directions are random, but some seed makes the triangle a cycle.
        let tri = vec![[0, 1], [1, 2], [2, 0]];
        for seed in 0..32 {
            let c = build_all_chains(&tri, GraphKind::Directed, &mut SplitMix64::new(seed));
            assert_eq!(edges_used(&c), 3, "seed {seed}");
        }
    }

    #[test]
    fn same_seed_same_chains() {
        let a = build_all_chains(&paper_graph(), GraphKind::Directed, &mut SplitMix64::new(5));
        let b = build_all_chains(&paper_graph(), GraphKind::Directed, &mut SplitMix64::new(5));
        assert_eq!(a, b);
        let (n, l) = chain_stats(&a);
        assert!(n >= 1 && l >= 2.0);
    }

    #[test]
    fn an_undirected_open_line_is_one_chain_from_end_to_end() {
        // A path of 30 edges and a T: three ends and one branch vertex.
        let mut e: Vec<[u32; 2]> = (0..30).map(|i| [i, i + 1]).collect();
        e.extend((0..10).map(|i| if i == 0 { [15, 100] } else { [99 + i, 100 + i] }));
        for seed in 0..20 {
            let c = build_all_chains(&e, GraphKind::Undirected, &mut SplitMix64::new(seed));
            assert_eq!(edges_used(&c), 40);
            // Two chains: end to end through the branch, and the rest.
            assert_eq!(c.len(), 2, "seed {seed}: {c:?}");
            for ch in &c {
                let ends = [ch.vertices[0], *ch.vertices.last().unwrap()];
                assert!(
                    ends.iter().all(|v| [0, 30, 109, 15].contains(v)),
                    "{ends:?}"
                );
            }
        }
    }
}
