//! Thresholds given as a value or as a percentile of the mesh's own values
//! (`--cap-threshold 97%`), so that one default adapts to a mesh's noise,
//! curvature distribution and triangulation (issue 12).
//!
//! A percentile P picks the value below which P % of the mesh's values lie
//! (nearest rank over the finite values); it never goes below a floor the
//! caller names, so a mesh with no feature at all (a flat plate, a sphere)
//! does not have its flattest noise drawn. Written and read as a number
//! (`4`) or a string (`"97%"`), in the options record as on the command line.

use std::fmt;

/// A threshold: a fixed value, or a percentile of the values it is used on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Threshold {
    /// This value.
    Value(f32),
    /// The P-th percentile, P in [0, 100].
    Percentile(f32),
}

impl Threshold {
    /// Parses `4`, `-0.5` or `97%`.
    pub fn parse(text: &str) -> Result<Threshold, String> {
        let t = text.trim();
        let num = |s: &str| {
            s.trim()
                .parse::<f32>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{text}`: expected a number or a percentile such as 97%"))
        };
        match t.strip_suffix('%') {
            Some(p) => {
                let p = num(p)?;
                if (0.0..=100.0).contains(&p) {
                    Ok(Threshold::Percentile(p))
                } else {
                    Err(format!("`{text}`: a percentile must lie in 0..=100"))
                }
            }
            None => Ok(Threshold::Value(num(t)?)),
        }
    }

    /// Whether the value is finite and a percentile lies in [0, 100].
    pub fn is_valid(self) -> bool {
        match self {
            Threshold::Value(v) => v.is_finite(),
            Threshold::Percentile(p) => (0.0..=100.0).contains(&p),
        }
    }

    /// The value this threshold stands for over `values`: the value itself,
    /// or the percentile of `values` but at least `floor` (`floor` also when
    /// there are no finite values).
    pub fn resolve(self, values: impl Iterator<Item = f32>, floor: f32) -> f32 {
        match self {
            Threshold::Value(v) => v,
            Threshold::Percentile(p) => {
                let mut v: Vec<f32> = values.filter(|x| x.is_finite()).collect();
                percentile(&mut v, f64::from(p)).map_or(floor, |x| x.max(floor))
            }
        }
    }
}

/// The `p`-th percentile of `values` by nearest rank (reorders `values`);
/// `None` when empty.
pub fn percentile(values: &mut [f32], p: f64) -> Option<f32> {
    if values.is_empty() {
        return None;
    }
    let k = ((values.len() - 1) as f64 * (p / 100.0).clamp(0.0, 1.0)).round() as usize;
    let (_, x, _) = values.select_nth_unstable_by(k, f32::total_cmp);
    Some(*x)
}

impl fmt::Display for Threshold {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Threshold::Value(v) => write!(f, "{v}"),
            Threshold::Percentile(p) => write!(f, "{p}%"),
        }
    }
}

impl serde::Serialize for Threshold {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Threshold::Value(v) => s.serialize_f32(*v),
            Threshold::Percentile(_) => s.serialize_str(&self.to_string()),
        }
    }
}

impl<'de> serde::Deserialize<'de> for Threshold {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(serde::Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f32),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Number(v) => Ok(Threshold::Value(v)),
            Raw::Text(t) => Threshold::parse(&t).map_err(serde::de::Error::custom),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_values_and_percentiles_and_refuses_the_rest() {
        assert_eq!(Threshold::parse("4").unwrap(), Threshold::Value(4.0));
        assert_eq!(
            Threshold::parse(" 97% ").unwrap(),
            Threshold::Percentile(97.0)
        );
        assert!(Threshold::parse("101%").is_err());
        assert!(Threshold::parse("x%").is_err() && Threshold::parse("inf").is_err());
    }

    #[test]
    fn a_percentile_resolves_over_the_values_but_not_below_the_floor() {
        let v = (0..=100).map(|i| i as f32);
        assert_eq!(Threshold::Percentile(97.0).resolve(v.clone(), 0.0), 97.0);
        assert_eq!(Threshold::Percentile(10.0).resolve(v.clone(), 50.0), 50.0);
        assert_eq!(Threshold::Value(3.0).resolve(v, 50.0), 3.0);
        assert_eq!(
            Threshold::Percentile(50.0).resolve(std::iter::empty(), 2.0),
            2.0
        );
    }

    #[test]
    fn round_trips_through_json_as_number_or_string() {
        for t in [Threshold::Value(4.0), Threshold::Percentile(97.5)] {
            let j = serde_json::to_value(t).unwrap();
            assert_eq!(serde_json::from_value::<Threshold>(j).unwrap(), t);
        }
        assert_eq!(
            serde_json::to_value(Threshold::Percentile(97.0)).unwrap(),
            "97%"
        );
    }
}
