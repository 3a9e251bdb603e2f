//! A small SVG writer with the workspace's y axis pointing up, and drawings of
//! scenes and arms built on it.
//!
//! Pictures are part of the product: every figure in docs/ comes from here.

use std::fmt::Write as _;

use geometry::Point;

use planner::Scene;

/// Colours used throughout, so figures look alike.
pub mod palette {
    /// Obstacle fill.
    pub const OBSTACLE: &str = "#5b6770";
    /// Workspace background.
    pub const FREE: &str = "#fbfaf7";
    /// Arm links.
    pub const ARM: &str = "#d1495b";
    /// Links that collide (`hgpp render --config`): a bright red halo,
    /// apart from the arm's own crimson.
    pub const COLLIDING: &str = "#ff0000";
    /// Start marker.
    pub const START: &str = "#2e86ab";
    /// Goal marker.
    pub const GOAL: &str = "#3bb273";
    /// A qualitative palette for classes and series.
    pub const SERIES: [&str; 8] = [
        "#e76f51", "#2a9d8f", "#8e44ad", "#f4a261", "#264653", "#e9c46a", "#1d3557", "#c1121f",
    ];
    /// One colour per homotopy class drawn, shortest first: every two at
    /// least 20 apart in CIE76 ΔE (SERIES has near twins: its 5th and 7th
    /// are both navy), so no two classes shown look alike.
    pub const CLASSES: [&str; 20] = [
        "#e76f51", "#2a9d8f", "#8e44ad", "#264653", "#e9c46a", "#c1121f", "#0067a5", "#8db600",
        "#e68fac", "#654522", "#f38400", "#a1caf1", "#5a189a", "#008856", "#dcd300", "#882d17",
        "#b3446c", "#848482", "#111111", "#00b4d8",
    ];
}

/// An SVG document over a world rectangle `[0, width] × [0, height]` with y up.
#[derive(Debug)]
pub struct Svg {
    width: f64,
    height: f64,
    scale: f64,
    margin: f64,
    extra_bottom: f64,
    body: String,
}

impl Svg {
    /// A canvas for world size `width × height`, drawn at `scale` pixels per unit.
    pub fn new(width: f64, height: f64, scale: f64) -> Self {
        Svg {
            width,
            height,
            scale,
            margin: 12.0,
            extra_bottom: 0.0,
            body: String::new(),
        }
    }

    /// Reserves `px` pixels below the drawing (for a legend).
    pub fn reserve_bottom(&mut self, px: f64) {
        self.extra_bottom = px;
    }

    /// Pixel coordinates of a world point.
    pub fn to_px(&self, p: Point) -> (f64, f64) {
        (
            self.margin + p.x * self.scale,
            self.margin + (self.height - p.y) * self.scale,
        )
    }

    /// Pixel height of the drawing area including margins (not the legend).
    pub fn drawing_height_px(&self) -> f64 {
        self.height * self.scale + 2.0 * self.margin
    }

    /// Appends raw SVG markup.
    pub fn raw(&mut self, markup: &str) {
        self.body.push_str(markup);
        self.body.push('\n');
    }

    fn points_attr(&self, pts: &[Point]) -> String {
        let mut s = String::new();
        for p in pts {
            let (x, y) = self.to_px(*p);
            let _ = write!(s, "{x:.2},{y:.2} ");
        }
        s.trim_end().to_string()
    }

    /// A closed polygon.
    pub fn polygon(&mut self, pts: &[Point], style: &str) {
        let attr = self.points_attr(pts);
        self.raw(&format!(r#"<polygon points="{attr}" {style}/>"#));
    }

    /// An open polyline.
    pub fn polyline(&mut self, pts: &[Point], style: &str) {
        let attr = self.points_attr(pts);
        self.raw(&format!(
            r#"<polyline points="{attr}" fill="none" {style}/>"#
        ));
    }

    /// A line segment.
    pub fn line(&mut self, a: Point, b: Point, style: &str) {
        let (x1, y1) = self.to_px(a);
        let (x2, y2) = self.to_px(b);
        self.raw(&format!(
            r#"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" {style}/>"#
        ));
    }

    /// A circle of pixel radius `r_px`.
    pub fn circle(&mut self, c: Point, r_px: f64, style: &str) {
        let (x, y) = self.to_px(c);
        self.raw(&format!(
            r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r_px:.2}" {style}/>"#
        ));
    }

    /// Text anchored at a world point, offset by pixels.
    pub fn text(&mut self, at: Point, dx: f64, dy: f64, size: f64, s: &str) {
        let (x, y) = self.to_px(at);
        self.text_px(x + dx, y + dy, size, s);
    }

    /// Text at pixel coordinates.
    pub fn text_px(&mut self, x: f64, y: f64, size: f64, s: &str) {
        self.text_px_coloured(x, y, size, "#222", s);
    }

    /// Text at pixel coordinates in colour `fill`.
    pub fn text_px_coloured(&mut self, x: f64, y: f64, size: f64, fill: &str, s: &str) {
        self.raw(&format!(
            r#"<text x="{x:.2}" y="{y:.2}" font-family="Helvetica, Arial, sans-serif" font-size="{size}" fill="{fill}">{}</text>"#,
            escape(s)
        ));
    }

    /// The finished document.
    pub fn finish(self) -> String {
        let w = self.width * self.scale + 2.0 * self.margin;
        let h = self.drawing_height_px() + self.extra_bottom;
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.2} {h:.2}">
<rect x="0" y="0" width="{w:.2}" height="{h:.2}" fill="white"/>
{}</svg>
"#,
            self.body
        )
    }
}

