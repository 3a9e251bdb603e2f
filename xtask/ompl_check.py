#!/usr/bin/env python3
"""Sanity check of a benchmark database made by OMPL's ompl_benchmark_statistics.

`cargo xtask robustness` writes OMPL-format benchmark logs (the `ompl-log` crate, crates/ompl-log);
OMPL's `ompl_benchmark_statistics` (from `pip install ompl`) turns them into
an SQLite database. This script checks that the database holds what the logs
should have put there, using only the Python standard library.

Usage:
    ompl_benchmark_statistics robustness.log -d robustness.db
    python3 xtask/ompl_check.py robustness.db \
        [--planners hgpp-shortest hgpp-all] [--runs 1000] [--experiments 1]

It prints the number of experiments and planner configurations, for every
(experiment, planner) pair the number of runs and the fraction solved, and,
when there are several experiments, the same per planner over all of them.

Exit status:
    0  everything is present;
    1  something is missing: no experiment, no planner, an expected planner
       absent, a pair with no runs, fewer or more runs than --runs (or than
       the experiment's declared run count), a missing `solved` column or
       `solved` values that are NULL;
    2  the database cannot be read (missing file, not an OMPL database).
"""

import argparse
import sqlite3
import sys
from pathlib import Path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("database", type=Path, help="SQLite database from ompl_benchmark_statistics")
    parser.add_argument("--planners", nargs="*", default=[], help="planner names that must be present")
    parser.add_argument("--runs", type=int, help="runs every planner must have in every experiment")
    parser.add_argument("--experiments", type=int, help="number of experiments expected")
    args = parser.parse_args()

    if not args.database.is_file():
        print(f"error: {args.database} does not exist", file=sys.stderr)
        return 2
    try:
        # Read-only: a typo must not create an empty database.
        conn = sqlite3.connect(f"file:{args.database}?mode=ro", uri=True)
        tables = {row[0] for row in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        missing_tables = {"experiments", "plannerConfigs", "runs"} - tables
        if missing_tables:
            print(f"error: not an OMPL benchmark database (no {', '.join(sorted(missing_tables))})", file=sys.stderr)
            return 2
        return check(conn, args)
    except sqlite3.DatabaseError as e:
        print(f"error: cannot read {args.database}: {e}", file=sys.stderr)
        return 2


def check(conn, args):
    problems = []
    experiments = conn.execute("SELECT id, name, runcount FROM experiments ORDER BY id").fetchall()
    planners = conn.execute("SELECT id, name FROM plannerConfigs ORDER BY id").fetchall()
    run_columns = {row[1] for row in conn.execute("PRAGMA table_info(runs)")}
    print(f"experiments: {len(experiments)}")
    print(f"planners: {len(planners)}")

    if not experiments:
        problems.append("no experiment")
    if args.experiments is not None and len(experiments) != args.experiments:
        problems.append(f"{len(experiments)} experiments, expected {args.experiments}")
    if not planners:
        problems.append("no planner")
    names = {name for _, name in planners}
    for name in args.planners:
        if name not in names:
            problems.append(f"planner {name!r} missing")
    has_solved = "solved" in run_columns
    if not has_solved:
        problems.append("runs have no 'solved' column")

    solved_expr = "AVG(solved), SUM(solved IS NULL)" if has_solved else "NULL, 0"
    for exp_id, exp_name, declared_runs in experiments:
        for planner_id, planner_name in planners:
            runs, solved, null_solved = conn.execute(
                f"SELECT COUNT(*), {solved_expr} FROM runs WHERE experimentid=? AND plannerid=?",
                (exp_id, planner_id),
            ).fetchone()
            if runs == 0:
                # One log can hold planners that another experiment lacks:
                # only the expected ones must appear in every experiment.
                if planner_name in args.planners or not args.planners:
                    problems.append(f"experiment {exp_name!r}: planner {planner_name!r} has no runs")
                continue
            fraction = "n/a" if solved is None else f"{solved:.3f}"
            print(f"experiment {exp_name!r} planner {planner_name!r}: runs {runs}, solved fraction {fraction}")
            expected = args.runs if args.runs is not None else (declared_runs if declared_runs and declared_runs > 0 else None)
            if expected is not None and runs != expected:
                problems.append(f"experiment {exp_name!r}: planner {planner_name!r} has {runs} runs, expected {expected}")
            if null_solved:
                problems.append(f"experiment {exp_name!r}: planner {planner_name!r} has {null_solved} runs without 'solved'")

    if len(experiments) > 1:
        # Totals per planner name over all experiments (e.g. over all scenes).
        for name, runs, solved in conn.execute(
            f"SELECT p.name, COUNT(*), {'AVG(solved)' if has_solved else 'NULL'} FROM runs r "
            "JOIN plannerConfigs p ON p.id = r.plannerid GROUP BY p.name ORDER BY MIN(p.id)"
        ):
            fraction = "n/a" if solved is None else f"{solved:.3f}"
            print(f"all experiments planner {name!r}: runs {runs}, solved fraction {fraction}")

    for problem in problems:
        print(f"problem: {problem}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
