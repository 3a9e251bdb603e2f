#!/usr/bin/env python3
"""Summarize the OMPL 1.5.2 PlanarManipulator benchmark logs ($RESULTS/raw/*.log, from run-ik.sh and
run-goal.sh) into docs/data/ompl-native.json, merging both goal modes:
  "ik-goal-sampler": the demo's own goal (PlanarManipulatorIKGoal: EE within 1e-3 of the goal point,
                     goal states made by the demo's background FABRIK thread)
  "goal-state":      --goal-config FILE: ompl::base::GoalState at a given configuration, joint-space
                     (Euclidean, rad) threshold 1e-3, no goal-sampling thread.
Adapted from the anchor's scripts/summarize.py (same log parser).
usage: RESULTS=$HOME/ompl-native/results python3 bench/ompl-native/summarize.py [--out FILE] [--readme]
  --readme  also rewrite the table between the <!-- table:start/end --> markers of bench/ompl-native/README.md
"""
import argparse, glob, json, math, os, re, statistics

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
RES = os.environ.get("RESULTS") or os.path.join(os.path.expanduser("~"), "ompl-native", "results")
RAW = os.path.join(RES, "raw")
STATUS = ["Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
          "Approximate solution", "Exact solution", "Crash", "Abort", "Type count"]
MODES = {"0": "ik-goal-sampler", "1": "goal-state"}
PLANNERS = ["RRTConnect", "KPIECE1", "XXL", "TSRRT", "STRIDE"]


def parse_log(path):
    """OMPL Benchmark log -> {experiment, <INTEGER experiment properties>, planners: {name: {runs: [...]}}}."""
    lines = [l.rstrip("\n") for l in open(path)]
    i = 0
    exp = {"planners": {}}
    while i < len(lines):
        l = lines[i]
        m = re.match(r"^(\w+) INTEGER = (\S+)$", l)
        if m:
            exp[m.group(1)] = int(m.group(2))
        m = re.match(r"^Experiment (.*)$", l)
        if m:
            exp["experiment"] = m.group(1)
        m = re.match(r"^(\d+) planners$", l)
        if m:
            i += 1
            for _ in range(int(m.group(1))):
                name = lines[i]; i += 1
                nc = int(lines[i].split()[0]); i += 1
                i += nc
                npr = int(lines[i].split()[0]); i += 1
                props = [" ".join(x.split()[:-1]) for x in lines[i:i + npr]]; i += npr
                nr = int(lines[i].split()[0]); i += 1
                runs = []
                for x in lines[i:i + nr]:
                    vals = [v.strip() for v in x.split(";")]
                    runs.append({p: vals[k] for k, p in enumerate(props) if k < len(vals)})
                i += nr
                while i < len(lines) and lines[i] != ".":
                    i += 1
                i += 1
                exp["planners"][name.replace("geometric_", "")] = {"runs": runs}
            continue
        i += 1
    return exp


def fnum(v):
    try:
        x = float(v)
        return None if math.isnan(x) else x
    except (TypeError, ValueError):
        return None


def meta(tag):
    p = os.path.join(RAW, tag + ".meta")
    d = {}
    if os.path.exists(p):
        for l in open(p):
            k, _, v = l.partition(": ")
            d[k] = v.strip()
    return d


def p95(xs):
    """Nearest-rank 95th percentile: the ceil(0.95 k)-th smallest of k values (= the max for k <= 19)."""
    xs = sorted(xs)
    return xs[max(0, math.ceil(0.95 * len(xs)) - 1)] if xs else None


