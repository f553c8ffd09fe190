//! Fitting text and ticks into the room a layout leaves them, whatever the figure's width:
//! a title or caption shrinks a little, then wraps onto a second line at its best break, then
//! is shortened with an ellipsis; an axis keeps only as many ticks as its labels have room for
//! (the next coarser step, 1–2–5, until no two labels come closer than a gap).

use super::axes::Axis;
use super::font::cap_height;
use super::scene::{Scene, TextStyle, text_width};

/// How far a text may shrink on one line before it is wrapped instead.
const ONE_LINE_SCALE: f64 = 0.85;
/// The line height of wrapped text, as a multiple of its size.
pub(crate) const LINE_HEIGHT: f64 = 1.2;

/// Text set to fit a width: its lines, and the style they are drawn in.
#[derive(Debug, Clone)]
pub(crate) struct Fitted {
    pub lines: Vec<String>,
    pub style: TextStyle,
}

impl Fitted {
    /// The distance between the baselines of its lines.
    pub(crate) fn line_height(&self) -> f64 {
        self.style.size * LINE_HEIGHT
    }
}

/// `text` in `style` fitted into `room` units on at most `max_lines` lines, its size no smaller
/// than `min_scale` of the style's: one line at full size if it fits, else one line shrunk to
/// at most [`ONE_LINE_SCALE`], else (if more lines are allowed) two lines at the best break at
/// the largest size that fits, else one line (or two) at the smallest size, shortened with an
/// ellipsis.
pub(crate) fn fit(
    text: &str,
    style: &TextStyle,
    room: f64,
    max_lines: usize,
    min_scale: f64,
) -> Fitted {
    let sized = |scale: f64| TextStyle {
        size: style.size * scale,
        ..*style
    };
    let natural = text_width(text, style);
    let room = room.max(1.0);
    let one_line = |scale: f64| Fitted {
        lines: vec![text.to_owned()],
        style: sized(scale),
    };
    if natural <= room {
        return one_line(1.0);
    }
    let first_floor = if max_lines > 1 {
        ONE_LINE_SCALE.max(min_scale)
    } else {
        min_scale
    };
    if room / natural >= first_floor {
        return one_line(room / natural);
    }
    if max_lines > 1 {
        let mut scale = 1.0;
        while scale >= min_scale - 1e-9 {
            let s = sized(scale);
            if let Some((a, b)) = best_break(text, &s, room) {
                return Fitted {
                    lines: vec![a, b],
                    style: s,
                };
            }
            scale -= 0.05;
        }
    }
    let s = sized(min_scale);
    if max_lines > 1 {
        // The best break at the smallest size, the second line shortened.
        if let Some(i) = breaks(text)
            .into_iter()
            .filter(|&i| text_width(&text[..i], &s) <= room)
            .max()
        {
            return Fitted {
                lines: vec![
                    text[..i].to_owned(),
                    shorten(text[i + 1..].trim(), &s, room),
                ],
                style: s,
            };
        }
    }
    Fitted {
        lines: vec![shorten(text, &s, room)],
        style: s,
    }
}

/// The byte positions of the spaces `text` may break at: not next to an operator or before a
/// bracketed unit, so that "a − b", "t = 2 s" and "z_e [m]" stay whole.
fn breaks(text: &str) -> Vec<usize> {
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let glue = |c: char| "=−+–×·/".contains(c);
    (1..chars.len().saturating_sub(1))
        .filter(|&k| {
            let (prev, (_, c), (_, next)) = (chars[k - 1].1, chars[k], chars[k + 1]);
            c == ' ' && !glue(prev) && !glue(next) && next != '[' && prev != ' '
        })
        .map(|k| chars[k].0)
        .collect()
}

/// The best place to break `text` into two lines that fit `room` in `style`: after a comma or
/// before a parenthesis if that is nearly as good, otherwise the break whose longer line is the
/// shortest.
fn best_break(text: &str, style: &TextStyle, room: f64) -> Option<(String, String)> {
    breaks(text)
        .into_iter()
        .filter_map(|i| {
            let (a, b) = (&text[..i], text[i + 1..].trim_start());
            let longer = text_width(a, style).max(text_width(b, style));
            (longer <= room).then(|| {
                let natural = a.ends_with(',') || b.starts_with('(') || a.ends_with(':');
                (longer * if natural { 1.0 } else { 1.25 }, i)
            })
        })
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .map(|(_, i)| (text[..i].to_owned(), text[i + 1..].trim_start().to_owned()))
}

