//! The first pass: TOML syntax, known keys and value types; defaults filled in; every problem
//! collected.

use coxswain::environment::PaperCase;
use std::path::Path;

use coxswain::params::Param;
use toml::Table;

use super::model::Scenario;
use super::paths::{self, PathConfig};
use super::problem::Problem;
use super::registry;
use super::table_reader::{self, Reader};
use super::vessel;

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// TOML syntax: the table, or the one problem.
pub fn parse_table(text: &str) -> Result<Table, Vec<Problem>> {
    text.parse::<Table>().map_err(|e| {
        let place = e
            .span()
            .map(|s| {
                let (l, c) = line_col(text, s.start);
                format!(" at line {l}, column {c}")
            })
            .unwrap_or_default();
        let message = e.message().replace('\n', " ");
        vec![Problem {
            key: String::new(),
            value: String::new(),
            rule: format!("invalid TOML{place}: {}", message.trim()),
        }]
    })
}

/// The first pass: TOML syntax, known keys and value types; defaults filled in (a vessel file
/// relative to the working directory).
pub fn parse(text: &str, default_name: &str) -> Result<Scenario, Vec<Problem>> {
    parse_in(text, default_name, Path::new(""))
}

/// [`parse`] of a scenario file in directory `dir` (where its vessel file is).
pub fn parse_in(text: &str, default_name: &str, dir: &Path) -> Result<Scenario, Vec<Problem>> {
    let table = parse_table(text)?;
    match parse_collecting(table, default_name, dir) {
        (s, problems) if problems.is_empty() => Ok(s),
        (_, problems) => Err(problems),
    }
}

/// The first pass over a table, keeping going past key problems: the scenario (keys with
/// problems keep their defaults) and the problems found.
pub(super) fn parse_collecting(
    table: Table,
    default_name: &str,
    dir: &Path,
) -> (Scenario, Vec<Problem>) {
    let mut r = Reader {
        dir: dir.to_path_buf(),
        ..Reader::default()
    };
    let mut s = Scenario {
        name: default_name.into(),
        ..Scenario::default()
    };
    s.apply(&mut r, table);
    (s, r.problems)
}

