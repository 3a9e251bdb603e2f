//! `hgpp assemble` and `hgpp merge-assemblies`: thin over
//! `evaluate::assembly`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Result;
use evaluate::assembly::{self, PrepareStep, Progress, RunSpec, Shard};

use crate::Io;

/// Parses `i/n` with 1 ≤ i ≤ n.
pub(crate) fn parse_shard(s: &str) -> std::result::Result<Shard, String> {
    let bad = || format!("expected i/n with 1 ≤ i ≤ n (e.g. 2/7), found {s:?}");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if i == 0 || n == 0 || i > n || n > 1_000_000 {
        return Err(bad());
    }
    Ok(Shard { index: i, count: n })
}

/// Progress on a terminal as a bar, else as a line per tenth.
struct Reporter {
    bar: Option<indicatif::ProgressBar>,
    next_tenth: usize,
}

impl Reporter {
    fn new() -> Self {
        Reporter {
            bar: None,
            next_tenth: 0,
        }
    }
    fn report(&mut self, p: Progress, err: &mut dyn std::io::Write) {
        if std::io::stderr().is_terminal() {
            let bar = self.bar.get_or_insert_with(|| {
                let bar = indicatif::ProgressBar::new(p.total as u64);
                bar.set_style(
                    indicatif::ProgressStyle::with_template(
                        "{bar:40} {pos}/{len} assemblies, {msg} [{elapsed_precise}, eta {eta}]",
                    )
                    .expect("a valid template"),
                );
                bar
            });
            bar.set_position(p.done as u64);
            bar.set_message(format!("{} meet the required success", p.meeting));
            return;
        }
        let tenth = (p.done * 10).checked_div(p.total).unwrap_or(10);
        if tenth >= self.next_tenth {
            let _ = writeln!(
                err,
                "assemble: {}/{} assemblies done, {} meet the required success",
                p.done, p.total, p.meeting
            );
            self.next_tenth = tenth + 1;
        }
    }
}

/// Preparation's progress: a line as each step begins, and while random
/// queries are drawn or classes searched, one per tenth or every few
/// seconds, whichever comes first.
struct PrepareReporter {
    last: Option<(PrepareStep, Instant)>,
}

impl PrepareReporter {
    /// At most this long between two lines of one step.
    const EVERY: Duration = Duration::from_secs(5);

    fn new() -> Self {
        PrepareReporter { last: None }
    }

    fn report(&mut self, step: PrepareStep, err: &mut dyn std::io::Write) {
        let (done, total, what) = match step {
            PrepareStep::GlobalPlanner => {
                let _ = writeln!(err, "assemble: building the global planner");
                self.last = Some((step, Instant::now()));
                return;
            }
            PrepareStep::RandomQueries { drawn, total } => (drawn, total, "random queries drawn"),
            PrepareStep::ClassSearches { done, total } => (done, total, "class searches done"),
        };
        let tenth = |d: usize| (d * 10).checked_div(total).unwrap_or(10);
        let same_kind =
            |a: PrepareStep| std::mem::discriminant(&a) == std::mem::discriminant(&step);
        let due = match self.last {
            Some((last, at)) if same_kind(last) => {
                let last_done = match last {
                    PrepareStep::RandomQueries { drawn, .. } => drawn,
                    PrepareStep::ClassSearches { done, .. } => done,
                    PrepareStep::GlobalPlanner => 0,
                };
                tenth(done) > tenth(last_done) || at.elapsed() >= Self::EVERY
            }
            _ => true,
        };
        if due {
            let _ = writeln!(err, "assemble: {done}/{total} {what}");
            self.last = Some((step, Instant::now()));
        }
    }
}

/// `hgpp assemble`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn assemble(
    task: &Path,
    catalogue: &Path,
    seed: u64,
    threads: Option<usize>,
    shard: Shard,
    (out, json): (&Path, bool),
    prepare_time_limit: Option<Duration>,
    io: &mut Io<'_>,
) -> Result<u8> {
    let spec = RunSpec {
        task: absolute(task)?,
        catalogue: absolute(catalogue)?,
        seed,
        shard,
        threads,
    };
    let mut reporter = Reporter::new();
    let mut preparing = PrepareReporter::new();
    let err = std::cell::RefCell::new(&mut *io.err);
    let limit = prepare_time_limit
        .unwrap_or_else(|| Duration::from_secs_f64(assembly::DEFAULT_PREPARE_TIME_LIMIT));
    let result = assembly::assemble_with(
        &spec,
        out,
        limit,
        &mut |step| preparing.report(step, *err.borrow_mut()),
        &mut |p| reporter.report(p, *err.borrow_mut()),
    );
    let outcome = match result {
        Ok(outcome) => outcome,
        Err(e) => return usage_error(e, spec.threads, io),
    };
    if let Some(bar) = reporter.bar {
        bar.finish();
    }
    if outcome.resumed > 0 {
        writeln!(
            io.err,
            "assemble: resumed {} assemblies from {}",
            outcome.resumed,
            out.display()
        )?;
    }
    print_summary(&outcome.summary, out, json, io)?;
    Ok(0)
}

