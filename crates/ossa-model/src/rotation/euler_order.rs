//! Euler axis orders: which three axes, in which sequence, about rotating or fixed axes.

use std::fmt;

/// An Euler axis order, named like scipy: upper case `"ZYX"` is intrinsic (rotating axes),
/// lower case `"zyx"` is extrinsic (fixed axes). Angles are always listed in letter order.
///
/// Intrinsic `"ZYX"` with angles (a, b, c) is `R = Rz(a) · Ry(b) · Rx(c)`; extrinsic `"zyx"`
/// rotates about fixed z by a, then fixed y by b, then fixed x by c: `R = Rx(c) · Ry(b) · Rz(a)`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct EulerOrder {
    /// The three axes in letter order (0 = x, 1 = y, 2 = z); neighbours differ, and the first may
    /// equal the last (proper Euler angles).
    pub axes: [usize; 3],
    /// True for rotating (intrinsic) axes, false for fixed (extrinsic) axes.
    pub intrinsic: bool,
}

const LETTERS: [char; 3] = ['x', 'y', 'z'];

const fn order(axes: [usize; 3], intrinsic: bool) -> EulerOrder {
    EulerOrder { axes, intrinsic }
}

impl EulerOrder {
    /// All 24 orders: the 6 Tait–Bryan and 6 proper-Euler sequences, intrinsic then extrinsic.
    pub const ALL: [EulerOrder; 24] = {
        const SEQUENCES: [[usize; 3]; 12] = [
            [0, 1, 2],
            [0, 2, 1],
            [1, 0, 2],
            [1, 2, 0],
            [2, 0, 1],
            [2, 1, 0],
            [0, 1, 0],
            [0, 2, 0],
            [1, 0, 1],
            [1, 2, 1],
            [2, 0, 2],
            [2, 1, 2],
        ];
        let mut all = [order([0, 1, 2], true); 24];
        let mut n = 0;
        while n < 12 {
            all[n] = order(SEQUENCES[n], true);
            all[n + 12] = order(SEQUENCES[n], false);
            n += 1;
        }
        all
    };

    /// An intrinsic order from axis indices (0 = x, 1 = y, 2 = z); the caller passes a valid
    /// sequence (see [`EulerOrder::is_valid`]).
    pub const fn intrinsic(a: usize, b: usize, c: usize) -> EulerOrder {
        order([a, b, c], true)
    }

    /// An extrinsic order from axis indices (0 = x, 1 = y, 2 = z).
    pub const fn extrinsic(a: usize, b: usize, c: usize) -> EulerOrder {
        order([a, b, c], false)
    }

    /// Parses `"XYZ"`, `"zxz"`, ...: three letters of one case from `xyz`, neighbours different.
    pub fn parse(s: &str) -> Option<EulerOrder> {
        let chars: Vec<char> = s.chars().collect();
        if chars.len() != 3 {
            return None;
        }
        let upper = chars.iter().all(|c| c.is_ascii_uppercase());
        let lower = chars.iter().all(|c| c.is_ascii_lowercase());
        if !(upper || lower) {
            return None;
        }
        let mut axes = [0; 3];
        for (slot, c) in axes.iter_mut().zip(&chars) {
            *slot = LETTERS.iter().position(|l| *l == c.to_ascii_lowercase())?;
        }
        let parsed = order(axes, upper);
        parsed.is_valid().then_some(parsed)
    }

    /// Whether the axes are in range and neighbouring axes differ.
    pub fn is_valid(self) -> bool {
        let [a, b, c] = self.axes;
        a < 3 && b < 3 && c < 3 && a != b && b != c
    }

    /// Whether the first axis equals the last (proper Euler angles such as ZXZ).
    pub fn is_proper(self) -> bool {
        self.axes[0] == self.axes[2]
    }

    /// The name, `"ZYX"` for intrinsic and `"zyx"` for extrinsic orders.
    pub fn name(self) -> String {
        self.axes
            .iter()
            .map(|&a| {
                let letter = LETTERS[a % 3];
                if self.intrinsic {
                    letter.to_ascii_uppercase()
                } else {
                    letter
                }
            })
            .collect()
    }

    /// The same rotation sequence about the other kind of axes with reversed letters: intrinsic
    /// `"XYZ"` (a, b, c) equals extrinsic `"zyx"` (c, b, a).
    pub fn reversed(self) -> EulerOrder {
        let [a, b, c] = self.axes;
        order([c, b, a], !self.intrinsic)
    }
}

impl fmt::Display for EulerOrder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// The error for a string that is not an Euler order.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "'{0}' is not an Euler order (three letters from xyz, neighbours different; upper case intrinsic, lower case extrinsic)"
)]
pub struct ParseEulerOrderError(pub String);

impl std::str::FromStr for EulerOrder {
    type Err = ParseEulerOrderError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        EulerOrder::parse(s).ok_or_else(|| ParseEulerOrderError(s.to_string()))
    }
}

impl TryFrom<String> for EulerOrder {
    type Error = ParseEulerOrderError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<EulerOrder> for String {
    fn from(order: EulerOrder) -> String {
        order.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn all_orders_are_distinct_valid_and_named_round_trip() {
        let names: HashSet<String> = EulerOrder::ALL.iter().map(|o| o.name()).collect();
        assert_eq!(names.len(), 24);
        for o in EulerOrder::ALL {
            assert!(o.is_valid());
            assert_eq!(EulerOrder::parse(&o.name()), Some(o));
            assert_eq!(o.to_string(), o.name());
        }
        assert_eq!(EulerOrder::ALL.iter().filter(|o| o.is_proper()).count(), 12);
    }

    #[test]
    fn parse_rejects_bad_names() {
        for bad in ["", "XY", "XYZX", "XXY", "XyZ", "abc", "XYY", "ZYZ "] {
            assert_eq!(EulerOrder::parse(bad), None, "{bad:?}");
        }
        assert_eq!(
            EulerOrder::parse("ZYX"),
            Some(EulerOrder::intrinsic(2, 1, 0))
        );
        assert_eq!(
            EulerOrder::parse("zxz"),
            Some(EulerOrder::extrinsic(2, 0, 2))
        );
    }

    #[test]
    fn serde_uses_the_name() {
        let o = EulerOrder::intrinsic(2, 1, 0);
        assert_eq!(serde_json::to_string(&o).unwrap(), "\"ZYX\"");
        let back: EulerOrder = serde_json::from_str("\"zyx\"").unwrap();
        assert_eq!(back, EulerOrder::extrinsic(2, 1, 0));
        assert!(serde_json::from_str::<EulerOrder>("\"ZZX\"").is_err());
    }

    #[test]
    fn reversed_swaps_kind_and_letters() {
        assert_eq!(EulerOrder::parse("XYZ").unwrap().reversed().name(), "zyx");
        assert_eq!(EulerOrder::parse("zxz").unwrap().reversed().name(), "ZXZ");
    }
}
