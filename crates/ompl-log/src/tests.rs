use super::*;

fn experiment() -> Experiment {
    Experiment {
        name: "robustness-maze".to_owned(),
        host: "lab1".to_owned(),
        cpu: "2 cores".to_owned(),
        date_unix_s: 1_700_000_000,
        seed: 7,
        time_limit_s: 10.0,
        memory_limit_mb: 4096.0,
        run_count: 2,
        total_time_s: 3.5,
        version: "hgpp 0.1.0".to_owned(),
        setup: "scene maze.ron".to_owned(),
    }
}

/// One planner, a solved and an unsolved run.
fn planner(name: &str) -> PlannerBlock {
    PlannerBlock {
        name: name.to_owned(),
        params: vec![
            ("population".to_owned(), "50".to_owned()),
            ("policy".to_owned(), "all".to_owned()),
        ],
        properties: vec![
            ("time".to_owned(), PropertyType::Real),
            ("solved".to_owned(), PropertyType::Boolean),
            ("solution length".to_owned(), PropertyType::Real),
            ("classes tried".to_owned(), PropertyType::Integer),
        ],
        runs: vec![
            vec![
                Value::Real(0.25),
                Value::Boolean(true),
                Value::Real(12.5),
                Value::Integer(3),
            ],
            vec![
                Value::Real(10.0),
                Value::Boolean(false),
                Value::Real(f64::NAN),
                Value::Integer(7),
            ],
        ],
    }
}

fn lines(text: &str) -> Vec<&str> {
    text.lines().collect()
}

/// The log of valid input.
fn write(experiment: &Experiment, planners: &[PlannerBlock]) -> String {
    write_log(experiment, planners).expect("valid input")
}

/// The run rows of the first planner block, as the parser sees them.
fn run_rows(log: &str) -> Vec<String> {
    let all = lines(log);
    let start = all
        .iter()
        .position(|l| l.ends_with(" runs") && !l.ends_with("per planner"))
        .unwrap_or(all.len());
    let count: usize = all[start]
        .split(' ')
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    all[start + 1..start + 1 + count]
        .iter()
        .map(|s| (*s).to_owned())
        .collect()
}

#[test]
fn golden_log_matches_ompl_layout() {
    // Written by hand from Benchmark::saveResultsToStream: header, setup
    // and cpu blocks, counts, then the planner block closed by ".".
    let expected = "\
hgpp version 0.1.0
Experiment robustness-maze
0 experiment properties
Running on lab1
Starting at 2023-11-14 22:13:20
<<<|
scene maze.ron
|>>>
<<<|
2 cores
|>>>
7 is the random seed
10 seconds per run
4096 MB per run
2 runs per planner
3.5 seconds spent to collect the data
0 enum types
1 planners
hgpp all
2 common properties
policy = all
population = 50
4 properties for each run
time REAL
solved BOOLEAN
solution length REAL
classes tried INTEGER
2 runs
0.25; 1; 12.5; 3; \n10; 0; ; 7; \n.
";
    assert_eq!(
        write_log(&experiment(), &[planner("hgpp all")]),
        Ok(expected.to_owned())
    );
}

#[test]
fn counts_keep_the_words_the_parser_matches() {
    // The parser matches "planners" and "runs per planner" as last words,
    // also for a count of one; OMPL writes the empty experiment-property and
    // enum-type counts, which the parser matches as optional lines.
    let log = write_log(&experiment(), &[planner("a")]).unwrap_or_default();
    let all = lines(&log);
    assert!(all.contains(&"1 planners"), "{log}");
    assert!(all.contains(&"0 experiment properties"), "{log}");
    assert!(all.contains(&"0 enum types"), "{log}");
    assert!(all.contains(&"2 runs per planner"), "{log}");
    // Header order as the parser reads it.
    let order = [
        "hgpp version",
        "Experiment ",
        "0 experiment properties",
        "Running on ",
        "Starting at ",
        "<<<|",
        "7 is the random seed",
        "10 seconds per run",
        "4096 MB per run",
        "2 runs per planner",
        "3.5 seconds spent to collect the data",
        "0 enum types",
        "1 planners",
        "a",
    ];
    let positions: Vec<usize> = order
        .iter()
        .map(|p| {
            all.iter()
                .position(|l| l.starts_with(p))
                .unwrap_or(usize::MAX)
        })
        .collect();
    assert!(
        positions.windows(2).all(|w| w[0] < w[1]),
        "{positions:?}\n{log}"
    );
}

