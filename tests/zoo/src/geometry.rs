//! Plane geometry on (x, z) pairs, counterclockwise angles (docs/conventions.md).

pub type V2 = [f64; 2];

pub fn rot(p: V2, angle: f64) -> V2 {
    let (s, c) = angle.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

pub fn add(a: V2, b: V2) -> V2 {
    [a[0] + b[0], a[1] + b[1]]
}

pub fn sub(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}

pub fn scale(a: V2, k: f64) -> V2 {
    [a[0] * k, a[1] * k]
}

pub fn norm(a: V2) -> f64 {
    a[0].hypot(a[1])
}

/// The direction of `a`, rad.
pub fn direction(a: V2) -> f64 {
    a[1].atan2(a[0])
}

pub fn polar(r: f64, angle: f64) -> V2 {
    let (s, c) = angle.sin_cos();
    [r * c, r * s]
}

/// `p` reflected across the line through `through` in the direction `angle`.
pub fn reflect(p: V2, through: V2, angle: f64) -> V2 {
    let d = sub(p, through);
    let (s, c) = (2.0 * angle).sin_cos();
    add(through, [c * d[0] + s * d[1], s * d[0] - c * d[1]])
}

/// The intersection of the circles (c1, r1) and (c2, r2) on the `side` (+1 left, −1 right)
/// of the line c1 → c2, if they meet (the reference model's rule, `planar::circle_intersection`).
pub fn circle_intersection(c1: V2, r1: f64, c2: V2, r2: f64, side: f64) -> Option<V2> {
    let d = sub(c2, c1);
    let dist = norm(d);
    if dist == 0.0 {
        return None;
    }
    let ex = scale(d, 1.0 / dist);
    let a = (r1 * r1 - r2 * r2 + dist * dist) / (2.0 * dist);
    let h2 = r1 * r1 - a * a;
    (h2 >= 0.0).then(|| add(add(c1, scale(ex, a)), scale([-ex[1], ex[0]], side * h2.sqrt())))
}

/// An angle wrapped into (−π, π].
pub fn wrap_pi(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let w = a - tau * (a / tau).round();
    if w <= -std::f64::consts::PI { w + tau } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: V2, b: V2) -> bool {
        norm(sub(a, b)) < 1e-12
    }

    #[test]
    fn reflections_and_rotations() {
        assert!(close(reflect([1.0, 1.0], [0.0, 0.0], 0.0), [1.0, -1.0]));
        assert!(close(reflect([1.0, 0.0], [0.0, 0.0], std::f64::consts::FRAC_PI_2), [-1.0, 0.0]));
        assert!(close(reflect([2.0, 1.0], [1.0, 1.0], std::f64::consts::FRAC_PI_4), [1.0, 2.0]));
        assert!(close(rot([1.0, 0.0], std::f64::consts::FRAC_PI_2), [0.0, 1.0]));
        assert!((wrap_pi(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn circles_meet_on_the_asked_side() {
        let h = circle_intersection([0.0, 0.0], 5.0, [8.0, 0.0], 5.0, 1.0).unwrap_or_default();
        assert!(close(h, [4.0, 3.0]));
        let h = circle_intersection([0.0, 0.0], 5.0, [8.0, 0.0], 5.0, -1.0).unwrap_or_default();
        assert!(close(h, [4.0, -3.0]));
        assert!(circle_intersection([0.0, 0.0], 1.0, [8.0, 0.0], 1.0, 1.0).is_none());
    }
}
