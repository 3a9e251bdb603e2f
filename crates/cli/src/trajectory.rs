//! `hgpp plan --trajectory DT`: the plan as a trajectory a controller can
//! run (the `trajectory` crate), written as CSV or ROS JSON; and the plan
//! options that only some planners or outputs read, checked before planning.

use anyhow::{Context, Result};
use planner::{Plan, Robot};
use trajectory::Trajectory;

use crate::{Io, PlanArgs, write_file};

/// How `--trajectory` writes the samples.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TrajectoryFormat {
    /// `time,q1..qn,v1..vn,a1..an`, a row per sample.
    Csv,
    /// The JSON of a ROS `trajectory_msgs/JointTrajectory`.
    RosJson,
}

/// A sample period in seconds: a finite number of at least
/// [`trajectory::MIN_PERIOD`].
pub(crate) fn parse_period(s: &str) -> std::result::Result<f64, String> {
    let dt: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number of seconds"))?;
    if !(dt.is_finite() && dt >= trajectory::MIN_PERIOD) {
        return Err(format!(
            "the sample period must be a finite number of seconds, at least {}, found `{s}`",
            trajectory::MIN_PERIOD
        ));
    }
    Ok(dt)
}

/// A joint speed in rad/s for the animation: positive and finite.
pub(crate) fn parse_speed(s: &str) -> std::result::Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a speed in rad/s"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!(
            "the speed must be a positive number of rad/s, found `{s}`"
        ));
    }
    Ok(v)
}

/// What is wrong with a combination of `hgpp plan`'s options (a usage
/// error, found before anything runs).
pub(crate) fn usage_problem(args: &PlanArgs) -> Option<String> {
    if args.policy.is_some() && !args.planner.specs.uses_policy {
        let readers: Vec<&str> = planner::registry()
            .iter()
            .filter(|e| e.specs.uses_policy)
            .map(|e| e.name)
            .collect();
        return Some(format!(
            "--policy applies only to --planner {}; the {} planner does not read it",
            readers.join(", "),
            args.planner.name
        ));
    }
    if args.start_config.is_some() && !args.planner.specs.accepts_start_configuration {
        return Some(format!(
            "--start-config does not apply to --planner {}: it solves the start's inverse kinematics itself (give --start, or another planner)",
            args.planner.name
        ));
    }
    if args.json && args.trajectory.is_some() && args.trajectory_out.is_none() {
        return Some(
            "--json and --trajectory both print to stdout: give --trajectory-out FILE".into(),
        );
    }
    None
}

/// Whether the trajectory goes to stdout (so the plan's summary does not).
pub(crate) fn to_stdout(args: &PlanArgs) -> bool {
    args.trajectory.is_some() && args.trajectory_out.is_none()
}

/// Writes the plan's trajectory, if `--trajectory` asks for one: to
/// `--trajectory-out` or stdout. An unsolved plan has none (said on stderr).
pub(crate) fn write(args: &PlanArgs, robot: &Robot, plan: &Plan, io: &mut Io<'_>) -> Result<()> {
    let Some(period) = args.trajectory else {
        return Ok(());
    };
    if !plan.solved() {
        writeln!(io.err, "no trajectory: the plan is not solved")?;
        return Ok(());
    }
    if !plan.certified() {
        writeln!(
            io.err,
            "warning: not every motion of the plan is certified; the trajectory follows it as it is"
        )?;
    }
    let traj = Trajectory::along(robot, &plan.configurations, period)
        .context("cannot make the trajectory")?;
    let text = match args.trajectory_format {
        TrajectoryFormat::Csv => traj.to_csv(),
        TrajectoryFormat::RosJson => format!("{}\n", traj.to_ros_json()),
    };
    match &args.trajectory_out {
        Some(path) => {
            write_file(path, &text)?;
            writeln!(
                io.err,
                "wrote the trajectory to {}: {} samples over {:.3} s",
                path.display(),
                traj.times.len(),
                traj.duration()
            )?;
        }
        None => io.out.write_all(text.as_bytes())?,
    }
    Ok(())
}
