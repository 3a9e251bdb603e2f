//! Trajectories a controller can run: a plan's joint path, time-parameterized
//! under per-joint speed and acceleration limits, and sampled at a period.
//!
//! A certified plan is a list of configurations whose straight joint-space
//! interpolation (each joint the shorter way round, limited joints the
//! direct way) is proven collision-free. [`Trajectory::along`] unwraps the
//! angles ([`scene::Robot::unwrapped`]), so that plain linear interpolation
//! is that motion, and follows it exactly: each segment is traversed on its
//! path parameter with a synchronized trapezoid (or triangle) of the
//! parameter's speed, starting and ending at rest, as fast as the tightest
//! joint allows. Nothing blends corners (that would leave the certified
//! path), so the arm stops at each waypoint; within that, the timing is the
//! fastest the limits allow. The samples are every multiple of the period
//! plus the exact instant of each waypoint, with positions, velocities and
//! accelerations. [`Trajectory::to_csv`] and [`Trajectory::to_ros_json`]
//! write them (the latter of the shape of ROS's
//! `trajectory_msgs/JointTrajectory`).
//!
//! Depends on `scene` only, of our crates.

use std::fmt::Write as _;

use scene::Robot;

/// The shortest sample period accepted, in seconds (ROS times are whole
/// nanoseconds; a thousandth of the period keeps samples apart in them).
pub const MIN_PERIOD: f64 = 1e-6;

/// The most samples a trajectory may have (a guard against a period that
/// would fill the memory).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Why a trajectory could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// The sample period is not a finite number of at least [`MIN_PERIOD`].
    #[error(
        "the sample period must be a finite number of seconds, at least {MIN_PERIOD}, found {0}"
    )]
    BadPeriod(f64),
    /// No configuration at all.
    #[error("the path has no configuration")]
    EmptyPath,
    /// A configuration with the wrong number of angles, or a non-finite one.
    #[error("configuration {index} needs {joints} finite angles, found {found} values")]
    BadConfiguration {
        /// The configuration (from 0).
        index: usize,
        /// The robot's number of joints.
        joints: usize,
        /// How many values it has.
        found: usize,
    },
    /// The period is so short that the samples would be too many.
    #[error("a period of {period} s over {duration:.3} s gives more than {MAX_SAMPLES} samples")]
    TooManySamples {
        /// The period.
        period: f64,
        /// The trajectory's duration.
        duration: f64,
    },
}

/// A time-parameterized joint path, sampled: one entry per sample in each
/// list, times strictly increasing from 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Sample times, in seconds from the start.
    pub times: Vec<f64>,
    /// Joint angles (radians, unwrapped) at each sample.
    pub positions: Vec<Vec<f64>>,
    /// Joint velocities (rad/s) at each sample.
    pub velocities: Vec<Vec<f64>>,
    /// Joint accelerations (rad/s²) at each sample. At a waypoint, where
    /// the arm is at rest and the acceleration jumps, it is that of the
    /// motion that leaves it (of the one that arrives, at the end).
    pub accelerations: Vec<Vec<f64>>,
    /// For each configuration of the path, the index of the sample at
    /// which the arm is exactly there (repeated configurations share one).
    pub waypoints: Vec<usize>,
}

/// How one segment's path parameter s ∈ [0, 1] moves with time: up at
/// `accel` to `peak` speed, on at it, and down at `accel` to rest.
#[derive(Clone, Copy, Debug)]
struct Profile {
    accel: f64,
    peak: f64,
    /// Time to reach the peak speed.
    ramp: f64,
    /// The whole duration.
    duration: f64,
}

impl Profile {
    /// The fastest rest-to-rest profile with `ṡ ≤ speed` and `|s̈| ≤ accel`.
    fn fastest(speed: f64, accel: f64) -> Profile {
        if speed * speed >= accel {
            // The peak speed is never reached: a triangle.
            let ramp = (1.0 / accel).sqrt();
            Profile {
                accel,
                peak: accel * ramp,
                ramp,
                duration: 2.0 * ramp,
            }
        } else {
            let ramp = speed / accel;
            Profile {
                accel,
                peak: speed,
                ramp,
                duration: ramp + 1.0 / speed,
            }
        }
    }

