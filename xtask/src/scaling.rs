//! `cargo xtask scaling`: the scaling benchmark (`evaluate::scaling`) on
//! 10 to 1,000 random obstacles, each step in its own process so that its
//! peak memory (the kernel's high-water mark, `VmHWM`) is its own.

use std::process::Command;
use std::time::Duration;

use anyhow::{Context, Result, bail};
use drawing::{BarGroup, bar_chart_log};
use evaluate::scaling::{Step, measure};
use serde_json::{Value, json};

use crate::files::{root, write};

/// Arguments of the scaling task.
#[derive(clap::Args, Debug)]
pub struct ScalingArgs {
    /// Obstacle counts.
    #[arg(long, value_delimiter = ',', default_value = "10,30,100,300,1000")]
    sizes: Vec<usize>,
    /// Seed of the random scenes.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Time limit of the plan, seconds.
    #[arg(long, default_value_t = 2.0)]
    time_limit: f64,
    /// Also write docs/data/scaling.json and docs/figures/scaling.svg.
    #[arg(long)]
    docs: bool,
    /// Internal: run one step on one size and print it as JSON.
    #[arg(long, hide = true, num_args = 2, value_names = ["SIZE", "STEP"])]
    one: Option<Vec<String>>,
}

pub fn run(args: &ScalingArgs) -> Result<()> {
    anyhow::ensure!(
        args.time_limit.is_finite() && args.time_limit > 0.0 && args.time_limit <= 3600.0,
        "--time-limit must be a number of seconds in (0, 3600]"
    );
    if let Some(one) = &args.one {
        return run_one(args, one);
    }
    let exe = std::env::current_exe().context("cannot find the xtask binary")?;
    println!(
        "  {:>9} {:>12} {:>12} {:>12} {:>12} {:>10} {:>10} {:>10}",
        "obstacles", "build", "first class", "plan", "solved", "MB build", "MB class", "MB plan"
    );
    let mut rows = Vec::new();
    for &n in &args.sizes {
        let mut row = json!({ "obstacles": n });
        for step in Step::ALL {
            let out = Command::new(&exe)
                .args([
                    "scaling",
                    "--seed",
                    &args.seed.to_string(),
                    "--time-limit",
                    &args.time_limit.to_string(),
                    "--one",
                    &n.to_string(),
                    step.name(),
                ])
                .output()
                .context("cannot run a scaling step")?;
            if !out.status.success() {
                bail!(
                    "{n} obstacles, {}: {}",
                    step.name(),
                    String::from_utf8_lossy(&out.stderr)
                );
            }
            let v: Value = serde_json::from_slice(&out.stdout)
                .with_context(|| format!("{n} obstacles, {}: no JSON", step.name()))?;
            row[step.name()] = v;
        }
        let ms = |s: &str, k: &str| row[s][k].as_f64().unwrap_or(f64::NAN) * 1e3;
        let mb = |s: &str| row[s]["peak_mb"].as_f64().unwrap_or(f64::NAN);
        println!(
            "  {:>9} {:>10.1}ms {:>10.2}ms {:>10.1}ms {:>12} {:>10.1} {:>10.1} {:>10.1}",
            n,
            ms("build", "time_s"),
            ms("first-class", "inner_s"),
            ms("plan", "inner_s"),
            row["plan"]["solved"],
            mb("build"),
            mb("first-class"),
            mb("plan"),
        );
        rows.push(row);
    }
    let data = json!({
        "task": "scaling",
        "command": format!(
            "cargo xtask scaling --sizes {} --seed {} --time-limit {}",
            args.sizes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(","),
            args.seed,
            args.time_limit
        ),
        "rows": rows,
    });
    let out = root().join("target/experiments/scaling");
    write(
        &out.join("scaling.json"),
        &serde_json::to_string_pretty(&data)?,
    )?;
    let chart = chart(&data);
    write(&out.join("scaling.svg"), &chart)?;
    if args.docs {
        write(
            &root().join("docs/data/scaling.json"),
            &serde_json::to_string_pretty(&data)?,
        )?;
        write(&root().join("docs/figures/scaling.svg"), &chart)?;
    }
    Ok(())
}

/// One step in this process: its times, and the process's peak memory.
fn run_one(args: &ScalingArgs, one: &[String]) -> Result<()> {
    let n: usize = one[0].parse().context("SIZE must be a number")?;
    let step = Step::from_name(&one[1]).context("STEP must be build, first-class or plan")?;
    let t = measure(n, args.seed, step, Duration::from_secs_f64(args.time_limit))?;
    let v = json!({
        "time_s": t.time.as_secs_f64(),
        "inner_s": t.inner.map(|d| d.as_secs_f64()),
        "solved": t.solved,
        "failure": t.failure,
        "peak_mb": peak_resident_mb(),
    });
    println!("{v}");
    Ok(())
}

/// This process's peak resident memory in MB (`VmHWM` in /proc/self/status;
/// `None` where there is no such file).
fn peak_resident_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Redraws docs/figures/scaling.svg from docs/data/scaling.json, if there.
pub fn redraw_docs_chart() -> Result<()> {
    let path = root().join("docs/data/scaling.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(());
    };
    let data: Value =
        serde_json::from_str(&text).with_context(|| format!("cannot read {}", path.display()))?;
    write(&root().join("docs/figures/scaling.svg"), &chart(&data))
}

/// Time per step against the obstacle count, one group per count, on a
/// log axis (the steps span microseconds to seconds).
fn chart(data: &Value) -> String {
    let rows = data["rows"].as_array().cloned().unwrap_or_default();
    let ms = |v: Option<f64>| v.map(|s| s * 1e3);
    let groups: Vec<BarGroup> = rows
        .iter()
        .map(|r| BarGroup {
            label: format!("{} obstacles", r["obstacles"]),
            values: vec![
                ms(r["build"]["time_s"].as_f64()),
                ms(r["first-class"]["inner_s"].as_f64()),
                ms(r["plan"]["inner_s"].as_f64()),
            ],
        })
        .collect();
    bar_chart_log(
        "hgpp on random scenes: time per step (ms, log scale)",
        "ms",
        &[
            ("build the global planner", "#264653", false),
            ("first class", "#2a9d8f", false),
            ("whole plan (hgpp, 2 s limit)", "#e9c46a", false),
        ],
        &groups,
    )
}
