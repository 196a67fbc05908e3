//! Intersections and distances of circles, lines and segments in the
//! plane, allocation-free for inner loops.

use super::vec2::{cross, dot, norm, sub, Point as P};

/// Squared distance from p to the segment a-b.
#[inline]
pub fn point_segment2(p: P, a: P, b: P) -> f64 {
    let d = sub(b, a);
    let len2 = dot(d, d);
    let t = if len2 > 0.0 {
        (dot(sub(p, a), d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let e = sub(p, [a[0] + t * d[0], a[1] + t * d[1]]);
    dot(e, e)
}

/// Whether the segments a0-a1 and b0-b1 come within `r` of each other.
pub fn segments_within(a0: P, a1: P, b0: P, b1: P, r: f64) -> bool {
    let (da, db) = (sub(a1, a0), sub(b1, b0));
    let side = |d: P, o: P, p: P| cross(d, sub(p, o));
    let (s0, s1) = (side(da, a0, b0), side(da, a0, b1));
    let (t0, t1) = (side(db, b0, a0), side(db, b0, a1));
    if s0 * s1 < 0.0 && t0 * t1 < 0.0 {
        return true;
    }
    let r2 = r * r;
    point_segment2(a0, b0, b1) <= r2
        || point_segment2(a1, b0, b1) <= r2
        || point_segment2(b0, a0, a1) <= r2
        || point_segment2(b1, a0, a1) <= r2
}

/// Up to two intersection points (no allocation: this is the inner loop).
#[derive(Debug, Clone, Copy)]
pub struct Points {
    p: [P; 2],
    n: usize,
}

impl Points {
    /// No point.
    pub const NONE: Points = Points {
        p: [[0.0; 2]; 2],
        n: 0,
    };

    /// Two points.
    pub fn two(a: P, b: P) -> Points {
        Points { p: [a, b], n: 2 }
    }

    /// One point.
    pub fn one(a: P) -> Points {
        Points { p: [a, a], n: 1 }
    }

    /// The points.
    pub fn iter(&self) -> impl Iterator<Item = P> + '_ {
        self.p[..self.n].iter().copied()
    }

    /// The points that `keep` accepts.
    pub fn filter(self, keep: impl Fn(P) -> bool) -> Points {
        let mut out = Points::NONE;
        for x in self.iter() {
            if keep(x) {
                out.p[out.n] = x;
                out.n += 1;
            }
        }
        out
    }
}

/// Where two circles meet.
pub fn circle_circle(c0: P, r0: f64, c1: P, r1: f64) -> Points {
    let d = sub(c1, c0);
    let dist = norm(d);
    if dist == 0.0 || dist > r0 + r1 || dist < (r0 - r1).abs() {
        return Points::NONE;
    }
    let a = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
    let h = (r0 * r0 - a * a).max(0.0).sqrt();
    let (ux, uy) = (d[0] / dist, d[1] / dist);
    let base = [c0[0] + a * ux, c0[1] + a * uy];
    Points::two(
        [base[0] - h * uy, base[1] + h * ux],
        [base[0] + h * uy, base[1] - h * ux],
    )
}

/// Where a circle meets the line p + t dir.
pub fn circle_line(c: P, r: f64, p: P, dir: P) -> Points {
    let o = sub(p, c);
    let (a, b, cc) = (dot(dir, dir), 2.0 * dot(o, dir), dot(o, o) - r * r);
    let disc = b * b - 4.0 * a * cc;
    if a == 0.0 || disc < 0.0 {
        return Points::NONE;
    }
    let s = disc.sqrt();
    let at = |t: f64| [p[0] + t * dir[0], p[1] + t * dir[1]];
    Points::two(at((-b - s) / (2.0 * a)), at((-b + s) / (2.0 * a)))
}

/// A capsule: the points within `thick` of the segment a-b.
#[derive(Debug, Clone, Copy)]
pub struct Capsule {
    /// One end of the core segment.
    pub a: P,
    /// The other end.
    pub b: P,
    /// Distance from the core segment to the capsule's surface.
    pub thick: f64,
}

impl Capsule {
    /// Whether two capsules, inside the circles `bound` and `other_bound`,
    /// come within `margin` of each other (the circles tested first).
    #[inline]
    pub fn near(
        &self,
        bound: (P, f64),
        other: &Capsule,
        other_bound: (P, f64),
        margin: f64,
    ) -> bool {
        let d = sub(bound.0, other_bound.0);
        let reach = bound.1 + other_bound.1 + margin;
        if dot(d, d) > reach * reach {
            return false;
        }
        segments_within(
            self.a,
            self.b,
            other.a,
            other.b,
            self.thick + other.thick + margin,
        )
    }

    /// The smallest circle around the capsule that is centred on its chord.
    pub fn bound(&self) -> (P, f64) {
        let mid = [(self.a[0] + self.b[0]) / 2.0, (self.a[1] + self.b[1]) / 2.0];
        (mid, norm(sub(self.b, self.a)) / 2.0 + self.thick)
    }
}
