//! Fixed-length arrays that are exactly their length in a file (issue 16).
//!
//! serde reads a `[T; N]` by taking N elements and stopping: the TOML deserializer then drops
//! whatever follows, so `start = [1, 4, 2, "junk"]` or a 4-number vertex was read as the first
//! three numbers without a word. [`Exact`] reads N elements and then refuses any further one,
//! naming the length it found.

use serde::de::{self, Deserialize, Deserializer, IgnoredAny, SeqAccess, Visitor};
use std::fmt;
use std::marker::PhantomData;

/// `[T; N]` read from a sequence of exactly N elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exact<T, const N: usize>(pub [T; N]);

impl<T, const N: usize> Exact<T, N> {
    /// The array.
    pub fn into_inner(self) -> [T; N] {
        self.0
    }
}

impl<const N: usize, const M: usize> Exact<Exact<f64, M>, N> {
    /// A nested array (matrix rows) as plain arrays.
    pub fn rows(self) -> [[f64; M]; N] {
        self.0.map(|r| r.0)
    }
}

struct ExactVisitor<T, const N: usize>(PhantomData<T>);

impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for ExactVisitor<T, N> {
    type Value = Exact<T, N>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of exactly {N} values")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut items = Vec::with_capacity(N);
        while items.len() < N {
            match seq.next_element()? {
                Some(x) => items.push(x),
                None => return Err(de::Error::invalid_length(items.len(), &self)),
            }
        }
        // Count the rest (bounded by the file size) so that the message says how many.
        let mut len = N;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            len += 1;
        }
        if len > N {
            return Err(de::Error::invalid_length(len, &self));
        }
        let array: [T; N] = items
            .try_into()
            .map_err(|_| de::Error::invalid_length(len, &self))?;
        Ok(Exact(array))
    }
}

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Exact<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(ExactVisitor::<T, N>(PhantomData))
    }
}

#[cfg(test)]
mod tests {
    use super::Exact;

    #[derive(serde::Deserialize, Debug)]
    struct T {
        v: Exact<f64, 3>,
        m: Option<Exact<Exact<f64, 2>, 2>>,
    }

    #[test]
    fn exactly_n_values_are_accepted_and_no_other_count() {
        let t: T = toml::from_str("v = [1, 2.5, 3]\nm = [[1, 0], [0, 1]]").unwrap();
        assert_eq!(t.v.into_inner(), [1.0, 2.5, 3.0]);
        assert_eq!(t.m.unwrap().rows(), [[1.0, 0.0], [0.0, 1.0]]);
        for (text, len) in [
            ("v = [1, 2, 3, 4]", "4"),
            ("v = [1, 2, 3, \"junk\"]", "4"),
            ("v = [1, 2]", "2"),
            ("v = [1, 2, 3]\nm = [[1, 0, 9], [0, 1]]", "3"),
            ("v = [1, 2, 3]\nm = [[1, 0], [0, 1], []]", "3"),
        ] {
            let e = toml::from_str::<T>(text).unwrap_err().to_string();
            assert!(
                e.contains(&format!("invalid length {len}")) && e.contains("exactly"),
                "{text}: {e}"
            );
        }
    }
}
