//! Options that may differ per line kind (`--order silhouette=4,crease=2`,
//! `--graph crease=directed`): the paper varies the B-spline order and the
//! chaining graph per feature type (Figs. 9–10).
//!
//! Written on the command line as `V`, `KIND=V,…` or `V,KIND=V,…` (a bare
//! value sets every kind not named); in the options record as the bare
//! value when no kind is named, else as an object `{"default": V, "KIND":
//! V, …}`; in a style file as `order` and `graph` under `[kinds.KIND]`.

use crate::LineKind;
use std::collections::BTreeMap;

/// A value for every line kind: `default`, except the kinds in `kinds`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PerKind<T> {
    /// The value of every kind not in `kinds`.
    pub default: T,
    /// The kinds with their own value.
    pub kinds: BTreeMap<LineKind, T>,
}

/// What one `--order`/`--graph` argument said: perhaps a bare value, and
/// values for some kinds; laid over a [`PerKind`] by [`PerKindArg::apply`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PerKindArg<T> {
    /// The bare value, if given.
    pub default: Option<T>,
    /// `KIND=V` entries.
    pub kinds: BTreeMap<LineKind, T>,
}

impl<T: Copy> PerKind<T> {
    /// The same value for every kind.
    pub fn uniform(v: T) -> Self {
        PerKind {
            default: v,
            kinds: BTreeMap::new(),
        }
    }

    /// The value for `kind`.
    pub fn get(&self, kind: LineKind) -> T {
        self.kinds.get(&kind).copied().unwrap_or(self.default)
    }

    /// Every value given (the default and each kind's).
    pub fn values(&self) -> impl Iterator<Item = T> + '_ {
        std::iter::once(self.default).chain(self.kinds.values().copied())
    }
}

impl<T: Copy> PerKindArg<T> {
    /// Parses `V`, `KIND=V,…` or `V,KIND=V,…`, each V with `value`.
    pub fn parse(text: &str, value: impl Fn(&str) -> Result<T, String>) -> Result<Self, String> {
        let mut out = PerKindArg {
            default: None,
            kinds: BTreeMap::new(),
        };
        for item in text.split(',').map(str::trim) {
            match item.split_once('=') {
                Some((k, v)) => {
                    let kind = kind_named(k.trim())
                        .ok_or_else(|| format!("`{k}`: not a mesh line kind"))?;
                    out.kinds.insert(kind, value(v.trim())?);
                }
                None => out.default = Some(value(item)?),
            }
        }
        Ok(out)
    }

    /// Lays these values over `base`.
    pub fn apply(&self, base: &mut PerKind<T>) {
        if let Some(d) = self.default {
            base.default = d;
        }
        base.kinds.extend(self.kinds.iter().map(|(k, v)| (*k, *v)));
    }
}

/// The mesh line kind called `name` (`silhouette`, …, `suggestive`).
pub fn kind_named(name: &str) -> Option<LineKind> {
    super::MESH_KINDS.into_iter().find(|k| k.name() == name)
}

impl<T: serde::Serialize> serde::Serialize for PerKind<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        if self.kinds.is_empty() {
            return self.default.serialize(s);
        }
        let mut m = s.serialize_map(Some(self.kinds.len() + 1))?;
        m.serialize_entry("default", &self.default)?;
        for (k, v) in &self.kinds {
            m.serialize_entry(k.name(), v)?;
        }
        m.end()
    }
}

impl<'de, T: serde::Deserialize<'de>> serde::Deserialize<'de> for PerKind<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(serde::Deserialize)]
        #[serde(untagged)]
        enum Raw<T> {
            One(T),
            Map(BTreeMap<String, T>),
        }
        match Raw::<T>::deserialize(d)? {
            Raw::One(v) => Ok(PerKind {
                default: v,
                kinds: BTreeMap::new(),
            }),
            Raw::Map(mut m) => {
                let default = m
                    .remove("default")
                    .ok_or_else(|| serde::de::Error::custom("per-kind value without `default`"))?;
                let mut kinds = BTreeMap::new();
                for (k, v) in m {
                    let kind = kind_named(&k).ok_or_else(|| {
                        serde::de::Error::custom(format!("`{k}`: not a mesh line kind"))
                    })?;
                    kinds.insert(kind, v);
                }
                Ok(PerKind { default, kinds })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(s: &str) -> Result<usize, String> {
        s.parse().map_err(|_| format!("`{s}`: not a number"))
    }

    #[test]
    fn parses_bare_values_and_kind_entries_and_lays_them_over() {
        let a = PerKindArg::parse("silhouette=4, crease=2", num).unwrap();
        assert_eq!(a.default, None);
        let mut base = PerKind::uniform(3);
        a.apply(&mut base);
        assert_eq!(base.get(LineKind::Silhouette), 4);
        assert_eq!(base.get(LineKind::Crease), 2);
        assert_eq!(base.get(LineKind::Cap), 3);
        PerKindArg::parse("5", num).unwrap().apply(&mut base);
        assert_eq!(
            (base.get(LineKind::Cap), base.get(LineKind::Silhouette)),
            (5, 4)
        );
        assert!(PerKindArg::parse("ridge=2", num).is_err());
        assert!(PerKindArg::parse("silhouette=x", num).is_err());
    }

    #[test]
    fn the_record_is_a_bare_value_until_a_kind_differs() {
        let mut p = PerKind::uniform(3usize);
        assert_eq!(serde_json::to_value(&p).unwrap(), serde_json::json!(3));
        p.kinds.insert(LineKind::Silhouette, 4);
        let v = serde_json::to_value(&p).unwrap();
        assert_eq!(v, serde_json::json!({"default": 3, "silhouette": 4}));
        assert_eq!(serde_json::from_value::<PerKind<usize>>(v).unwrap(), p);
        let bad = serde_json::json!({"default": 3, "ridge": 4});
        assert!(serde_json::from_value::<PerKind<usize>>(bad).is_err());
    }
}
