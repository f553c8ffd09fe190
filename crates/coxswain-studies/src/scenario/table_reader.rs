//! Reading TOML tables into parameter structs through their key definitions
//! ([`coxswain::params::Param`]), collecting every problem instead of stopping at the first.

use coxswain::params::{Field, Param};
use toml::{Table, Value};

use super::problem::Problem;

/// A value as shown in a problem line: TOML syntax, cut after about 60 characters.
pub fn shown(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 60 {
        format!(
            "{}…",
            &s[..s.char_indices().nth(57).map_or(s.len(), |(i, _)| i)]
        )
    } else {
        s
    }
}

/// `prefix.key`, or `key` at the top level.
pub fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// Takes typed values out of TOML tables, collecting problems.
#[derive(Debug, Default)]
pub struct Reader {
    /// The problems found so far.
    pub problems: Vec<Problem>,
    /// The directory of the file being read (files it names are relative to it).
    pub dir: std::path::PathBuf,
}

impl Reader {
    /// Records a problem.
    pub fn problem(&mut self, key: String, value: String, rule: impl Into<String>) {
        self.problems.push(Problem {
            key,
            value,
            rule: rule.into(),
        });
    }

    /// Takes the string `key` out of `t`.
    pub fn string(&mut self, t: &mut Table, prefix: &str, key: &str) -> Option<String> {
        match t.remove(key)? {
            Value::String(s) => Some(s),
            other => {
                self.problem(join(prefix, key), shown(&other), "must be a string");
                None
            }
        }
    }

    /// Takes the integer `key` out of `t`.
    pub fn integer(&mut self, t: &mut Table, prefix: &str, key: &str) -> Option<i64> {
        match t.remove(key)? {
            Value::Integer(i) => Some(i),
            other => {
                self.problem(join(prefix, key), shown(&other), "must be an integer");
                None
            }
        }
    }

    /// Takes the number `key` out of `t` (integers are accepted).
    pub fn number(&mut self, t: &mut Table, prefix: &str, key: &str) -> Option<f64> {
        match t.remove(key)? {
            Value::Float(f) => Some(f),
            Value::Integer(i) => Some(i as f64),
            other => {
                self.problem(join(prefix, key), shown(&other), "must be a number");
                None
            }
        }
    }

    /// Takes the array of numbers `key` out of `t`.
    pub fn numbers(&mut self, t: &mut Table, prefix: &str, key: &str) -> Option<Vec<f64>> {
        let v = t.remove(key)?;
        let numbers: Option<Vec<f64>> = match &v {
            Value::Array(items) => items
                .iter()
                .map(|item| match item {
                    Value::Float(f) => Some(*f),
                    Value::Integer(i) => Some(*i as f64),
                    _ => None,
                })
                .collect(),
            _ => None,
        };
        if numbers.is_none() {
            self.problem(join(prefix, key), shown(&v), "must be an array of numbers");
        }
        numbers
    }

    /// Takes the sub-table `key` out of `t` (an empty table when absent).
    pub fn table(&mut self, t: &mut Table, prefix: &str, key: &str) -> Table {
        match t.remove(key) {
            None => Table::new(),
            Some(Value::Table(sub)) => sub,
            Some(other) => {
                self.problem(join(prefix, key), shown(&other), "must be a table");
                Table::new()
            }
        }
    }

    /// Reports every key left in `t` as unknown.
    pub fn unknown(&mut self, t: Table, prefix: &str, known: &[&str]) {
        for (key, value) in t {
            self.problem(
                join(prefix, &key),
                shown(&value),
                format!("unknown key (expected one of: {})", known.join(", ")),
            );
        }
    }

