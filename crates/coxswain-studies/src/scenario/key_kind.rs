//! The type of a core scenario key ([`Key`]) and how a sweep's draw changes it ([`How`]): the
//! entries of the registry in [`registry`](super::registry) and of the world tables' own files.

use coxswain::params::Param;

use super::model::Scenario;

/// How a sweep's drawn value changes a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum How {
    /// The drawn value replaces the key's value; `relative_*` distributions multiply the
    /// base scenario's value.
    Replace,
    /// The drawn value multiplies the key's value (a scale; relative base 1).
    Scale,
    /// The drawn value is added to the key's value (a shift; relative base 0).
    Shift,
}

/// A core scenario key: its definition (the key relative to its table) and, if a sweep may
/// vary it under a short name, that name and how the draw applies.
pub struct Key {
    /// The definition (its key is the full dotted key).
    pub param: Param<Scenario>,
    /// The sweep's `[vary]` name and rule, for the keys a sweep offers by a short name.
    pub vary: Option<(&'static str, How)>,
}

impl std::fmt::Debug for Key {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Key")
            .field("key", &self.param.key)
            .field("vary", &self.vary)
            .finish()
    }
}

/// A number key of an optional world table (`[actuator]`, `[sensor]`): reading it with the
/// table absent gives the table's default, and setting it creates the table from its default,
/// so the table's presence is what configures its model. `table_key!(table: Type, "key",
/// "unit", rule, "doc", field.path)`.
macro_rules! table_key {
    ($table:ident: $ty:ty, $key:literal, $unit:literal, $rule:expr, $doc:literal, $($place:tt)+) => {
        $crate::scenario::key_kind::Key {
            param: ::coxswain::params::Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: $rule,
                field: ::coxswain::params::Field::Number {
                    get: |s: &$crate::scenario::model::Scenario| {
                        s.$table.unwrap_or_default().$($place)+
                    },
                    set: |s: &mut $crate::scenario::model::Scenario, v| {
                        s.$table.get_or_insert_with(<$ty>::default).$($place)+ = v
                    },
                },
            },
            vary: None,
        }
    };
}
pub(crate) use table_key;
