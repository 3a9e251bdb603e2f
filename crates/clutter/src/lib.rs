//! Random cluttered workspaces, for the scaling benchmark
//! (`evaluate::scaling`, `cargo xtask scaling`) and for tests of large
//! scenes: [`jittered_grid`], `n` disjoint rectangles on a jittered grid,
//! the same for the same seed on every platform.
//!
//! Depends on `geometry` only, of our crates.

use geometry::{Polygon, Workspace};

/// A cluttered scene: `n` disjoint rectangles of sides 2 to 6 on a grid of
/// 12-unit cells, each jittered by up to 3, in a square workspace 4 wider
/// than the grid; from the random stream of `seed`. Corners (1, 1) to
/// (side − 1, side − 1) stay free.
pub fn jittered_grid(n: usize, seed: u64) -> (Workspace, Vec<Polygon>) {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let side = (n as f64).sqrt().ceil() as usize;
    let cell = 12.0;
    let size = side as f64 * cell + 4.0;
    let mut obstacles = Vec::with_capacity(n);
    'grid: for i in 0..side {
        for j in 0..side {
            if obstacles.len() == n {
                break 'grid;
            }
            let x0 = 4.0 + i as f64 * cell + rng.random_range(0.0..3.0);
            let y0 = 4.0 + j as f64 * cell + rng.random_range(0.0..3.0);
            let w = rng.random_range(2.0..6.0);
            let h = rng.random_range(2.0..6.0);
            obstacles.push(
                Polygon::rectangle(x0, y0, x0 + w, y0 + h)
                    .expect("a rectangle of positive sides is a valid polygon"),
            );
        }
    }
    (Workspace::new(size, size), obstacles)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_is_reproducible_and_its_rectangles_disjoint_and_inside() {
        let (ws, obstacles) = jittered_grid(25, 3);
        assert_eq!(obstacles.len(), 25);
        assert_eq!(jittered_grid(25, 3).1, obstacles);
        assert_ne!(jittered_grid(25, 4).1, obstacles);
        for (i, a) in obstacles.iter().enumerate() {
            assert!(a.vertices().iter().all(|p| ws.contains(*p)));
            for b in &obstacles[i + 1..] {
                assert!(!geometry::polygons_overlap(a, b));
            }
        }
    }
}
