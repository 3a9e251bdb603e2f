//! The limits every scene keeps: the largest coordinate, the most links,
//! the largest start angle, the largest file, the longest name. On nothing else of the crate, so
//! that the model, the robot and the file reader can all use them.

/// The largest workspace side (and so coordinate) accepted: the range for which
/// the tolerance policy of `geometry::tolerance` is sound.
pub const MAX_COORDINATE: f64 = 1e4;

/// The most links a robot may have: enough for any modular arm, few enough
/// that one forward kinematics stays microseconds.
pub const MAX_LINKS: usize = 1000;

/// The largest scene file `Scene::load` reads, in bytes (16 MiB: a
/// thousand-obstacle scene is well under 1 MiB).
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

/// The largest start angle accepted, in radians either way, in a scene's
/// `start_config` and on the command line alike: up to it an angle still
/// resolves 10⁻¹⁰ rad, so wrapping it into one turn means something; 1e300
/// rad is no particular angle at all.
pub const MAX_START_ANGLE: f64 = 1e6;

/// The longest scene name, in characters.
pub const MAX_NAME_CHARS: usize = 200;
