//! Euler axis orders: which three axes, in which sequence, about rotating or fixed axes.

use std::fmt;

/// An Euler axis order, named like scipy (and closed like glam's `EulerRot`): upper case `ZYX` is
/// intrinsic (rotating axes), lower case `zyx` is extrinsic (fixed axes). Angles are always
/// listed in letter order. The 24 values are the 6 Tait–Bryan and 6 proper-Euler sequences, each
/// intrinsic and extrinsic.
///
/// Intrinsic `ZYX` with angles (a, b, c) is `R = Rz(a) · Ry(b) · Rx(c)`; extrinsic `zyx`
/// rotates about fixed z by a, then fixed y by b, then fixed x by c: `R = Rx(c) · Ry(b) · Rz(a)`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "String", into = "String")]
#[allow(non_camel_case_types)] // the extrinsic orders are lower case, as scipy spells them
pub enum EulerOrder {
    /// Intrinsic `XYZ` (rotating axes): `R = Rx(a) · Ry(b) · Rz(c)`.
    XYZ,
    /// Intrinsic `XZY` (rotating axes): `R = Rx(a) · Rz(b) · Ry(c)`.
    XZY,
    /// Intrinsic `YXZ` (rotating axes): `R = Ry(a) · Rx(b) · Rz(c)`.
    YXZ,
    /// Intrinsic `YZX` (rotating axes): `R = Ry(a) · Rz(b) · Rx(c)`.
    YZX,
    /// Intrinsic `ZXY` (rotating axes): `R = Rz(a) · Rx(b) · Ry(c)`.
    ZXY,
    /// Intrinsic `ZYX` (rotating axes): `R = Rz(a) · Ry(b) · Rx(c)`.
    ZYX,
    /// Intrinsic `XYX` (rotating axes): `R = Rx(a) · Ry(b) · Rx(c)`.
    XYX,
    /// Intrinsic `XZX` (rotating axes): `R = Rx(a) · Rz(b) · Rx(c)`.
    XZX,
    /// Intrinsic `YXY` (rotating axes): `R = Ry(a) · Rx(b) · Ry(c)`.
    YXY,
    /// Intrinsic `YZY` (rotating axes): `R = Ry(a) · Rz(b) · Ry(c)`.
    YZY,
    /// Intrinsic `ZXZ` (rotating axes): `R = Rz(a) · Rx(b) · Rz(c)`.
    ZXZ,
    /// Intrinsic `ZYZ` (rotating axes): `R = Rz(a) · Ry(b) · Rz(c)`.
    ZYZ,
    /// Extrinsic `xyz` (fixed axes): `R = Rz(c) · Ry(b) · Rx(a)`.
    xyz,
    /// Extrinsic `xzy` (fixed axes): `R = Ry(c) · Rz(b) · Rx(a)`.
    xzy,
    /// Extrinsic `yxz` (fixed axes): `R = Rz(c) · Rx(b) · Ry(a)`.
    yxz,
    /// Extrinsic `yzx` (fixed axes): `R = Rx(c) · Rz(b) · Ry(a)`.
    yzx,
    /// Extrinsic `zxy` (fixed axes): `R = Ry(c) · Rx(b) · Rz(a)`.
    zxy,
    /// Extrinsic `zyx` (fixed axes): `R = Rx(c) · Ry(b) · Rz(a)`.
    zyx,
    /// Extrinsic `xyx` (fixed axes): `R = Rx(c) · Ry(b) · Rx(a)`.
    xyx,
    /// Extrinsic `xzx` (fixed axes): `R = Rx(c) · Rz(b) · Rx(a)`.
    xzx,
    /// Extrinsic `yxy` (fixed axes): `R = Ry(c) · Rx(b) · Ry(a)`.
    yxy,
    /// Extrinsic `yzy` (fixed axes): `R = Ry(c) · Rz(b) · Ry(a)`.
    yzy,
    /// Extrinsic `zxz` (fixed axes): `R = Rz(c) · Rx(b) · Rz(a)`.
    zxz,
    /// Extrinsic `zyz` (fixed axes): `R = Rz(c) · Ry(b) · Rz(a)`.
    zyz,
}