/// The params of a key list, for the reader.
fn params_of(keys: &'static [registry::Key]) -> Vec<&'static Param<Scenario>> {
    keys.iter().map(|k| &k.param).collect()
}

fn names_of(keys: &'static [registry::Key]) -> impl Iterator<Item = &'static str> {
    keys.iter().map(|k| k.param.key)
}

impl Scenario {
    /// Applies the keys of a scenario table onto `self` (which holds the defaults).
    pub fn apply(&mut self, r: &mut Reader, mut t: Table) {
        let mut top_known: Vec<&str> = names_of(registry::TOP).collect();
        r.apply(&mut t, "", params_of(registry::TOP), self);
        for (section, _, list) in &registry::SECTIONS[1..] {
            top_known.push(section);
            let before = r.problems.len();
            let present = t.contains_key(*section);
            let mut sub = if *section == "vessel" {
                self.vessel_table(r, &mut t)
            } else {
                r.table(&mut t, "", section)
            };
            // A world table configures its model by being there, with or without keys.
            match *section {
                "actuator" if present => {
                    self.actuator.get_or_insert_with(Default::default);
                }
                "sensor" if present => {
                    self.sensor.get_or_insert_with(Default::default);
                }
                "observer" if present => {
                    self.observer.get_or_insert_with(Default::default);
                }
                "wind" if present => {
                    self.wind.get_or_insert_with(Default::default);
                }
                "waves" if present => {
                    self.waves.get_or_insert_with(Default::default);
                }
                "sea" if present => {
                    self.sea_preset.get_or_insert_with(Default::default);
                }
                "route" if present => {
                    self.path.get_or_insert_with(Default::default).route_given = true;
                }
                "guidance" if present => {
                    self.path.get_or_insert_with(Default::default);
                }
                _ => {}
            }
            let mut known: Vec<&str> = names_of(list).collect();
            if *section == "disturbance" {
                known.insert(0, "case");
                self.apply_case(r, &mut sub);
            }
            match *section {
                "wind" => known.insert(0, "gust"),
                "waves" => known.insert(0, "spectrum"),
                "vessel" => known.extend([
                    "wind",
                    "hull",
                    super::sea_rao::TABLE,
                    super::crossflow::TABLE,
                    super::thrusters::THRUSTER_TABLE,
                ]),
                _ => {}
            }
            self.apply_sea_strings(r, section, &mut sub);
            if *section == "vessel" {
                self.apply_vessel_sea(r, &mut sub);
                self.apply_force_rao(r, &mut sub);
                self.apply_crossflow(r, &mut sub);
                self.apply_thrusters(r, &mut sub);
            }
            r.apply(&mut sub, section, params_of(list), self);
            if *section == "vessel" {
                self.controller.inherit(self.plant_inertia());
            }
            r.unknown(sub, section, &known);
            if *section == "vessel"
                && let Some(file) = &self.vessel.file
            {
                for p in &mut r.problems[before..] {
                    p.rule = format!("{} (in the vessel file {file})", p.rule);
                }
            }
        }
        top_known.extend([
            "reference",
            "controller",
            super::thrusters::ALLOCATION_TABLE,
        ]);
        if t.contains_key(super::thrusters::ALLOCATION_TABLE) {
            let sub = r.table(&mut t, "", super::thrusters::ALLOCATION_TABLE);
            self.apply_allocation(r, sub);
        }
        let sub = r.table(&mut t, "", "reference");
        self.apply_reference(r, sub);
        let sub = r.table(&mut t, "", "controller");
        self.apply_controller(r, sub, "controller");
        r.unknown(t, "", &top_known);
    }

    /// The `[vessel]` table, or the table of the vessel file `vessel = "FILE"` names (its
    /// problems then name the file).
    fn vessel_table(&mut self, r: &mut Reader, t: &mut Table) -> Table {
        let Some(toml::Value::String(name)) = t.get("vessel").cloned() else {
            return r.table(t, "", "vessel");
        };
        t.remove("vessel");
        let file = vessel::read_file(&r.dir, &name).and_then(|(shown, text)| {
            let table = parse_table(&text).map_err(|p| Problem {
                key: "vessel".into(),
                value: format!("{name:?}"),
                rule: p
                    .first()
                    .map_or(String::new(), |p| format!("{shown}: {}", p.rule)),
            })?;
            Ok((shown, table))
        });
        match file {
            Ok((shown, table)) => {
                self.vessel.file = Some(shown);
                table
            }
            Err(p) => {
                r.problems.push(p);
                Table::new()
            }
        }
    }

    fn apply_case(&mut self, r: &mut Reader, t: &mut Table) {
        if let Some(case) = t.remove("case") {
            match case.as_integer().and_then(PaperCase::from_number) {
                Some(c) => self.disturbance.case = c,
                None => r.problem(
                    "disturbance.case".into(),
                    table_reader::shown(&case),
                    "must be 0 (none), 1 or 2 (SPEC §2)",
                ),
            }
        }
    }

    fn apply_reference(&mut self, r: &mut Reader, mut t: Table) {
        const P: &str = "reference";
        if let Some(name) = r.string(&mut t, P, "kind") {
            match paths::kind(&name) {
                Some(k) if k.name != self.reference.kind().name => {
                    self.reference = PathConfig::new(k)
                }
                Some(_) => {}
                None => r.problem(
                    "reference.kind".into(),
                    format!("{name:?}"),
                    paths::kind_rule(),
                ),
            }
        }
        self.reference.params_mut().apply(r, &mut t, P);
        let mut known = vec!["kind"];
        known.extend(self.reference.params().names());
        r.unknown(t, P, &known);
    }

    /// Applies a `[controller]` table (of the file, a sweep variant or a controller file):
    /// `scheme`, the family's keys, `z0`; unknown keys are problems under `prefix`.
    pub fn apply_controller(&mut self, r: &mut Reader, mut t: Table, prefix: &str) {
        let inertia = self.plant_inertia();
        self.controller.apply_layer(r, &mut t, prefix, inertia);
        r.apply(&mut t, prefix, params_of(registry::CONTROLLER), self);
        let mut known = vec!["scheme"];
        known.extend(names_of(registry::CONTROLLER));
        known.extend(self.controller.params().names());
        r.unknown(t, prefix, &known);
    }
}
