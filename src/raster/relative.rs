//! Feature scale relative to the photograph (§5.2).
//!
//! The fields are min–max normalised over the whole image (§8), so a few
//! outlying pixels decide what f = 0.45 means, and one threshold drops
//! nearly every stroke of one photograph and none of another. Strokes are
//! therefore judged by where their mean f lies within the spread of f over
//! the image's ridge pixels — the pixels that lines are made of: the
//! [`LOW_PERCENTILE`]th percentile maps to 0 and the [`HIGH_PERCENTILE`]th
//! to 1 (at least [`MIN_SPAN`] apart). Done after the fields, on the CPU, so
//! both backends share it; measured over every ridge pixel, not the
//! selected strokes, so it does not depend on T_h.
//!
//! Blurriness keeps the paper's normalisation: it is anchored at 1 by every
//! flat pixel (no line can be fitted there), so it already means the same
//! across photographs, and a relative blurriness would call the least sharp
//! part of a sharp photograph blurred.

use super::fields::Fields;
use super::ridge::{Ridges, RIDGE_NOISE_FLOOR};

/// The percentile of ridge pixels' values that maps to 0.
pub const LOW_PERCENTILE: f32 = 2.0;
/// The percentile of ridge pixels' values that maps to 1.
pub const HIGH_PERCENTILE: f32 = 98.0;
/// The narrowest spread: where the percentiles lie closer than this (a
/// drawing whose lines are all alike, such as a synthetic one), the spread
/// is this wide around their middle, so that like strokes stay in the
/// middle of the range instead of being pulled apart to 0 and 1.
pub const MIN_SPAN: f32 = 0.5;

/// A linear map of one field onto [0, 1] by two percentiles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// The value that maps to 0.
    pub low: f32,
    /// The value that maps to 1.
    pub high: f32,
}

impl Spread {
    /// The spread of `values` over the pixels `at`; the identity if empty.
    pub fn of(values: &[f32], at: &[usize]) -> Spread {
        let mut v: Vec<f32> = at.iter().map(|&i| values[i]).collect();
        if v.is_empty() {
            return Spread {
                low: 0.0,
                high: 1.0,
            };
        }
        v.sort_by(f32::total_cmp);
        let pick = |p: f32| v[((p / 100.0) * (v.len() - 1) as f32).round() as usize];
        let (low, high) = (pick(LOW_PERCENTILE), pick(HIGH_PERCENTILE));
        if high - low >= MIN_SPAN {
            return Spread { low, high };
        }
        let mid = 0.5 * (low + high);
        Spread {
            low: mid - 0.5 * MIN_SPAN,
            high: mid + 0.5 * MIN_SPAN,
        }
    }

    /// `v` relative to the spread, clamped to [0, 1].
    pub fn apply(&self, v: f32) -> f32 {
        if self.high <= self.low {
            return if v > self.low { 1.0 } else { 0.5 };
        }
        ((v - self.low) / (self.high - self.low)).clamp(0.0, 1.0)
    }
}

/// The spread of feature scale over the ridge pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relative {
    /// Feature scale f.
    pub feature_scale: Spread,
}

impl Relative {
    /// Measures the spread over the ridge pixels with L above the noise floor.
    pub fn measure(ridges: &Ridges, fields: &Fields) -> Relative {
        let at: Vec<usize> = (0..ridges.is_ridge.len())
            .filter(|&i| ridges.is_ridge[i] && fields.likelihood[i] > RIDGE_NOISE_FLOOR)
            .collect();
        Relative {
            feature_scale: Spread::of(&fields.feature_scale, &at),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_map_to_zero_and_one_and_outliers_do_not_count() {
        let mut values: Vec<f32> = (0..101).map(|k| 0.2 + 0.004 * k as f32).collect();
        values[100] = 50.0; // one outlier
        let at: Vec<usize> = (0..101).collect();
        let s = Spread::of(&values, &at);
        assert!((s.low - 0.22).abs() < 1e-5, "{s:?}");
        assert!((s.high - 0.58).abs() < 1e-5, "{s:?}");
        assert_eq!(s.apply(0.1), 0.0);
        assert_eq!(s.apply(1.0), 1.0);
        assert!((s.apply(0.4) - 0.5).abs() < 1e-5);
    }

    #[test]
    fn alike_values_stay_in_the_middle() {
        let values = vec![0.5, 0.51, 0.52];
        let s = Spread::of(&values, &[0, 1, 2]);
        assert!((s.high - s.low - MIN_SPAN).abs() < 1e-6);
        assert!((s.apply(0.51) - 0.5).abs() < 1e-5);
    }
}
