//! Small frictions of the command line, each pinned: what `render` and
//! `graph` say they wrote, what `check` shows of an arm, the class colours
//! of `graph`, and the exit statuses in `--help`.

use hgpp_tests::{hgpp, root, scene, temp_dir};

#[test]
fn regression_render_and_graph_printed_nothing_on_success() {
    let dir = temp_dir("frictions_wrote");
    let svg = dir.join("np.svg");
    let np = scene("narrow-passage");
    let out = hgpp(&["render", np.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    assert!(svg.exists());
    assert_eq!(
        out.stdout,
        format!("wrote {}: narrow-passage\n", svg.display())
    );
    let graph = dir.join("graph.svg");
    let out = hgpp(&["graph", np.to_str().unwrap(), "-o", graph.to_str().unwrap()]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    assert!(graph.exists());
    assert!(
        out.stdout
            .starts_with(&format!("wrote {}: ", graph.display())),
        "{}",
        out.stdout
    );
    // With --json the JSON is alone on stdout, and the note goes to stderr.
    let out = hgpp(&[
        "graph",
        np.to_str().unwrap(),
        "-o",
        graph.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    serde_json::from_str::<serde_json::Value>(&out.stdout).unwrap();
    assert!(out.stderr.starts_with("wrote "), "{}", out.stderr);
}

#[test]
fn regression_check_printed_a_modular_arm_like_a_thin_one() {
    let modular = root().join("examples/modular-arm.ron");
    let out = hgpp(&["check", modular.to_str().unwrap()]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let arm = out
        .stdout
        .lines()
        .find(|l| l.trim_start().starts_with("arm"))
        .unwrap();
    for shown in [
        "link widths 0.8, 0.8, 0.6, 0.6, 0.4, 0.4",
        "joint limits free, ±2.6, ±2.6, ±2.6, ±2.6, ±2.6 rad",
        "self-collision checked",
    ] {
        assert!(arm.contains(shown), "{arm}");
    }
    let plain = hgpp(&["check", scene("large-obstacle").to_str().unwrap()]);
    let plain_arm = plain
        .stdout
        .lines()
        .find(|l| l.trim_start().starts_with("arm"))
        .unwrap();
    assert!(
        plain_arm.contains("thin links; free joints; self-collision not checked"),
        "{plain_arm}"
    );
}

/// CIE L*a*b* of an sRGB colour `#rrggbb` (D65).
fn lab(hex: &str) -> [f64; 3] {
    let c = |i: usize| {
        let v = u8::from_str_radix(&hex[i..i + 2], 16).unwrap() as f64 / 255.0;
        if v > 0.04045 {
            ((v + 0.055) / 1.055).powf(2.4)
        } else {
            v / 12.92
        }
    };
    let (r, g, b) = (c(1), c(3), c(5));
    let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    let f = |t: f64| {
        if t > 0.008856 {
            t.cbrt()
        } else {
            7.787 * t + 16.0 / 116.0
        }
    };
    [
        116.0 * f(y) - 16.0,
        500.0 * (f(x) - f(y)),
        200.0 * (f(y) - f(z)),
    ]
}

#[test]
fn regression_graph_showed_8_of_12_classes_and_two_in_navy() {
    let dir = temp_dir("frictions_classes");
    let svg = dir.join("graph.svg");
    let out = hgpp(&[
        "graph",
        scene("narrow-passage").to_str().unwrap(),
        "--classes",
        "12",
        "--cutoff",
        "4",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 0, "{}", out.stderr);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("12 homotopy classes within"),
        "the scene has 12 classes"
    );
    assert!(text.contains("(all shown)"), "caption");
    // The legend's swatches: one per class, every two clearly apart
    // (CIE76 ΔE ≥ 20; the old 5th and 7th, both navy, were 17 apart).
    let fills: Vec<&str> = text
        .split(r#"<rect x="14" "#)
        .skip(1)
        .map(|r| {
            let at = r.find(r#"fill=""#).unwrap() + 6;
            &r[at..at + 7]
        })
        .collect();
    assert_eq!(fills.len(), 12, "{fills:?}");
    for i in 0..fills.len() {
        for j in i + 1..fills.len() {
            let (a, b) = (lab(fills[i]), lab(fills[j]));
            let de = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            assert!(
                de >= 20.0,
                "classes {i} and {j}: {} and {} are {de:.1} apart",
                fills[i],
                fills[j]
            );
        }
    }
}

#[test]
fn regression_exit_codes_were_only_in_the_readme() {
    let out = hgpp(&["--help"]);
    assert_eq!(out.status, 0);
    for line in [
        "Exit status:",
        "  2  a usage error",
        "  3  `hgpp plan` ran but found no motion",
    ] {
        assert!(out.stdout.contains(line), "{}", out.stdout);
    }
}
