//! Typed handles for the parts of the dual arm, like a physics engine's body
//! handles: [`LinkIndex`] is link (or joint) 1, 2 or 3 of one arm, counted
//! from the base; [`LinkId`] is a link of either arm; [`Links`] holds one
//! value per link of both arms, indexed by [`LinkId`].
//!
//! Arrays of one value per arm (`[T; 2]`) are indexed by [`ArmSide`], and an
//! arm's arrays and vectors of one value per link (`[T; 3]`, `Vector3`) by
//! [`LinkIndex`], so that no code outside this module works a position out of
//! numbers. Inside, a link counts from 0; the numbers people read (1–3, and
//! the `l1`…`r3` of the trace) come from [`LinkIndex::number`],
//! [`LinkId::label`] and `Display`, where text is written.

use std::ops::{Index, IndexMut};

use nalgebra::{Scalar, Vector3};

use super::ArmSide;

/// Link (or the joint that drives it) 1, 2 or 3 of one arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LinkIndex(u8);

impl LinkIndex {
    /// Link 1, on the base.
    pub const FIRST: LinkIndex = LinkIndex(0);
    /// Link 2.
    pub const SECOND: LinkIndex = LinkIndex(1);
    /// Link 3, which carries the fingertip pad.
    pub const LAST: LinkIndex = LinkIndex(2);
    /// From the base out.
    pub const ALL: [LinkIndex; 3] = [LinkIndex::FIRST, LinkIndex::SECOND, LinkIndex::LAST];

    /// Link `number` as people count (1–3).
    pub fn from_number(number: usize) -> Option<LinkIndex> {
        LinkIndex::ALL.into_iter().find(|l| l.number() == number)
    }

    /// 1, 2 or 3: the number people read.
    pub fn number(self) -> usize {
        self.position() + 1
    }

    /// Where the link is in an arm's slices (0–2), for the code that stores
    /// per-link values in a slice of its own.
    #[inline]
    pub fn position(self) -> usize {
        usize::from(self.0)
    }

    /// The two ends of the link among an arm's joints and tip (joint 1,
    /// joint 2, joint 3, tip): the joint that drives it and the next point
    /// out.
    pub fn ends<T: Copy>(self, points: &[T; 4]) -> (T, T) {
        let i = self.position();
        (points[i], points[i + 1])
    }
}

impl std::fmt::Display for LinkIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.number())
    }
}

/// A link of the dual arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LinkId {
    pub arm: ArmSide,
    pub index: LinkIndex,
}

impl LinkId {
    /// Left 1–3, then right 1–3: the order of every table, trace and list.
    pub const ALL: [LinkId; 6] = [
        LinkId::new(ArmSide::Left, LinkIndex::FIRST),
        LinkId::new(ArmSide::Left, LinkIndex::SECOND),
        LinkId::new(ArmSide::Left, LinkIndex::LAST),
        LinkId::new(ArmSide::Right, LinkIndex::FIRST),
        LinkId::new(ArmSide::Right, LinkIndex::SECOND),
        LinkId::new(ArmSide::Right, LinkIndex::LAST),
    ];

    pub const fn new(arm: ArmSide, index: LinkIndex) -> LinkId {
        LinkId { arm, index }
    }

    /// `l1`, …, `r3`: the link's name in trace columns.
    pub fn label(self) -> &'static str {
        match (self.arm, self.index.0) {
            (ArmSide::Left, 0) => "l1",
            (ArmSide::Left, 1) => "l2",
            (ArmSide::Left, _) => "l3",
            (ArmSide::Right, 0) => "r1",
            (ArmSide::Right, 1) => "r2",
            (ArmSide::Right, _) => "r3",
        }
    }
}

/// `left link 1`, …
impl std::fmt::Display for LinkId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} link {}", self.arm, self.index)
    }
}

/// One value per link of both arms, indexed by [`LinkId`] and iterated in
/// the order of [`LinkId::ALL`]. Serialized as a list of six.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Links<T>([[T; 3]; 2]);

impl<T> Links<T> {
    /// The value `f` gives each link, in the order of [`LinkId::ALL`].
    // Written out: the tables are made every tick, and nested array maps
    // are not always inlined.
    #[inline]
    pub fn from_fn(mut f: impl FnMut(LinkId) -> T) -> Links<T> {
        let [l1, l2, l3, r1, r2, r3] = LinkId::ALL;
        Links([[f(l1), f(l2), f(l3)], [f(r1), f(r2), f(r3)]])
    }

    /// The table of each arm's values, link 1 to 3.
    pub fn from_arms(arms: [[T; 3]; 2]) -> Links<T> {
        Links(arms)
    }

    /// One arm's values, link 1 to 3.
    pub fn arm(&self, arm: ArmSide) -> &[T; 3] {
        &self.0[arm]
    }

    pub fn arm_mut(&mut self, arm: ArmSide) -> &mut [T; 3] {
        &mut self.0[arm]
    }

