//! SVG charts of results: grouped bars (on a linear or a logarithmic axis),
//! heat maps and line charts on logarithmic axes. They know no evaluation
//! type: callers pass titles, series and numbers (the `xtask` experiments
//! draw theirs with them).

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
    let mut s = chart_open(w, h, title);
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

/// One point of a [`LineSeries`]; a `hollow` point is drawn as an open
/// marker (for example a value that is only a bound).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinePoint {
    /// Its abscissa (positive, for a logarithmic axis).
    pub x: f64,
    /// Its ordinate (positive, for a logarithmic axis).
    pub y: f64,
    /// Drawn as an open marker.
    pub hollow: bool,
}

/// One line of a line chart: its legend name, colour, dash, and points
/// joined in the order given.
#[derive(Debug, Clone, PartialEq)]
pub struct LineSeries {
    /// The legend's name.
    pub name: String,
    /// An SVG colour.
    pub colour: String,
    /// Drawn dashed.
    pub dashed: bool,
    /// The points, joined in this order.
    pub points: Vec<LinePoint>,
}

/// A logarithmic axis from `lo` to `hi`, both steps of the 1-2-5
/// sequence (1, 2 and 5 times a power of ten).
#[derive(Clone, Copy, Debug, PartialEq)]
struct LogAxis {
    lo: f64,
    hi: f64,
}

/// The step `m`·10^`k` of the 1-2-5 sequence, parsed from its decimal so
/// that it is the nearest `f64` and prints as such.
fn step(m: u8, k: i32) -> f64 {
    format!("{m}e{k}").parse().unwrap_or(f64::NAN)
}

/// The 1-2-5 steps from the decade of `lo` to the one after `hi`'s.
fn steps(lo: f64, hi: f64) -> Vec<f64> {
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    (k0..=k1)
        .flat_map(|k| [1, 2, 5].map(|m| step(m, k)))
        .collect()
}

