//! MAKLINK free-space decomposition and the midpoint visibility graph: the
//! global path planner's map of the workspace (§II.A of the paper).
//!
//! [`Decomposition::build`] takes the workspace rectangle and the polygonal
//! obstacles and draws *free links* — segments through free space from
//! obstacle vertices to vertices of other obstacles or to the walls — until
//! every obstacle vertex is convex, i.e. until obstacle edges, links and walls
//! cut the free space into convex [`Cell`]s. [`VisibilityGraph::new`] then joins
//! the links' midpoints whenever the straight segment between them is free,
//! and [`VisibilityGraph::with_query`] adds a start and a goal. The planner
//! searches that graph for paths in distinct homotopy classes.
//!
//! Scenes may be degenerate: obstacles may touch each other or the walls,
//! share coordinates, have straight or reflex vertices. The rules that make
//! those cases exact are documented in the [`decomposition`] module. All
//! decisions use the tolerances of [`geometry::tolerance`]; there is no
//! exact float comparison of points, and every tie is broken by indices, so
//! the output is deterministic.
//!
//! ```
//! use geometry::{Polygon, Workspace, pt};
//! use maklink::{Decomposition, VisibilityGraph};
//!
//! let workspace = Workspace::new(100.0, 80.0);
//! let square = Polygon::rectangle(40.0, 30.0, 60.0, 50.0)?;
//! let decomposition = Decomposition::build(&workspace, &[square])?;
//! // One link from each corner to its nearest wall.
//! assert_eq!(decomposition.free_links().len(), 4);
//! let graph = VisibilityGraph::new(&decomposition);
//! let query = graph.with_query(pt(10.0, 10.0), pt(90.0, 70.0))?;
//! assert_eq!(query.start(), graph.node_count());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! This crate depends only on `geometry`.

mod angles;
mod cells;
pub mod decomposition;
mod error;
mod free_space;
mod graph;
mod index;

pub use cells::Cell;
pub use decomposition::{Decomposition, FreeLink, LinkEnd};
pub use error::{MaklinkError, QueryEndpoint, QueryPointError};
pub use geometry::workspace::Wall;
pub use graph::{GraphEdge, MAX_GRAPH_EDGES, Neighbor, QueryGraph, VisibilityGraph};
