//! A path on the ground: a polyline with arc length, projection and look-ahead.

use serde::{Deserialize, Serialize};

/// A path through world (x, y) points, m, in driving order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Path {
    points: Vec<(f64, f64)>,
    /// Arc length at each point, m.
    station_m: Vec<f64>,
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
        Self { points, station_m }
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

    /// Nearest point of the path to (x, y), searching all segments.
    pub fn project(&self, x: f64, y: f64) -> Projection {
        let mut best = Projection {
            station_m: 0.0,
            lateral_m: f64::INFINITY,
            segment: 0,
        };
        let mut best_d2 = f64::INFINITY;
        for (i, w) in self.points.windows(2).enumerate() {
            let (ax, ay) = w[0];
            let (dx, dy) = (w[1].0 - ax, w[1].1 - ay);
            let len2 = dx * dx + dy * dy;
            let t = (((x - ax) * dx + (y - ay) * dy) / len2).clamp(0.0, 1.0);
            let (px, py) = (ax + t * dx, ay + t * dy);
            let d2 = (x - px).powi(2) + (y - py).powi(2);
            if d2 < best_d2 {
                best_d2 = d2;
                let cross = dx * (y - ay) - dy * (x - ax);
                best = Projection {
                    station_m: self.station_m[i] + t * len2.sqrt(),
                    lateral_m: best_d2.sqrt() * cross.signum(),
                    segment: i,
                };
            }
        }
        best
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

#[cfg(test)]
mod tests {
    use super::*;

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
