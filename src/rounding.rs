//! `floor` and `ceil` that give exactly what the standard library
//! gives, for every input, but compile to a few inline instructions.
//!
//! The build targets baseline x86-64, which has no rounding instruction
//! (`roundss` is SSE4.1). There, `f32::floor` and its kin become a call into
//! a software implementation of twenty-odd instructions. In the hot loops
//! that call them once or twice a row (the Z-buffer's scan-conversion)
//! those calls cost more than the arithmetic around them (docs/ARCHITECTURE.md, "CPU
//! speed"). Where the target has a rounding instruction (SSE4.1 enabled
//! at build time, or any other architecture) the standard functions are
//! used as they are.
//!
//! The inline forms truncate with float arithmetic alone, correct the
//! result by one where truncation went the wrong way, and copy the input's
//! sign so that zeros keep theirs (`floor(-0.0)` is `-0.0`, `ceil(-0.5)` is
//! `-0.0`). Magnitudes at or above 2²³ (f32) or 2⁵² (f64), infinities and
//! NaN are returned unchanged: such floats are already whole.

#[cfg(all(target_arch = "x86_64", not(target_feature = "sse4.1")))]
mod inline {
    /// 2²³: every f32 at least this large is a whole number.
    const WHOLE_F32: f32 = 8_388_608.0;
    /// 2⁵²: every f64 at least this large is a whole number.
    const WHOLE_F64: f64 = 4_503_599_627_370_496.0;

    /// `x.trunc()` for |x| < 2²³ (callers pass the rest through): adding
    /// and taking away 2²³ rounds |x| to the nearest whole number (both
    /// results are whole floats below 2²⁴, so nothing else is rounded),
    /// and one less where that rounded up. No integer conversion: Rust's
    /// saturating `as` costs more than the float operations.
    #[inline(always)]
    fn trunc_f32(x: f32) -> f32 {
        let a = x.abs();
        let r = (a + WHOLE_F32) - WHOLE_F32;
        (if r > a { r - 1.0 } else { r }).copysign(x)
    }

    /// [`trunc_f32`] for f64 below 2⁵².
    #[inline(always)]
    fn trunc_f64(x: f64) -> f64 {
        let a = x.abs();
        let r = (a + WHOLE_F64) - WHOLE_F64;
        (if r > a { r - 1.0 } else { r }).copysign(x)
    }

    #[inline(always)]
    pub fn floor_f32(x: f32) -> f32 {
        if x.is_nan() || x.abs() >= WHOLE_F32 {
            return x;
        }
        let t = trunc_f32(x);
        (if t > x { t - 1.0 } else { t }).copysign(x)
    }

    #[inline(always)]
    pub fn ceil_f32(x: f32) -> f32 {
        if x.is_nan() || x.abs() >= WHOLE_F32 {
            return x;
        }
        let t = trunc_f32(x);
        (if t < x { t + 1.0 } else { t }).copysign(x)
    }

    #[inline(always)]
    pub fn floor_f64(x: f64) -> f64 {
        if x.is_nan() || x.abs() >= WHOLE_F64 {
            return x;
        }
        let t = trunc_f64(x);
        (if t > x { t - 1.0 } else { t }).copysign(x)
    }
}

#[cfg(not(all(target_arch = "x86_64", not(target_feature = "sse4.1"))))]
mod inline {
    #[inline(always)]
    pub fn floor_f32(x: f32) -> f32 {
        x.floor()
    }

    #[inline(always)]
    pub fn ceil_f32(x: f32) -> f32 {
        x.ceil()
    }

    #[inline(always)]
    pub fn floor_f64(x: f64) -> f64 {
        x.floor()
    }
}

/// `x.floor()`, bit for bit.
#[inline(always)]
pub fn floor_f32(x: f32) -> f32 {
    inline::floor_f32(x)
}

/// `x.ceil()`, bit for bit.
#[inline(always)]
pub fn ceil_f32(x: f32) -> f32 {
    inline::ceil_f32(x)
}