/// Escapes text for SVG content.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // XML 1.0 allows no control characters but tab and newlines.
            c if c.is_control() && !matches!(c, '\t' | '\n' | '\r') => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// Pixels per workspace unit that make a scene about `target_px` wide.
pub fn scale_for(scene: &Scene, target_px: f64) -> f64 {
    target_px / scene.workspace().width.max(scene.workspace().height)
}

/// A canvas for `scene` with the workspace and obstacles drawn.
pub fn scene_canvas(scene: &Scene, target_px: f64) -> Svg {
    let ws = scene.workspace();
    let mut svg = Svg::new(ws.width, ws.height, scale_for(scene, target_px));
    svg.polygon(
        &ws.corners(),
        &format!(
            r##"fill="{}" stroke="#222" stroke-width="1.5""##,
            palette::FREE
        ),
    );
    for (k, poly) in scene.obstacles().polygons().iter().enumerate() {
        svg.polygon(
            poly.vertices(),
            &format!(
                r##"fill="{}" stroke="#333" stroke-width="1""##,
                palette::OBSTACLE
            ),
        );
        let (x, y) = svg.to_px(poly.interior_point());
        svg.text_px_coloured(x - 3.0, y + 4.0, 11.0, "#e8ecef", &format!("{k}"));
    }
    svg
}

/// Draws the arm whose joint points are `pts` (base first); `opacity` in [0, 1].
pub fn draw_arm(svg: &mut Svg, pts: &[Point], opacity: f64) {
    let w = 3.0;
    svg.polyline(
        pts,
        &format!(
            r#"stroke="{}" stroke-width="{w}" stroke-linejoin="round" stroke-linecap="round" opacity="{opacity:.3}""#,
            palette::ARM
        ),
    );
    // Joints are marked only where links are long enough on the page to
    // show them apart (a 1,000-link arm would be a string of beads).
    let drawn: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let links = pts.len().saturating_sub(1).max(1) as f64;
    if drawn * svg.scale / links < 8.0 {
        return;
    }
    for p in &pts[1..pts.len() - 1] {
        svg.circle(
            *p,
            2.5,
            &format!(
                r#"fill="white" stroke="{}" stroke-width="1.2" opacity="{opacity:.3}""#,
                palette::ARM
            ),
        );
    }
}

