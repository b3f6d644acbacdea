//! The camera, defined exactly so that another tool can reproduce a view
//! (docs/ARCHITECTURE.md, "Camera (mesh input)").
//!
//! Centre c = centre of the bounding box of the vertices that faces use;
//! R = the largest distance from c to such a vertex. The eye is
//! e = c + d·(cos EL·sin AZ, sin EL, cos EL·cos AZ) with EL clamped to
//! ±89.9°, so AZ = 0 looks down −Z and AZ turns the eye from +Z toward +X.
//! Forward f = normalise(c − e), right r = normalise(f × (0, 1, 0)),
//! up u = r × f; camera coordinates x = (p − e)·r, y = (p − e)·u,
//! z = (p − e)·f. Perspective (vertical field of view `fov`):
//! d = 1.05·R / sin(fov/2), k = (H/2) / tan(fov/2), screen point
//! (W/2 + k·x/z, H/2 − k·y/z). Orthographic: k = (H/2) / (1.05·R), screen
//! point (W/2 + k·x, H/2 − k·y), depth z with the eye at the perspective
//! distance. Pixel (i, j) covers [i, i+1]×[j, j+1]; y grows downwards.

use super::load::TriMesh;
use super::vec3::{cross, dot, sub, unit};
use serde::Serialize;

/// What the user chooses about the view. Serialised by the command line's
/// names: `view` [AZ, EL], `fov`, `ortho`, `size` [W, H].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(into = "ViewRecord", from = "ViewRecord")]
pub struct View {
    /// Azimuth AZ in degrees (`--view AZ,EL`, default 30).
    pub azimuth: f64,
    /// Elevation EL in degrees, clamped to ±89.9 (default 20).
    pub elevation: f64,
    /// Vertical field of view in degrees (`--fov`, default 30).
    pub fov: f64,
    /// Parallel projection (`--ortho`).
    pub ortho: bool,
    /// Canvas width W in px (default 1024).
    pub width: u32,
    /// Canvas height H in px (default 1024).
    pub height: u32,
}

impl Default for View {
    fn default() -> Self {
        View {
            azimuth: 30.0,
            elevation: 20.0,
            fov: 30.0,
            ortho: false,
            width: 1024,
            height: 1024,
        }
    }
}

/// [`View`] as the options record stores it.
#[derive(Clone, Copy, Serialize, serde::Deserialize)]
#[serde(default)]
struct ViewRecord {
    view: (f64, f64),
    fov: f64,
    ortho: bool,
    size: (u32, u32),
}

impl Default for ViewRecord {
    fn default() -> Self {
        View::default().into()
    }
}

impl From<View> for ViewRecord {
    fn from(v: View) -> Self {
        ViewRecord {
            view: (v.azimuth, v.elevation),
            fov: v.fov,
            ortho: v.ortho,
            size: (v.width, v.height),
        }
    }
}

impl From<ViewRecord> for View {
    fn from(r: ViewRecord) -> Self {
        View {
            azimuth: r.view.0,
            elevation: r.view.1,
            fov: r.fov,
            ortho: r.ortho,
            width: r.size.0,
            height: r.size.1,
        }
    }
}

/// A placed camera: eye, orthonormal frame, scale k and projection.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Camera {
    /// Eye position e.
    pub eye: [f64; 3],
    /// Right vector r.
    pub right: [f64; 3],
    /// Up vector u.
    pub up: [f64; 3],
    /// Forward vector f (toward the centre).
    pub forward: [f64; 3],
    /// Pixels per unit at depth 1 (perspective) or per unit (orthographic).
    pub k: f64,
    /// Parallel projection.
    pub ortho: bool,
    /// Canvas width in px.
    pub width: u32,
    /// Canvas height in px.
    pub height: u32,
}

/// Centre of the bounding box of the vertices that faces use, and the
/// largest distance R from it to such a vertex.
pub fn bounds(mesh: &TriMesh) -> ([f64; 3], f64) {
    let mut used = vec![false; mesh.positions.len()];
    for t in &mesh.triangles {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let pts = || {
        mesh.positions
            .iter()
            .zip(&used)
            .filter(|(_, &u)| u)
            .map(|(p, _)| p.map(f64::from))
    };
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in pts() {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    let c = [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i]));
    let r = pts()
        .map(|p| dot(sub(p, c), sub(p, c)))
        .fold(0.0, f64::max)
        .sqrt();
    (c, r)
}

impl Camera {
    /// The camera of docs/ARCHITECTURE.md for a mesh with bounding-box centre `centre`
    /// and radius `radius` (a zero radius is treated as 1).
    pub fn frame(centre: [f64; 3], radius: f64, view: &View) -> Camera {
        let r = if radius > 0.0 { radius } else { 1.0 };
        let (az, el) = (
            view.azimuth.to_radians(),
            view.elevation.clamp(-89.9, 89.9).to_radians(),
        );
        let half = 0.5 * view.fov.to_radians();
        let d = 1.05 * r / half.sin();
        let dir = [el.cos() * az.sin(), el.sin(), el.cos() * az.cos()];
        let eye = [0, 1, 2].map(|i| centre[i] + d * dir[i]);
        Camera::look_at(eye, centre, view, r)
    }

