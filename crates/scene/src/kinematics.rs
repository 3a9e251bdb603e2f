//! Forward kinematics of the planar arm.
//!
//! Joint angles are relative, in radians: θ1 is measured from the +x axis and
//! θk from link k−1, so link k points along θ1 + … + θk.

use geometry::Point;

use crate::angles::angle_difference;
use crate::robot::Robot;

impl Robot {
    /// Number of joints (= number of links).
    #[inline]
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// Walks the chain, calling `visit(k, p)` with joint point `k` (the base
    /// is 0, the end effector `dof()`). The one forward kinematics of hgpp:
    /// every caller, the GA's batch path included, uses `sin_cos_fast`, so
    /// the planner checks exactly the arm the GA evaluated.
    ///
    /// Walks of [`FK_CHUNK`] links or more go in chunks: the chunk's
    /// headings first (a running sum), then their sines and cosines
    /// (independent of one another, so the compiler runs them two lanes at
    /// once), then the points (running sums again). Each value comes from
    /// the same operations in the same order as a walk one link at a time,
    /// so the points are the same to the bit; a 48-link arm's walk costs
    /// about a third fewer instructions (docs/performance.md).
    #[inline]
    pub fn walk_joints(&self, angles: &[f64], mut visit: impl FnMut(usize, Point)) {
        // A prefix of the angles walks the first links only.
        debug_assert!(angles.len() <= self.links.len());
        if angles.len() >= FK_CHUNK {
            // (Out of line: its buffers would cost short arms' walks.)
            return self.walk_joints_in_chunks(angles, visit);
        }
        // Short arms one link at a time: a chunk's unused lanes would cost
        // the paper's six-link arm more than the lanes save.
        visit(0, self.base);
        let (mut x, mut y, mut heading) = (self.base.x, self.base.y, 0.0_f64);
        for (k, (&len, &theta)) in self.links.iter().zip(angles).enumerate() {
            heading += theta;
            let (s, c) = sin_cos_fast(heading);
            x += len * c;
            y += len * s;
            visit(k + 1, Point::new(x, y));
        }
    }

    /// [`Self::walk_joints`] of [`FK_CHUNK`] links or more.
    #[inline(never)]
    fn walk_joints_in_chunks(&self, angles: &[f64], mut visit: impl FnMut(usize, Point)) {
        visit(0, self.base);
        let (mut x, mut y, mut heading) = (self.base.x, self.base.y, 0.0_f64);
        let mut headings = [0.0_f64; FK_CHUNK];
        let (mut sines, mut cosines) = ([0.0_f64; FK_CHUNK], [0.0_f64; FK_CHUNK]);
        // (As the walk one link at a time, angles beyond the links are
        // not walked.)
        let n = angles.len().min(self.links.len());
        let (links, angles) = (&self.links[..n], &angles[..n]);
        for (chunk, (lens, thetas)) in links
            .chunks(FK_CHUNK)
            .zip(angles.chunks(FK_CHUNK))
            .enumerate()
        {
            for (h, &theta) in headings.iter_mut().zip(thetas) {
                heading += theta;
                *h = heading;
            }
            // Every lane, the unused ones of a last short chunk too (their
            // values are never read): a loop of fixed length vectorises.
            for ((s, c), &h) in sines.iter_mut().zip(&mut cosines).zip(&headings) {
                (*s, *c) = sin_cos_fast(h);
            }
            for (i, &len) in lens.iter().enumerate() {
                x += len * cosines[i];
                y += len * sines[i];
                visit(chunk * FK_CHUNK + i + 1, Point::new(x, y));
            }
        }
    }

    /// Writes the base and every joint point, ending with the end effector,
    /// into `out` (cleared first): `dof() + 1` points.
    pub fn joint_points_into(&self, angles: &[f64], out: &mut Vec<Point>) {
        out.clear();
        self.walk_joints(angles, |_, p| out.push(p));
    }

