//! The 3D scene of a recording, as Foxglove's `foxglove.SceneUpdate` in JSON: the hull's
//! outline in the vessel's frame, the reference path (or the route's waypoints) and the track
//! in the world frame, each a line primitive of one entity.
//!
//! The world frame is z-up (ENU): a point `(x, y)` of the simulator's north-east frame is
//! `(y, x, 0)`, and the heading `φ` (from north toward east) is the yaw `π/2 − φ` about z.
//! The vessel's frame is forward-left-up, its origin at the vessel's position.

use serde_json::{Value, json};

/// The schema name Foxglove knows.
pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";

/// A JSON Schema of the `foxglove.SceneUpdate` messages a recording writes (the fields it
/// uses of Foxglove's schema: entities of line primitives).
pub const SCENE_UPDATE_SCHEMA: &str = r##"{
  "title": "foxglove.SceneUpdate",
  "description": "An update to the entities displayed in a 3D scene",
  "type": "object",
  "properties": {
    "deletions": { "type": "array", "items": { "type": "object" } },
    "entities": {
      "type": "array",
      "items": {
        "type": "object",
        "properties": {
          "timestamp": { "$ref": "#/$defs/time" },
          "frame_id": { "type": "string" },
          "id": { "type": "string" },
          "lifetime": { "$ref": "#/$defs/time" },
          "frame_locked": { "type": "boolean" },
          "lines": {
            "type": "array",
            "items": {
              "type": "object",
              "properties": {
                "type": { "type": "integer", "description": "0 line strip, 1 line loop, 2 line list" },
                "thickness": { "type": "number" },
                "scale_invariant": { "type": "boolean" },
                "points": { "type": "array", "items": { "$ref": "#/$defs/vector3" } },
                "color": { "$ref": "#/$defs/color" }
              }
            }
          }
        }
      }
    }
  },
  "$defs": {
    "time": { "type": "object", "properties": { "sec": { "type": "integer" }, "nsec": { "type": "integer" } } },
    "vector3": { "type": "object", "properties": { "x": { "type": "number" }, "y": { "type": "number" }, "z": { "type": "number" } } },
    "color": { "type": "object", "properties": { "r": { "type": "number" }, "g": { "type": "number" }, "b": { "type": "number" }, "a": { "type": "number" } } }
  }
}"##;

/// The world frame's name.
pub const WORLD: &str = "world";

/// The hull drawn when the vessel gives no main dimensions: the supply vessel's, 32 m × 7 m.
pub const DEFAULT_HULL: (f64, f64) = (32.0, 7.0);

/// A point `(x, y)` of the simulator's north-east frame in the z-up world frame.
#[inline]
pub fn enu(x: f64, y: f64) -> [f64; 3] {
    [y, x, 0.0]
}

/// The yaw about the world's z axis of the heading `phi`.
#[inline]
pub fn yaw(phi: f64) -> f64 {
    std::f64::consts::FRAC_PI_2 - phi
}

/// The kinds of Foxglove's line primitive.
#[derive(Debug, Clone, Copy)]
pub enum Line {
    /// Consecutive points joined.
    Strip = 0,
    /// A strip closed back to its first point.
    Loop = 1,
}

fn time(ns: u64) -> Value {
    let (sec, nsec) = super::cdr::sec_nsec(ns);
    json!({ "sec": sec, "nsec": nsec })
}

/// One entity of one line in `frame`, at `ns`, kept until replaced (`id`) or the end: the
/// `SceneUpdate` that adds it, as JSON bytes.
pub fn line_entity(
    ns: u64,
    frame: &str,
    id: &str,
    line: Line,
    points: &[[f64; 3]],
    color: [f64; 4],
    thickness: f64,
) -> Vec<u8> {
    let points: Vec<Value> = points
        .iter()
        .map(|p| json!({ "x": p[0], "y": p[1], "z": p[2] }))
        .collect();
    let entity = json!({
        "timestamp": time(ns),
        "frame_id": frame,
        "id": id,
        "lifetime": time(0),
        "frame_locked": true,
        "metadata": [],
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
        "lines": [{
            "type": line as u8,
            "pose": {
                "position": { "x": 0.0, "y": 0.0, "z": 0.0 },
                "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 }
            },
            "thickness": thickness,
            "scale_invariant": true,
            "points": points,
            "color": { "r": color[0], "g": color[1], "b": color[2], "a": color[3] },
            "colors": [],
            "indices": []
        }],
        "triangles": [], "texts": [], "models": []
    });
    serde_json::to_vec(&json!({ "deletions": [], "entities": [entity] }))
        .expect("a JSON value serialises")
}

/// The outline of a hull of length `length` and beam `beam` in its forward-left-up frame,
/// origin amidships: a transom at `−L/2`, parallel sides to `L/4`, and a bow to the point
/// `(L/2, 0)`.
pub fn hull_outline(length: f64, beam: f64) -> Vec<[f64; 3]> {
    let (l, b) = (0.5 * length, 0.5 * beam);
    vec![
        [-l, -b, 0.0],
        [0.5 * l, -b, 0.0],
        [l, 0.0, 0.0],
        [0.5 * l, b, 0.0],
        [-l, b, 0.0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn north_is_the_worlds_y_and_a_heading_north_points_along_it() {
        assert_eq!(enu(3.0, 4.0), [4.0, 3.0, 0.0]);
        // Heading north (φ = 0) is a yaw of π/2 (the world's +y); east (φ = π/2) is yaw 0.
        assert_eq!(yaw(0.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(yaw(std::f64::consts::FRAC_PI_2), 0.0);
    }

    #[test]
    fn a_line_entity_is_a_scene_update_with_its_points() {
        let bytes = line_entity(
            2_000_000_001,
            WORLD,
            "track-1",
            Line::Strip,
            &[[1.0, 2.0, 0.0], [3.0, 4.0, 0.0]],
            [1.0, 0.0, 0.0, 1.0],
            2.0,
        );
        let v: Value = serde_json::from_slice(&bytes).unwrap();
        let e = &v["entities"][0];
        assert_eq!(e["timestamp"], json!({ "sec": 2, "nsec": 1 }));
        assert_eq!(e["id"], "track-1");
        assert_eq!(e["lines"][0]["type"], 0);
        assert_eq!(
            e["lines"][0]["points"][1],
            json!({ "x": 3.0, "y": 4.0, "z": 0.0 })
        );
        let schema: Value = serde_json::from_str(SCENE_UPDATE_SCHEMA).unwrap();
        assert_eq!(schema["title"], SCENE_UPDATE);
    }

    #[test]
    fn the_hull_is_as_long_and_wide_as_its_dimensions() {
        let h = hull_outline(32.0, 7.0);
        let span = |i: usize| {
            let vals = h.iter().map(|p| p[i]);
            vals.clone().fold(f64::MIN, f64::max) - vals.fold(f64::MAX, f64::min)
        };
        assert_eq!((span(0), span(1)), (32.0, 7.0));
    }
}
