//! Parameter sets behind trait objects, so that a scenario can hold any registered
//! controller's or path's parameters: [`Typed`] wraps a struct with its key definitions.

use std::any::Any;
use std::fmt::Debug;

use coxswain::params::{Field, Parameters, show_number};
use toml::Table;

use super::table_reader::{Reader, top_level_names};

/// One key of a parameter set, for documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyDoc {
    /// The key (dotted for a sub-table).
    pub key: &'static str,
    /// Its type (`number`, `boolean`, …).
    pub type_name: String,
    /// The unit.
    pub unit: &'static str,
    /// The default, as a TOML file would write it.
    pub default: String,
    /// The range rule's text (empty when none).
    pub rule: String,
    /// What it is.
    pub doc: &'static str,
}

/// What every erased parameter set offers: keys read from TOML, numbers by key, docs.
pub trait DynKeys: Send + Sync + Debug {
    /// Applies the known keys of `t` (removing them) and returns those set.
    fn apply(&mut self, r: &mut Reader, t: &mut Table, prefix: &str) -> Vec<&'static str>;
    /// The table-level key names (for "expected one of" lists).
    fn names(&self) -> Vec<&'static str>;
    /// The number `key`, if it is a number key.
    fn number(&self, key: &str) -> Option<f64>;
    /// Sets the number `key`; false when it is not a number key.
    fn set_number(&mut self, key: &str, value: f64) -> bool;
    /// The flag `key`, if it is a boolean key.
    fn flag(&self, key: &str) -> Option<bool>;
    /// Every key, with the defaults of this set's type.
    fn docs(&self) -> Vec<KeyDoc>;
    /// The set as `Any`, to tell types apart and downcast.
    fn as_any(&self) -> &dyn Any;
    /// The value of every key, as `key = value` TOML lines (for reports).
    fn to_toml(&self) -> String;
}

/// A parameter struct with its key definitions, behind [`DynKeys`].
#[derive(Debug, Clone, PartialEq)]
pub struct Typed<P>(pub P);

impl<P: Parameters + Default + Debug + Send + Sync> DynKeys for Typed<P> {
    fn apply(&mut self, r: &mut Reader, t: &mut Table, prefix: &str) -> Vec<&'static str> {
        r.apply(t, prefix, P::params().collect::<Vec<_>>(), &mut self.0)
    }

    fn names(&self) -> Vec<&'static str> {
        top_level_names(P::params())
    }

    fn number(&self, key: &str) -> Option<f64> {
        match &P::param(key)?.field {
            Field::Number { get, .. } => Some(get(&self.0)),
            _ => None,
        }
    }

    fn set_number(&mut self, key: &str, value: f64) -> bool {
        match P::param(key).map(|p| &p.field) {
            Some(Field::Number { set, .. }) => {
                set(&mut self.0, value);
                true
            }
            _ => false,
        }
    }

    fn flag(&self, key: &str) -> Option<bool> {
        match &P::param(key)?.field {
            Field::Flag { get, .. } => Some(get(&self.0)),
            _ => None,
        }
    }

    fn docs(&self) -> Vec<KeyDoc> {
        let defaults = P::default();
        P::params()
            .map(|p| KeyDoc {
                key: p.key,
                type_name: p.field.type_name(),
                unit: p.unit,
                default: p.field.show(&defaults),
                rule: p.rule.text(),
                doc: p.doc,
            })
            .collect()
    }

    fn as_any(&self) -> &dyn Any {
        &self.0
    }

    fn to_toml(&self) -> String {
        P::params()
            .map(|p| format!("{} = {}\n", p.key, p.field.show(&self.0)))
            .collect()
    }
}

/// A number as a scenario problem shows it.
pub fn shown_number(v: f64) -> String {
    show_number(v)
}
