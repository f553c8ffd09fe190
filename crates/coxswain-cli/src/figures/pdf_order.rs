//! The PDFs byte for byte reproducible: svg2pdf keeps a page's (or a form's) resources in a
//! `HashMap` and writes each resource dictionary (`/ExtGState`, `/XObject`, `/Pattern`,
//! `/Shading`, `/Font`, `/ColorSpace`) in its iteration order, which changes from one process
//! to the next (the standard library seeds every map's hasher at random). The names and the
//! objects they refer to are the same in every process (allocated in drawing order); only the
//! order of a dictionary's entries moves. [`canonical_resource_order`] sorts those entries by
//! name, in place: a permutation of whole lines inside one dictionary, so the file's length
//! and every cross-reference offset stay as they are.
//!
//! The scan skips stream data (deflated content, fonts, ICC profiles) by each stream's
//! `/Length`, so it reads only the dictionaries pdf-writer writes as text: one entry a line,
//! `<<` at the end of the key's line, `>>` alone on the last.

/// The resource dictionaries whose entries are sorted.
const RESOURCE_KEYS: [&[u8]; 6] = [
    b"/ExtGState <<\n",
    b"/XObject <<\n",
    b"/Pattern <<\n",
    b"/Shading <<\n",
    b"/Font <<\n",
    b"/ColorSpace <<\n",
];

/// What precedes a stream's data in pdf-writer's output: its dictionary's end and the keyword.
const STREAM: &[u8] = b">>\nstream\n";

/// Sorts the entries of every resource dictionary of `pdf` by name (`/gs2` before `/gs10`),
/// in place. A dictionary not laid out as pdf-writer writes it is left as it is.
pub(crate) fn canonical_resource_order(pdf: &mut [u8]) {
    let mut i = 0;
    // Where the current object's dictionary starts, for its stream's `/Length`.
    let mut object = 0;
    while i < pdf.len() {
        let rest = &pdf[i..];
        if rest.starts_with(b" obj\n") {
            object = i;
        } else if rest.starts_with(STREAM) {
            let Some(len) = stream_length(&pdf[object..i]) else {
                return; // a stream of unknown length: nothing past it can be read safely
            };
            i += STREAM.len() + len;
            continue;
        } else if let Some(key) = RESOURCE_KEYS.iter().find(|k| rest.starts_with(k)) {
            let start = i + key.len();
            if let Some(end) = sort_entries(&mut pdf[start..]) {
                i = start + end;
                continue;
            }
        }
        i += 1;
    }
}

/// The value of the last `/Length N` in `dict` (a direct integer, as pdf-writer writes it).
fn stream_length(dict: &[u8]) -> Option<usize> {
    const KEY: &[u8] = b"/Length ";
    let at = dict.windows(KEY.len()).rposition(|w| w == KEY)? + KEY.len();
    let digits: Vec<u8> = dict[at..]
        .iter()
        .copied()
        .take_while(u8::is_ascii_digit)
        .collect();
    std::str::from_utf8(&digits).ok()?.parse().ok()
}

/// Sorts the entry lines at the start of `body` (each an indented `/Name …` line) up to the
/// closing `>>` line; returns the offset just past the entries, or `None` (and leaves `body`
/// untouched) when the lines are not laid out so.
fn sort_entries(body: &mut [u8]) -> Option<usize> {
    let mut lines: Vec<(usize, usize)> = Vec::new();
    let mut at = 0;
    loop {
        let len = body[at..].iter().position(|&b| b == b'\n')? + 1;
        let line = &body[at..at + len];
        let text = line.trim_ascii_start();
        if text.starts_with(b">>") {
            break;
        }
        // An entry: a name, then a value on the same line (a nested dictionary would end
        // its line with `<<`; then this is not a flat resource dictionary).
        if !text.starts_with(b"/") || text.trim_ascii_end().ends_with(b"<<") {
            return None;
        }
        lines.push((at, len));
        at += len;
    }
    let end = at;
    let name = |&(s, l): &(usize, usize)| -> Vec<u8> {
        let text = body[s..s + l].trim_ascii_start();
        text.iter()
            .copied()
            .take_while(|b| !b.is_ascii_whitespace() && *b != b'[')
            .collect()
    };
    let mut sorted = lines.clone();
    // Names of one kind share a prefix and differ in a number: by length, then bytes.
    sorted.sort_by_key(|e| {
        let n = name(e);
        (n.len(), n)
    });
    if sorted == lines {
        return Some(end);
    }
    let mut out = Vec::with_capacity(end);
    for &(s, l) in &sorted {
        out.extend_from_slice(&body[s..s + l]);
    }
    body[..end].copy_from_slice(&out);
    Some(end)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A page dictionary as pdf-writer writes it, its graphics states out of order, and a
    /// stream whose data holds the bytes of a resource key (which must stay as they are).
    #[test]
    fn resource_entries_are_sorted_in_place_and_stream_data_is_skipped() {
        let data = b"/ExtGState <<\n  /gs1 1 0 R\n  /gs0 2 0 R\n>>\n";
        let mut pdf = Vec::new();
        pdf.extend_from_slice(b"%PDF-1.7\n\n3 0 obj\n<<\n  /Resources <<\n    /ExtGState <<\n");
        pdf.extend_from_slice(b"      /gs10 9 0 R\n      /gs2 7 0 R\n      /gs0 5 0 R\n    >>\n");
        pdf.extend_from_slice(b"    /Font <<\n      /f0 4 0 R\n    >>\n  >>\n>>\nendobj\n\n");
        pdf.extend_from_slice(
            format!("4 0 obj\n<<\n  /Length {}\n>>\nstream\n", data.len()).as_bytes(),
        );
        pdf.extend_from_slice(data);
        pdf.extend_from_slice(b"\nendstream\nendobj\n");
        let before = pdf.clone();
        canonical_resource_order(&mut pdf);
        assert_eq!(pdf.len(), before.len());
        let text = String::from_utf8(pdf.clone()).unwrap();
        let order: Vec<usize> = ["/gs0 5", "/gs2 7", "/gs10 9"]
            .iter()
            .map(|n| text.find(n).unwrap())
            .collect();
        assert!(order.windows(2).all(|w| w[0] < w[1]), "{text}");
        // The stream's data is untouched.
        let at = text.find("stream\n").unwrap() + "stream\n".len();
        assert_eq!(&pdf[at..at + data.len()], data);
        // Sorting again changes nothing.
        let once = pdf.clone();
        canonical_resource_order(&mut pdf);
        assert_eq!(pdf, once);
    }
}
