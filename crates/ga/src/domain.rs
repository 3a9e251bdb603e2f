//! The range of values a gene may take.

use rand::{Rng, RngExt};

use crate::GaError;

/// The range of values one gene may take.
///
/// A circular domain is for angles: `start` and `start + period` are the same
/// point, values wrap around, and the half-open range `[start, start + period)`
/// holds each point exactly once. An interval is a closed range `[lo, hi]` with
/// walls at both ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Domain {
    /// `[start, start + period)`, wrapping around (angles).
    Circular {
        /// The smallest representative value.
        start: f64,
        /// The length of one turn; must be positive and finite.
        period: f64,
    },
    /// The closed range `[lo, hi]`; `lo == hi` fixes the gene.
    Interval {
        /// Lower bound (inclusive).
        lo: f64,
        /// Upper bound (inclusive).
        hi: f64,
    },
}

impl Domain {
    /// A joint angle: `[0, 2π)`, circular, as in the paper.
    pub const ANGLE: Domain = Domain::Circular {
        start: 0.0,
        period: std::f64::consts::TAU,
    };

    /// Checks that the bounds are finite and ordered and the period positive.
    pub fn validate(&self) -> Result<(), &'static str> {
        match *self {
            Domain::Circular { start, period } => {
                if !start.is_finite() || !period.is_finite() {
                    Err("circular domain with a non-finite start or period")
                } else if period <= 0.0 {
                    Err("circular domain with a period that is not positive")
                } else if start + period <= start {
                    Err("circular domain whose period vanishes next to its start")
                } else {
                    Ok(())
                }
            }
            Domain::Interval { lo, hi } => {
                if !lo.is_finite() || !hi.is_finite() {
                    Err("interval with a non-finite bound")
                } else if lo > hi {
                    Err("interval with lo > hi")
                } else {
                    Ok(())
                }
            }
        }
    }

    /// The length of the domain: the period, or `hi - lo`.
    pub fn width(&self) -> f64 {
        match *self {
            Domain::Circular { period, .. } => period,
            Domain::Interval { lo, hi } => hi - lo,
        }
    }

    /// Whether `x` is a canonical value of this domain: in `[start, start + period)`
    /// or in `[lo, hi]`. NaN is in no domain.
    pub fn contains(&self, x: f64) -> bool {
        match *self {
            Domain::Circular { start, period } => start <= x && x < start + period,
            Domain::Interval { lo, hi } => lo <= x && x <= hi,
        }
    }

    /// A uniformly random value of the domain.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        self.at_fraction(rng.random())
    }

    /// The value a fraction `u ∈ [0, 1)` of the way through the domain; a
    /// uniform `u` gives a uniform value.
    #[inline]
    pub(crate) fn at_fraction(&self, u: f64) -> f64 {
        match *self {
            Domain::Circular { start, period } => {
                let x = start + u * period;
                // `u < 1`, but the sum can still round up to the excluded end.
                if x < start + period { x } else { start }
            }
            Domain::Interval { lo, hi } => (lo + u * (hi - lo)).clamp(lo, hi),
        }
    }

    /// Brings `x` into the domain: wraps it around a circular domain, clamps it
    /// into an interval. NaN maps to the domain's start (or `lo`).
    pub fn wrap_or_clamp(&self, x: f64) -> f64 {
        match *self {
            Domain::Circular { start, period } => wrap(x, start, period),
            Domain::Interval { lo, hi } => {
                if x.is_nan() {
                    lo
                } else {
                    x.clamp(lo, hi)
                }
            }
        }
    }

    /// Brings `x` into the domain: wraps it around a circular domain, reflects it
    /// off the walls of an interval (as often as needed). NaN maps to the start (or `lo`).
    pub fn wrap_or_reflect(&self, x: f64) -> f64 {
        match *self {
            Domain::Circular { start, period } => wrap(x, start, period),
            Domain::Interval { lo, hi } => {
                if x.is_nan() {
                    return lo;
                }
                if (lo..=hi).contains(&x) {
                    return x;
                }
                let width = hi - lo;
                if width <= 0.0 || !x.is_finite() {
                    return x.clamp(lo, hi);
                }
                // Reflection is periodic with period 2·width: fold, then mirror
                // the second half back.
                let t = (x - lo).rem_euclid(2.0 * width);
                let t = if t > width { 2.0 * width - t } else { t };
                (lo + t).clamp(lo, hi)
            }
        }
    }
}

/// `x` wrapped into `[start, start + period)`.
fn wrap(x: f64, start: f64, period: f64) -> f64 {
    if !x.is_finite() {
        return start;
    }
    if start <= x && x < start + period {
        return x;
    }
    let y = start + (x - start).rem_euclid(period);
    // `rem_euclid` may return `period` itself, and the sum may round up to the
    // excluded end; both mean the start.
    if start <= y && y < start + period {
        y
    } else {
        start
    }
}

/// Checks a list of domains, naming the first bad gene.
pub(crate) fn validate_domains(domains: &[Domain]) -> Result<(), GaError> {
    if domains.is_empty() {
        return Err(GaError::NoGenes);
    }
    for (gene, domain) in domains.iter().enumerate() {
        domain
            .validate()
            .map_err(|reason| GaError::InvalidDomain { gene, reason })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_of_tiny_negative_angle_stays_below_the_period() {
        // -1e-20 rem_euclid 2π rounds to 2π itself; the result must be the start.
        let x = Domain::ANGLE.wrap_or_clamp(-1e-20);
        assert!(Domain::ANGLE.contains(x), "{x}");
        assert_eq!(x, 0.0);
    }

    #[test]
    fn wrap_moves_by_whole_periods() {
        let d = Domain::Circular {
            start: -1.0,
            period: 2.0,
        };
        assert!((d.wrap_or_clamp(1.5) - (-0.5)).abs() < 1e-12);
        assert!((d.wrap_or_clamp(-3.25) - 0.75).abs() < 1e-12);
    }

    #[test]
    fn reflect_folds_back_from_both_walls() {
        let d = Domain::Interval { lo: 0.0, hi: 1.0 };
        assert!((d.wrap_or_reflect(1.25) - 0.75).abs() < 1e-12);
        assert!((d.wrap_or_reflect(-0.25) - 0.25).abs() < 1e-12);
        assert!((d.wrap_or_reflect(2.25) - 0.25).abs() < 1e-12);
        assert_eq!(d.wrap_or_clamp(2.25), 1.0);
    }

    #[test]
    fn malformed_domains_are_rejected() {
        assert!(Domain::Interval { lo: 1.0, hi: 0.0 }.validate().is_err());
        assert!(
            Domain::Circular {
                start: 0.0,
                period: 0.0
            }
            .validate()
            .is_err()
        );
        assert!(
            Domain::Interval {
                lo: f64::NAN,
                hi: 0.0
            }
            .validate()
            .is_err()
        );
        assert_eq!(validate_domains(&[]), Err(GaError::NoGenes));
    }
}