/// Draws the base marker.
pub fn draw_base(svg: &mut Svg, base: Point) {
    let (x, y) = svg.to_px(base);
    svg.raw(&format!(
        r##"<rect x="{:.2}" y="{:.2}" width="12" height="8" fill="#222"/>"##,
        x - 6.0,
        y - 2.0
    ));
    svg.circle(base, 3.5, r##"fill="#222""##);
}

/// Draws start and goal markers with labels.
pub fn draw_query(svg: &mut Svg, start: Point, goal: Point) {
    for (p, colour, label) in [
        (start, palette::START, "start"),
        (goal, palette::GOAL, "goal"),
    ] {
        svg.circle(
            p,
            5.0,
            &format!(r#"fill="{colour}" stroke="white" stroke-width="1.5""#),
        );
        svg.text(p, 7.0, -6.0, 12.0, label);
    }
}

/// The scene picture: workspace, obstacles, base, optionally the arm in a
/// configuration, and the query markers.
pub fn render_scene(scene: &Scene, config: Option<&[f64]>) -> String {
    let title = match config {
        Some(_) => format!("{} (configuration shown)", scene.name()),
        None => scene.name().to_string(),
    };
    render_scene_titled(scene, config, &title)
}

/// [`render_scene`] with `title` under the drawing instead of the scene's
/// name.
pub fn render_scene_titled(scene: &Scene, config: Option<&[f64]>, title: &str) -> String {
    render_scene_titled_marked(scene, config, &[], title)
}

/// [`render_scene`] with the links `colliding` (numbered from 0, from the
/// base) of the configuration drawn red over the arm, and a note of them.
pub fn render_scene_marked(scene: &Scene, config: Option<&[f64]>, colliding: &[usize]) -> String {
    let title = match (config, colliding) {
        (Some(_), []) => format!("{} (configuration shown)", scene.name()),
        (Some(_), links) => format!(
            "{} (configuration shown; link{} {} collide{}, in red)",
            scene.name(),
            if links.len() == 1 { "" } else { "s" },
            links
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", "),
            if links.len() == 1 { "s" } else { "" },
        ),
        (None, _) => scene.name().to_string(),
    };
    render_scene_titled_marked(scene, config, colliding, &title)
}

fn render_scene_titled_marked(
    scene: &Scene,
    config: Option<&[f64]>,
    colliding: &[usize],
    title: &str,
) -> String {
    let mut svg = scene_canvas(scene, 640.0);
    if let Some(q) = scene.query() {
        draw_query(&mut svg, q.start, q.goal);
    }
    if let Some(theta) = config {
        // Wrapped first: the fast sine's range reduction holds for moderate
        // angles only (1e300 rad gave `inf` coordinates).
        let theta: Vec<f64> = theta.iter().map(|&a| planner::scene::wrap(a)).collect();
        let points = scene.robot().joint_points(&theta);
        draw_arm(&mut svg, &points, 1.0);
        for &k in colliding.iter().filter(|&&k| k + 1 < points.len()) {
            svg.polyline(
                &points[k..k + 2],
                &format!(
                    r#"class="colliding-link" stroke="{}" stroke-width="9" stroke-linecap="round" opacity="0.55""#,
                    palette::COLLIDING
                ),
            );
        }
    }
    draw_base(&mut svg, scene.robot().base());
    let h = svg.drawing_height_px();
    svg.reserve_bottom(22.0);
    svg.text_px(12.0, h + 10.0, 13.0, title);
    svg.finish()
}

impl Svg {
    /// The width of the finished document in pixels.
    pub fn width_px(&self) -> f64 {
        self.width * self.scale + 2.0 * self.margin
    }

    /// The height of the finished document in pixels.
    pub fn height_px(&self) -> f64 {
        self.drawing_height_px() + self.extra_bottom
    }

    /// The markup of the drawing without the `<svg>` wrapper.
    pub fn body(&self) -> &str {
        &self.body
    }
}

/// Lays out panels side by side in one document.
pub fn hstack(panels: &[Svg]) -> String {
    let gap = 10.0;
    let w: f64 = panels.iter().map(|p| p.width_px()).sum::<f64>()
        + gap * panels.len().saturating_sub(1) as f64;
    let h = panels.iter().map(|p| p.height_px()).fold(0.0, f64::max);
    let mut out = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.2} {h:.2}">
<rect x="0" y="0" width="{w:.2}" height="{h:.2}" fill="white"/>
"#
    );
    let mut x = 0.0;
    for p in panels {
        out.push_str(&format!(
            "<g transform=\"translate({x:.2},0)\">\n{}</g>\n",
            p.body()
        ));
        x += p.width_px() + gap;
    }
    out.push_str("</svg>\n");
    out
}

/// Adds a caption below the drawing.
pub fn caption(svg: &mut Svg, text: &str) {
    caption_line(svg, 0, text);
}

/// Writes caption line `line` (0 first) under the drawing.
pub fn caption_line(svg: &mut Svg, line: usize, text: &str) {
    let h = svg.drawing_height_px();
    svg.reserve_bottom(24.0 + 18.0 * line as f64);
    svg.text_px(12.0, h + 10.0 + 18.0 * line as f64, 13.0, text);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escape_makes_text_safe_for_xml() {
        assert_eq!(
            escape(r#"a<b>&"c"'d'"#),
            "a&lt;b&gt;&amp;&quot;c&quot;&apos;d&apos;"
        );
        // Control characters XML 1.0 forbids are replaced; tab and newlines stay.
        assert_eq!(escape("x\u{0}y\tz\n"), "x\u{FFFD}y\tz\n");
    }

    #[test]
    fn world_y_points_up() {
        let svg = Svg::new(10.0, 5.0, 2.0);
        // The margin is 12 px; y = 5 (the top) is the top of the drawing.
        assert_eq!(svg.to_px(Point::new(0.0, 5.0)), (12.0, 12.0));
        assert_eq!(svg.to_px(Point::new(10.0, 0.0)), (32.0, 22.0));
    }
}