#[test]
fn run_rows_have_one_field_per_property() {
    let block = planner("p");
    let rows = run_rows(&write(&experiment(), std::slice::from_ref(&block)));
    assert_eq!(rows.len(), block.runs.len());
    for row in rows {
        // The parser splits on "; " and drops the last (empty) piece.
        let fields: Vec<&str> = row.split("; ").collect();
        assert_eq!(fields.len(), block.properties.len() + 1, "{row:?}");
        assert_eq!(fields.last(), Some(&""), "{row:?}");
    }
}

#[test]
fn booleans_are_written_as_one_and_zero() {
    let rows = run_rows(&write(&experiment(), &[planner("p")]));
    let solved: Vec<&str> = rows
        .iter()
        .map(|r| r.split("; ").nth(1).unwrap_or("?"))
        .collect();
    assert_eq!(solved, ["1", "0"]);
}

#[test]
fn non_finite_and_missing_values_are_empty_fields() {
    let mut block = planner("p");
    block.runs = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
        .iter()
        .map(|&x| {
            vec![
                Value::Real(x),
                Value::Missing,
                Value::Real(1.0),
                Value::Missing,
            ]
        })
        .collect();
    block.runs.push(vec![
        Value::Real(2.0),
        Value::Missing,
        Value::Real(f64::NAN),
        Value::Missing,
    ]);
    // Missing values are valid in any column.
    let log = write(
        &Experiment {
            run_count: 4,
            ..experiment()
        },
        &[block],
    );
    assert_eq!(
        run_rows(&log),
        ["; ; 1; ; ", "; ; 1; ; ", "; ; 1; ; ", "2; ; ; ; "]
    );
}

#[test]
fn names_with_spaces_are_kept() {
    let log = write(&experiment(), &[planner("hgpp all classes")]);
    let all = lines(&log);
    assert!(all.contains(&"hgpp all classes"));
    assert!(all.contains(&"classes tried INTEGER"));
    assert!(all.contains(&"solution length REAL"));
}

#[test]
fn regression_experiment_and_host_names_must_be_single_tokens() {
    // The parser keeps only the last word of these lines.
    let log = write(&experiment(), &[planner("p")]);
    assert!(lines(&log).contains(&"Experiment robustness-maze"), "{log}");
    assert!(lines(&log).contains(&"Running on lab1"), "{log}");
    let refused = |exp: Experiment| match write_log(&exp, &[planner("p")]) {
        Err(LogError::InvalidText { field, reason }) => Some((field, reason)),
        _ => None,
    };
    let spaced = Experiment {
        name: "my robustness run".to_owned(),
        ..experiment()
    };
    assert_eq!(
        refused(spaced),
        Some((
            "experiment name".to_owned(),
            "must be one token (the parser keeps only the last word)"
        ))
    );
    let tabbed = Experiment {
        host: "lab\t1".to_owned(),
        ..experiment()
    };
    assert_eq!(
        refused(tabbed),
        Some((
            "host".to_owned(),
            "must be one token (the parser keeps only the last word)"
        ))
    );
    let unnamed = Experiment {
        name: String::new(),
        ..experiment()
    };
    assert_eq!(
        refused(unnamed),
        Some(("experiment name".to_owned(), "is empty"))
    );
    let no_host = Experiment {
        host: String::new(),
        ..experiment()
    };
    assert_eq!(refused(no_host), Some(("host".to_owned(), "is empty")));
}

#[test]
fn header_needs_a_two_word_version_and_finite_numbers() {
    let exp = Experiment {
        version: "hgpp".to_owned(),
        ..experiment()
    };
    assert!(matches!(
        write_log(&exp, &[planner("p")]),
        Err(LogError::InvalidText { ref field, .. }) if field == "version"
    ));
    for (exp, field) in [
        (
            Experiment {
                time_limit_s: f64::NAN,
                ..experiment()
            },
            "time limit",
        ),
        (
            Experiment {
                memory_limit_mb: f64::INFINITY,
                ..experiment()
            },
            "memory limit",
        ),
        (
            Experiment {
                total_time_s: f64::NEG_INFINITY,
                ..experiment()
            },
            "total time",
        ),
    ] {
        assert_eq!(
            write_log(&exp, &[planner("p")]),
            Err(LogError::NonFinite {
                field: field.to_owned()
            })
        );
    }
}

