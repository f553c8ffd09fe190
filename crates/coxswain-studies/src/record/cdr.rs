//! The binary messages of a recording: ROS 2's message definitions (`ros2msg`) and their CDR
//! encoding (little-endian, the 4-byte encapsulation header, each field aligned to its size
//! from the end of that header), which Foxglove and Lichtblick decode without a ROS
//! installation.

use coxswain::log::LogSchema;

/// The encapsulation header of little-endian plain CDR (`CDR_LE`).
const HEADER: [u8; 4] = [0, 1, 0, 0];

/// The name of Foxglove's frame transform in ROS 2 form.
pub const FRAME_TRANSFORM: &str = "foxglove_msgs/msg/FrameTransform";

/// The `ros2msg` definition of [`FRAME_TRANSFORM`], with the types it uses (the layout of
/// `foxglove_msgs`).
pub const FRAME_TRANSFORM_DEFINITION: &str = "\
builtin_interfaces/Time timestamp
string parent_frame_id
string child_frame_id
geometry_msgs/Vector3 translation
geometry_msgs/Quaternion rotation
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x 0
float64 y 0
float64 z 0
float64 w 1
";

/// The `ros2msg` definition of a run's logged row: one `float64` field per column of
/// `schema`, named as the column (the `timeseries.csv` header), in the CSV's order.
pub fn log_definition(schema: &LogSchema) -> String {
    let mut text = String::new();
    for c in schema.columns() {
        text.push_str("float64 ");
        text.push_str(c.name);
        text.push_str("  # ");
        text.push_str(c.unit);
        text.push('\n');
    }
    text
}

/// Appends the CDR message of one logged row of `values` (all `float64`, so every field is
/// aligned as it comes) to `out`.
#[inline]
pub fn push_row(out: &mut Vec<u8>, values: impl Iterator<Item = f64>) {
    out.extend_from_slice(&HEADER);
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// A CDR message being written: the position of every field counts from the end of the
/// encapsulation header.
struct Cdr<'a> {
    out: &'a mut Vec<u8>,
    start: usize,
}

impl<'a> Cdr<'a> {
    fn new(out: &'a mut Vec<u8>) -> Self {
        out.extend_from_slice(&HEADER);
        let start = out.len();
        Self { out, start }
    }

    fn align(&mut self, size: usize) {
        let at = self.out.len() - self.start;
        let pad = (size - at % size) % size;
        self.out.extend(std::iter::repeat_n(0, pad));
    }

    fn u32(&mut self, v: u32) {
        self.align(4);
        self.out.extend_from_slice(&v.to_le_bytes());
    }

    /// A string: its length with the terminating NUL, its bytes, the NUL.
    fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.out.extend_from_slice(s.as_bytes());
        self.out.push(0);
    }
}

