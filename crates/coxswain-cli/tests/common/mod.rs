//! Helpers shared by the integration tests.

#![allow(dead_code)]

use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

/// A GitHub-flavoured Markdown table as a renderer sees it: the header cells and each body
/// row's cells, as text (code spans without their backticks, `\|` as `|`).
#[derive(Debug, Clone, PartialEq)]
pub struct MdTable {
    /// The header row.
    pub header: Vec<String>,
    /// The body rows.
    pub rows: Vec<Vec<String>>,
}

/// Every table of `md`, parsed by pulldown-cmark with GFM tables enabled.
pub fn md_tables(md: &str) -> Vec<MdTable> {
    let mut tables = Vec::new();
    let mut current: Option<MdTable> = None;
    let mut row: Vec<String> = Vec::new();
    let mut cell: Option<String> = None;
    for event in Parser::new_ext(md, Options::ENABLE_TABLES) {
        match event {
            Event::Start(Tag::Table(_)) => {
                current = Some(MdTable {
                    header: Vec::new(),
                    rows: Vec::new(),
                })
            }
            Event::End(TagEnd::Table) => tables.extend(current.take()),
            Event::Start(Tag::TableHead | Tag::TableRow) => row.clear(),
            Event::End(TagEnd::TableHead) => {
                current.as_mut().unwrap().header = std::mem::take(&mut row)
            }
            Event::End(TagEnd::TableRow) => current
                .as_mut()
                .unwrap()
                .rows
                .push(std::mem::take(&mut row)),
            Event::Start(Tag::TableCell) => cell = Some(String::new()),
            Event::End(TagEnd::TableCell) => row.extend(cell.take()),
            Event::Text(t) | Event::Code(t) => {
                if let Some(c) = &mut cell {
                    c.push_str(&t);
                }
            }
            _ => {}
        }
    }
    tables
}

/// The cells of a raw table line, split at the pipes that are not escaped (what a reader of
/// the file sees; GFM drops a row's excess cells, so the parsed table alone would hide them).
pub fn raw_cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|');
    let inner = inner.strip_suffix('|').unwrap_or(inner);
    let mut cells = vec![String::new()];
    let mut escaped = false;
    for c in inner.chars() {
        match c {
            '|' if !escaped => cells.push(String::new()),
            _ => cells.last_mut().unwrap().push(c),
        }
        escaped = c == '\\' && !escaped;
    }
    cells.into_iter().map(|c| c.trim().to_owned()).collect()
}

/// Checks that every table line of `md` has `columns` cells, and returns its tables.
pub fn checked_md_tables(md: &str, columns: usize) -> Vec<MdTable> {
    for line in md.lines().filter(|l| l.starts_with('|')) {
        assert_eq!(raw_cells(line).len(), columns, "{line}");
    }
    let tables = md_tables(md);
    for t in &tables {
        assert_eq!(t.header.len(), columns, "{:?}", t.header);
        for r in &t.rows {
            assert_eq!(r.len(), columns, "{r:?}");
        }
    }
    tables
}
