//! Placing a label beside the point it names: a small search over candidate positions around
//! the point (the preferred direction first, then the others by how far they turn from it, at
//! growing distances), taking the first whose box stays inside the plotting area and touches
//! no other label, no mark and no curve; if every candidate collides, the one that collides
//! least (a curve crossing rather than another label).

use super::scene::Region;

/// A segment of a drawn curve (drawing units).
pub(crate) type Segment = ((f64, f64), (f64, f64));

/// What a label must not touch.
#[derive(Default)]
pub(crate) struct Obstacles {
    /// Boxes: labels placed before, marks (left, top, right, bottom).
    pub boxes: Vec<Region>,
    /// The curves' segments.
    pub segments: Vec<Segment>,
}

impl Obstacles {
    /// Adds the segments of a polyline.
    pub(crate) fn add_curve(&mut self, points: &[(f64, f64)]) {
        self.segments
            .extend(points.windows(2).map(|w| (w[0], w[1])));
    }

    /// How badly the box `b` collides: the curve segments it touches, and a hundred for each
    /// box (another label, a mark), which would hide text.
    fn collisions(&self, b: Region) -> usize {
        let boxes = self.boxes.iter().filter(|o| overlap(**o, b)).count();
        let segments = self
            .segments
            .iter()
            .filter(|s| segment_hits_box(**s, b))
            .count();
        COVERS * boxes + segments
    }
}

fn overlap(a: Region, b: Region) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// Whether the segment crosses or lies in the box (Liang–Barsky clipping).
pub(crate) fn segment_hits_box(((x0, y0), (x1, y1)): Segment, (l, t, r, b): Region) -> bool {
    if x0.max(x1) < l || x0.min(x1) > r || y0.max(y1) < t || y0.min(y1) > b {
        return false;
    }
    let (dx, dy) = (x1 - x0, y1 - y0);
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, x0 - l), (dx, r - x0), (-dy, y0 - t), (dy, b - y0)] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let u = q / p;
            if p < 0.0 {
                lo = lo.max(u);
            } else {
                hi = hi.min(u);
            }
        }
    }
    lo <= hi
}

/// The gaps (drawing units) between the point and the label's box that are tried, nearest first.
const GAPS: [f64; 7] = [5.0, 12.0, 22.0, 36.0, 54.0, 76.0, 100.0];
/// The directions tried at each gap.
const DIRECTIONS: usize = 16;

/// The centre of the box (`w` × `h`) of a label for the point `anchor` (see the module), and
/// how badly it collides there (0: not at all; 100 or more: it covers another label or a
/// mark); `None` if no candidate lies within `bounds`. `preferred` is the direction (screen
/// units, y down) to try first; `pad` how far the label keeps from curves and boxes.
pub(crate) fn place(
    anchor: (f64, f64),
    (w, h): (f64, f64),
    preferred: (f64, f64),
    bounds: Region,
    obstacles: &Obstacles,
    pad: f64,
) -> Option<((f64, f64), usize)> {
    let base = preferred.1.atan2(preferred.0);
    let step = std::f64::consts::TAU / DIRECTIONS as f64;
    // 0, +1, −1, +2, −2, … steps away from the preferred direction.
    let turns: Vec<f64> = (0..DIRECTIONS as i64)
        .map(|k| {
            let n = (k + 1) / 2;
            (if k % 2 == 1 { n } else { -n }) as f64
        })
        .collect();
    let mut best: Option<(usize, (f64, f64))> = None;
    for gap in GAPS {
        for &turn in &turns {
            let a = base + turn * step;
            let (c, s) = (a.cos(), a.sin());
            let centre = (
                anchor.0 + c * (w / 2.0 + gap),
                anchor.1 + s * (h / 2.0 + gap),
            );
            let b = (
                centre.0 - w / 2.0,
                centre.1 - h / 2.0,
                centre.0 + w / 2.0,
                centre.1 + h / 2.0,
            );
            if b.0 < bounds.0 || b.2 > bounds.2 || b.1 < bounds.1 || b.3 > bounds.3 {
                continue;
            }
            let padded = (b.0 - pad, b.1 - pad, b.2 + pad, b.3 + pad);
            let hits = obstacles.collisions(padded);
            if hits == 0 {
                return Some((centre, 0));
            }
            if best.is_none_or(|(n, _)| hits < n) {
                best = Some((hits, centre));
            }
        }
    }
    best.map(|(hits, c)| (c, hits))
}

/// The collision count from which a label would cover another label or a mark.
pub(crate) const COVERS: usize = 100;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_and_boxes_collide_only_where_they_meet() {
        let b = (0.0, 0.0, 10.0, 10.0);
        assert!(segment_hits_box(((-5.0, 5.0), (15.0, 5.0)), b));
        assert!(segment_hits_box(((2.0, 2.0), (3.0, 3.0)), b));
        assert!(!segment_hits_box(((-5.0, -1.0), (15.0, -1.0)), b));
        // A diagonal passing by the corner.
        assert!(!segment_hits_box(((8.0, -5.0), (15.0, 2.0)), b));
    }

    #[test]
    fn a_label_avoids_a_curve_through_its_first_choice_and_stays_in_bounds() {
        // A horizontal curve just right of the point: the preferred place (to the right) is
        // taken, so the label goes elsewhere, clear of the curve.
        let mut o = Obstacles::default();
        o.add_curve(&[(105.0, 100.0), (300.0, 100.0)]);
        let (w, h) = (40.0, 12.0);
        let bounds = (0.0, 0.0, 400.0, 400.0);
        let (c, hits) = place((100.0, 100.0), (w, h), (1.0, 0.0), bounds, &o, 2.0).unwrap();
        assert_eq!(hits, 0);
        let b = (c.0 - w / 2.0, c.1 - h / 2.0, c.0 + w / 2.0, c.1 + h / 2.0);
        assert_eq!(
            o.collisions((b.0 - 2.0, b.1 - 2.0, b.2 + 2.0, b.3 + 2.0)),
            0,
            "{c:?}"
        );
        // A label already there is avoided as well.
        o.boxes.push(b);
        let (d, _) = place((100.0, 100.0), (w, h), (1.0, 0.0), bounds, &o, 2.0).unwrap();
        let e = (d.0 - w / 2.0, d.1 - h / 2.0, d.0 + w / 2.0, d.1 + h / 2.0);
        assert!(!overlap(b, e), "{c:?} {d:?}");
        // At the edge of the bounds the label stays inside.
        let (f, _) = place((2.0, 2.0), (w, h), (-1.0, -1.0), bounds, &o, 2.0).unwrap();
        assert!(f.0 - w / 2.0 >= 0.0 && f.1 - h / 2.0 >= 0.0, "{f:?}");
    }
}