/// `x.floor()`, bit for bit.
#[inline(always)]
pub fn floor_f64(x: f64) -> f64 {
    inline::floor_f64(x)
}

/// `x.ceil() as usize` for 0 ≤ x < 2³¹: x truncated by the integer
/// conversion, and one more where that went down.
#[inline(always)]
pub fn ceil_index(x: f32) -> usize {
    debug_assert!((0.0..2_147_483_648.0).contains(&x), "{x}");
    let t = x as i32;
    (t + i32::from((t as f32) < x)) as usize
}

/// `x.floor() as usize` for 0 ≤ x < 2³¹ (truncation, for x ≥ 0).
#[inline(always)]
pub fn floor_index(x: f32) -> usize {
    debug_assert!((0.0..2_147_483_648.0).contains(&x), "{x}");
    x as i32 as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Special and boundary values, each with both signs.
    fn edges_f32() -> Vec<f32> {
        let mut v = vec![
            0.0,
            f32::MIN_POSITIVE,
            1e-45,
            0.25,
            0.5,
            0.75,
            1.0,
            1.5,
            2.5,
            1.0 - f32::EPSILON / 2.0,
            1.0 + f32::EPSILON,
            8_388_607.5,
            8_388_608.0,
            8_388_609.0,
            16_777_217.0,
            2_147_483_647.0,
            2_147_483_648.0,
            3e9,
            f32::MAX,
            f32::INFINITY,
        ];
        for k in 0..40 {
            v.push(k as f32 * 0.5 - 10.0);
        }
        let neg: Vec<f32> = v.iter().map(|x| -x).collect();
        v.extend(neg);
        v
    }

    fn same_f32(a: f32, b: f32) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    fn same_f64(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// A fixed xorshift stream of bit patterns (every class of float:
    /// subnormal, normal, huge, NaN).
    fn bits(n: usize) -> impl Iterator<Item = u64> {
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        (0..n).map(move |_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        })
    }

    #[test]
    fn f32_floor_and_ceil_match_the_standard_library_bit_for_bit() {
        let mut xs = edges_f32();
        xs.push(f32::NAN);
        // Random bit patterns, and random values of moderate size where
        // the inline path (not the pass-through) is taken.
        xs.extend(bits(200_000).map(|b| f32::from_bits(b as u32)));
        xs.extend(bits(200_000).map(|b| (b as i32) as f32 / 65_536.0));
        for x in xs {
            assert!(same_f32(floor_f32(x), x.floor()), "floor({x:e})");
            assert!(same_f32(ceil_f32(x), x.ceil()), "ceil({x:e})");
        }
    }

    #[test]
    fn indices_are_the_floor_and_ceiling_of_non_negative_floats() {
        let mut xs: Vec<f32> = edges_f32()
            .into_iter()
            .filter(|x| (0.0..2_147_483_648.0).contains(x))
            .collect();
        xs.extend(bits(200_000).map(|b| (b as u32 >> 8) as f32 / 256.0));
        for x in xs {
            assert_eq!(ceil_index(x), x.ceil() as usize, "ceil({x:e})");
            assert_eq!(floor_index(x), x.floor() as usize, "floor({x:e})");
        }
    }

    #[test]
    fn f64_floor_matches_the_standard_library_bit_for_bit() {
        let mut xs: Vec<f64> = edges_f32().into_iter().map(f64::from).collect();
        xs.extend([
            f64::NAN,
            0.5 - f64::EPSILON / 4.0,
            4_503_599_627_370_495.5,
            4_503_599_627_370_496.0,
            9_007_199_254_740_993.0,
            9.2e18,
            f64::MAX,
        ]);
        let neg: Vec<f64> = xs.iter().map(|x| -x).collect();
        xs.extend(neg);
        xs.extend(bits(200_000).map(f64::from_bits));
        xs.extend(bits(200_000).map(|b| (b as i64) as f64 / 4_294_967_296.0));
        xs.extend(bits(200_000).map(|b| (b as i32) as f64 / 1024.0));
        for x in xs {
            assert!(same_f64(floor_f64(x), x.floor()), "floor({x:e})");
        }
    }
}
