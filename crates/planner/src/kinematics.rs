//! Forward kinematics of the planar arm.
//!
//! Joint angles are relative, in radians: θ1 is measured from the +x axis and
//! θk from link k−1, so link k points along θ1 + … + θk.

use geometry::Point;

use crate::scene::Robot;

impl Robot {
    /// Number of joints (= number of links).
    #[inline]
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// Writes the base and every joint point, ending with the end effector,
    /// into `out` (cleared first): `dof() + 1` points.
    pub fn joint_points_into(&self, angles: &[f64], out: &mut Vec<Point>) {
        debug_assert_eq!(angles.len(), self.links.len());
        out.clear();
        out.push(self.base);
        let (mut x, mut y, mut heading) = (self.base.x, self.base.y, 0.0_f64);
        for (&len, &theta) in self.links.iter().zip(angles) {
            heading += theta;
            let (s, c) = heading.sin_cos();
            x += len * c;
            y += len * s;
            out.push(Point::new(x, y));
        }
    }

    /// The base, the joints and the end effector for `angles`.
    pub fn joint_points(&self, angles: &[f64]) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.links.len() + 1);
        self.joint_points_into(angles, &mut out);
        out
    }

    /// The end-effector position for `angles`.
    pub fn end_effector(&self, angles: &[f64]) -> Point {
        let (mut x, mut y, mut heading) = (self.base.x, self.base.y, 0.0_f64);
        for (&len, &theta) in self.links.iter().zip(angles) {
            heading += theta;
            let (s, c) = heading.sin_cos();
            x += len * c;
            y += len * s;
        }
        Point::new(x, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn relative_angles_accumulate_along_the_chain() {
        let r = Robot {
            base: Point::new(1.0, 2.0),
            links: vec![2.0, 3.0],
        };
        // θ1 = 90° points up; θ2 = -90° turns back to +x.
        let pts = r.joint_points(&[FRAC_PI_2, -FRAC_PI_2]);
        assert!((pts[1] - Point::new(1.0, 4.0)).norm() < 1e-12);
        assert!((pts[2] - Point::new(4.0, 4.0)).norm() < 1e-12);
        assert!((r.end_effector(&[FRAC_PI_2, -FRAC_PI_2]) - pts[2]).norm() < 1e-12);
    }
}
