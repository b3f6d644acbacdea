//! Visibility of chains against the Z-buffer (§3.5), in screen space.
//!
//! Each chain edge is sampled about once per Z-buffer sample along its
//! projection. A sample is the chain point moved by the §3.5 offset along
//! the interpolated vertex normal, p + δ·R·N (Rössl et al.: a crease or cap
//! comes toward the viewer, a silhouette moves off the surface sideways),
//! projected, and compared with the buffer: it is **visible** when its depth
//! is at most the largest depth of the 3×3 samples around it (times
//! 1 + 10⁻⁵), **hidden** when it is behind, and **out** when it falls off
//! the canvas or behind the eye. Runs of equal state become strokes; a run
//! boundary lies halfway between the two samples that differ. The offset
//! only moves the depth test: strokes are drawn at the chain's own
//! projected positions, so they lie exactly on the `source` render.
//!
//! On an open boundary the offset goes to the side of the surface that the
//! eye sees (the normal turned over where it points away from the eye):
//! a sheet seen from its back, such as the inside of a car body through a
//! window, would otherwise hide its own edge (issue 12, item 7;
//! docs/ARCHITECTURE.md, "Open and non-manifold meshes").

use super::camera::Camera;
use super::chain::Chain;
use super::zbuffer::DepthBuffer;
use kurbo::Point;

/// A piece of a chain with one visibility, ready to become a stroke.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Screen points: the run's end points and the chain vertices between.
    pub points: Vec<Point>,
    /// |w| at each point (interpolated at the ends).
    pub weights: Vec<f32>,
    /// How much of the paper's ribbon v + |w|N (§3.3) the camera sees at
    /// each point, relative to a ribbon square to the line of sight at the
    /// depth of the centre: |N − (N·d)d| · z_c / z, d the unit line of
    /// sight, z the point's depth (1 for orthographic depth).
    pub facing: Vec<f32>,
    /// The chain parameters (vertex index plus fraction) of its ends; on a
    /// closed chain they may pass 0 or n, where the run wraps.
    pub span: (f64, f64),
    /// The whole closed chain, visible or hidden as one loop.
    pub closed: bool,
    /// Not occluded.
    pub visible: bool,
}

/// What [`split_runs`] needs to know about the mesh and the view.
pub struct Scene<'a> {
    /// Vertex positions.
    pub positions: &'a [[f32; 3]],
    /// Unit vertex normals.
    pub normals: &'a [[f32; 3]],
    /// Curvature w per vertex.
    pub curvature: &'a [f32],
    /// The camera.
    pub camera: &'a Camera,
    /// The Z-buffer.
    pub zbuffer: &'a DepthBuffer,
    /// World-space offset δ·R.
    pub offset: f64,
    /// Camera depth z_c of the mesh's centre, the depth at which a ribbon
    /// square to the line of sight keeps its width.
    pub ref_depth: f64,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum State {
    Visible,
    Hidden,
    Out,
}

impl Scene<'_> {
    fn pos(&self, v: u32) -> [f64; 3] {
        self.positions[v as usize].map(f64::from)
    }

    /// The depth-test point of vertex v, on the side of the eye when
    /// `toward_eye`.
    fn lifted(&self, v: u32, toward_eye: bool) -> [f64; 3] {
        let p = self.pos(v);
        let n = self.normals[v as usize].map(f64::from);
        let to_eye = if self.camera.ortho {
            self.camera.forward.map(|c| -c)
        } else {
            [0, 1, 2].map(|i| self.camera.eye[i] - p[i])
        };
        let away = n[0] * to_eye[0] + n[1] * to_eye[1] + n[2] * to_eye[2] < 0.0;
        let d = if toward_eye && away {
            -self.offset
        } else {
            self.offset
        };
        [0, 1, 2].map(|i| p[i] + d * n[i])
    }

    /// [`Run::facing`] at `p` with (unnormalised) normal `n` and depth `z`.
    fn facing(&self, p: [f64; 3], n: [f64; 3], z: f64) -> f32 {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len == 0.0 {
            return 0.0;
        }
        let d = if self.camera.ortho {
            self.camera.forward
        } else {
            let e = self.camera.eye;
            let r = [p[0] - e[0], p[1] - e[1], p[2] - e[2]];
            let l = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt().max(1e-300);
            r.map(|c| c / l)
        };
        let nd = (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / len;
        let side = (1.0 - nd * nd).max(0.0).sqrt();
        let depth = if self.camera.ortho || z <= 0.0 {
            1.0
        } else {
            self.ref_depth / z
        };
        (side * depth) as f32
    }

    fn state(&self, q: [f64; 3]) -> State {
        let Some([x, y, z]) = self.camera.project(q) else {
            return State::Out;
        };
        let (w, h) = (f64::from(self.camera.width), f64::from(self.camera.height));
        if !(0.0..w).contains(&x) || !(0.0..h).contains(&y) {
            return State::Out;
        }
        if self.zbuffer.visible(x, y, z) {
            State::Visible
        } else {
            State::Hidden
        }
    }
}

fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i] + t * (b[i] - a[i]))
}

/// Splits `chain` into visible runs (and hidden ones when `keep_hidden`);
/// `toward_eye` (open boundaries) offsets the depth test to the side of
/// the surface the eye sees.
pub fn split_runs(chain: &Chain, scene: &Scene, keep_hidden: bool, toward_eye: bool) -> Vec<Run> {
    let v = &chain.vertices;
    let n = v.len();
    if n < 2 {
        return Vec::new();
    }
    let segs = if chain.closed { n } else { n - 1 };
    let s = f64::from(scene.zbuffer.scale);
    // (parameter, state) samples; parameter i + t along segment i.
    let mut samples: Vec<(f64, State)> = Vec::with_capacity(segs * 4);
    for i in 0..segs {
        let (a, b) = (v[i], v[(i + 1) % n]);
        let (la, lb) = (scene.lifted(a, toward_eye), scene.lifted(b, toward_eye));
        let len = match (scene.camera.project(la), scene.camera.project(lb)) {
            (Some(p), Some(q)) => ((p[0] - q[0]).hypot(p[1] - q[1]) * s).min(1e5),
            _ => 1.0,
        };
        let k = len.ceil().max(1.0) as usize;
        for j in 0..k {
            let t = j as f64 / k as f64;
            samples.push((i as f64 + t, scene.state(lerp(la, lb, t))));
        }
    }
    if !chain.closed {
        samples.push((segs as f64, scene.state(scene.lifted(v[n - 1], toward_eye))));
    }
    // Group equal states into parameter intervals.
    let mut groups: Vec<(f64, f64, State)> = Vec::new();
    for (k, &(u, st)) in samples.iter().enumerate() {
        match groups.last_mut() {
            Some(g) if g.2 == st => g.1 = u,
            _ => {
                let start = if k == 0 {
                    u
                } else {
                    0.5 * (samples[k - 1].0 + u)
                };
                if let Some(g) = groups.last_mut() {
                    g.1 = start;
                }
                groups.push((start, u, st));
            }
        }
    }
    if chain.closed {
        if groups.len() == 1 {
            let st = groups[0].2;
            if st == State::Out || (st == State::Hidden && !keep_hidden) {
                return Vec::new();
            }
            return run_points(chain, scene, 0.0, n as f64)
                .map(|(points, weights, facing)| Run {
                    points,
                    weights,
                    facing,
                    span: (0.0, n as f64),
                    closed: true,
                    visible: st == State::Visible,
                })
                .into_iter()
                .collect();
        }
        // The last group runs on to the end of the loop; it joins the first
        // when both have the same state.
        let last = groups.len() - 1;
        let wrap_end = 0.5 * (samples[samples.len() - 1].0 + n as f64);
        groups[last].1 = wrap_end;
        if groups[0].2 == groups[last].2 {
            let first = groups.remove(0);
            let l = groups.last_mut().expect("two groups or more");
            l.1 = first.1 + n as f64;
        } else {
            groups[0].0 = wrap_end - n as f64;
        }
    }
    groups
        .into_iter()
        .filter(|g| g.2 == State::Visible || (keep_hidden && g.2 == State::Hidden))
        .filter_map(|(a, b, st)| {
            run_points(chain, scene, a, b).map(|(points, weights, facing)| Run {
                points,
                weights,
                facing,
                span: (a, b),
                closed: false,
                visible: st == State::Visible,
            })
        })
        .collect()
}

/// Screen points, weights and ribbon facing at every vertex of `chain`
/// (what its whole B-spline is fitted to), or `None` when a vertex is
/// behind the eye.
pub fn chain_points(chain: &Chain, scene: &Scene) -> Option<Triple> {
    let n = chain.vertices.len();
    if n < 2 {
        return None;
    }
    let end = if chain.closed { n } else { n - 1 };
    run_points(chain, scene, 0.0, end as f64)
}

/// Screen points, weights and ribbon facing of the chain between
/// parameters `a < b` (they may pass the end of a closed chain, or start
/// before 0).
pub fn run_points(chain: &Chain, scene: &Scene, a: f64, b: f64) -> Option<Triple> {
    let v = &chain.vertices;
    let n = v.len();
    let at = |u: f64| -> Option<(Point, f32, f32)> {
        let seg = u.floor();
        let t = u - seg;
        let i = (seg as isize).rem_euclid(n as isize) as usize;
        let j = if chain.closed {
            (i + 1) % n
        } else {
            (i + 1).min(n - 1)
        };
        let p = lerp(scene.pos(v[i]), scene.pos(v[j]), t);
        let q = scene.camera.project(p)?;
        let (wi, wj) = (
            scene.curvature[v[i] as usize],
            scene.curvature[v[j] as usize],
        );
        let (ni, nj) = (scene.normals[v[i] as usize], scene.normals[v[j] as usize]);
        let nrm = [0, 1, 2].map(|k| f64::from(ni[k]) + t * f64::from(nj[k] - ni[k]));
        Some((
            Point::new(q[0], q[1]),
            (wi + t as f32 * (wj - wi)).abs(),
            scene.facing(p, nrm, q[2]),
        ))
    };
    let mut points = Vec::new();
    let mut weights = Vec::new();
    let mut facing = Vec::new();
    let mut push = |pw: Option<(Point, f32, f32)>| -> Option<()> {
        let (p, w, f) = pw?;
        points.push(p);
        weights.push(w);
        facing.push(f);
        Some(())
    };
    if chain.closed && a == 0.0 && b == n as f64 {
        for i in 0..n {
            push(at(i as f64))?;
        }
        return Some((points, weights, facing));
    }
    push(at(a))?;
    let mut k = a.floor() + 1.0;
    while k < b {
        push(at(k))?;
        k += 1.0;
    }
    push(at(b))?;
    Some((points, weights, facing))
}