    /// Each link with its value, in the order of [`LinkId::ALL`].
    pub fn iter(&self) -> impl Iterator<Item = (LinkId, &T)> {
        LinkId::ALL.into_iter().map(move |l| (l, &self[l]))
    }

    /// The values, in the order of [`LinkId::ALL`].
    pub fn values(&self) -> impl Iterator<Item = &T> {
        self.into_iter()
    }

    pub fn values_mut(&mut self) -> impl Iterator<Item = &mut T> {
        self.0.iter_mut().flatten()
    }

    #[inline]
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> Links<U> {
        let [[l1, l2, l3], [r1, r2, r3]] = self.0;
        Links([[f(l1), f(l2), f(l3)], [f(r1), f(r2), f(r3)]])
    }
}

impl<T: Copy> Links<T> {
    /// `value` on every link.
    pub fn splat(value: T) -> Links<T> {
        Links([[value; 3]; 2])
    }
}

impl<'a, T> IntoIterator for &'a Links<T> {
    type Item = &'a T;
    type IntoIter = std::iter::Flatten<std::slice::Iter<'a, [T; 3]>>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter().flatten()
    }
}

impl<T> Index<LinkId> for Links<T> {
    type Output = T;
    #[inline]
    fn index(&self, l: LinkId) -> &T {
        &self.0[l.arm][l.index]
    }
}

impl<T> IndexMut<LinkId> for Links<T> {
    #[inline]
    fn index_mut(&mut self, l: LinkId) -> &mut T {
        &mut self.0[l.arm][l.index]
    }
}

impl<T: serde::Serialize> serde::Serialize for Links<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.values())
    }
}

/// Six values, as [`Links`] serializes them.
impl<T: schemars::JsonSchema> schemars::JsonSchema for Links<T> {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        format!("Links_of_{}", T::schema_name()).into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        <[T; 6]>::json_schema(generator)
    }
}

impl ArmSide {
    /// Where the arm is in a per-arm array: its discriminant (0 left, 1
    /// right), so that indexing is a plain offset.
    #[inline]
    fn position(self) -> usize {
        self as usize
    }
}

impl<T> Index<ArmSide> for [T; 2] {
    type Output = T;
    #[inline]
    fn index(&self, side: ArmSide) -> &T {
        &self[side.position()]
    }
}

impl<T> IndexMut<ArmSide> for [T; 2] {
    #[inline]
    fn index_mut(&mut self, side: ArmSide) -> &mut T {
        &mut self[side.position()]
    }
}

impl<T> Index<LinkIndex> for [T; 3] {
    type Output = T;
    #[inline]
    fn index(&self, l: LinkIndex) -> &T {
        &self[l.position()]
    }
}

impl<T> IndexMut<LinkIndex> for [T; 3] {
    #[inline]
    fn index_mut(&mut self, l: LinkIndex) -> &mut T {
        &mut self[l.position()]
    }
}

impl<T: Scalar> Index<LinkIndex> for Vector3<T> {
    type Output = T;
    #[inline]
    fn index(&self, l: LinkIndex) -> &T {
        &self[l.position()]
    }
}

impl<T: Scalar> IndexMut<LinkIndex> for Vector3<T> {
    #[inline]
    fn index_mut(&mut self, l: LinkIndex) -> &mut T {
        &mut self[l.position()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_are_in_one_order_and_numbered_from_one() {
        let t = Links::from_fn(|l| (l.arm, l.index.number()));
        let flat: Vec<_> = t.values().copied().collect();
        assert_eq!(
            flat,
            [
                (ArmSide::Left, 1),
                (ArmSide::Left, 2),
                (ArmSide::Left, 3),
                (ArmSide::Right, 1),
                (ArmSide::Right, 2),
                (ArmSide::Right, 3),
            ]
        );
        for (l, v) in t.iter() {
            assert_eq!(*v, (l.arm, l.index.number()));
            assert_eq!(t[l], *v);
        }
        let labels: Vec<_> = LinkId::ALL.iter().map(|l| l.label()).collect();
        assert_eq!(labels, ["l1", "l2", "l3", "r1", "r2", "r3"]);
        assert_eq!(LinkId::ALL[4].to_string(), "right link 2");
        assert_eq!(LinkIndex::from_number(3), Some(LinkIndex::LAST));
        assert_eq!(LinkIndex::from_number(0), None);
        assert_eq!(LinkIndex::from_number(4), None);
        assert_eq!(
            serde_json::to_string(&Links::from_fn(|l| l.index.number())).unwrap(),
            "[1,2,3,1,2,3]"
        );
        let v = Vector3::new(1.0, 2.0, 3.0);
        assert_eq!(v[LinkIndex::SECOND], 2.0);
        assert_eq!([4, 5][ArmSide::Right], 5);
        assert_eq!(LinkIndex::LAST.ends(&[0, 1, 2, 3]), (2, 3));
    }
}
