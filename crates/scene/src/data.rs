//! A scene as plain values ([`SceneData`]), for callers that build scenes
//! from their own data rather than from a file (the Python package's
//! `Scene(...)`): the same fields as a scene file, and the same validation
//! ([`Scene::from_data`]), so a scene is valid however it was given.

use geometry::Point;

#[cfg(doc)]
use crate::Scene;

/// The fields of a scene file as plain values. Nothing here is checked
/// until [`Scene::from_data`] validates it exactly as the loader validates a
/// file (problems are reported without positions, as there is no text).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneData {
    /// The scene's name.
    pub name: String,
    /// The workspace's width and height.
    pub workspace: (f64, f64),
    /// Each obstacle's vertices, in order.
    pub obstacles: Vec<Vec<Point>>,
    /// The robot's base.
    pub base: Point,
    /// Link lengths, from the base out.
    pub links: Vec<f64>,
    /// Link widths (empty: thin links).
    pub thickness: Vec<f64>,
    /// Joint limits ±limit (empty: free joints).
    pub joint_limits: Vec<f64>,
    /// Whether non-adjacent links must not touch each other.
    pub self_collision: bool,
    /// The default query's start point (optional with a start configuration).
    pub start: Option<Point>,
    /// The default query's goal (optional with a goal configuration).
    pub goal: Option<Point>,
    /// The default query's start configuration.
    pub start_config: Option<Vec<f64>>,
    /// The default query's goal configuration.
    pub goal_config: Option<Vec<f64>>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Scene, SceneError};

    fn messages(e: SceneError) -> Vec<String> {
        e.problems.into_iter().map(|p| p.message).collect()
    }

    /// A scene file's text with one obstacle, the links and the query.
    fn text(obstacle: &str, links: &str, query: &str) -> String {
        format!(
            "(name: \"t\", workspace: (width: 10, height: 10), obstacles: [{obstacle}], \
             robot: (base: (1, 1), links: {links}), {query})"
        )
    }

    /// The same scene as text and as data: what the loader says of the text
    /// (positions aside) is what `from_data` says of the data.
    #[test]
    fn data_is_validated_as_files_are() {
        let pt = Point::new;
        let base = SceneData {
            name: "t".into(),
            workspace: (10.0, 10.0),
            obstacles: vec![vec![pt(4.0, 4.0), pt(6.0, 4.0), pt(6.0, 6.0), pt(4.0, 6.0)]],
            base: pt(1.0, 1.0),
            links: vec![2.0, 2.0],
            start: Some(pt(3.0, 1.0)),
            goal: Some(pt(1.0, 3.0)),
            ..SceneData::default()
        };
        let square = "[(4, 4), (6, 4), (6, 6), (4, 6)]";
        let query = "query: Some((start: (3, 1), goal: (1, 3)))";
        // Valid: the same scene either way.
        let from_text = Scene::parse(&text(square, "[2, 2]", query), "t.ron").unwrap();
        let from_data = Scene::from_data(base.clone()).unwrap();
        assert_eq!(from_text.robot(), from_data.robot());
        assert_eq!(from_text.query(), from_data.query());
        assert_eq!(
            from_text.obstacles().polygons(),
            from_data.obstacles().polygons()
        );
        // Invalid in several ways at once: a vertex outside, a bad link, a
        // goal inside the obstacle; the same messages in the same order.
        let bad_obstacle = "[(4, 4), (16, 4), (6, 6)]";
        let bad_query = "query: Some((start: (3, 1), goal: (5, 5)))";
        let bad = text(bad_obstacle, "[2, -1]", bad_query);
        let from_text = messages(Scene::parse(&bad, "t.ron").unwrap_err());
        let mut data = base.clone();
        data.obstacles = vec![vec![pt(4.0, 4.0), pt(16.0, 4.0), pt(6.0, 6.0)]];
        data.links = vec![2.0, -1.0];
        data.goal = Some(pt(5.0, 5.0));
        let from_data = messages(Scene::from_data(data).unwrap_err());
        assert!(from_text.len() >= 2, "{from_text:?}");
        assert_eq!(from_text, from_data);
        // A start configuration that the start point contradicts.
        let contradicted = text(
            square,
            "[2, 2]",
            "query: Some((start: (1, 3), goal: (1, 3), start_config: Some([0, 0])))",
        );
        let from_text = messages(Scene::parse(&contradicted, "t.ron").unwrap_err());
        let mut data = base;
        data.start = Some(pt(1.0, 3.0));
        data.start_config = Some(vec![0.0, 0.0]);
        assert_eq!(from_text, messages(Scene::from_data(data).unwrap_err()));
    }

    #[test]
    fn a_start_without_a_goal_is_refused() {
        let data = SceneData {
            name: "t".into(),
            workspace: (10.0, 10.0),
            base: Point::new(1.0, 1.0),
            links: vec![1.0],
            start: Some(Point::new(2.0, 1.0)),
            ..SceneData::default()
        };
        let e = Scene::from_data(data).unwrap_err();
        assert!(e.to_string().contains("needs a goal"), "{e}");
    }
}