/// `path` made absolute; the error names it (the working folder may be gone).
fn absolute(path: &Path) -> Result<PathBuf> {
    use anyhow::Context;
    std::path::absolute(path).with_context(|| format!("cannot resolve {}", path.display()))
}

/// `hgpp merge-assemblies`.
pub(crate) fn merge(dirs: &[PathBuf], out: &Path, json: bool, io: &mut Io<'_>) -> Result<u8> {
    if dirs.iter().any(|d| crate::same_file(d, out)) {
        writeln!(
            io.err,
            "error: --out {} is one of the folders merged: give another --out",
            out.display()
        )?;
        return Ok(2);
    }
    let summary = match assembly::merge(dirs, out) {
        Ok(summary) => summary,
        Err(e) => return usage_error(e, None, io),
    };
    print_summary(&summary, out, json, io)?;
    Ok(0)
}

/// An output over an input is a usage error (exit 2), as `render` and
/// `plan` treat it; any other error is returned.
fn usage_error(e: assembly::AssemblyError, threads: Option<usize>, io: &mut Io<'_>) -> Result<u8> {
    if matches!(e, assembly::AssemblyError::OutputIsInput { .. }) {
        writeln!(io.err, "error: {e}")?;
        return Ok(2);
    }
    let is_threads = matches!(e, assembly::AssemblyError::Threads(_));
    let e = anyhow::Error::from(e);
    Err(match threads.filter(|_| is_threads) {
        Some(n) => e.context(format!(
            "--threads {n}: the system would not start {n} worker threads; give fewer"
        )),
        None => e,
    })
}

/// Warns when outcomes hit the task's time limit: which ones do depends on
/// the machine's speed and load (and the threads), so the result may too.
fn warn_of_time_limits(summary: &serde_json::Value, io: &mut Io<'_>) -> Result<()> {
    let hit = summary["time_limit_outcomes"].as_u64().unwrap_or(0);
    if hit > 0 {
        writeln!(
            io.err,
            "assemble: warning: {hit} query outcomes hit the task's time limit ({} s): this result may depend on the machine (its speed, its load, --threads); a longer time_limit makes it reproducible",
            summary["time_limit_s"]
        )?;
    }
    Ok(())
}

fn print_summary(
    summary: &serde_json::Value,
    out: &Path,
    json: bool,
    io: &mut Io<'_>,
) -> Result<()> {
    warn_of_time_limits(summary, io)?;
    if json {
        writeln!(io.out, "{}", serde_json::to_string_pretty(summary)?)?;
        return Ok(());
    }
    let front = summary["front"].as_array().map_or(0, Vec::len);
    writeln!(
        io.out,
        "{} assemblies ({} out of reach), {} queries; {} on the Pareto front (success, cost):",
        summary["assemblies"],
        summary["out_of_reach"],
        summary["queries"].as_array().map_or(0, Vec::len),
        front
    )?;
    for entry in summary["ranking"]
        .as_array()
        .into_iter()
        .flatten()
        .take(front)
    {
        // Costs are sums of decimals: shown to six places, trailing zeros off.
        let cost = format!("{:.6}", entry["cost"].as_f64().unwrap_or(0.0));
        let cost = cost.trim_end_matches('0').trim_end_matches('.');
        writeln!(
            io.out,
            "  {:>6.1}%  cost {:<8}  {} ({} links)",
            entry["success"].as_f64().unwrap_or(0.0) * 100.0,
            cost,
            entry["modules"].as_str().unwrap_or(""),
            entry["links"].as_array().map_or(0, Vec::len),
        )?;
    }
    if front == 0 {
        writeln!(io.out, "  (no assembly meets the required success)")?;
    }
    writeln!(io.out, "written to {}", out.display())?;
    Ok(())
}