impl LogAxis {
    /// The smallest axis over `values` (their positive, finite ones) that
    /// starts and ends at a 1-2-5 step and spans at least one step (1 to
    /// 10 for no value).
    fn spanning(values: impl Iterator<Item = f64>) -> LogAxis {
        let (min, max) = values
            .filter(|v| *v > 0.0 && v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if min > max {
            return LogAxis { lo: 1.0, hi: 10.0 };
        }
        let all = steps(min, max);
        // A hair of slack, so that a value at a step is not rounded past it.
        let lo = all
            .iter()
            .copied()
            .filter(|&v| v <= min * (1.0 + 1e-9))
            .fold(all[0], f64::max);
        let hi = all
            .iter()
            .copied()
            .filter(|&v| v >= max * (1.0 - 1e-9) && v > lo)
            .fold(f64::INFINITY, f64::min);
        LogAxis { lo, hi }
    }

    /// Where `v` falls, from 0 (`lo`) to 1 (`hi`).
    fn position(self, v: f64) -> f64 {
        (v / self.lo).log10() / (self.hi / self.lo).log10()
    }

    /// The ticks: every 1-2-5 step from `lo` to `hi`, as (value, label);
    /// the 2s and 5s are labelled only on axes of three decades or fewer
    /// or at the axis's ends (otherwise their label is empty).
    fn ticks(self) -> Vec<(f64, String)> {
        let label_minor = (self.hi / self.lo).log10() <= 3.0 + 1e-9;
        steps(self.lo, self.hi)
            .into_iter()
            .filter(|&v| v >= self.lo && v <= self.hi)
            .map(|v| {
                let power = v.log10().fract().abs() < 1e-9;
                let end = v == self.lo || v == self.hi;
                let label = if power || label_minor || end {
                    format!("{v}")
                } else {
                    String::new()
                };
                (v, label)
            })
            .collect()
    }
}

/// A line chart with both axes logarithmic (from and to steps of the
/// 1-2-5 sequence, a tick at each step), one line per series with a marker at each point (open
/// where the point is `hollow`), a legend below the axes and `notes`, one
/// line each, under the legend. Points that are not positive and finite
/// are left out.
pub fn line_chart_loglog(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[LineSeries],
    notes: &[&str],
) -> String {
    let drawable = |p: &&LinePoint| p.x > 0.0 && p.y > 0.0 && p.x.is_finite() && p.y.is_finite();
    let points = || series.iter().flat_map(|s| s.points.iter().filter(drawable));
    let xa = LogAxis::spanning(points().map(|p| p.x));
    let ya = LogAxis::spanning(points().map(|p| p.y));
    let (w, left, right, top) = (760.0, 80.0, 30.0, 50.0);
    let plot_w = w - left - right;
    let plot_h = 360.0;
    // Legend rows below the x axis's title, then the notes.
    let entry_width = |name: &str| 44.0 + 6.6 * name.chars().count() as f64;
    let mut rows = 1;
    let mut x = left;
    for s in series {
        if x + entry_width(&s.name) > w - right && x > left {
            rows += 1;
            x = left;
        }
        x += entry_width(&s.name);
    }
    let legend_top = top + plot_h + 58.0;
    let notes_top = legend_top + 18.0 * rows as f64 + 8.0;
    let h = notes_top + 16.0 * notes.len() as f64 + 10.0;
    let px = |p: &LinePoint| {
        (
            left + plot_w * xa.position(p.x),
            top + plot_h - plot_h * ya.position(p.y),
        )
    };
    let mut s = chart_open(w, h, title);
    for (v, label) in ya.ticks() {
        let y = top + plot_h - plot_h * ya.position(v);
        let colour = if label.is_empty() { "#f0f0f0" } else { "#ddd" };
        let _ = writeln!(
            s,
            r#"<line x1="{left}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}"/><text x="{:.1}" y="{:.1}" {FONT} font-size="11" text-anchor="end">{}</text>"#,
            left + plot_w,
            left - 6.0,
            y + 4.0,
            escape(&label)
        );
    }
    for (v, label) in xa.ticks() {
        let x = left + plot_w * xa.position(v);
        let colour = if label.is_empty() { "#f0f0f0" } else { "#ddd" };
        let _ = writeln!(
            s,
            r#"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{:.1}" stroke="{colour}"/><text x="{x:.1}" y="{:.1}" {FONT} font-size="11" text-anchor="middle">{}</text>"#,
            top + plot_h,
            top + plot_h + 16.0,
            escape(&label)
        );
    }
    let _ = writeln!(
        s,
        r##"<rect x="{left}" y="{top}" width="{plot_w}" height="{plot_h}" fill="none" stroke="#333"/>
<text x="{:.1}" y="{:.1}" {FONT} font-size="12" text-anchor="middle">{}</text>
<text transform="translate(20,{:.1}) rotate(-90)" {FONT} font-size="12" text-anchor="middle">{}</text>"##,
        left + plot_w / 2.0,
        top + plot_h + 36.0,
        escape(x_label),
        top + plot_h / 2.0,
        escape(y_label)
    );
    let marker = |s: &mut String, x: f64, y: f64, colour: &str, hollow: bool| {
        let fill = if hollow { "white" } else { colour };
        let _ = writeln!(
            s,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="{fill}" stroke="{colour}" stroke-width="1.8"/>"#
        );
    };
    for line in series {
        let colour = escape(&line.colour);
        let dash = if line.dashed {
            r#" stroke-dasharray="6 4""#
        } else {
            ""
        };
        let pts: Vec<(f64, f64)> = line.points.iter().filter(drawable).map(px).collect();
        if pts.len() > 1 {
            let attr: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>"#,
                attr.join(" ")
            );
        }
        for p in line.points.iter().filter(drawable) {
            let (x, y) = px(p);
            marker(&mut s, x, y, &colour, p.hollow);
        }
    }
    let (mut x, mut y) = (left, legend_top);
    for line in series {
        let width = entry_width(&line.name);
        if x + width > w - right && x > left {
            x = left;
            y += 18.0;
        }
        let colour = escape(&line.colour);
        let dash = if line.dashed {
            r#" stroke-dasharray="5 3""#
        } else {
            ""
        };
        let _ = writeln!(
            s,
            r#"<line x1="{x:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="2"{dash}/><text x="{:.1}" y="{y:.1}" {FONT} font-size="12">{}</text>"#,
            y - 4.0,
            x + 28.0,
            y - 4.0,
            x + 34.0,
            escape(&line.name)
        );
        marker(&mut s, x + 14.0, y - 4.0, &colour, false);
        x += width;
    }
    for (k, note) in notes.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<text x="{left}" y="{:.1}" {FONT} font-size="11" fill="#444">{}</text>"##,
            notes_top + 16.0 * k as f64,
            escape(note)
        );
    }
    s.push_str("</svg>\n");
    s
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

