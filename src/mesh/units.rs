//! Model units and drawing scale (`--units`, `--model-scale`): technical
//! drawings are to scale, so with a scale the page size follows the model's
//! size (docs/ARCHITECTURE.md, "Mesh input").

use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// The length one model unit stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// Millimetres (the default for OBJ, STL and PLY).
    Mm,
    /// Centimetres.
    Cm,
    /// Metres (glTF's, by its specification).
    M,
    /// Inches.
    In,
}

impl Units {
    /// Millimetres per model unit.
    pub fn mm(self) -> f64 {
        match self {
            Units::Mm => 1.0,
            Units::Cm => 10.0,
            Units::M => 1000.0,
            Units::In => 25.4,
        }
    }

    /// Parses `mm`, `cm`, `m` or `in`.
    pub fn parse(text: &str) -> Result<Units> {
        match text.trim().to_ascii_lowercase().as_str() {
            "mm" => Ok(Units::Mm),
            "cm" => Ok(Units::Cm),
            "m" => Ok(Units::M),
            "in" => Ok(Units::In),
            _ => Err(Error::BadParameter(format!(
                "--units `{text}`: use mm, cm, m or in"
            ))),
        }
    }
}

/// A drawing scale A:B: A mm on paper for every B mm of the model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelScale(pub f64, pub f64);

impl ModelScale {
    /// Parses `1:2`, `2:1`, `1:100` (positive, finite numbers).
    pub fn parse(text: &str) -> Result<ModelScale> {
        let bad = || {
            Error::BadParameter(format!(
                "--model-scale `{text}`: expected A:B such as 1:2 or 5:1"
            ))
        };
        let (a, b) = text.split_once(':').ok_or_else(bad)?;
        let num = |x: &str| {
            x.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
        };
        let s = ModelScale(num(a).ok_or_else(bad)?, num(b).ok_or_else(bad)?);
        s.validate()?;
        Ok(s)
    }

    /// Paper length per model length.
    pub fn ratio(self) -> f64 {
        self.0 / self.1
    }

    /// Checks that both numbers are positive and finite, and the ratio
    /// within 1:100000 and 100000:1.
    pub fn validate(self) -> Result<()> {
        let r = self.ratio();
        if self.0 > 0.0 && self.1 > 0.0 && r.is_finite() && (1e-5..=1e5).contains(&r) {
            Ok(())
        } else {
            Err(Error::BadParameter(format!(
                "--model-scale {}:{}: both must be positive, the ratio within 1:100000 and 100000:1",
                self.0, self.1
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_and_scales_parse() {
        assert_eq!(Units::parse("CM").unwrap().mm(), 10.0);
        assert_eq!(Units::parse("in").unwrap().mm(), 25.4);
        assert!(Units::parse("ft").is_err());
        assert_eq!(ModelScale::parse("1:2").unwrap().ratio(), 0.5);
        assert_eq!(ModelScale::parse(" 5 : 1 ").unwrap().ratio(), 5.0);
        for bad in ["1", "0:2", "1:-1", "a:b", "1:1e9"] {
            assert!(ModelScale::parse(bad).is_err(), "{bad}");
        }
    }
}
