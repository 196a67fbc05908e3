//! Plane vectors as `[f64; 2]`: the arithmetic every 2D module shares.

/// A point or vector of the plane, mm (or any length unit).
pub type Point = [f64; 2];

/// a - b.
#[inline]
pub fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1]]
}

/// a + k b.
#[inline]
pub fn add_scaled(a: Point, b: Point, k: f64) -> Point {
    [a[0] + k * b[0], a[1] + k * b[1]]
}

/// Dot product.
#[inline]
pub fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// z of the cross product (positive when b is counter-clockwise of a).
#[inline]
pub fn cross(a: Point, b: Point) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Euclidean length as sqrt(x^2 + y^2) (the inner-loop form).
#[inline]
pub fn norm(a: Point) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}

/// Euclidean length by `hypot` (no overflow or underflow in the squares).
#[inline]
pub fn length(a: Point) -> f64 {
    a[0].hypot(a[1])
}

/// Distance from p to q by `hypot`.
#[inline]
pub fn distance(p: Point, q: Point) -> f64 {
    (q[0] - p[0]).hypot(q[1] - p[1])
}

/// v turned counter-clockwise by `angle` (rad) about the origin.
#[inline]
pub fn rotate(v: Point, angle: f64) -> Point {
    let (s, c) = angle.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// p turned counter-clockwise by `angle` (rad) about c.
#[inline]
pub fn rotate_about(p: Point, c: Point, angle: f64) -> Point {
    let (s, co) = angle.sin_cos();
    let d = sub(p, c);
    [c[0] + co * d[0] - s * d[1], c[1] + s * d[0] + co * d[1]]
}