const LETTERS: [char; 3] = ['x', 'y', 'z'];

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

    /// The three axes in letter order (0 = x, 1 = y, 2 = z); neighbours differ, and the first
    /// may equal the last (proper Euler angles).
    #[must_use]
    pub const fn axes(self) -> [usize; 3] {
        match self {
            EulerOrder::XYZ | EulerOrder::xyz => [0, 1, 2],
            EulerOrder::XZY | EulerOrder::xzy => [0, 2, 1],
            EulerOrder::YXZ | EulerOrder::yxz => [1, 0, 2],
            EulerOrder::YZX | EulerOrder::yzx => [1, 2, 0],
            EulerOrder::ZXY | EulerOrder::zxy => [2, 0, 1],
            EulerOrder::ZYX | EulerOrder::zyx => [2, 1, 0],
            EulerOrder::XYX | EulerOrder::xyx => [0, 1, 0],
            EulerOrder::XZX | EulerOrder::xzx => [0, 2, 0],
            EulerOrder::YXY | EulerOrder::yxy => [1, 0, 1],
            EulerOrder::YZY | EulerOrder::yzy => [1, 2, 1],
            EulerOrder::ZXZ | EulerOrder::zxz => [2, 0, 2],
            EulerOrder::ZYZ | EulerOrder::zyz => [2, 1, 2],
        }
    }

    /// True for rotating (intrinsic) axes, false for fixed (extrinsic) axes.
    #[must_use]
    pub const fn is_intrinsic(self) -> bool {
        matches!(
            self,
            EulerOrder::XYZ
                | EulerOrder::XZY
                | EulerOrder::YXZ
                | EulerOrder::YZX
                | EulerOrder::ZXY
                | EulerOrder::ZYX
                | EulerOrder::XYX
                | EulerOrder::XZX
                | EulerOrder::YXY
                | EulerOrder::YZY
                | EulerOrder::ZXZ
                | EulerOrder::ZYZ
        )
    }

    /// The order with these `axes` (0 = x, 1 = y, 2 = z) about rotating (`intrinsic`) or fixed
    /// axes; `None` when an axis is out of range or two neighbours are equal.
    #[must_use]
    pub fn from_axes(axes: [usize; 3], intrinsic: bool) -> Option<EulerOrder> {
        EulerOrder::ALL
            .into_iter()
            .find(|o| o.axes() == axes && o.is_intrinsic() == intrinsic)
    }

    /// Parses `"XYZ"`, `"zxz"`, ...: three letters of one case from `xyz`, neighbours different.
    #[must_use]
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
        EulerOrder::from_axes(axes, upper)
    }

    /// Whether the first axis equals the last (proper Euler angles such as ZXZ).
    #[must_use]
    pub fn is_proper(self) -> bool {
        let [a, _, c] = self.axes();
        a == c
    }

    /// The name, `"ZYX"` for intrinsic and `"zyx"` for extrinsic orders.
    #[must_use]
    pub fn name(self) -> String {
        self.axes()
            .iter()
            .map(|&a| {
                let letter = LETTERS[a];
                if self.is_intrinsic() {
                    letter.to_ascii_uppercase()
                } else {
                    letter
                }
            })
            .collect()
    }

    /// The same rotation sequence about the other kind of axes with reversed letters: intrinsic
    /// `"XYZ"` (a, b, c) equals extrinsic `"zyx"` (c, b, a).
    #[must_use]
    pub fn reversed(self) -> EulerOrder {
        let [a, b, c] = self.axes();
        EulerOrder::from_axes([c, b, a], !self.is_intrinsic())
            .expect("a valid order reversed is a valid order")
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
            let [a, b, c] = o.axes();
            assert!(a < 3 && b < 3 && c < 3 && a != b && b != c, "{o}");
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
            assert_eq!(o.is_intrinsic(), i < 12);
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
