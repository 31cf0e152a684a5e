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

/// The intrinsic orders, named as [`EulerOrder::name`] spells them (upper case).
impl EulerOrder {
    /// Intrinsic `XYZ` (rotating axes): `R = Rx(a) · Ry(b) · Rz(c)`.
    pub const XYZ: EulerOrder = order([0, 1, 2], true);
    /// Intrinsic `XZY` (rotating axes): `R = Rx(a) · Rz(b) · Ry(c)`.
    pub const XZY: EulerOrder = order([0, 2, 1], true);
    /// Intrinsic `YXZ` (rotating axes): `R = Ry(a) · Rx(b) · Rz(c)`.
    pub const YXZ: EulerOrder = order([1, 0, 2], true);
    /// Intrinsic `YZX` (rotating axes): `R = Ry(a) · Rz(b) · Rx(c)`.
    pub const YZX: EulerOrder = order([1, 2, 0], true);
    /// Intrinsic `ZXY` (rotating axes): `R = Rz(a) · Rx(b) · Ry(c)`.
    pub const ZXY: EulerOrder = order([2, 0, 1], true);
    /// Intrinsic `ZYX` (rotating axes): `R = Rz(a) · Ry(b) · Rx(c)`.
    pub const ZYX: EulerOrder = order([2, 1, 0], true);
    /// Intrinsic `XYX` (rotating axes): `R = Rx(a) · Ry(b) · Rx(c)`.
    pub const XYX: EulerOrder = order([0, 1, 0], true);
    /// Intrinsic `XZX` (rotating axes): `R = Rx(a) · Rz(b) · Rx(c)`.
    pub const XZX: EulerOrder = order([0, 2, 0], true);
    /// Intrinsic `YXY` (rotating axes): `R = Ry(a) · Rx(b) · Ry(c)`.
    pub const YXY: EulerOrder = order([1, 0, 1], true);
    /// Intrinsic `YZY` (rotating axes): `R = Ry(a) · Rz(b) · Ry(c)`.
    pub const YZY: EulerOrder = order([1, 2, 1], true);
    /// Intrinsic `ZXZ` (rotating axes): `R = Rz(a) · Rx(b) · Rz(c)`.
    pub const ZXZ: EulerOrder = order([2, 0, 2], true);
    /// Intrinsic `ZYZ` (rotating axes): `R = Rz(a) · Ry(b) · Rz(c)`.
    pub const ZYZ: EulerOrder = order([2, 1, 2], true);
}

/// The extrinsic orders, named as [`EulerOrder::name`] spells them: lower case, like scipy, so
/// `EulerOrder::zyx` is `"zyx"`.
#[allow(non_upper_case_globals)]
impl EulerOrder {
    /// Extrinsic `xyz` (fixed axes): `R = Rz(c) · Ry(b) · Rx(a)`.
    pub const xyz: EulerOrder = order([0, 1, 2], false);
    /// Extrinsic `xzy` (fixed axes): `R = Ry(c) · Rz(b) · Rx(a)`.
    pub const xzy: EulerOrder = order([0, 2, 1], false);
    /// Extrinsic `yxz` (fixed axes): `R = Rz(c) · Rx(b) · Ry(a)`.
    pub const yxz: EulerOrder = order([1, 0, 2], false);
    /// Extrinsic `yzx` (fixed axes): `R = Rx(c) · Rz(b) · Ry(a)`.
    pub const yzx: EulerOrder = order([1, 2, 0], false);
    /// Extrinsic `zxy` (fixed axes): `R = Ry(c) · Rx(b) · Rz(a)`.
    pub const zxy: EulerOrder = order([2, 0, 1], false);
    /// Extrinsic `zyx` (fixed axes): `R = Rx(c) · Ry(b) · Rz(a)`.
    pub const zyx: EulerOrder = order([2, 1, 0], false);
    /// Extrinsic `xyx` (fixed axes): `R = Rx(c) · Ry(b) · Rx(a)`.
    pub const xyx: EulerOrder = order([0, 1, 0], false);
    /// Extrinsic `xzx` (fixed axes): `R = Rx(c) · Rz(b) · Rx(a)`.
    pub const xzx: EulerOrder = order([0, 2, 0], false);
    /// Extrinsic `yxy` (fixed axes): `R = Ry(c) · Rx(b) · Ry(a)`.
    pub const yxy: EulerOrder = order([1, 0, 1], false);
    /// Extrinsic `yzy` (fixed axes): `R = Ry(c) · Rz(b) · Ry(a)`.
    pub const yzy: EulerOrder = order([1, 2, 1], false);
    /// Extrinsic `zxz` (fixed axes): `R = Rz(c) · Rx(b) · Rz(a)`.
    pub const zxz: EulerOrder = order([2, 0, 2], false);
    /// Extrinsic `zyz` (fixed axes): `R = Rz(c) · Ry(b) · Rz(a)`.
    pub const zyz: EulerOrder = order([2, 1, 2], false);
}