    /// (s, ṡ, s̈) at time `t` into the segment.
    fn at(&self, t: f64) -> (f64, f64, f64) {
        let Profile {
            accel,
            peak,
            ramp,
            duration,
        } = *self;
        if t < ramp {
            (0.5 * accel * t * t, accel * t, accel)
        } else if t <= duration - ramp {
            (0.5 * accel * ramp * ramp + peak * (t - ramp), peak, 0.0)
        } else {
            let r = duration - t;
            (1.0 - 0.5 * accel * r * r, accel * r, -accel)
        }
    }
}

impl Trajectory {
    /// The trajectory of a plan's `configurations` for `robot`, under the
    /// robot's speed and acceleration limits ([`Robot::max_velocity`],
    /// [`Robot::max_acceleration`]), sampled every `period` seconds. The
    /// angles are unwrapped first, so the positions follow the certified
    /// motion.
    pub fn along(
        robot: &Robot,
        configurations: &[Vec<f64>],
        period: f64,
    ) -> Result<Trajectory, TrajectoryError> {
        let n = robot.dof();
        if let Some(index) = configurations
            .iter()
            .position(|q| q.len() != n || q.iter().any(|x| !x.is_finite()))
        {
            return Err(TrajectoryError::BadConfiguration {
                index,
                joints: n,
                found: configurations[index].len(),
            });
        }
        let speed: Vec<f64> = (0..n).map(|k| robot.max_velocity(k)).collect();
        let accel: Vec<f64> = (0..n).map(|k| robot.max_acceleration(k)).collect();
        Trajectory::through(&robot.unwrapped(configurations), &speed, &accel, period)
    }

    /// The trajectory through `waypoints` (joint angles as they are: the
    /// motion is their plain linear interpolation) with per-joint `speed`
    /// and `accel` limits (positive), sampled every `period` seconds.
    ///
    /// # Panics
    /// If a waypoint or a limit list does not have one value per joint of
    /// the first waypoint ([`Trajectory::along`] checks its input).
    pub fn through(
        waypoints: &[Vec<f64>],
        speed: &[f64],
        accel: &[f64],
        period: f64,
    ) -> Result<Trajectory, TrajectoryError> {
        if !(period.is_finite() && period >= MIN_PERIOD) {
            return Err(TrajectoryError::BadPeriod(period));
        }
        let first = waypoints.first().ok_or(TrajectoryError::EmptyPath)?;
        let n = first.len();
        assert!(speed.len() == n && accel.len() == n);
        assert!(waypoints.iter().all(|q| q.len() == n));
        // Each segment's profile, and when it starts.
        let mut segments = Vec::with_capacity(waypoints.len().saturating_sub(1));
        let mut start = 0.0;
        for pair in waypoints.windows(2) {
            let profile = segment_profile(&pair[0], &pair[1], speed, accel);
            segments.push((start, profile));
            start += profile.map_or(0.0, |p| p.duration);
        }
        let duration = start;
        if duration / period > MAX_SAMPLES as f64 {
            return Err(TrajectoryError::TooManySamples { period, duration });
        }
        let mut out = Trajectory {
            times: Vec::new(),
            positions: Vec::new(),
            velocities: Vec::new(),
            accelerations: Vec::new(),
            waypoints: Vec::with_capacity(waypoints.len()),
        };
        // The first waypoint, accelerating into the first real motion.
        let leaving = |k: usize| {
            segments[k..]
                .iter()
                .zip(&waypoints[k..])
                .zip(&waypoints[k + 1..])
                .find_map(|((&(_, p), a), b)| p.map(|p| scaled(a, b, p.accel)))
        };
        out.push(
            0.0,
            first.clone(),
            vec![0.0; n],
            leaving(0).unwrap_or(vec![0.0; n]),
        );
        out.waypoints.push(0);
        // Grid times closer than this to a waypoint's instant are left to it.
        let margin = 1e-3 * period;
        let mut tick = 1u64;
        for (k, &(t0, profile)) in segments.iter().enumerate() {
            let (a, b) = (&waypoints[k], &waypoints[k + 1]);
            let Some(p) = profile else {
                // A repeated configuration: the same sample.
                out.waypoints.push(out.times.len() - 1);
                continue;
            };
            let t1 = t0 + p.duration;
            loop {
                let t = tick as f64 * period;
                if t > t1 - margin {
                    break;
                }
                tick += 1;
                if t < t0 + margin {
                    continue;
                }
                let (s, ds, dds) = p.at(t - t0);
                out.push(t, lerp(a, b, s), scaled(a, b, ds), scaled(a, b, dds));
            }
            // The waypoint at its exact instant, exactly; leaving into the
            // next motion, or still braking at the end.
            let next = leaving(k + 1).unwrap_or_else(|| scaled(a, b, -p.accel));
            out.push(t1, b.clone(), vec![0.0; n], next);
            out.waypoints.push(out.times.len() - 1);
            // The next grid time after this instant.
            while (tick as f64) * period < t1 + margin {
                tick += 1;
            }
        }
        Ok(out)
    }

