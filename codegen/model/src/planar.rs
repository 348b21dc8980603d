//! Plane geometry in the x–z plane (counterclockwise angles, see docs/conventions.md).

use nalgebra::Vector2;

pub type Point = Vector2<f64>;

pub fn point(p: [f64; 2]) -> Point {
    Point::new(p[0], p[1])
}

/// `v` turned counterclockwise by `angle`.
pub fn rotate(angle: f64, v: &Point) -> Point {
    let (s, c) = angle.sin_cos();
    Point::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// `v` turned a quarter turn counterclockwise: d/dα of R(α)v is perp(R(α)v).
pub fn perp(v: &Point) -> Point {
    Point::new(-v.y, v.x)
}

/// The direction of `v`, rad.
pub fn angle(v: &Point) -> f64 {
    v.y.atan2(v.x)
}

/// The z component of a × b: > 0 when b lies counterclockwise of a.
pub fn cross(a: &Point, b: &Point) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The intersection of the circles (c1, r1) and (c2, r2) on the `side` (+1 left, −1
/// right) of the line c1 → c2, and whether the circles really meet: when they do not,
/// the nearest point of the would-be intersection (h = 0) is returned with `false`, so
/// that callers outside the valid range still get a finite point.
pub fn circle_intersection(c1: &Point, r1: f64, c2: &Point, r2: f64, side: f64) -> (Point, bool) {
    let d = c2 - c1;
    let dist = d.norm();
    if dist == 0.0 {
        return (*c1, false);
    }
    let ex = d / dist;
    let a = (r1 * r1 - r2 * r2 + dist * dist) / (2.0 * dist);
    let h2 = r1 * r1 - a * a;
    let meets = h2 >= 0.0;
    let h = if meets { h2.sqrt() } else { 0.0 };
    (c1 + ex * a + perp(&ex) * (side * h), meets)
}

/// Shared with generated code, so that both pick the same branch of an angle.
pub use excavator_control::math::{distance_to_range, wrap_into};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circles_meet_where_expected() {
        let (p, ok) = circle_intersection(&Point::new(0.0, 0.0), 5.0, &Point::new(8.0, 0.0), 5.0, 1.0);
        assert!(ok && (p - Point::new(4.0, 3.0)).norm() < 1e-12, "{p}");
        let (p, _) = circle_intersection(&Point::new(0.0, 0.0), 5.0, &Point::new(8.0, 0.0), 5.0, -1.0);
        assert!((p - Point::new(4.0, -3.0)).norm() < 1e-12);
        let (_, ok) = circle_intersection(&Point::new(0.0, 0.0), 1.0, &Point::new(8.0, 0.0), 1.0, 1.0);
        assert!(!ok);
    }

    #[test]
    fn wrapping() {
        let tau = std::f64::consts::TAU;
        assert!((wrap_into(0.5 + tau, 0.0, 1.0) - 0.5).abs() < 1e-12);
        assert!((wrap_into(-2.5 + tau, -2.6, -0.5) + 2.5).abs() < 1e-12);
        assert!((wrap_into(3.0, 0.0, 1.0) - 3.0).abs() < 1e-12);
    }
}