#[test]
fn regression_setup_block_always_ends_with_the_marker_line() {
    // Without a line starting with "|>>>" the parser never stops reading.
    let exp = Experiment {
        setup: "a\r\n|>>> not the end\rb".to_owned(),
        cpu: "2 cores\n|>>>x".to_owned(),
        ..experiment()
    };
    let log = write(&exp, &[planner("p")]);
    let all = lines(&log);
    let open = all.iter().position(|l| *l == "<<<|").unwrap_or(0);
    let close = all.iter().position(|l| l.starts_with("|>>>")).unwrap_or(0);
    assert_eq!(&all[open + 1..close], ["a", " |>>> not the end", "b"]);
    assert_eq!(all[close], "|>>>");
    // The cpu block follows, escaped the same way.
    assert_eq!(
        &all[close + 1..close + 5],
        ["<<<|", "2 cores", " |>>>x", "|>>>"]
    );
    assert_eq!(all[close + 5], "7 is the random seed");
    // An empty cpu text still gives a well-formed (empty) block.
    let empty = write(
        &Experiment {
            cpu: String::new(),
            ..experiment()
        },
        &[planner("p")],
    );
    assert!(
        empty.contains("|>>>\n<<<|\n|>>>\n7 is the random seed\n"),
        "{empty}"
    );
}

#[test]
fn params_are_sorted_by_name_like_ompl() {
    let mut block = planner("p");
    block.params = vec![
        ("z".to_owned(), "1".to_owned()),
        ("a".to_owned(), "2 3".to_owned()),
    ];
    let log = write(&experiment(), std::slice::from_ref(&block));
    let all = lines(&log);
    let at = all
        .iter()
        .position(|l| *l == "2 common properties")
        .unwrap_or(0);
    assert_eq!(&all[at + 1..at + 3], ["a = 2 3", "z = 1"]);
    // A line break would end the parameter line early.
    for broken in ["2\n3", "2\r3"] {
        block.params[1].1 = broken.to_owned();
        assert!(matches!(
            write_log(&experiment(), std::slice::from_ref(&block)),
            Err(LogError::InvalidText {
                reason: "contains a line break",
                ..
            })
        ));
    }
    let mut block = planner("p\nq");
    block.params.clear();
    assert_eq!(
        write_log(&experiment(), &[block]),
        Err(LogError::InvalidText {
            field: "planner name".to_owned(),
            reason: "contains a line break"
        })
    );
}

#[test]
fn reals_read_back_as_the_same_number_and_stay_short() {
    let values = [
        0.0,
        -0.0,
        1.0,
        0.1,
        0.1 + 0.2,
        1e-5,
        9.99e-6,
        1e15,
        1e16,
        -1.5e-7,
        1e-300,
        1e300,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
        -123_456.789,
        1.0 / 3.0,
    ];
    for x in values {
        let text = format_real(x);
        assert_eq!(text.parse::<f64>().ok(), Some(x), "{x:e} written as {text}");
        assert!(text.len() <= 24, "{x:e} written as {text}");
        assert!(!text.contains([' ', ';', ',']), "{text}");
    }
}

#[test]
fn utc_dates_match_known_calendar_days() {
    // Reference values from Python's datetime (UTC).
    assert_eq!(format_utc(0), "1970-01-01 00:00:00");
    assert_eq!(format_utc(951_782_400), "2000-02-29 00:00:00");
    assert_eq!(format_utc(951_868_799), "2000-02-29 23:59:59");
    assert_eq!(format_utc(1_700_000_000), "2023-11-14 22:13:20");
    assert_eq!(format_utc(4_107_542_399), "2100-02-28 23:59:59");
    assert_eq!(format_utc(253_402_300_799), "9999-12-31 23:59:59");
    // No overflow at the far end (u64::MAX mod 86400 s is 07:00:15).
    assert!(format_utc(u64::MAX).ends_with(" 07:00:15"));
}

#[test]
fn strict_mode_rejects_rows_of_wrong_length() {
    let mut block = planner("p");
    block.runs[0].pop();
    block.runs[1].push(Value::Integer(1));
    let err = write_log(&experiment(), std::slice::from_ref(&block));
    assert_eq!(
        err,
        Err(LogError::RowLength {
            planner: "p".to_owned(),
            run: 0,
            expected: 4,
            found: 3
        })
    );
    // Too long a row is refused as well.
    block.runs[0].push(Value::Integer(3));
    assert_eq!(
        write_log(&experiment(), &[block]),
        Err(LogError::RowLength {
            planner: "p".to_owned(),
            run: 1,
            expected: 4,
            found: 5
        })
    );
}

