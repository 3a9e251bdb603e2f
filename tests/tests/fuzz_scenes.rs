//! A fuzz target for the scene loader, as a proptest generator of mutated
//! and nested scene texts, RON and JSON (no nightly toolchain needed): every command
//! loads scenes, so `hgpp check` on hostile text must never panic or
//! abort, must exit 0 or 1, must give a `file:line:col:` for every problem
//! of a file it could read, and must stay within a memory bound.
//!
//! The cases are bounded for CI (`FUZZ_CASES`, default 400, about a
//! second); run longer with `FUZZ_CASES=100000 cargo test -p hgpp-tests
//! --test fuzz_scenes --release`.
//!
//! This file is its own test binary with one test, so the counting
//! allocator below sees only the case being run.

use hgpp_tests::{hgpp, temp_dir};
use peak_alloc::PeakAlloc;
use proptest::prelude::*;

/// The system allocator, with the peak of the bytes live (`peak_alloc`).
#[global_allocator]
static ALLOCATOR: PeakAlloc = PeakAlloc;

/// A valid scene to mutate.
const SEED_TEXT: &str = r#"// a scene
(
    name: "fuzz",
    workspace: (width: 40.0, height: 30.0),
    obstacles: [
        [(10.0, 10.0), (20.0, 10.0), (20.0, 20.0), (10.0, 20.0)], /* one */
        [(25.0, 2.0), (30.0, 2.0), (30.0, 8.0)],
    ],
    robot: (base: (5.0, 2.0), links: [5.0, 5.0, 5.0]),
    query: Some((start: (2.0, 25.0), goal: (30.0, 25.0))),
)
"#;

/// The same scene as JSON, as `json.dump` writes it.
const SEED_JSON: &str = r#"{"name": "fuzz", "workspace": {"width": 40.0, "height": 30.0},
 "obstacles": [[[10.0, 10.0], [20.0, 10.0], [20.0, 20.0], [10.0, 20.0]],
               [[25.0, 2.0], [30.0, 2.0], [30.0, 8.0]]],
 "robot": {"base": [5.0, 2.0], "links": [5.0, 5.0, 5.0], "thickness": null},
 "query": {"start": [2.0, 25.0], "goal": [30.0, 25.0], "start_config": null}}
"#;

/// Fragments that mean something to RON, JSON or the validator.
const FRAGMENTS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "\"",
    "'",
    "/*",
    "*/",
    "//",
    "\n",
    "r#\"",
    "\"#",
    "r\"",
    "Some(",
    "None",
    "1e308",
    "-1e308",
    "1e-320",
    "NaN",
    "inf",
    "-0.0",
    "0",
    "1e400",
    "name",
    "workspace",
    "obstacles",
    "robot",
    "links",
    "query",
    "start_config",
    "\u{1b}",
    "\u{0}",
    "é",
    "\u{feff}",
    "\\",
    "\\u{41}",
    "true",
    "(1.0, 2.0)",
    "[(0.0,0.0)]",
    "null",
    "[1.0, 2.0]",
    "[[0.0,0.0]]",
    "\"links\": ",
    "\\u0041",
    "{\"a\": 1}",
];

/// One edit of a text.
#[derive(Clone, Debug)]
enum Edit {
    /// Delete `len` characters at (a fraction of the text's length) `at`.
    Delete { at: f64, len: usize },
    /// Insert a fragment `times` times at `at`.
    Insert {
        at: f64,
        fragment: usize,
        times: usize,
    },
    /// Duplicate `len` characters at `at`.
    Duplicate { at: f64, len: usize },
    /// Replace a character at `at` by an arbitrary one.
    Replace { at: f64, c: char },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0, 1usize..40).prop_map(|(at, len)| Edit::Delete { at, len }),
        (
            0.0..1.0,
            0..FRAGMENTS.len(),
            prop_oneof![Just(1usize), Just(2), 1usize..3000]
        )
            .prop_map(|(at, fragment, times)| Edit::Insert {
                at,
                fragment,
                times
            }),
        (0.0..1.0, 1usize..200).prop_map(|(at, len)| Edit::Duplicate { at, len }),
        (0.0..1.0, any::<char>()).prop_map(|(at, c)| Edit::Replace { at, c }),
    ]
}

/// The character index `at` (a fraction) of `chars`.
fn index(chars: &[char], at: f64) -> usize {
    ((chars.len() as f64 * at) as usize).min(chars.len())
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for e in edits {
        match *e {
            Edit::Delete { at, len } => {
                let i = index(&chars, at);
                let j = (i + len).min(chars.len());
                chars.drain(i..j);
            }
            Edit::Insert {
                at,
                fragment,
                times,
            } => {
                let i = index(&chars, at);
                let insert: Vec<char> = FRAGMENTS[fragment].repeat(times).chars().collect();
                chars.splice(i..i, insert);
            }
            Edit::Duplicate { at, len } => {
                let i = index(&chars, at);
                let j = (i + len).min(chars.len());
                let copy: Vec<char> = chars[i..j].to_vec();
                chars.splice(j..j, copy);
            }
            Edit::Replace { at, c } => {
                let i = index(&chars, at);
                if i < chars.len() {
                    chars[i] = c;
                }
            }
        }
    }
    chars.into_iter().collect()
}

/// The most memory one check of a fuzzed file may hold at once.
const MEMORY_BOUND: usize = 256 << 20;

fn cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(400)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn hostile_scene_texts_get_a_clear_error_never_a_crash(
        edits in prop::collection::vec(edit(), 1..8),
        json in any::<bool>(),
    ) {
        let text = apply(if json { SEED_JSON } else { SEED_TEXT }, &edits);
        let dir = temp_dir("fuzz");
        let file = dir.join(if json { "scene.json" } else { "scene.ron" });
        std::fs::write(&file, &text).unwrap();
        ALLOCATOR.reset_peak_usage();
        let before = ALLOCATOR.current_usage();
        let out = std::panic::catch_unwind(|| hgpp(&["check", file.to_str().unwrap()]));
        let peak = ALLOCATOR.peak_usage().saturating_sub(before);
        prop_assert!(out.is_ok(), "panicked on {text:?}");
        let out = out.unwrap();
        prop_assert!(out.status == 0 || out.status == 1, "status {} on {text:?}", out.status);
        prop_assert!(peak < MEMORY_BOUND, "{peak} bytes at once on {} chars", text.len());
        if out.status == 1 {
            let name = file.display().to_string();
            let problems: Vec<&str> = out
                .stderr
                .lines()
                .filter(|l| !l.starts_with("error: ") && !l.trim().is_empty())
                .collect();
            prop_assert!(!problems.is_empty(), "no problem named: {}", out.stderr);
            for line in problems {
                // `file:line:col: message`, line and column numbers.
                let rest = line.strip_prefix(&format!("{name}:"));
                let place = rest.and_then(|r| {
                    let mut parts = r.splitn(3, ':');
                    let l = parts.next()?.parse::<usize>().ok()?;
                    let c = parts.next()?.parse::<usize>().ok()?;
                    Some((l, c))
                });
                prop_assert!(
                    place.is_some_and(|(l, c)| l >= 1 && c >= 1),
                    "no line:col in {line:?} for {text:?}"
                );
            }
        }
    }
}