/// The seconds and nanoseconds of `ns` nanoseconds (`builtin_interfaces/Time`).
pub fn sec_nsec(ns: u64) -> (u32, u32) {
    ((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

/// The [`FRAME_TRANSFORM`] messages from one frame to another: the two frames' names are
/// encoded once, and each message copies them between its time and its pose.
#[derive(Debug, Clone)]
pub struct FrameTransforms {
    /// The CDR of the parent's and the child's names, from offset 8 (after the time) to the
    /// translation's first `float64`, padding included: the same at every message, since the
    /// time before them always takes 8 bytes.
    frames: Vec<u8>,
}

impl FrameTransforms {
    /// The transforms from `parent` to `child`.
    pub fn new(parent: &str, child: &str) -> Self {
        let mut out = Vec::new();
        let mut m = Cdr::new(&mut out);
        m.u32(0);
        m.u32(0);
        m.string(parent);
        m.string(child);
        m.align(8);
        let frames = out[HEADER.len() + 8..].to_vec();
        Self { frames }
    }

    /// Appends the message at `ns`: the child's origin at `translation` in the parent frame,
    /// rotated by `yaw` (rad) about the parent's z axis.
    #[inline]
    pub fn push(&self, out: &mut Vec<u8>, ns: u64, translation: [f64; 3], yaw: f64) {
        let (sec, nanosec) = sec_nsec(ns);
        let (s, c) = (0.5 * yaw).sin_cos();
        out.extend_from_slice(&HEADER);
        out.extend_from_slice(&sec.to_le_bytes());
        out.extend_from_slice(&nanosec.to_le_bytes());
        out.extend_from_slice(&self.frames);
        for v in [
            translation[0],
            translation[1],
            translation[2],
            0.0,
            0.0,
            s,
            c,
        ] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_transform_is_laid_out_as_cdr_aligns_it() {
        let mut out = Vec::new();
        FrameTransforms::new("world", "vessel").push(&mut out, 1_500_000_000, [1.0, 2.0, 0.0], 0.0);
        // After the 4-byte header (offsets from its end): sec at 0, nanosec at 4, the length
        // of "world" (6 with its NUL) at 8 and its bytes at 12..18, padded to 20; the length
        // of "vessel" (7) at 20 and its bytes at 24..31, padded to 32; 7 float64 at 32..88.
        assert_eq!(out.len(), 4 + 88);
        assert_eq!(&out[4..8], &1u32.to_le_bytes());
        assert_eq!(&out[8..12], &500_000_000u32.to_le_bytes());
        assert_eq!(&out[12..16], &6u32.to_le_bytes());
        assert_eq!(&out[16..22], b"world\0");
        assert_eq!(&out[24..28], &7u32.to_le_bytes());
        assert_eq!(&out[28..35], b"vessel\0");
        let f = |i: usize| f64::from_le_bytes(out[36 + 8 * i..44 + 8 * i].try_into().unwrap());
        // Translation (1, 2, 0), then the identity quaternion of a zero yaw: w = 1 last.
        assert_eq!(
            [f(0), f(1), f(2), f(3), f(4), f(5), f(6)],
            [1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0]
        );
    }

    #[test]
    fn frame_names_of_any_length_keep_the_pose_aligned() {
        // The parent "w": its length at 8, its 2 bytes (with the NUL) at 12..14, padded to 16;
        // the child's length at 16 and its n + 1 bytes at 20..21 + n; the translation starts
        // at the next multiple of 8: the message's length is 4 + that + 56, whatever the time.
        for n in 1..=9 {
            let child = "c".repeat(n);
            let transforms = FrameTransforms::new("w", &child);
            for ns in [0, 999_999_999, 12_345_000_000_000] {
                let mut out = vec![7];
                transforms.push(&mut out, ns, [1.0, -2.0, 0.5], 1.0);
                let end = 21 + n;
                let start = end.div_ceil(8) * 8;
                assert_eq!(out.len(), 1 + 4 + start + 56);
                let body = &out[5..];
                assert_eq!(&body[8..12], &2u32.to_le_bytes());
                assert_eq!(&body[12..14], b"w\0");
                assert_eq!(&body[16..20], &((n + 1) as u32).to_le_bytes());
                assert_eq!(&body[20..end - 1], child.as_bytes());
                assert!(body[end - 1..start].iter().all(|&b| b == 0));
                let f = |i: usize| {
                    f64::from_le_bytes(body[start + 8 * i..start + 8 + 8 * i].try_into().unwrap())
                };
                // The yaw of 1 rad is the quaternion (0, 0, sin ½, cos ½).
                assert_eq!(
                    [f(0), f(1), f(2), f(3), f(4), f(5), f(6)],
                    [1.0, -2.0, 0.5, 0.0, 0.0, 0.5f64.sin(), 0.5f64.cos()]
                );
            }
        }
    }

    #[test]
    fn a_row_is_its_values_after_the_header() {
        let mut out = Vec::new();
        push_row(&mut out, [0.25, -3.0].into_iter());
        assert_eq!(&out[..4], &HEADER);
        assert_eq!(&out[4..12], &0.25f64.to_le_bytes());
        assert_eq!(&out[12..20], &(-3.0f64).to_le_bytes());
    }
}
