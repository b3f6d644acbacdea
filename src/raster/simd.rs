//! Run-time choice of the instruction set for the per-pixel loops
//! (docs/ARCHITECTURE.md, "CPU speed").
//!
//! The hot loops (the gradient, both line fits, the splats, the field
//! composition, the ridges) are written once, as plain Rust over small
//! fixed-width lane arrays, and marked `#[inline(always)]`. [`run`] calls
//! such a loop inside a function compiled for AVX2 when the processor has
//! it, so the compiler vectorises the same code eight lanes wide instead of
//! four; the baseline x86-64 build keeps running everywhere. On aarch64
//! NEON is part of the baseline, so there is nothing to choose.
//!
//! The AVX2 path gives the same bits as the baseline path: Rust never fuses
//! a multiply and an add into an FMA unless asked (`mul_add`), never
//! reorders a floating-point sum, and every lane computes what the scalar
//! code computes. So the output of a run does not depend on the processor.
//!
//! `FEWLINES_SIMD=scalar` forces the baseline path (for comparisons and for
//! bisecting a suspected miscompilation); `FEWLINES_SIMD=avx2` is taken
//! only where the processor has AVX2.

use std::sync::OnceLock;

/// An instruction set the per-pixel loops can be compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// The build's baseline (SSE2 on x86-64, NEON on aarch64).
    Scalar,
    /// x86-64 with AVX2 (and FMA, which the code never uses implicitly).
    Avx2,
}

impl Isa {
    /// The name `FEWLINES_SIMD` takes for this instruction set.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Scalar => "scalar",
            Isa::Avx2 => "avx2",
        }
    }

    /// Whether this processor can run code compiled for this set.
    pub fn available(self) -> bool {
        match self {
            Isa::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Avx2 => false,
        }
    }
}

/// The best instruction set this processor has, or the one `FEWLINES_SIMD`
/// asks for where the processor has it. Detected once per process.
pub fn active() -> Isa {
    static ACTIVE: OnceLock<Isa> = OnceLock::new();
    *ACTIVE.get_or_init(|| {
        let asked = std::env::var("FEWLINES_SIMD").ok();
        match asked.as_deref() {
            Some("scalar") => Isa::Scalar,
            _ if Isa::Avx2.available() => Isa::Avx2,
            _ => Isa::Scalar,
        }
    })
}

/// Runs `f` compiled for `isa` where the processor has it (else for the
/// baseline). `f` and the hot functions it calls must be
/// `#[inline(always)]`, so that they are compiled into the wrapper that
/// carries the target feature.
#[inline(always)]
pub fn run<R>(isa: Isa, f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Avx2 && Isa::Avx2.available() {
        // SAFETY: the processor has AVX2 and FMA (checked just above), the
        // only requirement of a `#[target_feature(enable = "avx2,fma")]`
        // function.
        #[allow(unsafe_code)]
        return unsafe { with_avx2(f) };
    }
    let _ = isa;
    f()
}

/// `f()`, compiled with AVX2 and FMA enabled.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn with_avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// max(v, 0) as one compare-and-select, which is a single `maxps`: 0 for
/// NaN (as `f32::max(NaN, 0.0)` gives) and +0 for −0 (where `f32::max` may
/// give either zero; no sum below can tell them apart).
#[inline(always)]
pub fn max_zero(v: f32) -> f32 {
    if v > 0.0 {
        v
    } else {
        0.0
    }
}

/// N f32 lanes, with the few lane-wise operations the per-pixel loops
/// need. Each is a plain loop over the lanes, which the compiler turns into
/// vector instructions (one AVX2 instruction for eight lanes, two SSE2 ones
/// on the baseline) with the same result in every lane as the scalar
/// operation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<const N: usize>(pub [f32; N]);

/// Eight lanes: one AVX2 register.
pub type F32x8 = Lanes<8>;

impl<const N: usize> Lanes<N> {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(v: f32) -> Lanes<N> {
        Lanes([v; N])
    }

    /// The first N values of `s`.
    #[inline(always)]
    pub fn load(s: &[f32]) -> Lanes<N> {
        Lanes(s[..N].try_into().expect("N values"))
    }

    /// Writes the lanes into the first N values of `s`.
    #[inline(always)]
    pub fn store(self, s: &mut [f32]) {
        s[..N].copy_from_slice(&self.0);
    }

    /// `f` of each lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f32) -> f32) -> Lanes<N> {
        let mut r = self.0;
        for v in &mut r {
            *v = f(*v);
        }
        Lanes(r)
    }

    /// max(lane, 0), as [`max_zero`].
    #[inline(always)]
    pub fn max_zero(self) -> Lanes<N> {
        self.map(max_zero)
    }

    /// |lane|.
    #[inline(always)]
    pub fn abs(self) -> Lanes<N> {
        self.map(f32::abs)
    }

    /// √lane.
    #[inline(always)]
    pub fn sqrt(self) -> Lanes<N> {
        self.map(f32::sqrt)
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        #[allow(clippy::assign_op_pattern)] // `a = a op b` for every operator
        impl<const N: usize> std::ops::$trait for Lanes<N> {
            type Output = Lanes<N>;
            #[inline(always)]
            fn $method(self, o: Lanes<N>) -> Lanes<N> {
                let mut r = self.0;
                for (a, b) in r.iter_mut().zip(o.0) {
                    *a = *a $op b;
                }
                Lanes(r)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_baseline_is_always_available_and_active_is_available() {
        assert!(Isa::Scalar.available());
        assert!(active().available());
        assert_eq!(run(Isa::Scalar, || 2 + 2), 4);
        assert_eq!(run(active(), || 3 * 3), 9);
    }
}