/// A chart's opening: the SVG element `w` × `h`, a white ground and the
/// title centred at the top.
fn chart_open(w: f64, h: f64, title: &str) -> String {
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">
<rect width="{w}" height="{h}" fill="white"/>
<text x="{}" y="28" {FONT} font-size="16" text-anchor="middle">{}</text>
"#,
        w / 2.0,
        escape(title)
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

    /// Whether every element of `svg` that opens is closed, in order.
    fn balanced(svg: &str) -> bool {
        let mut open: Vec<&str> = Vec::new();
        let mut rest = svg;
        while let Some(start) = rest.find('<') {
            let Some(len) = rest[start..].find('>') else {
                return false;
            };
            let tag = &rest[start + 1..start + len];
            rest = &rest[start + len + 1..];
            if let Some(name) = tag.strip_prefix('/') {
                if open.pop() != Some(name.trim()) {
                    return false;
                }
            } else if !tag.ends_with('/') {
                open.push(tag.split_whitespace().next().unwrap_or(""));
            }
        }
        open.is_empty()
    }

    #[test]
    fn a_loglog_line_chart_is_well_formed_with_open_markers_where_asked() {
        let series = [
            LineSeries {
                name: "a & b".into(),
                colour: "#264653".into(),
                dashed: false,
                points: vec![
                    LinePoint {
                        x: 10.0,
                        y: 0.004,
                        hollow: false,
                    },
                    LinePoint {
                        x: 100.0,
                        y: 0.3,
                        hollow: false,
                    },
                    LinePoint {
                        x: 1000.0,
                        y: 10.0,
                        hollow: true,
                    },
                ],
            },
            LineSeries {
                name: "c".into(),
                colour: "#e9c46a".into(),
                dashed: true,
                // Not drawable on a log axis: left out.
                points: vec![LinePoint {
                    x: 0.0,
                    y: 1.0,
                    hollow: false,
                }],
            },
        ];
        let svg = line_chart_loglog("<t>", "links", "time (s)", &series, &["open: a bound"]);
        assert!(balanced(&svg), "{svg}");
        assert!(svg.contains("&lt;t&gt;") && svg.contains("a &amp; b"));
        // Three points of the first series and one legend marker each.
        assert_eq!(svg.matches("<circle").count(), 5);
        assert_eq!(svg.matches(r##"fill="white" stroke="#264653""##).count(), 1);
        // Labelled decades on both axes.
        for label in [">10<", ">100<", ">1000<", ">0.01<", ">1<"] {
            assert!(svg.contains(label), "{label}");
        }
    }

    #[test]
    fn log_ticks_rise_monotonically_from_step_to_step() {
        let axis = LogAxis::spanning([0.004, 0.3, 10.0].into_iter());
        assert_eq!(
            axis,
            LogAxis {
                lo: 0.002,
                hi: 10.0
            }
        );
        let ticks = axis.ticks();
        let at: Vec<f64> = ticks.iter().map(|(v, _)| axis.position(*v)).collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{at:?}");
        assert!(at[0].abs() < 1e-12 && (at[at.len() - 1] - 1.0).abs() < 1e-12);
        // 0.002, 0.005, then 1, 2, 5 of three decades, and 10.
        assert_eq!(ticks.len(), 12);
        assert_eq!(ticks[0].1, "0.002", "the ends are labelled");
        assert_eq!(ticks[1].1, "", "minor ticks unlabelled over 3.7 decades");
        assert_eq!(ticks[2].1, "0.01");
        let links = LogAxis::spanning([6.0, 10.0, 1000.0].into_iter());
        assert_eq!(
            links,
            LogAxis {
                lo: 5.0,
                hi: 1000.0
            }
        );
        let labels: Vec<String> = links.ticks().into_iter().map(|(_, l)| l).collect();
        assert_eq!(labels, ["5", "10", "20", "50", "100", "200", "500", "1000"]);
        // A value on a step is not rounded past it; one value spans a step.
        assert_eq!(
            LogAxis::spanning([2.0].into_iter()),
            LogAxis { lo: 2.0, hi: 5.0 }
        );
    }

    #[test]
    fn log_scale_spans_whole_decades() {
        let scale = Scale::Log { lo: -3, hi: 1 };
        assert_eq!(scale.ticks().len(), 5);
        assert!((scale.position(0.1) - 0.5).abs() < 1e-12);
        assert_eq!(scale.position(0.0), 0.0);
    }
}