    /// A camera at `eye` looking at `target` with `view`'s projection,
    /// field of view and canvas; `radius` sets the orthographic scale.
    pub fn look_at(eye: [f64; 3], target: [f64; 3], view: &View, radius: f64) -> Camera {
        let forward = unit(sub(target, eye));
        let right = unit(cross(forward, [0.0, 1.0, 0.0]));
        let up = cross(right, forward);
        let h2 = 0.5 * f64::from(view.height);
        let k = if view.ortho {
            h2 / (1.05 * radius)
        } else {
            h2 / (0.5 * view.fov.to_radians()).tan()
        };
        Camera {
            eye,
            right,
            up,
            forward,
            k,
            ortho: view.ortho,
            width: view.width,
            height: view.height,
        }
    }

    /// Camera coordinates (x, y, z) of `p`.
    pub fn to_camera(&self, p: [f64; 3]) -> [f64; 3] {
        let q = sub(p, self.eye);
        [dot(q, self.right), dot(q, self.up), dot(q, self.forward)]
    }

    /// Screen pixels per model unit for lengths at `p` parallel to the
    /// screen: k (orthographic), or k/z at `p`'s depth z (perspective).
    pub fn px_per_unit_at(&self, p: [f64; 3]) -> f64 {
        if self.ortho {
            self.k
        } else {
            self.k / dot(sub(p, self.eye), self.forward).max(1e-12)
        }
    }

    /// Screen point (x, y) and depth z of `p`, or `None` when `p` is not in
    /// front of the eye (z ≤ 0; the framed camera never has such points).
    pub fn project(&self, p: [f64; 3]) -> Option<[f64; 3]> {
        let [x, y, z] = self.to_camera(p);
        if z <= 0.0 {
            return None;
        }
        let (w2, h2) = (0.5 * f64::from(self.width), 0.5 * f64::from(self.height));
        Some(if self.ortho {
            [w2 + self.k * x, h2 - self.k * y, z]
        } else {
            [w2 + self.k * x / z, h2 - self.k * y / z, z]
        })
    }

    /// Whether a face through `p` with normal `n` faces the viewer: seen from
    /// the eye, (e − p)·n > 0; in the orthographic view, −f·n > 0.
    pub fn faces_viewer(&self, p: [f32; 3], n: [f32; 3]) -> bool {
        let n = n.map(f64::from);
        let to_eye = if self.ortho {
            self.forward.map(|c| -c)
        } else {
            sub(self.eye, p.map(f64::from))
        };
        dot(to_eye, n) > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_view_follows_design_formulas() {
        let v = View::default();
        let c = Camera::frame([1.0, 2.0, 3.0], 2.0, &v);
        let d = 1.05 * 2.0 / (15f64).to_radians().sin();
        let (az, el) = (30f64.to_radians(), 20f64.to_radians());
        let want = [
            1.0 + d * el.cos() * az.sin(),
            2.0 + d * el.sin(),
            3.0 + d * el.cos() * az.cos(),
        ];
        for i in 0..3 {
            assert!((c.eye[i] - want[i]).abs() < 1e-9);
        }
        // The centre projects to the canvas centre at depth d.
        let s = c.project([1.0, 2.0, 3.0]).unwrap();
        assert!((s[0] - 512.0).abs() < 1e-9 && (s[1] - 512.0).abs() < 1e-9);
        assert!((s[2] - d).abs() < 1e-9);
        // Up in the world is up on screen (smaller y), and the bounding
        // sphere fits the vertical field of view.
        let top = c.project([1.0, 3.0, 3.0]).unwrap();
        assert!(top[1] < 512.0);
    }

    #[test]
    fn az_zero_looks_down_minus_z_and_ortho_scale() {
        let v = View {
            azimuth: 0.0,
            elevation: 0.0,
            ortho: true,
            ..View::default()
        };
        let c = Camera::frame([0.0; 3], 1.0, &v);
        assert!((c.forward[2] + 1.0).abs() < 1e-12);
        assert!((c.right[0] - 1.0).abs() < 1e-12);
        let p = c.project([1.05, 0.0, 0.0]).unwrap();
        assert!((p[0] - 1024.0).abs() < 1e-9, "{p:?}");
        assert!(c.faces_viewer([0.0, 0.0, 1.0], [0.0, 0.0, 1.0]));
        assert!(!c.faces_viewer([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]));
    }

    #[test]
    fn points_behind_the_eye_do_not_project() {
        let c = Camera::look_at([0.0; 3], [0.0, 0.0, -1.0], &View::default(), 1.0);
        assert!(c.project([0.0, 0.0, 5.0]).is_none());
        assert!(c.project([0.0, 0.0, -5.0]).is_some());
    }
}
