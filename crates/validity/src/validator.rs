//! One interface for judging a joint-space motion, with the three checks
//! hgpp knows as implementations.

use scene::Robot;

use crate::certify::{MotionCertificate, certify_motion};
use crate::collision::CollisionChecker;
use crate::motion::motion_is_free;

/// The verdict on one motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionCheck {
    /// Whether the validator accepts the motion.
    pub valid: bool,
    /// The certificate, from [`Certificate`] (the others prove nothing).
    pub certificate: Option<MotionCertificate>,
}

/// Judges the straight joint-space motion between two configurations of
/// one arm in one scene (OMPL's `MotionValidator::checkMotion`). Planners
/// take a validator rather than calling a check by name.
pub trait MotionValidator {
    /// A short name: `certificate`, `sampled`, `swept-region`.
    fn name(&self) -> &'static str;
    /// Whether the check is a proof: an accepted motion is collision-free
    /// for every t, not only where it was looked at.
    fn is_proof(&self) -> bool;
    /// The verdict on the motion from `a` to `b` of `robot`.
    fn check_motion(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        a: &[f64],
        b: &[f64],
    ) -> MotionCheck;
}

/// The proof by conservative advancement ([`certify_motion`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Certificate;

impl MotionValidator for Certificate {
    fn name(&self) -> &'static str {
        "certificate"
    }
    fn is_proof(&self) -> bool {
        true
    }
    fn check_motion(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        a: &[f64],
        b: &[f64],
    ) -> MotionCheck {
        let certificate = certify_motion(robot, checker, a, b);
        MotionCheck {
            valid: certificate.certified,
            certificate: Some(certificate),
        }
    }
}

/// The sampled check ([`motion_is_free`]): collision-free at steps of at
/// most `step` radians of the largest joint change, both ends included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampled {
    /// The largest joint change between two samples, in radians.
    pub step: f64,
}

impl MotionValidator for Sampled {
    fn name(&self) -> &'static str {
        "sampled"
    }
    fn is_proof(&self) -> bool {
        false
    }
    fn check_motion(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        a: &[f64],
        b: &[f64],
    ) -> MotionCheck {
        MotionCheck {
            valid: motion_is_free(robot, checker, a, b, self.step),
            certificate: None,
        }
    }
}

/// The paper's criterion: both configurations free, and no obstacle vertex
/// inside the region the links sweep between them
/// ([`geometry::SweptRegion`]). Sound only for small motions.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SweptRegion;

impl MotionValidator for SweptRegion {
    fn name(&self) -> &'static str {
        "swept-region"
    }
    fn is_proof(&self) -> bool {
        false
    }
    fn check_motion(
        &self,
        robot: &Robot,
        checker: &CollisionChecker<'_>,
        a: &[f64],
        b: &[f64],
    ) -> MotionCheck {
        let (pa, pb) = (robot.joint_points(a), robot.joint_points(b));
        let valid = !checker.collides(&pa)
            && !checker.collides(&pb)
            && swept_vertex(checker, &pa, &pb).is_none();
        MotionCheck {
            valid,
            certificate: None,
        }
    }
}

/// The first obstacle vertex inside the region swept from the arm through
/// the joint points `before` to the arm through `after`, if any: the
/// paper's criterion, which the LMP reports by its vertex.
pub fn swept_vertex(
    checker: &CollisionChecker<'_>,
    before: &[geometry::Point],
    after: &[geometry::Point],
) -> Option<geometry::Point> {
    let region = geometry::SweptRegion::new(before, after);
    checker.obstacles().vertices().find(|&v| region.contains(v))
}
