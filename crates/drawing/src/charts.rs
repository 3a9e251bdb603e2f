//! SVG charts of results: grouped bars (on a linear or a logarithmic axis)
//! and heat maps. They know no evaluation type: callers pass titles,
//! series and numbers (the `xtask` experiments draw theirs with them).

use std::fmt::Write as _;

use crate::svg::escape;

/// One group of bars (e.g. a scene), with one value per series.
#[derive(Debug, Clone)]
pub struct BarGroup {
    /// Label under the group.
    pub label: String,
    /// One value per series; `None` draws nothing.
    pub values: Vec<Option<f64>>,
}

const FONT: &str = r#"font-family="Helvetica, Arial, sans-serif""#;

/// A grouped bar chart. `series` names the bars of each group (legend), with
/// their colours; `outline` series are drawn hollow (reference values).
pub fn bar_chart(
    title: &str,
    y_label: &str,
    series: &[(&str, &str, bool)],
    groups: &[BarGroup],
    y_max: Option<f64>,
) -> String {
    let max = y_max.unwrap_or_else(|| {
        groups
            .iter()
            .flat_map(|g| g.values.iter().flatten().copied())
            .fold(0.0, f64::max)
            * 1.1
    });
    let max = if max > 0.0 { max } else { 1.0 };
    draw_bars(title, y_label, series, groups, Scale::Linear { max })
}

/// [`bar_chart`] on a logarithmic axis, one grid line per power of ten:
/// for values spanning decades, such as times from microseconds to
/// seconds. Bars are labelled with their values; values at or below the
/// lowest power shown get no bar.
pub fn bar_chart_log(
    title: &str,
    y_label: &str,
    series: &[(&str, &str, bool)],
    groups: &[BarGroup],
) -> String {
    let values: Vec<f64> = groups
        .iter()
        .flat_map(|g| g.values.iter().flatten().copied())
        .filter(|v| *v > 0.0 && v.is_finite())
        .collect();
    let lo = values.iter().fold(f64::INFINITY, |m, v| m.min(*v));
    let hi = values.iter().fold(0.0_f64, |m, v| m.max(*v));
    let (lo, hi) = if values.is_empty() {
        (0, 1)
    } else {
        let lo = lo.log10().floor() as i32;
        (lo, (hi.log10().ceil() as i32).max(lo + 1))
    };
    draw_bars(title, y_label, series, groups, Scale::Log { lo, hi })
}

/// The value axis of a bar chart.
#[derive(Clone, Copy)]
enum Scale {
    /// From 0 to `max`.
    Linear { max: f64 },
    /// From 10^lo to 10^hi.
    Log { lo: i32, hi: i32 },
}

impl Scale {
    /// Where `v` falls on the axis, from 0 (bottom) to 1 (top).
    fn position(self, v: f64) -> f64 {
        match self {
            Scale::Linear { max } => (v / max).clamp(0.0, 1.0),
            Scale::Log { lo, hi } => {
                if v > 0.0 {
                    ((v.log10() - lo as f64) / (hi - lo) as f64).clamp(0.0, 1.0)
                } else {
                    0.0
                }
            }
        }
    }

    /// The grid lines: (value, position).
    fn ticks(self) -> Vec<(f64, f64)> {
        match self {
            Scale::Linear { max } => (0..=5)
                .map(|k| (max * k as f64 / 5.0, k as f64 / 5.0))
                .collect(),
            Scale::Log { lo, hi } => (lo..=hi)
                .map(|k| (10f64.powi(k), (k - lo) as f64 / (hi - lo) as f64))
                .collect(),
        }
    }
}

