//! A path on the ground: a polyline with arc length, projection and look-ahead.

use serde::{Deserialize, Serialize};

/// How many segments past the last one that came nearer [`Path::project_near`] looks on.
pub const LOCAL_SEARCH_SLACK: usize = 3;

/// Beyond this distance from the path, m, [`Path::project_near`] searches the whole path.
pub const LOCAL_SEARCH_RADIUS_M: f64 = 5.0;

/// A path through world (x, y) points, m, in driving order. Serialized as its points.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "PathPoints", into = "PathPoints")]
pub struct Path {
    points: Vec<(f64, f64)>,
    /// Arc length at each point, m.
    station_m: Vec<f64>,
    /// Per segment: its direction vector (m) and the inverse of its squared length (1/m^2),
    /// so a projection onto it costs no division.
    segments: Vec<Segment>,
}

/// A segment's direction `(dx, dy)` and `1 / (dx^2 + dy^2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Segment {
    dx: f64,
    dy: f64,
    inv_len2: f64,
}

/// What a [`Path`] is stored as.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct PathPoints {
    points: Vec<(f64, f64)>,
}

impl From<PathPoints> for Path {
    fn from(p: PathPoints) -> Self {
        Path::new(p.points)
    }
}

impl From<Path> for PathPoints {
    fn from(p: Path) -> Self {
        PathPoints { points: p.points }
    }
}

/// Where a point lies relative to a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Arc length of the nearest point of the path, m.
    pub station_m: f64,
    /// Signed distance from the path, m (positive: left of the path's direction).
    pub lateral_m: f64,
    /// Index of the segment the nearest point lies on.
    pub segment: usize,
}

