//! Numbers and points as a person would write them, for messages.

use geometry::Point;

/// A point as `(x, y)`, each coordinate as [`fmt_num`] writes it.
pub(crate) fn fmt_point(p: Point) -> String {
    format!("({}, {})", fmt_num(p.x), fmt_num(p.y))
}

/// A number as a person would write it: plain in the usual range, in
/// scientific notation when huge or tiny (1e300 is not 301 digits, and a
/// subnormal not 300 zeros).
pub fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && a != 0.0 && !(1e-4..1e7).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