impl EulerOrder {
    /// All 24 orders: the 6 Tait–Bryan and 6 proper-Euler sequences, intrinsic then extrinsic.
    pub const ALL: [EulerOrder; 24] = [
        EulerOrder::XYZ,
        EulerOrder::XZY,
        EulerOrder::YXZ,
        EulerOrder::YZX,
        EulerOrder::ZXY,
        EulerOrder::ZYX,
        EulerOrder::XYX,
        EulerOrder::XZX,
        EulerOrder::YXY,
        EulerOrder::YZY,
        EulerOrder::ZXZ,
        EulerOrder::ZYZ,
        EulerOrder::xyz,
        EulerOrder::xzy,
        EulerOrder::yxz,
        EulerOrder::yzx,
        EulerOrder::zxy,
        EulerOrder::zyx,
        EulerOrder::xyx,
        EulerOrder::xzx,
        EulerOrder::yxy,
        EulerOrder::yzy,
        EulerOrder::zxz,
        EulerOrder::zyz,
    ];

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
    fn named_constants_are_their_names() {
        let named = [
            (EulerOrder::XYZ, "XYZ"),
            (EulerOrder::ZYX, "ZYX"),
            (EulerOrder::ZXZ, "ZXZ"),
            (EulerOrder::xyz, "xyz"),
            (EulerOrder::zyx, "zyx"),
            (EulerOrder::yzy, "yzy"),
        ];
        for (order, name) in named {
            assert_eq!(order.name(), name);
        }
        // ALL lists the sequences XYZ XZY YXZ YZX ZXY ZYX XYX XZX YXY YZY ZXZ ZYZ, intrinsic
        // then extrinsic.
        for (i, o) in EulerOrder::ALL.iter().enumerate() {
            assert_eq!(o.intrinsic, i < 12);
            assert_eq!(
                o.name().to_ascii_uppercase(),
                EulerOrder::ALL[i % 12].name()
            );
        }
    }

    #[test]
    fn parse_rejects_bad_names() {
        for bad in ["", "XY", "XYZX", "XXY", "XyZ", "abc", "XYY", "ZYZ "] {
            assert_eq!(EulerOrder::parse(bad), None, "{bad:?}");
        }
        assert_eq!(EulerOrder::parse("ZYX"), Some(EulerOrder::ZYX));
        assert_eq!(EulerOrder::parse("zxz"), Some(EulerOrder::zxz));
    }

    #[test]
    fn serde_uses_the_name() {
        let o = EulerOrder::ZYX;
        assert_eq!(serde_json::to_string(&o).unwrap(), "\"ZYX\"");
        let back: EulerOrder = serde_json::from_str("\"zyx\"").unwrap();
        assert_eq!(back, EulerOrder::zyx);
        assert!(serde_json::from_str::<EulerOrder>("\"ZZX\"").is_err());
    }

    #[test]
    fn reversed_swaps_kind_and_letters() {
        assert_eq!(EulerOrder::XYZ.reversed(), EulerOrder::zyx);
        assert_eq!(EulerOrder::zxz.reversed(), EulerOrder::ZXZ);
    }
}
