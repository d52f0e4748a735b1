//! The four wheel corners and their order in every per-wheel array.

use serde::{Deserialize, Serialize};

/// Index of the front-left wheel in per-wheel arrays.
pub const FL: usize = 0;
/// Index of the front-right wheel.
pub const FR: usize = 1;
/// Index of the rear-left wheel.
pub const RL: usize = 2;
/// Index of the rear-right wheel.
pub const RR: usize = 3;

/// A wheel corner. Per-wheel arrays are ordered FL, FR, RL, RR.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Corner {
    /// Front left.
    FrontLeft,
    /// Front right.
    FrontRight,
    /// Rear left.
    RearLeft,
    /// Rear right.
    RearRight,
}

impl Corner {
    /// All corners in array order.
    pub const ALL: [Corner; 4] = [
        Corner::FrontLeft,
        Corner::FrontRight,
        Corner::RearLeft,
        Corner::RearRight,
    ];

    /// Index into per-wheel arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// True for the two front wheels.
    pub fn is_front(self) -> bool {
        matches!(self, Corner::FrontLeft | Corner::FrontRight)
    }

    /// True for the two left wheels.
    pub fn is_left(self) -> bool {
        matches!(self, Corner::FrontLeft | Corner::RearLeft)
    }

    /// The corner on the other side (left <-> right).
    pub fn mirrored(self) -> Self {
        match self {
            Corner::FrontLeft => Corner::FrontRight,
            Corner::FrontRight => Corner::FrontLeft,
            Corner::RearLeft => Corner::RearRight,
            Corner::RearRight => Corner::RearLeft,
        }
    }

    /// Short name (fl, fr, rl, rr) for channel names.
    pub fn short_name(self) -> &'static str {
        match self {
            Corner::FrontLeft => "fl",
            Corner::FrontRight => "fr",
            Corner::RearLeft => "rl",
            Corner::RearRight => "rr",
        }
    }
}

/// Swap left and right entries of a per-wheel array.
pub fn mirror_wheels<T: Copy>(a: [T; 4]) -> [T; 4] {
    [a[FR], a[FL], a[RR], a[RL]]
}