/// Points, weights and facing of a run.
pub type Triple = (Vec<Point>, Vec<f32>, Vec<f32>);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::camera::View;

    /// A 3-segment chain along x at depth 10 seen straight on, with a
    /// blocker covering the middle third of the canvas when `blocked`.
    fn setup(blocked: bool) -> (Vec<[f32; 3]>, Camera, DepthBuffer) {
        let view = View {
            ortho: true,
            width: 60,
            height: 60,
            azimuth: 0.0,
            elevation: 0.0,
            ..View::default()
        };
        let cam = Camera::look_at([0.0, 0.0, 10.0], [0.0; 3], &view, 1.0);
        let pts = vec![
            [-0.9, 0.0, 0.0],
            [-0.3, 0.0, 0.0],
            [0.3, 0.0, 0.0],
            [0.9, 0.0, 0.0],
        ];
        let verts: Vec<[f32; 3]> = if blocked {
            vec![
                [25.0, 0.0, 5.0],
                [35.0, 0.0, 5.0],
                [25.0, 60.0, 5.0],
                [35.0, 60.0, 5.0],
            ]
        } else {
            Vec::new()
        };
        let tris: Vec<[u32; 3]> = if blocked {
            vec![[0, 1, 2], [1, 3, 2]]
        } else {
            Vec::new()
        };
        let (zb, _) = DepthBuffer::render(&verts, &tris, 60, 60, 2, true, &[0, 0]);
        (pts, cam, zb)
    }

    fn runs(blocked: bool, hidden: bool) -> Vec<Run> {
        let (pts, cam, zb) = setup(blocked);
        let normals = vec![[0.0, 0.0, 1.0]; 4];
        let w = vec![1.0; 4];
        let scene = Scene {
            positions: &pts,
            normals: &normals,
            curvature: &w,
            camera: &cam,
            zbuffer: &zb,
            offset: 0.01,
            ref_depth: 10.0,
        };
        let chain = Chain {
            vertices: vec![0, 1, 2, 3],
            closed: false,
        };
        split_runs(&chain, &scene, hidden, false)
    }

    #[test]
    fn unoccluded_chain_is_one_run_through_its_vertices() {
        let r = runs(false, false);
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].points.len(), 4);
        assert!(r[0].visible);
        // Normals toward the eye: the ribbon is seen edge on.
        assert!(r[0].facing.iter().all(|&f| f < 1e-6), "{:?}", r[0].facing);
    }

    #[test]
    fn blocker_splits_the_chain_and_hidden_part_is_kept_on_request() {
        let r = runs(true, false);
        assert_eq!(r.len(), 2);
        assert!(r.iter().all(|r| r.visible));
        // The gap is the blocker's extent x ∈ [25, 35] px.
        assert!(
            (r[0].points.last().unwrap().x - 25.0).abs() < 1.0,
            "{:?}",
            r[0].points
        );
        assert!((r[1].points[0].x - 35.0).abs() < 1.0);
        let h = runs(true, true);
        assert_eq!(h.len(), 3);
        assert!(!h[1].visible);
    }

    #[test]
    fn an_edge_of_a_sheet_seen_from_its_back_is_seen_when_offset_toward_the_eye() {
        // A sheet below the chain (screen y 30..60, depth 10), its normals
        // pointing away from the eye and down into it on screen.
        let (pts, cam, _) = setup(false);
        let verts = vec![
            [0.0, 30.0, 10.0],
            [60.0, 30.0, 10.0],
            [0.0, 60.0, 10.0],
            [60.0, 60.0, 10.0],
        ];
        let (zb, _) =
            DepthBuffer::render(&verts, &[[0, 1, 2], [1, 3, 2]], 60, 60, 2, true, &[0, 0]);
        let normals = vec![[0.0, -0.6, -0.8]; 4];
        let w = vec![1.0; 4];
        let scene = Scene {
            positions: &pts,
            normals: &normals,
            curvature: &w,
            camera: &cam,
            zbuffer: &zb,
            offset: 0.1,
            ref_depth: 10.0,
        };
        let chain = Chain {
            vertices: vec![0, 1, 2, 3],
            closed: false,
        };
        assert!(split_runs(&chain, &scene, false, false).is_empty());
        let r = split_runs(&chain, &scene, false, true);
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].span, (0.0, 3.0));
    }
}
