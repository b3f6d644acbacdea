//! Linking (§4.2): from ridge pixels to ordered pixel paths, one per stroke.
//!
//! Two ways, chosen by [`Linking`]:
//!
//! * [`Linking::Contour`] (the default) traces chains that each follow one
//!   contour ([`trace`]), through crossings and across gaps by good
//!   continuation, and keeps those whose [`salience`] reaches T_h. The
//!   chains do not depend on T_h, so raising it only removes strokes.
//! * [`Linking::Paper`] is §4.2 as written: hysteresis clustering with gap
//!   bridging ([`super::cluster`]) and one cheapest path between the
//!   farthest pair of each cluster ([`super::extract`]).

pub mod join;
pub mod salience;
pub mod sides;
pub mod trace;

use super::cluster::{cluster_ridges, Cluster, ClusterParams};
use super::extract::{main_path, PixelPath, Scratch};
use super::ridge::Ridges;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use trace::{trace_chains, TraceParams};

/// What a traced chain is made of: [`trace`] makes chains, [`join`] joins
/// their ends (here, so that neither file needs the other's types).
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Pixel indices (row-major) in order, bridge pixels included.
    pub pixels: Vec<usize>,
    /// Whether the last pixel joins the first.
    pub closed: bool,
}

/// How ridge pixels become strokes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Linking {
    /// Chains that follow contours, selected by salience (see the module).
    #[default]
    Contour,
    /// The paper's clusters, one stroke each (§4.2.1–4.2.2).
    Paper,
}

impl std::str::FromStr for Linking {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "contour" => Ok(Linking::Contour),
            "paper" => Ok(Linking::Paper),
            _ => Err(format!("unknown linking {s:?} (contour, paper)")),
        }
    }
}

impl Linking {
    /// The option value naming this way.
    pub fn name(self) -> &'static str {
        match self {
            Linking::Contour => "contour",
            Linking::Paper => "paper",
        }
    }
}

/// ρ of the contour tracing: a chain stops where L falls below this share of
/// the mean L of its last few pixels (hysteresis relative to the chain,
/// §4.2.1).
pub const CONTINUATION: f32 = 0.25;

/// Thresholds of linking.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkParams {
    /// Which linking.
    pub linking: Linking,
    /// T_h: least salience of a contour stroke; least L of some pixel of a
    /// paper cluster.
    pub high: f32,
    /// T_l: ridge pixels at or below this are not linked.
    pub low: f32,
    /// h_b: the gap-bridging radius and largest eq. (5) cost of a bridge.
    pub bridge: f32,
}

/// What linking produced: the pixel paths strokes are made from, and for
/// [`Linking::Paper`] the clusters they came from (for `--debug-dir`).
#[derive(Clone, Debug, Default)]
pub struct Linked {
    /// Ridge pixel clusters (§4.2.1); empty for contour linking.
    pub clusters: Vec<Cluster>,
    /// Ordered pixel paths, one per future stroke.
    pub paths: Vec<PixelPath>,
    /// The [`salience::salience`] of each path, in the order of `paths`.
    pub salience: Vec<f32>,
}

/// Links the ridge pixels of `likelihood` into pixel paths.
pub fn link(
    ridges: &Ridges,
    likelihood: &[f32],
    sides: Option<&[f32]>,
    params: &LinkParams,
) -> Linked {
    link_with(ridges, likelihood, || sides.map(Cow::Borrowed), params)
}

/// [`link`], with the side factors made by `sides` while the ridges are
/// traced: tracing is sequential (each chain claims pixels the next may
/// not take, in an order fixed for determinism), so the side factors and
/// the surround are computed on the other core meanwhile.
pub fn link_with<'a>(
    ridges: &Ridges,
    likelihood: &[f32],
    sides: impl FnOnce() -> Option<Cow<'a, [f32]>> + Send,
    params: &LinkParams,
) -> Linked {
    // The tracing goes first, so that it starts on this thread at once;
    // the other worker takes the surround and the side factors.
    let (traced, (surround, sides)) = rayon::join(
        || match params.linking {
            Linking::Contour => {
                let trace = TraceParams {
                    floor: params.low,
                    continuation: CONTINUATION,
                    bridge: params.bridge,
                };
                Traced::Chains(trace_chains(ridges, likelihood, &trace))
            }
            Linking::Paper => {
                Traced::Clusters(cluster_ridges(ridges, likelihood, &params.cluster_params()))
            }
        },
        || {
            let surround = salience::surround(ridges, likelihood, params.bridge);
            (surround, sides())
        },
    );
    let sides = sides.as_deref();
    let salience_of = |p: &PixelPath| salience::salience(&p.pixels, likelihood, &surround, sides);
    match traced {
        Traced::Chains(chains) => {
            // Each chain's salience on its own, in parallel; the cut keeps
            // the chains' order.
            let (paths, salience) = chains
                .into_par_iter()
                .map(|c| {
                    let p = PixelPath {
                        pixels: c.pixels,
                        closed: c.closed,
                    };
                    let s = salience_of(&p);
                    (p, s)
                })
                .filter(|(_, s)| *s >= params.high)
                .unzip();
            Linked {
                clusters: Vec::new(),
                paths,
                salience,
            }
        }
        Traced::Clusters(clusters) => {
            let paths = paper_paths(&clusters, ridges);
            let salience = paths.par_iter().map(salience_of).collect();
            Linked {
                clusters,
                paths,
                salience,
            }
        }
    }
}

/// What the sequential part of linking gives.
enum Traced {
    Chains(Vec<Chain>),
    Clusters(Vec<Cluster>),
}

impl LinkParams {
    /// The paper's clustering thresholds (§4.2.1): T_h, T_l, and h_b as the
    /// bridging radius and largest bridge cost.
    pub fn cluster_params(&self) -> ClusterParams {
        ClusterParams {
            high: self.high,
            low: self.low,
            bridge_radius: self.bridge,
            bridge_cost: self.bridge,
        }
    }
}

/// One stroke per cluster, as the paper extracts it (§4.2.2).
pub fn paper_paths(clusters: &[Cluster], ridges: &Ridges) -> Vec<PixelPath> {
    // Clusters are independent: extract them in parallel, a few chunks a
    // thread, each with its own image-sized scratch buffers; the order and
    // the bytes are the same for any number of threads.
    let chunk = clusters
        .len()
        .div_ceil(2 * rayon::current_num_threads())
        .max(1);
    clusters
        .par_chunks(chunk)
        .map(|group| {
            let mut scratch = Scratch::new(ridges.width * ridges.height);
            group
                .iter()
                .filter_map(|c| main_path(c, ridges, &mut scratch))
                .collect::<Vec<_>>()
        })
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .collect()
}