#[test]
fn strict_mode_rejects_values_of_the_wrong_type() {
    let mut block = planner("p");
    block.runs[1][1] = Value::Integer(0);
    let err = write_log(&experiment(), &[block]);
    assert!(
        matches!(err, Err(LogError::TypeMismatch { run: 1, ref property, .. }) if property == "solved")
    );
    // An integer in a REAL column is fine (SQLite stores it as a real).
    let mut block = planner("p");
    block.runs[0][0] = Value::Integer(1);
    assert!(write_log(&experiment(), &[block]).is_ok());
}

#[test]
fn strict_mode_rejects_names_the_parser_cannot_turn_into_columns() {
    for bad in [
        "order",
        "Select",
        "id",
        "plannerid",
        "",
        "2nd try",
        "a-b",
        "solution (m)",
    ] {
        let mut block = planner("p");
        block.properties[3].0 = bad.to_owned();
        let err = write_log(&experiment(), &[block]);
        assert!(
            matches!(err, Err(LogError::InvalidName { ref name, .. }) if name == bad),
            "{bad:?}: {err:?}"
        );
    }
    // Duplicates, also up to case and spacing, within one planner.
    for duplicate in ["Solution  length", "solution_length", "TIME"] {
        let mut block = planner("p");
        block.properties[3].0 = duplicate.to_owned();
        assert!(
            matches!(
                write_log(&experiment(), &[block]),
                Err(LogError::InvalidName { ref name, reason, .. })
                    if name == duplicate && reason.starts_with("appears twice")
            ),
            "{duplicate:?}"
        );
    }
}

#[test]
fn strict_mode_rejects_columns_differing_in_case_across_planners() {
    let mut second = planner("q");
    second.properties[0].0 = "Time".to_owned();
    let planners = [planner("p"), second];
    assert!(matches!(
        write_log(&experiment(), &planners),
        Err(LogError::InvalidName { ref name, .. }) if name == "Time"
    ));
    // The same spelling in both planners shares one column.
    let log = write(&experiment(), &[planner("p"), planner("q")]);
    assert_eq!(
        lines(&log).iter().filter(|l| **l == "time REAL").count(),
        2,
        "{log}"
    );
}

#[test]
fn strict_mode_checks_run_count_planner_names_and_emptiness() {
    let exp = Experiment {
        run_count: 3,
        ..experiment()
    };
    assert!(matches!(
        write_log(&exp, &[planner("p")]),
        Err(LogError::RunCount {
            expected: 3,
            found: 2,
            ..
        })
    ));
    let exp = Experiment {
        run_count: 0,
        ..experiment()
    };
    assert!(write_log(&exp, &[planner("p")]).is_ok());
    assert_eq!(
        write_log(&experiment(), &[planner("p"), planner("p")]),
        Err(LogError::DuplicatePlanner {
            name: "p".to_owned()
        })
    );
    assert_eq!(write_log(&experiment(), &[]), Err(LogError::NoPlanners));
}

#[test]
fn value_conversions_map_none_to_missing() {
    assert_eq!(Value::from(Some(2.5)), Value::Real(2.5));
    assert_eq!(Value::from(None::<f64>), Value::Missing);
    assert_eq!(Value::from(Some(true)), Value::Boolean(true));
    assert_eq!(Value::from(3usize), Value::Integer(3));
    assert_eq!(Value::from(usize::MAX), Value::Integer(i64::MAX));
}

#[test]
fn standard_properties_are_in_the_documented_order() {
    let names: Vec<String> = standard_properties()
        .iter()
        .map(|(n, t)| format!("{n} {t}"))
        .collect();
    assert_eq!(
        names,
        [
            "time REAL",
            "solved BOOLEAN",
            "approximate solution BOOLEAN",
            "solution length REAL",
            "solution clearance REAL",
            "solution segments INTEGER",
            "graph states INTEGER",
            "memory REAL",
            "correct solution BOOLEAN",
        ]
    );
}

