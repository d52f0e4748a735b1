//! The road under the car: friction per position (uniform, split-mu, patches) and grade.

use serde::{Deserialize, Serialize};

/// A rectangle of the ground (world x, y) with its own friction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionPatch {
    /// Start of the patch along world x, m.
    pub x_min_m: f64,
    /// End of the patch along world x, m.
    pub x_max_m: f64,
    /// Right edge of the patch along world y, m.
    #[serde(default = "neg_inf")]
    pub y_min_m: f64,
    /// Left edge of the patch along world y, m.
    #[serde(default = "pos_inf")]
    pub y_max_m: f64,
    /// Road friction multiplier on the patch, dimensionless (1.0 = the tire file's road).
    pub mu: f64,
}

fn neg_inf() -> f64 {
    f64::NEG_INFINITY
}

fn pos_inf() -> f64 {
    f64::INFINITY
}

/// How friction varies over the ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Friction {
    /// The same friction everywhere.
    Uniform {
        /// Road friction multiplier, dimensionless.
        mu: f64,
    },
    /// One friction left of a line of constant world y, another right of it.
    SplitMu {
        /// Friction where y > `split_y_m`.
        mu_left: f64,
        /// Friction where y <= `split_y_m`.
        mu_right: f64,
        /// World y of the dividing line, m.
        #[serde(default)]
        split_y_m: f64,
    },
    /// A base friction with rectangular patches of other friction (the last patch that
    /// contains a point wins).
    Patches {
        /// Friction outside every patch.
        base_mu: f64,
        /// The patches.
        patches: Vec<FrictionPatch>,
    },
}

/// The road: friction field and grade.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Road {
    /// Friction over the ground.
    pub friction: Friction,
    /// Road grade along world x, rad (positive uphill when driving towards +x).
    #[serde(default)]
    pub grade_rad: f64,
}

impl Default for Road {
    fn default() -> Self {
        Self::uniform(1.0)
    }
}

impl Road {
    /// A flat road with one friction everywhere.
    pub fn uniform(mu: f64) -> Self {
        Self {
            friction: Friction::Uniform { mu },
            grade_rad: 0.0,
        }
    }

    /// A flat split-mu road divided along y = 0.
    pub fn split_mu(mu_left: f64, mu_right: f64) -> Self {
        Self {
            friction: Friction::SplitMu {
                mu_left,
                mu_right,
                split_y_m: 0.0,
            },
            grade_rad: 0.0,
        }
    }

    /// Road friction multiplier at world position (x, y), dimensionless.
    #[inline]
    pub fn mu_at(&self, x_m: f64, y_m: f64) -> f64 {
        match &self.friction {
            Friction::Uniform { mu } => *mu,
            Friction::SplitMu {
                mu_left,
                mu_right,
                split_y_m,
            } => {
                if y_m > *split_y_m {
                    *mu_left
                } else {
                    *mu_right
                }
            }
            Friction::Patches { base_mu, patches } => patches
                .iter()
                .rev()
                .find(|p| {
                    x_m >= p.x_min_m && x_m <= p.x_max_m && y_m >= p.y_min_m && y_m <= p.y_max_m
                })
                .map_or(*base_mu, |p| p.mu),
        }
    }

    /// The same road mirrored about y = 0 (for left/right versions of a maneuver).
    pub fn mirrored(&self) -> Self {
        let friction = match &self.friction {
            Friction::Uniform { mu } => Friction::Uniform { mu: *mu },
            Friction::SplitMu {
                mu_left,
                mu_right,
                split_y_m,
            } => Friction::SplitMu {
                mu_left: *mu_right,
                mu_right: *mu_left,
                split_y_m: -*split_y_m,
            },
            Friction::Patches { base_mu, patches } => Friction::Patches {
                base_mu: *base_mu,
                patches: patches
                    .iter()
                    .map(|p| FrictionPatch {
                        y_min_m: -p.y_max_m,
                        y_max_m: -p.y_min_m,
                        ..p.clone()
                    })
                    .collect(),
            },
        };
        Self {
            friction,
            grade_rad: self.grade_rad,
        }
    }
}