impl Path {
    /// A path through `points` (at least two, consecutive points distinct).
    pub fn new(points: Vec<(f64, f64)>) -> Self {
        assert!(points.len() >= 2, "a path needs two points");
        let mut station_m = Vec::with_capacity(points.len());
        let mut s = 0.0;
        station_m.push(0.0);
        for w in points.windows(2) {
            s += (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
            station_m.push(s);
        }
        let segments = points
            .windows(2)
            .map(|w| {
                let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
                Segment {
                    dx,
                    dy,
                    inv_len2: 1.0 / (dx * dx + dy * dy),
                }
            })
            .collect();
        Self {
            points,
            station_m,
            segments,
        }
    }

    /// A path sampling `y = f(x)` from `x0` to `x1` every `step_m`.
    pub fn from_function(x0: f64, x1: f64, step_m: f64, f: impl Fn(f64) -> f64) -> Self {
        let n = ((x1 - x0) / step_m).ceil().max(1.0) as usize;
        Self::new(
            (0..=n)
                .map(|i| {
                    let x = x0 + (x1 - x0) * i as f64 / n as f64;
                    (x, f(x))
                })
                .collect(),
        )
    }

    /// The points, m.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// Total length, m.
    pub fn length_m(&self) -> f64 {
        *self.station_m.last().expect("two points")
    }

    /// Nearest point of the path to (x, y), searching all segments (the first of equally
    /// near segments).
    pub fn project(&self, x: f64, y: f64) -> Projection {
        let mut best = (f64::INFINITY, 0, 0.0);
        for i in 0..self.points.len() - 1 {
            let (d2, t) = self.segment_distance2(i, x, y);
            if d2 < best.0 {
                best = (d2, i, t);
            }
        }
        self.projection(best.1, best.2, best.0, x, y)
    }

    /// Nearest point of the path to (x, y), searching outward from segment `hint` (the
    /// segment of the last projection): in O(1) per call while the point moves along the
    /// path. Each direction is walked while the distance falls and [`LOCAL_SEARCH_SLACK`]
    /// segments beyond; when the nearest point found so far is farther than
    /// [`LOCAL_SEARCH_RADIUS_M`] from (x, y) (the point jumped, or the hint is stale) the whole
    /// path is searched, as [`Path::project`] does. Near a path that does not come back
    /// within that radius of itself, the result is [`Path::project`]'s.
    pub fn project_near(&self, x: f64, y: f64, hint: usize) -> Projection {
        let n = self.points.len() - 1;
        let start = hint.min(n - 1);
        let (d2, t) = self.segment_distance2(start, x, y);
        let mut best = (d2, start, t);
        // Forward, then backward; ties keep the lower index, as the global search does.
        let mut misses = 0;
        let mut i = start + 1;
        while i < n && misses <= LOCAL_SEARCH_SLACK {
            let (d2, t) = self.segment_distance2(i, x, y);
            if d2 < best.0 {
                best = (d2, i, t);
                misses = 0;
            } else {
                misses += 1;
            }
            i += 1;
        }
        misses = 0;
        let mut i = start;
        while i > 0 && misses <= LOCAL_SEARCH_SLACK {
            i -= 1;
            let (d2, t) = self.segment_distance2(i, x, y);
            if d2 <= best.0 {
                best = (d2, i, t);
                misses = 0;
            } else {
                misses += 1;
            }
        }
        if best.0 > LOCAL_SEARCH_RADIUS_M * LOCAL_SEARCH_RADIUS_M {
            return self.project(x, y);
        }
        self.projection(best.1, best.2, best.0, x, y)
    }

    /// Squared distance from (x, y) to segment i, and where along it (0..1) the nearest
    /// point is.
    #[inline]
    fn segment_distance2(&self, i: usize, x: f64, y: f64) -> (f64, f64) {
        let (ax, ay) = self.points[i];
        let Segment { dx, dy, inv_len2 } = self.segments[i];
        let t = (((x - ax) * dx + (y - ay) * dy) * inv_len2).clamp(0.0, 1.0);
        let (px, py) = (ax + t * dx, ay + t * dy);
        ((x - px).powi(2) + (y - py).powi(2), t)
    }

    fn projection(&self, i: usize, t: f64, d2: f64, x: f64, y: f64) -> Projection {
        let (ax, ay) = self.points[i];
        let (bx, by) = self.points[i + 1];
        let (dx, dy) = (bx - ax, by - ay);
        let len2 = dx * dx + dy * dy;
        let cross = dx * (y - ay) - dy * (x - ax);
        Projection {
            station_m: self.station_m[i] + t * len2.sqrt(),
            lateral_m: d2.sqrt() * cross.signum(),
            segment: i,
        }
    }

    /// The point at arc length `station_m` (clamped to the path; beyond the end the last
    /// segment is extended), m.
    pub fn point_at(&self, station_m: f64) -> (f64, f64) {
        let n = self.points.len();
        let i = match self
            .station_m
            .binary_search_by(|s| s.partial_cmp(&station_m).expect("finite stations"))
        {
            Ok(i) => i.min(n - 2),
            Err(i) => i.clamp(1, n - 1) - 1,
        };
        let (a, b) = (self.points[i], self.points[i + 1]);
        let len = self.station_m[i + 1] - self.station_m[i];
        let t = (station_m - self.station_m[i]) / len;
        let t = if station_m < 0.0 { t } else { t.max(0.0) };
        (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
    }

    /// Heading of the path at arc length `station_m`, rad.
    pub fn heading_at(&self, station_m: f64) -> f64 {
        let (a, b) = (
            self.point_at(station_m - 0.5),
            self.point_at(station_m + 0.5),
        );
        (b.1 - a.1).atan2(b.0 - a.0)
    }

    /// The same path mirrored about the x axis (y -> -y).
    pub fn mirrored(&self) -> Self {
        Self::new(self.points.iter().map(|&(x, y)| (x, -y)).collect())
    }
}

/// A remembered projection segment for [`Path::project_near`] that can be updated through a
/// shared reference (a maneuver's `check_end` has `&self`): an atomic, so the owner stays
/// `Sync`. Shared between concurrent runs it stays correct, only slower (a stale hint costs
/// one whole-path search).
#[derive(Debug, Default)]
pub struct PathHint(std::sync::atomic::AtomicUsize);

impl Clone for PathHint {
    fn clone(&self) -> Self {
        Self(std::sync::atomic::AtomicUsize::new(
            self.0.load(std::sync::atomic::Ordering::Relaxed),
        ))
    }
}

impl PathHint {
    /// [`Path::project_near`] from the remembered segment, remembering the new one.
    pub fn project(&self, path: &Path, x: f64, y: f64) -> Projection {
        use std::sync::atomic::Ordering::Relaxed;
        let q = path.project_near(x, y, self.0.load(Relaxed));
        self.0.store(q.segment, Relaxed);
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator in [0, 1).
    fn uniform(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn the_local_search_finds_what_the_global_one_finds() {
        // A double-lane-change-like path sampled every 0.25 m, and three quarters of a 100 m
        // circle (1 m chords), walked by a point wandering within 4 m of them, with the hint
        // carried along as a caller does, and from stale hints. (A whole lap comes back
        // within the search radius of its start, where the two may differ.)
        let lane = Path::from_function(-20.0, 160.0, 0.25, |x| {
            3.5 * (1.0 / (1.0 + (-(x - 30.0) / 4.0).exp())
                - 1.0 / (1.0 + (-(x - 90.0) / 4.0).exp()))
        });
        let circle = Path::new(
            (0..471)
                .map(|k| {
                    let a = k as f64 * 0.01;
                    (100.0 * a.sin(), 100.0 * (1.0 - a.cos()))
                })
                .collect(),
        );
        let mut rng = 7u64;
        for path in [&lane, &circle] {
            let mut hint = 0;
            let steps = 4000;
            for k in 0..steps {
                let s = path.length_m() * k as f64 / steps as f64;
                let (px, py) = path.point_at(s);
                let h = path.heading_at(s);
                let off = 4.0 * (2.0 * uniform(&mut rng) - 1.0);
                let (x, y) = (px - off * h.sin(), py + off * h.cos());
                let near = path.project_near(x, y, hint);
                assert_eq!(near, path.project(x, y), "at {s} m, offset {off} m");
                hint = near.segment;
                let stale = (uniform(&mut rng) * path.points().len() as f64) as usize;
                assert_eq!(path.project_near(x, y, stale), path.project(x, y));
            }
        }
    }

    #[test]
    fn projection_and_lookup() {
        let p = Path::new(vec![(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)]);
        assert_eq!(p.length_m(), 20.0);
        let q = p.project(4.0, 1.5);
        assert!((q.station_m - 4.0).abs() < 1e-12 && (q.lateral_m - 1.5).abs() < 1e-12);
        let q = p.project(11.0, 5.0);
        assert!((q.station_m - 15.0).abs() < 1e-12 && (q.lateral_m + 1.0).abs() < 1e-12);
        assert_eq!(p.point_at(15.0), (10.0, 5.0));
        assert_eq!(p.point_at(25.0), (10.0, 15.0));
        assert!((p.heading_at(15.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}
