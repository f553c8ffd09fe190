//! The 3D scene of a recording, as Foxglove's `foxglove.SceneUpdate` in JSON: the hull's
//! outline in the vessel's frame, the reference path (or the route's waypoints) and the track
//! in the world frame, each a line primitive of one entity.
//!
//! The world frame is z-up (ENU): a point `(x, y)` of the simulator's north-east frame is
//! `(y, x, 0)`, and the heading `φ` (from north toward east) is the yaw `π/2 − φ` about z.
//! The vessel's frame is forward-left-up, its origin at the vessel's position.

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

/// How a line is drawn: its kind, colour (RGBA) and thickness (px).
#[derive(Debug, Clone, Copy)]
pub struct Style {
    /// Strip or loop.
    pub line: Line,
    /// Red, green, blue, alpha, each in [0, 1].
    pub color: [f64; 4],
    /// Pixels (the line is scale-invariant).
    pub thickness: f64,
}

/// Appends a number as JSON (serde_json's own form: the shortest round trip).
#[inline]
fn push_f64(out: &mut Vec<u8>, value: f64) {
    serde_json::to_writer(&mut *out, &value).expect("a number serialises");
}

/// Appends an integer as JSON.
#[inline]
fn push_u32(out: &mut Vec<u8>, value: u32) {
    serde_json::to_writer(&mut *out, &value).expect("an integer serialises");
}

/// Appends a string as JSON (quoted, escaped as serde_json escapes it).
#[inline]
fn push_str(out: &mut Vec<u8>, value: &str) {
    serde_json::to_writer(&mut *out, value).expect("a string serialises");
}

/// Appends a `{"nsec":…,"sec":…}` time of `ns` nanoseconds.
fn push_time(out: &mut Vec<u8>, ns: u64) {
    let (sec, nsec) = super::cdr::sec_nsec(ns);
    out.extend_from_slice(b"{\"nsec\":");
    push_u32(out, nsec);
    out.extend_from_slice(b",\"sec\":");
    push_u32(out, sec);
    out.push(b'}');
}

/// Appends a JSON object of the numbers `values` under the names `keys`, in that order.
fn push_numbers(out: &mut Vec<u8>, keys: &[&str], values: &[f64]) {
    out.push(b'{');
    for (i, (key, value)) in keys.iter().zip(values).enumerate() {
        if i > 0 {
            out.push(b',');
        }
        out.push(b'"');
        out.extend_from_slice(key.as_bytes());
        out.extend_from_slice(b"\":");
        push_f64(out, *value);
    }
    out.push(b'}');
}

/// Appends one entity of one line in `frame`, at `ns`, kept until replaced (`id`) or the end:
/// the `SceneUpdate` that adds it, as JSON, to `out`. The keys come in lexical order and the
/// numbers in serde_json's form, as serialising the same object as a `serde_json::Value`
/// writes them, without building one: a track segment costs no allocation.
pub fn push_line_entity(
    out: &mut Vec<u8>,
    ns: u64,
    frame: &str,
    id: &str,
    points: &[[f64; 3]],
    style: Style,
) {
    let Style {
        line,
        color,
        thickness,
    } = style;
    out.extend_from_slice(
        b"{\"deletions\":[],\"entities\":[{\"arrows\":[],\"cubes\":[],\"cylinders\":[],\"frame_id\":",
    );
    push_str(out, frame);
    out.extend_from_slice(b",\"frame_locked\":true,\"id\":");
    push_str(out, id);
    out.extend_from_slice(b",\"lifetime\":");
    push_time(out, 0);
    out.extend_from_slice(b",\"lines\":[{\"color\":");
    push_numbers(
        out,
        &["a", "b", "g", "r"],
        &[color[3], color[2], color[1], color[0]],
    );
    out.extend_from_slice(b",\"colors\":[],\"indices\":[],\"points\":[");
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            out.push(b',');
        }
        push_numbers(out, &["x", "y", "z"], p);
    }
    out.extend_from_slice(b"],\"pose\":{\"orientation\":");
    push_numbers(out, &["w", "x", "y", "z"], &[1.0, 0.0, 0.0, 0.0]);
    out.extend_from_slice(b",\"position\":");
    push_numbers(out, &["x", "y", "z"], &[0.0; 3]);
    out.extend_from_slice(b"},\"scale_invariant\":true,\"thickness\":");
    push_f64(out, thickness);
    out.extend_from_slice(b",\"type\":");
    push_u32(out, line as u32);
    out.extend_from_slice(
        b"}],\"metadata\":[],\"models\":[],\"spheres\":[],\"texts\":[],\"timestamp\":",
    );
    push_time(out, ns);
    out.extend_from_slice(b",\"triangles\":[]}]}");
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
    use serde_json::{Value, json};

    #[test]
    fn north_is_the_worlds_y_and_a_heading_north_points_along_it() {
        assert_eq!(enu(3.0, 4.0), [4.0, 3.0, 0.0]);
        // Heading north (φ = 0) is a yaw of π/2 (the world's +y); east (φ = π/2) is yaw 0.
        assert_eq!(yaw(0.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(yaw(std::f64::consts::FRAC_PI_2), 0.0);
    }

    /// The `SceneUpdate` of one line entity as a `serde_json::Value`: the message
    /// [`push_line_entity`] writes, built as an object (the form it writes without building).
    fn entity_value(ns: u64, frame: &str, id: &str, points: &[[f64; 3]], style: Style) -> Value {
        let Style {
            line,
            color,
            thickness,
        } = style;
        let time = |ns: u64| {
            let (sec, nsec) = super::super::cdr::sec_nsec(ns);
            json!({ "sec": sec, "nsec": nsec })
        };
        let points: Vec<Value> = points
            .iter()
            .map(|p| json!({ "x": p[0], "y": p[1], "z": p[2] }))
            .collect();
        json!({ "deletions": [], "entities": [{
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
        }]})
    }

    #[test]
    fn a_line_entity_is_a_scene_update_with_its_points() {
        let mut bytes = Vec::new();
        push_line_entity(
            &mut bytes,
            2_000_000_001,
            WORLD,
            "track-1",
            &[[1.0, 2.0, 0.0], [3.0, 4.0, 0.0]],
            Style {
                line: Line::Strip,
                color: [1.0, 0.0, 0.0, 1.0],
                thickness: 2.0,
            },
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
    fn a_line_entity_is_byte_for_byte_the_serialised_object() {
        // Numbers of every form serde_json writes (a fraction, a negative, a tiny and a huge
        // magnitude, a whole number) and a frame that needs escaping.
        let points = [
            [0.1, -2.5, 0.0],
            [1e-7, 3.5e21, 12000.0],
            [-0.0, 1.0 / 3.0, 0.0],
        ];
        for (ns, frame, line) in [
            (0, WORLD, Line::Strip),
            (123_456_789_012, "a \"b\"\\c/vessel", Line::Loop),
        ] {
            let style = Style {
                line,
                color: [0.9, 0.45, 0.05, 1.0],
                thickness: 1.5,
            };
            let mut bytes = b"before".to_vec();
            push_line_entity(&mut bytes, ns, frame, "reference", &points, style);
            let value = entity_value(ns, frame, "reference", &points, style);
            assert_eq!(&bytes[..6], b"before");
            assert_eq!(
                String::from_utf8(bytes[6..].to_vec()).unwrap(),
                serde_json::to_string(&value).unwrap()
            );
        }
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