    /// Writes the base and the joint points of the first `angles.len()`
    /// links into `out` (cleared first): `angles.len() + 1` points, the same
    /// as the first of [`Self::joint_points_into`]'s for any angles beyond.
    pub fn joint_points_of_first(&self, angles: &[f64], out: &mut Vec<Point>) {
        assert!(angles.len() <= self.links.len(), "more angles than joints");
        out.clear();
        self.walk_joints(angles, |_, p| out.push(p));
    }

    /// The base, the joints and the end effector for `angles`.
    pub fn joint_points(&self, angles: &[f64]) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.links.len() + 1);
        self.joint_points_into(angles, &mut out);
        out
    }

    /// The signed motion of joint `k` from angle `a` to angle `b`: the
    /// shorter way round for a free joint ([`angle_difference`]), the direct
    /// way `b − a` for a limited one (which never passes its far side).
    #[inline]
    pub fn joint_step(&self, k: usize, a: f64, b: f64) -> f64 {
        if self.joint_limit(k).is_finite() {
            b - a
        } else {
            angle_difference(a, b)
        }
    }

    /// Every joint's motion from `a` to `b` ([`Self::joint_step`]).
    pub fn joint_steps(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        a.iter()
            .zip(b)
            .enumerate()
            .map(|(k, (&x, &y))| self.joint_step(k, x, y))
            .collect()
    }

    /// `path` with its angles unwrapped: the first configuration as given,
    /// each next one the previous plus [`Self::joint_steps`] to it, so that
    /// plain linear interpolation of consecutive configurations (as
    /// `numpy.interp` or a joint-trajectory controller does it) is exactly
    /// the motion the planners certify. Limited joints are unchanged
    /// (their step is already the direct one).
    pub fn unwrapped(&self, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(path.len());
        for (k, q) in path.iter().enumerate() {
            let next = match out.last() {
                None => q.clone(),
                Some(prev) => prev
                    .iter()
                    .zip(self.joint_steps(&path[k - 1], q))
                    .map(|(a, d)| a + d)
                    .collect(),
            };
            out.push(next);
        }
        out
    }

    /// Whether every limited joint of `angles` is within its limit (free
    /// joints may take any angle). A configuration is in the arm's joint
    /// space iff this holds; limited joints are compared unwrapped.
    pub fn within_limits(&self, angles: &[f64]) -> bool {
        angles
            .iter()
            .enumerate()
            .all(|(k, &x)| x.abs() <= self.joint_limit(k))
    }

    /// `angles` moved into the joint space: limited joints clamped to their
    /// limits (free joints are left as they are).
    pub fn clamp_to_limits(&self, angles: &mut [f64]) {
        if self.joint_limits.is_empty() {
            return;
        }
        for (k, x) in angles.iter_mut().enumerate() {
            let l = self.joint_limit(k);
            if l.is_finite() {
                *x = x.clamp(-l, l);
            }
        }
    }

    /// A uniformly random angle for joint `k`: in `[-limit, limit]`, or
    /// `[-π, π)` for a free joint.
    pub fn random_joint_angle<R: rand::Rng + ?Sized>(&self, k: usize, rng: &mut R) -> f64 {
        use rand::RngExt;
        let l = self.joint_limit(k);
        if l.is_finite() {
            rng.random_range(-l..=l)
        } else {
            rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)
        }
    }

    /// The end-effector position for `angles`.
    pub fn end_effector(&self, angles: &[f64]) -> Point {
        let mut tip = self.base;
        self.walk_joints(angles, |_, p| tip = p);
        tip
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn angle_difference_takes_the_shorter_way_round() {
        let tau = std::f64::consts::TAU;
        assert!((angle_difference(0.1, tau - 0.1) + 0.2).abs() < 1e-12);
        assert!((angle_difference(tau - 0.1, 0.1) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn relative_angles_accumulate_along_the_chain() {
        let r = Robot::new(Point::new(1.0, 2.0), vec![2.0, 3.0]).unwrap();
        // θ1 = 90° points up; θ2 = -90° turns back to +x.
        let pts = r.joint_points(&[FRAC_PI_2, -FRAC_PI_2]);
        assert!((pts[1] - Point::new(1.0, 4.0)).norm() < 1e-12);
        assert!((pts[2] - Point::new(4.0, 4.0)).norm() < 1e-12);
        assert!((r.end_effector(&[FRAC_PI_2, -FRAC_PI_2]) - pts[2]).norm() < 1e-12);
    }

    #[test]
    fn unwrapped_paths_interpolate_linearly_the_shorter_way_round() {
        use std::f64::consts::PI;
        let r = Robot::builder(Point::new(0.0, 0.0), vec![1.0, 1.0])
            .joint_limits(vec![f64::INFINITY, 2.0])
            .build()
            .unwrap();
        // Joint 1 crosses ±π twice; joint 2 is limited and moves directly.
        let path = vec![
            vec![PI - 0.1, 1.5],
            vec![-PI + 0.1, -1.5],
            vec![PI - 0.2, 0.0],
        ];
        let u = r.unwrapped(&path);
        assert!((u[1][0] - (PI + 0.1)).abs() < 1e-12, "{u:?}");
        assert!((u[2][0] - (PI - 0.2)).abs() < 1e-12, "{u:?}");
        assert_eq!([u[1][1], u[2][1]], [-1.5, 0.0]);
        // Each unwrapped angle is the given one up to whole turns.
        for (a, b) in u.iter().flatten().zip(path.iter().flatten()) {
            assert!(angle_difference(*a, *b).abs() < 1e-12);
        }
    }
}

/// Links per chunk of [`Robot::walk_joints`].
const FK_CHUNK: usize = 8;

/// `(sin x, cos x)` by fdlibm's kernels after a Cody–Waite reduction to
/// `[-π/4, π/4]`: within 1.5 ulp of the exact values for `|x| < 40` (the
/// headings of arms up to 6 joints), and within about 20 ulp up to `1e5`.
///
/// Pure arithmetic without branches on the data, so the compiler can run it
/// on several angles at once when it is called in a loop over a batch, and the
/// result is the same on every platform (libm's `sin_cos` is not). The
/// planner's forward kinematics in the GA's hot loop uses it; profiling showed
/// libm's `sin_cos` taking a fifth to a third of a planning run.
#[inline(always)]
#[allow(
    clippy::excessive_precision,
    reason = "fdlibm's coefficients, kept digit for digit as published"
)]
pub fn sin_cos_fast(x: f64) -> (f64, f64) {
    // π/2 split so that k * PIO2_HI is exact for |k| < 2^20.
    const PIO2_HI: f64 = 1.570_796_326_734_125_614_17;
    const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;
    const S: [f64; 6] = [
        -1.666_666_666_666_663_243_48e-1,
        8.333_333_333_322_489_461_24e-3,
        -1.984_126_982_985_794_931_34e-4,
        2.755_731_370_707_006_767_89e-6,
        -2.505_076_025_340_686_341_95e-8,
        1.589_690_995_211_550_102_21e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_660_190_37e-2,
        -1.388_888_888_887_410_957_49e-3,
        2.480_158_728_947_672_941_78e-5,
        -2.755_731_435_139_066_330_35e-7,
        2.087_572_321_298_174_827_90e-9,
        -1.135_964_755_778_819_482_65e-11,
    ];
    // Round x·2/π to the nearest integer by adding and subtracting 1.5·2^52:
    // plain arithmetic (baseline x86-64 has no vector rounding instruction,
    // and a call to `round` stops vectorisation). The low bits of the sum hold
    // the integer, which gives the quadrant without a conversion.
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    let t = x * std::f64::consts::FRAC_2_PI + MAGIC;
    let k = t - MAGIC;
    let q = t.to_bits();
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let z = r * r;
    let s = r + r * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let c = 1.0 - 0.5 * z
        + z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    // sin(r + qπ/2), cos(r + qπ/2) for the quadrant q mod 4, with bit masks
    // instead of branches: odd quadrants swap sin and cos; quadrants 2 and 3
    // negate sin, quadrants 1 and 2 negate cos.
    let swap = (q & 1).wrapping_neg();
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin = (cb & swap) | (sb & !swap);
    let cos = (sb & swap) | (cb & !swap);
    let sin_sign = (q & 2) << 62;
    let cos_sign = ((q + 1) & 2) << 62;
    (
        f64::from_bits(sin ^ sin_sign),
        f64::from_bits(cos ^ cos_sign),
    )
}

#[cfg(test)]
mod fast_trig_tests {
    use super::sin_cos_fast;

    #[test]
    fn sin_cos_fast_agrees_with_libm_to_a_few_ulp() {
        let mut worst = 0.0f64;
        for i in -200_000..200_000 {
            let x = i as f64 * 1.37e-4 * std::f64::consts::PI;
            let (s, c) = sin_cos_fast(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        assert!(worst < 1e-15, "worst error {worst:e}");
    }

    #[test]
    fn quadrant_boundaries_are_exact_enough() {
        use std::f64::consts::{FRAC_PI_2, PI};
        for (x, s, c) in [
            (0.0, 0.0, 1.0),
            (FRAC_PI_2, 1.0, 0.0),
            (PI, 0.0, -1.0),
            (-FRAC_PI_2, -1.0, 0.0),
        ] {
            let (fs, fc) = sin_cos_fast(x);
            assert!(
                (fs - s).abs() < 1e-15 && (fc - c).abs() < 1e-15,
                "{x}: {fs} {fc}"
            );
        }
    }

    #[test]
    fn the_chunked_walk_places_every_joint_as_a_walk_one_link_at_a_time_does_to_the_bit() {
        use super::FK_CHUNK;
        use crate::Robot;
        use geometry::Point;
        // The walk one link at a time that `walk_joints` replaced.
        fn one_at_a_time(robot: &Robot, angles: &[f64]) -> Vec<Point> {
            let mut out = vec![robot.base()];
            let (mut x, mut y, mut heading) = (robot.base().x, robot.base().y, 0.0_f64);
            for (&len, &theta) in robot.links().iter().zip(angles) {
                heading += theta;
                let (s, c) = sin_cos_fast(heading);
                x += len * c;
                y += len * s;
                out.push(Point::new(x, y));
            }
            out
        }
        // A fixed pseudo-random sequence (no dependency for one test).
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in 1..=3 * FK_CHUNK + 1 {
            let links: Vec<f64> = (0..n).map(|_| 0.1 + 3.0 * next()).collect();
            let robot = Robot::new(Point::new(next(), next()), links).unwrap();
            let angles: Vec<f64> = (0..n).map(|_| 8.0 * (next() - 0.5)).collect();
            let bits = |points: &[Point]| -> Vec<(u64, u64)> {
                points
                    .iter()
                    .map(|p| (p.x.to_bits(), p.y.to_bits()))
                    .collect()
            };
            assert_eq!(
                bits(&robot.joint_points(&angles)),
                bits(&one_at_a_time(&robot, &angles)),
                "{n} links"
            );
            // A prefix of the angles walks the first links only.
            for m in 0..=n {
                let mut first = Vec::new();
                robot.joint_points_of_first(&angles[..m], &mut first);
                assert_eq!(
                    bits(&first),
                    bits(&one_at_a_time(&robot, &angles[..m])),
                    "{m} of {n} links"
                );
            }
            assert_eq!(
                robot.end_effector(&angles).x.to_bits(),
                one_at_a_time(&robot, &angles)[n].x.to_bits()
            );
        }
    }
}
