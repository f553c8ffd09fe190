//! MCAP recordings of runs, for Foxglove and Lichtblick (docs/foxglove.md): each logged row
//! as a message of its columns (`ros2msg` + CDR, one `float64` field per column), the
//! vessel's pose (`foxglove_msgs/msg/FrameTransform`, CDR) and the 3D scene (hull,
//! reference path, track: `foxglove.SceneUpdate`, JSON), streamed by a writer thread.
//!
//! - [`cdr`]: the binary messages and their definitions;
//! - [`scene`]: the scene's entities and the world frame (z-up);
//! - [`observer`]: [`RunRecorder`], a run's step observer;
//! - [`mod@file`]: [`Recording`], the file and its writer thread, and [`check_target`], the
//!   path's rules.

pub mod cdr;
pub mod file;
pub mod observer;
pub mod scene;

pub use file::{RecordNames, Recording, RunTopics, check_target};
pub use observer::RunRecorder;