def rows_from_logs():
    rows = []
    for path in sorted(glob.glob(os.path.join(RAW, "*.log"))):
        tag = os.path.basename(path)[:-4]
        exp = parse_log(path)
        problem = exp.get("experiment", "").split(" - ")[-1]
        mode = MODES.get(str(exp.get("goal_state", 0)))
        md = meta(tag)
        for pl, d in exp["planners"].items():
            runs = d["runs"]
            solved = [r for r in runs if r.get("solved") == "1"]
            ts = [t for t in (fnum(r.get("time")) for r in solved) if t is not None]
            statuses = {}
            for r in runs:
                s = r.get("status")
                s = STATUS[int(s)] if s not in (None, "") and int(s) < len(STATUS) else "?"
                statuses[s] = statuses.get(s, 0) + 1
            n = exp.get("num_links")
            script = ("bash bench/ompl-native/run-ik.sh %d" % n if mode == "ik-goal-sampler"
                      else "bash bench/ompl-native/run-goal.sh GOALDIR  # GOALDIR/%s-%d.txt" % (problem, n))
            row = {
                "problem": problem, "n": n, "planner": pl, "mode": mode,
                "runs": len(runs), "solved": len(solved),
                "median_s": statistics.median(ts) if ts else None,
                "mean_s": statistics.mean(ts) if ts else None,
                "p95_s": p95(ts),
                "solve_times_solved_s": ts,
                "run_times_all_s": [fnum(r.get("time")) for r in runs],
                "statuses": statuses,
                "command": md.get("cmd"),
                "script": script,
                "time_limit_s": fnum(re.search(r" -t (\S+)", md.get("cmd", "")).group(1)) if " -t " in md.get("cmd", "") else None,
                "median_graph_states": (statistics.median([g for g in (fnum(r.get("graph states")) for r in runs) if g is not None])
                                        if runs else None),
                "load_start": md.get("start"), "load_end": md.get("end"), "process_time": md.get("time"),
                "raw_log": os.path.basename(path),
            }
            if mode == "ik-goal-sampler":
                row["ik_goal_states_at_run_end"] = [int(r["goal states"]) for r in runs if r.get("goal states") not in (None, "")]
            else:
                row["goal_config"] = md.get("goal_config")
            rows.append(row)
    order = {"corridor": 0, "constricted": 1}
    plorder = {p: i for i, p in enumerate(PLANNERS)}
    rows.sort(key=lambda r: (order.get(r["problem"], 9), r["mode"] != "ik-goal-sampler", r["n"] or 0,
                             plorder.get(r["planner"], 9)))
    return rows


def table(rows):
    def f(x):
        return "-" if x is None else f"{x:.3f}"
    out = ["| problem | n | planner | mode | solved/runs | median s | mean s | p95 s | IK goal states at run end | statuses |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        gs = ",".join(map(str, r.get("ik_goal_states_at_run_end", []))) or "-"
        st = ", ".join(f"{k}: {v}" for k, v in sorted(r["statuses"].items()))
        out.append(f"| {r['problem']} | {r['n']} | {r['planner']} | {r['mode']} | {r['solved']}/{r['runs']} | "
                   f"{f(r['median_s'])} | {f(r['mean_s'])} | {f(r['p95_s'])} | {gs} | {st} |")
    return "\n".join(out)


def compact_table(rows):
    def f(x):
        return "-" if x is None else f"{x:.3f}"
    out = ["| problem | n | planner | mode | solved/runs | median s | p95 s | IK goal states at run end |",
           "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        gs = ",".join(map(str, r.get("ik_goal_states_at_run_end", []))) or "-"
        out.append(f"| {r['problem']} | {r['n']} | {r['planner']} | {r['mode']} | {r['solved']}/{r['runs']} | "
                   f"{f(r['median_s'])} | {f(r['p95_s'])} | {gs} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(REPO, "docs", "data", "ompl-native.json"))
    ap.add_argument("--readme", action="store_true")
    a = ap.parse_args()
    rows = rows_from_logs()
    loads = []
    lp = os.path.join(RAW, "load.txt")
    if os.path.exists(lp):
        loads = [l.rstrip("\n") for l in open(lp)]
    doc = {
        "what": "OMPL 1.5.2 (Debian libompl-dev 1.5.2+ds1-1) PlanarManipulator demo, native C++, benchmark mode "
                "(ompl::tools::Benchmark), one process per (problem, n, planner, mode), one process at a time, nice -n 5",
        "driver": "bench/ompl-native/PlanarManipulatorBench.cpp (anchor driver + goal-config.diff)",
        "modes": {
            "ik-goal-sampler": "the demo's PlanarManipulatorIKGoal: solved when the end effector is within 1e-3 (Euclidean) "
                               "of the goal point, orientation free; goal states from the demo's background FABRIK thread",
            "goal-state": "--goal-config FILE: ompl::base::GoalState at the given joint angles, threshold 1e-3 joint-space "
                          "Euclidean distance (rad); no goal-sampling thread",
        },
        "solved": "OMPL exact solution; approximate solutions count as unsolved",
        "times": "OMPL Benchmark `time` (wall time of solve(), incl. any wait for IK goal samples), solved runs only, seconds; "
                 "p95 is nearest-rank (= max for fewer than 20 solved runs)",
        "machine": "2-vCPU VM, shared with other work (see load)",
        "load": loads,
        "resummarize": "RESULTS=$HOME/ompl-native/results python3 bench/ompl-native/summarize.py --readme",
        "rows": rows,
    }
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    t = table(rows)
    print(t)
    print(f"{len(rows)} rows -> {a.out}")
    if a.readme:
        rp = os.path.join(HERE, "README.md")
        s = open(rp).read()
        ct = compact_table(rows)
        s2 = re.sub(r"(<!-- table:start -->\n).*?(<!-- table:end -->)", lambda m: m.group(1) + ct + "\n" + m.group(2),
                    s, flags=re.S)
        open(rp, "w").write(s2)


if __name__ == "__main__":
    main()