    /// Sets `param` of `target` from `value`, or records why not. Returns whether it was set.
    pub fn set<P>(&mut self, target: &mut P, param: &Param<P>, value: Value, path: &str) -> bool {
        let bad = |r: &mut Self, rule: &str| {
            r.problem(path.to_string(), shown(&value), rule);
            false
        };
        match (&param.field, &value) {
            (Field::Number { set, .. }, Value::Float(f)) => set(target, *f),
            (Field::Number { set, .. }, Value::Integer(i)) => set(target, *i as f64),
            (Field::Number { .. }, _) => return bad(self, "must be a number"),
            (Field::Integer { set, .. }, Value::Integer(i)) => set(target, *i),
            (Field::Integer { .. }, _) => return bad(self, "must be an integer"),
            (Field::Flag { set, .. }, Value::Boolean(b)) => set(target, *b),
            (Field::Flag { .. }, _) => return bad(self, "must be true or false"),
            (Field::Text { set, .. }, Value::String(s)) => set(target, s.clone()),
            (Field::Text { .. }, _) => return bad(self, "must be a string"),
            (Field::Numbers { len, set, .. }, Value::Array(items)) => {
                let numbers: Option<Vec<f64>> = items
                    .iter()
                    .map(|item| match item {
                        Value::Float(f) => Some(*f),
                        Value::Integer(i) => Some(*i as f64),
                        _ => None,
                    })
                    .collect();
                let Some(numbers) = numbers else {
                    return bad(self, "must be an array of numbers");
                };
                if let Some(n) = len
                    && numbers.len() != *n
                {
                    self.problem(
                        path.to_string(),
                        format!("{numbers:?}"),
                        format!("must have exactly {n} numbers"),
                    );
                    return false;
                }
                set(target, numbers)
            }
            (Field::Numbers { .. }, _) => return bad(self, "must be an array of numbers"),
            (Field::Rows { width, set, .. }, Value::Array(items)) => {
                let Some(rows) = rows_of_numbers(items, Some(*width)) else {
                    return bad(
                        self,
                        &format!("must be an array of rows of {width} numbers each, [[…], …]"),
                    );
                };
                set(target, rows)
            }
            (Field::Grid { set, .. }, Value::Array(items)) => {
                let Some(rows) = rows_of_numbers(items, None) else {
                    return bad(self, "must be an array of rows of numbers, [[…], …]");
                };
                set(target, rows)
            }
            (Field::Grid { .. }, _) => {
                return bad(self, "must be an array of rows of numbers, [[…], …]");
            }
            (Field::Rows { width, .. }, _) => {
                return bad(
                    self,
                    &format!("must be an array of rows of {width} numbers each, [[…], …]"),
                );
            }
        }
        true
    }

    /// Applies the keys of `params` found in `t` (dotted keys such as `rbf.width` from the
    /// sub-table `rbf`) to `target`, and returns the keys set. Keys of `t` that are not in
    /// `params` are left in `t` (and in its sub-tables' place, the rest of those sub-tables)
    /// for the caller to report; an unknown key of a sub-table is reported here.
    pub fn apply<'p, P: 'static>(
        &mut self,
        t: &mut Table,
        prefix: &str,
        params: impl IntoIterator<Item = &'p Param<P>> + Clone,
        target: &mut P,
    ) -> Vec<&'static str> {
        let mut set = Vec::new();
        let mut subtables: Vec<&'static str> = Vec::new();
        for param in params.clone() {
            match param.key.split_once('.') {
                None => {
                    if let Some(v) = t.remove(param.key)
                        && self.set(target, param, v, &join(prefix, param.key))
                    {
                        set.push(param.key);
                    }
                }
                Some((table, _)) => {
                    if !subtables.contains(&table) {
                        subtables.push(table);
                    }
                }
            }
        }
        for table in subtables {
            if !t.contains_key(table) {
                continue;
            }
            let sub_prefix = join(prefix, table);
            let mut sub = self.table(t, prefix, table);
            let mut known = Vec::new();
            for param in params.clone() {
                let Some((tab, key)) = param.key.split_once('.') else {
                    continue;
                };
                if tab != table {
                    continue;
                }
                known.push(key);
                if let Some(v) = sub.remove(key)
                    && self.set(target, param, v, &join(&sub_prefix, key))
                {
                    set.push(param.key);
                }
            }
            self.unknown(sub, &sub_prefix, &known);
        }
        set
    }
}

/// The table-level names of a parameter list (the first segment of dotted keys, once), for
/// "expected one of" lists.
pub fn top_level_names<'p, P: 'static>(
    params: impl IntoIterator<Item = &'p Param<P>>,
) -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for p in params {
        let name = p.key.split_once('.').map_or(p.key, |(t, _)| t);
        if !out.contains(&name) {
            out.push(name);
        }
    }
    out
}

/// `items` as rows of numbers (integers accepted), each of `width` numbers when given; `None`
/// if an item is not such a row.
fn rows_of_numbers(items: &[Value], width: Option<usize>) -> Option<Vec<Vec<f64>>> {
    items
        .iter()
        .map(|row| match row {
            Value::Array(row) if width.is_none_or(|w| row.len() == w) => row
                .iter()
                .map(|item| match item {
                    Value::Float(f) => Some(*f),
                    Value::Integer(i) => Some(*i as f64),
                    _ => None,
                })
                .collect(),
            _ => None,
        })
        .collect()
}