#[test]
fn error_messages_keep_their_wording() {
    let cases = [
        (LogError::NoPlanners, "no planner blocks to write"),
        (
            LogError::DuplicatePlanner {
                name: "p".to_owned(),
            },
            "planner name \"p\" appears twice",
        ),
        (
            LogError::InvalidText {
                field: "host".to_owned(),
                reason: "is empty",
            },
            "host: is empty",
        ),
        (
            LogError::InvalidName {
                context: "properties of planner \"p\"".to_owned(),
                name: "order".to_owned(),
                reason: "is an SQL keyword",
            },
            "properties of planner \"p\": property name \"order\" is an SQL keyword",
        ),
        (
            LogError::RowLength {
                planner: "p".to_owned(),
                run: 0,
                expected: 4,
                found: 3,
            },
            "planner \"p\", run 0: 3 values for 4 properties",
        ),
        (
            LogError::TypeMismatch {
                planner: "p".to_owned(),
                run: 1,
                property: "solved".to_owned(),
                expected: PropertyType::Boolean,
                found: Value::Integer(0),
            },
            "planner \"p\", run 1: value Integer(0) does not fit \"solved\" of type BOOLEAN",
        ),
        (
            LogError::RunCount {
                planner: "p".to_owned(),
                expected: 3,
                found: 2,
            },
            "planner \"p\" has 2 runs but the experiment declares 3 runs per planner",
        ),
        (
            LogError::NonFinite {
                field: "time limit".to_owned(),
            },
            "time limit must be a finite number",
        ),
    ];
    for (error, text) in cases {
        assert_eq!(error.to_string(), text);
    }
    // It is a std error, usable with `?` into `Box<dyn Error>` or anyhow.
    let boxed: Box<dyn std::error::Error> = Box::new(LogError::NoPlanners);
    assert!(boxed.source().is_none());
}

/// End to end with OMPL's own parser:
/// `cargo test -p hgpp-ompl-log -- --ignored ompl_benchmark_statistics`.
#[test]
#[ignore = "needs OMPL's ompl_benchmark_statistics (pip install ompl) and python3"]
fn ompl_benchmark_statistics_reads_the_log_back() {
    use std::process::Command;
    let dir = std::env::temp_dir().join(format!("hgpp-ompl-log-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let (log, db) = (dir.join("robustness.log"), dir.join("robustness.db"));
    let mut all = planner("hgpp-all");
    all.params[1].1 = "all classes".to_owned();
    let planners = [planner("hgpp-shortest"), all];
    let text = write_log(&experiment(), &planners).expect("valid input");
    std::fs::write(&log, text).expect("write log");

    let parse = Command::new("ompl_benchmark_statistics")
        .arg(&log)
        .arg("-d")
        .arg(&db)
        .output();
    let parse = parse.expect("ompl_benchmark_statistics on PATH");
    assert!(
        parse.status.success(),
        "{}",
        String::from_utf8_lossy(&parse.stderr)
    );

    // The header fields, both configurations, and per run: the unsolved run's
    // length is NULL, booleans are 0/1, the names with spaces became columns.
    let query = r#"
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
print(c.execute("SELECT name, hostname, date, runcount, seed, timelimit, memorylimit, totaltime, version, setup, cpuinfo FROM experiments").fetchall())
print(c.execute("SELECT name, settings FROM plannerConfigs ORDER BY id").fetchall())
print(c.execute("SELECT p.name, COUNT(*), AVG(r.solved) FROM runs r JOIN plannerConfigs p ON p.id = r.plannerid GROUP BY p.id ORDER BY p.id").fetchall())
print(c.execute("SELECT group_concat(coalesce(solution_length, 'NULL') || '/' || solved || '/' || classes_tried, ' ') FROM runs").fetchone()[0])
print(c.execute("SELECT COUNT(*) FROM enums").fetchone()[0], c.execute("SELECT COUNT(*) FROM progress").fetchone()[0])
"#;
    let dump = Command::new("python3")
        .args(["-c", query, &db.to_string_lossy()])
        .output()
        .expect("python3 on PATH");
    assert!(
        dump.status.success(),
        "{}",
        String::from_utf8_lossy(&dump.stderr)
    );
    let dump = String::from_utf8_lossy(&dump.stdout).into_owned();
    let expected = r#"[('robustness-maze', 'lab1', '2023-11-14 22:13:20', 2, '7', 10.0, 4096.0, 3.5, 'hgpp 0.1.0', 'scene maze.ron\n', '2 cores\n')]
[('hgpp-shortest', 'policy = all\n;population = 50\n;'), ('hgpp-all', 'policy = all classes\n;population = 50\n;')]
[('hgpp-shortest', 2, 0.5), ('hgpp-all', 2, 0.5)]
12.5/1/3 NULL/0/7 12.5/1/3 NULL/0/7
0 0
"#;
    assert_eq!(dump, expected);
    let _ = std::fs::remove_dir_all(&dir);
}