    fn push(&mut self, t: f64, q: Vec<f64>, v: Vec<f64>, a: Vec<f64>) {
        self.times.push(t);
        self.positions.push(q);
        self.velocities.push(v);
        self.accelerations.push(a);
    }

    /// The duration, in seconds.
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }

    /// The trajectory as CSV: a header `time,q1..qn,v1..vn,a1..an` (joints
    /// from 1 at the base), then a row per sample; numbers in the shortest
    /// form that reads back exactly.
    pub fn to_csv(&self) -> String {
        let n = self.positions.first().map_or(0, Vec::len);
        let mut out = String::from("time");
        for prefix in ["q", "v", "a"] {
            for j in 1..=n {
                let _ = write!(out, ",{prefix}{j}");
            }
        }
        out.push('\n');
        for (k, t) in self.times.iter().enumerate() {
            let _ = write!(out, "{t}");
            for x in self.positions[k]
                .iter()
                .chain(&self.velocities[k])
                .chain(&self.accelerations[k])
            {
                let _ = write!(out, ",{x}");
            }
            out.push('\n');
        }
        out
    }

    /// The trajectory as the JSON of a ROS `trajectory_msgs/JointTrajectory`:
    /// `header`, `joint_names` (`joint1`, ... from the base) and `points`,
    /// each with `positions`, `velocities`, `accelerations`, `effort` (empty)
    /// and `time_from_start` as `{sec, nanosec}`.
    pub fn to_ros_json(&self) -> serde_json::Value {
        use serde_json::json;
        let n = self.positions.first().map_or(0, Vec::len);
        let points: Vec<_> = self
            .times
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let (sec, nanosec) = ros_time(t);
                json!({
                    "positions": self.positions[k],
                    "velocities": self.velocities[k],
                    "accelerations": self.accelerations[k],
                    "effort": [],
                    "time_from_start": {"sec": sec, "nanosec": nanosec},
                })
            })
            .collect();
        json!({
            "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
            "joint_names": (1..=n).map(|j| format!("joint{j}")).collect::<Vec<_>>(),
            "points": points,
        })
    }
}

/// A time as ROS's whole seconds and nanoseconds, rounded to the nearest
/// nanosecond.
fn ros_time(t: f64) -> (u64, u32) {
    let total = (t * 1e9).round() as u64;
    (total / 1_000_000_000, (total % 1_000_000_000) as u32)
}

/// The fastest profile from `a` to `b` (`None` when they are the same):
/// the path parameter's speed and acceleration bounded by the tightest
/// joint, `limit_k / |b_k - a_k|`.
fn segment_profile(a: &[f64], b: &[f64], speed: &[f64], accel: &[f64]) -> Option<Profile> {
    let mut s_max = f64::INFINITY;
    let mut a_max = f64::INFINITY;
    for k in 0..a.len() {
        let d = (b[k] - a[k]).abs();
        if d > 0.0 {
            s_max = s_max.min(speed[k] / d);
            a_max = a_max.min(accel[k] / d);
        }
    }
    s_max.is_finite().then(|| Profile::fastest(s_max, a_max))
}

/// The point at parameter `s` on the segment from `a` to `b`.
fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
}

/// `(b - a)` times `f`: a rate of the path parameter as joint rates.
fn scaled(a: &[f64], b: &[f64], f: f64) -> Vec<f64> {
    // (+ 0.0 turns −0.0 into 0.0: a joint at rest reads 0, not -0.)
    a.iter().zip(b).map(|(x, y)| f * (y - x) + 0.0).collect()
}
