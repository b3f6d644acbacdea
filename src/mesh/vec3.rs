//! The few f64 3-vector operations the camera and the curvature tensors
//! share.

/// A point or vector in 3D.
pub type V3 = [f64; 3];

/// a − b.
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// a · b.
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a × b.
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// k · a.
pub fn scale(k: f64, a: V3) -> V3 {
    a.map(|x| k * x)
}

/// a / |a| (not finite for a zero vector; see [`unit_or_zero`]).
pub fn unit(a: V3) -> V3 {
    let l = dot(a, a).sqrt();
    [a[0] / l, a[1] / l, a[2] / l]
}

/// a / |a|, or the zero vector for a zero vector.
pub fn unit_or_zero(a: V3) -> V3 {
    let l = dot(a, a).sqrt();
    if l > 0.0 {
        scale(1.0 / l, a)
    } else {
        [0.0; 3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cross_product_is_perpendicular_and_units_have_length_one() {
        let (a, b) = ([1.0, 2.0, 3.0], [-2.0, 0.5, 1.0]);
        let c = cross(a, b);
        assert!(dot(c, a).abs() < 1e-12 && dot(c, b).abs() < 1e-12);
        assert!((dot(unit(c), unit(c)) - 1.0).abs() < 1e-12);
        assert_eq!(unit_or_zero([0.0; 3]), [0.0; 3]);
        assert_eq!(sub(a, a), [0.0; 3]);
        assert_eq!(scale(2.0, b), [-4.0, 1.0, 2.0]);
    }
}