fn draw_bars(
    title: &str,
    y_label: &str,
    series: &[(&str, &str, bool)],
    groups: &[BarGroup],
    scale: Scale,
) -> String {
    let (w, left, right) = (720.0, 70.0, 20.0);
    // Legend rows (see the legend below), each 16 px; the drawing grows
    // downwards for every row beyond two.
    let entry_width = |name: &str| 34.0 + 6.6 * name.chars().count() as f64;
    let mut rows = 1;
    let mut x = left + 10.0;
    for (name, _, _) in series {
        if x + entry_width(name) > w - right && x > left + 10.0 {
            rows += 1;
            x = left + 10.0;
        }
        x += entry_width(name);
    }
    let extra = 16.0 * (rows.max(2) - 2) as f64;
    let h = 420.0 + extra;
    let (top, bottom) = (50.0, 80.0 + extra);
    let plot_w = w - left - right;
    let plot_h = h - top - bottom;
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">
<rect width="{w}" height="{h}" fill="white"/>
<text x="{}" y="28" {FONT} font-size="16" text-anchor="middle">{}</text>
"#,
        w / 2.0,
        escape(title)
    );
    // Axis and ticks.
    for (v, at) in scale.ticks() {
        let y = top + plot_h - plot_h * at;
        let _ = writeln!(
            s,
            r##"<line x1="{left}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" {FONT} font-size="11" text-anchor="end">{}</text>"##,
            left + plot_w,
            left - 6.0,
            y + 4.0,
            fmt_tick(v)
        );
    }
    let _ = writeln!(
        s,
        r#"<text transform="translate(18,{:.1}) rotate(-90)" {FONT} font-size="12" text-anchor="middle">{}</text>"#,
        top + plot_h / 2.0,
        escape(y_label)
    );
    let gw = plot_w / groups.len().max(1) as f64;
    let bw = gw * 0.8 / series.len().max(1) as f64;
    for (gi, g) in groups.iter().enumerate() {
        let gx = left + gw * gi as f64 + gw * 0.1;
        for (si, v) in g.values.iter().enumerate() {
            let Some(v) = v else { continue };
            let (_, colour, hollow) = series[si];
            let bh = plot_h * scale.position(*v);
            let x = gx + bw * si as f64;
            let y = top + plot_h - bh;
            let style = if hollow {
                format!(r#"fill="none" stroke="{colour}" stroke-width="2" stroke-dasharray="5 3""#)
            } else {
                format!(r#"fill="{colour}""#)
            };
            let _ = writeln!(
                s,
                r#"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{bh:.1}" {style}/><text x="{:.1}" y="{:.1}" {FONT} font-size="10" text-anchor="middle">{}</text>"#,
                bw * 0.92,
                x + bw * 0.46,
                y - 4.0,
                fmt_tick(*v)
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" {FONT} font-size="12" text-anchor="middle">{}</text>"#,
            left + gw * (gi as f64 + 0.5),
            top + plot_h + 18.0,
            escape(&g.label)
        );
    }
    let _ = writeln!(
        s,
        r##"<line x1="{left}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#333"/>"##,
        top + plot_h,
        left + plot_w,
        top + plot_h
    );
    // Legend.
    // Legend entries side by side, each as wide as its text needs, wrapping
    // onto a second row when the first is full.
    let (mut x, mut y) = (left + 10.0, h - 30.0 - extra);
    for (name, colour, hollow) in series.iter() {
        let width = entry_width(name);
        if x + width > w - right && x > left + 10.0 {
            x = left + 10.0;
            y += 16.0;
        }
        let style = if *hollow {
            format!(r#"fill="none" stroke="{colour}" stroke-width="2" stroke-dasharray="4 2""#)
        } else {
            format!(r#"fill="{colour}""#)
        };
        let _ = writeln!(
            s,
            r#"<rect x="{x}" y="{:.1}" width="14" height="10" {style}/><text x="{:.1}" y="{:.1}" {FONT} font-size="12">{}</text>"#,
            y - 9.0,
            x + 20.0,
            y,
            escape(name)
        );
        x += width;
    }
    s.push_str("</svg>\n");
    s
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() < 1e-3 {
        format!("{v:.0e}")
    } else if v.abs() >= 100.0 {
        format!("{v:.0}")
    } else if v.abs() >= 1.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

/// A heat map of `values[row][col]` with axis labels, like the paper's Fig. 10.
/// `higher_is_better` picks the colour direction.
pub fn heat_map(
    title: &str,
    x_label: &str,
    y_label: &str,
    ticks: &[f64],
    values: &[Vec<f64>],
    higher_is_better: bool,
) -> String {
    let n = ticks.len();
    let cell = 44.0;
    let (left, top) = (80.0, 50.0);
    let w = left + cell * n as f64 + 110.0;
    let h = top + cell * n as f64 + 70.0;
    let finite = values.iter().flatten().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let span = if hi > lo { hi - lo } else { 1.0 };
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">
<rect width="{w}" height="{h}" fill="white"/>
<text x="{:.1}" y="28" {FONT} font-size="15" text-anchor="middle">{}</text>
"#,
        left + cell * n as f64 / 2.0,
        escape(title)
    );
    for (r, row) in values.iter().enumerate() {
        for (c, &v) in row.iter().enumerate() {
            // Row r is the base rate ticks[r], drawn bottom-up.
            let x = left + cell * c as f64;
            let y = top + cell * (n - 1 - r) as f64;
            let t = if v.is_finite() { (v - lo) / span } else { 0.0 };
            let good = if higher_is_better { t } else { 1.0 - t };
            let colour = viridis(good);
            let text = if good > 0.6 { "#111" } else { "#fff" };
            let _ = writeln!(
                s,
                r#"<rect x="{x:.1}" y="{y:.1}" width="{cell}" height="{cell}" fill="{colour}"/><text x="{:.1}" y="{:.1}" {FONT} font-size="10" fill="{text}" text-anchor="middle">{}</text>"#,
                x + cell / 2.0,
                y + cell / 2.0 + 4.0,
                fmt_tick(v)
            );
        }
    }
    for (k, t) in ticks.iter().enumerate() {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" {FONT} font-size="11" text-anchor="middle">{t}</text><text x="{:.1}" y="{:.1}" {FONT} font-size="11" text-anchor="end">{t}</text>"#,
            left + cell * (k as f64 + 0.5),
            top + cell * n as f64 + 16.0,
            left - 6.0,
            top + cell * (n - 1 - k) as f64 + cell / 2.0 + 4.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" {FONT} font-size="12" text-anchor="middle">{}</text><text transform="translate(24,{:.1}) rotate(-90)" {FONT} font-size="12" text-anchor="middle">{}</text>"#,
        left + cell * n as f64 / 2.0,
        top + cell * n as f64 + 40.0,
        escape(x_label),
        top + cell * n as f64 / 2.0,
        escape(y_label)
    );
    // Colour scale.
    let sx = left + cell * n as f64 + 30.0;
    for k in 0..20 {
        let t = k as f64 / 19.0;
        let good = if higher_is_better { t } else { 1.0 - t };
        let _ = writeln!(
            s,
            r#"<rect x="{sx}" y="{:.1}" width="16" height="{:.1}" fill="{}"/>"#,
            top + cell * n as f64 * (1.0 - (k + 1) as f64 / 20.0),
            cell * n as f64 / 20.0 + 0.5,
            viridis(good)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" {FONT} font-size="10">{}</text><text x="{:.1}" y="{:.1}" {FONT} font-size="10">{}</text>"#,
        sx + 20.0,
        top + 8.0,
        fmt_tick(hi),
        sx + 20.0,
        top + cell * n as f64,
        fmt_tick(lo)
    );
    s.push_str("</svg>\n");
    s
}

/// A perceptually ordered colour for `t` in [0, 1] (a coarse viridis).
fn viridis(t: f64) -> String {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bar_chart_escapes_its_text_and_skips_missing_values() {
        let groups = [BarGroup {
            label: "a & b".into(),
            values: vec![Some(2.0), None],
        }];
        let svg = bar_chart(
            "<t>",
            "y",
            &[("one", "#000", false), ("two", "#111", true)],
            &groups,
            None,
        );
        assert!(svg.contains("&lt;t&gt;") && svg.contains("a &amp; b"));
        assert!(!svg.contains("<t>"));
        // One bar (and the legend's two swatches).
        assert_eq!(svg.matches("<rect x=").count(), 3);
    }

    #[test]
    fn log_scale_spans_whole_decades() {
        let scale = Scale::Log { lo: -3, hi: 1 };
        assert_eq!(scale.ticks().len(), 5);
        assert!((scale.position(0.1) - 0.5).abs() < 1e-12);
        assert_eq!(scale.position(0.0), 0.0);
    }
}