/// `text` cut at its end with an ellipsis so that it fits `room` in `style` (as it is if it
/// fits).
pub(crate) fn shorten(text: &str, style: &TextStyle, room: f64) -> String {
    if text_width(text, style) <= room {
        return text.to_owned();
    }
    let chars: Vec<char> = text.chars().collect();
    for keep in (0..chars.len()).rev() {
        let mut s: String = chars[..keep].iter().collect();
        s = s.trim_end().to_owned();
        s.push('…');
        if text_width(&s, style) <= room {
            return s;
        }
    }
    "…".to_owned()
}

/// `axis` with only as many major ticks as its labels have room for on an axis `length` units
/// long: the next coarser step until every two neighbouring labels (each `extent(label)` long
/// along the axis, centred on its tick) are at least `gap` apart.
pub(crate) fn thin_ticks(axis: &Axis, length: f64, extent: impl Fn(&str) -> f64, gap: f64) -> Axis {
    let fits = |a: &Axis| {
        let span = a.hi - a.lo;
        if span <= 0.0 {
            return true;
        }
        a.ticks.windows(2).all(|w| {
            let apart = (w[1] - w[0]).abs() / span * length;
            apart >= (extent(&a.format(w[0])) + extent(&a.format(w[1]))) / 2.0 + gap
        })
    };
    let mut current = axis.clone();
    while !fits(&current) {
        match current.coarser() {
            Some(next) => current = next,
            None => break,
        }
    }
    current
}

/// A study figure's title (the sweep's, the failures' and the envelope's plots): `title` in
/// `style` (anchored at its middle) on one line across the figure's width `w` less 12 units a
/// side, shrunk to no less than 0.6 of its size or shortened, its cap line 14 units from the
/// top.
pub(crate) fn title_line(scene: &mut Scene, title: &str, style: &TextStyle, w: f64) {
    let heading = fit(title, style, w - 24.0, 1, 0.6);
    scene.text(
        w / 2.0,
        14.0 + cap_height(style.size),
        &heading.lines[0],
        &heading.style,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::scene::Rgb;

    #[test]
    fn captions_shrink_then_wrap_at_a_natural_break_then_shorten() {
        let style = TextStyle::new(19.0, Rgb(0, 0, 0));
        let text = "(b) τ_u, last 100 s (t = 200–300 s)";
        let w = text_width(text, &style);
        // Room enough: as it is.
        let f = fit(text, &style, w + 1.0, 2, 0.7);
        assert_eq!((f.lines.len(), f.style.size), (1, 19.0));
        // 10 % short: one line, 10 % smaller.
        let f = fit(text, &style, 0.9 * w, 2, 0.7);
        assert_eq!(f.lines.len(), 1);
        assert!((f.style.size - 0.9 * 19.0).abs() < 1e-9);
        // 40 % short: two lines at full size, broken before the parenthesis (never inside
        // "t = 200–300 s").
        let f = fit(text, &style, 0.6 * w, 2, 0.7);
        assert_eq!(f.lines, ["(b) τ_u, last 100 s", "(t = 200–300 s)"]);
        assert_eq!(f.style.size, 19.0);
        for line in &f.lines {
            assert!(text_width(line, &f.style) <= 0.6 * w);
        }
        // Far too short: shortened with an ellipsis, within the room.
        let f = fit(text, &style, 40.0, 1, 0.7);
        assert!(f.lines[0].ends_with('…') && text_width(&f.lines[0], &f.style) <= 40.0);
    }

    #[test]
    fn ticks_thin_until_their_labels_have_room() {
        let axis = Axis::linear(0.0, 300.0, 6.0, "t [s]");
        let style = TextStyle::new(15.0, Rgb(0, 0, 0));
        let extent = |s: &str| text_width(s, &style);
        // 600 units: 100 per 50 s, room for "300".
        assert_eq!(thin_ticks(&axis, 600.0, extent, 8.0).ticks, axis.ticks);
        // 150 units: 25 per 50 s is too close for labels 29 wide; 100-s steps are 50 apart.
        let thin = thin_ticks(&axis, 150.0, extent, 8.0);
        assert_eq!(thin.ticks, [0.0, 100.0, 200.0, 300.0]);
        let log = Axis::log(-6, 0, "|z_e| [m]");
        let thin = thin_ticks(&log, 60.0, |_| 11.0, 4.0);
        assert_eq!(thin.ticks, [-6.0, -4.0, -2.0, 0.0]);
    }
}
