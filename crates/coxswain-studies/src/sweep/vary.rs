//! What a sweep can vary: every number key of the scenario registry, by its short `[vary]`
//! name where it has one (`disturbance_scale`, `m11`, `initial.x`, …, the names of the first
//! release) and by its dotted key otherwise (`reference.radius`, `controller.k_z1`, …), and
//! each number of the vessel's thrusters as `vessel.thruster.NAME.KEY` (`n_max`, `k_pos`, …).
//!
//! Values are drawn in a fixed order whatever the file's order: the short-named keys in
//! registry order (disturbance, vessel, initial state), then the others in registry order.

use coxswain::params::Field;

use crate::scenario::Scenario;
use crate::scenario::registry::{self, How, Key};
use crate::scenario::thrusters::{THRUSTER_NUMBERS, THRUSTER_TABLE, thruster_number};

/// Where a varied value goes.
#[derive(Debug, Clone, Copy)]
enum Target {
    /// A core scenario key.
    Core(&'static Key),
    /// A number key of the controller family (`controller.<key>`): variants whose family
    /// lacks it are left alone.
    Controller(&'static str),
    /// A number key of the path (`reference.<key>`).
    Reference(&'static str),
    /// A number key of the vessel's thruster with this index (`vessel.thruster.NAME.<key>`,
    /// BOATS §2; the vessel file's `[[thruster]]`).
    Thruster(usize, &'static str),
}

/// One quantity a sweep varies.
#[derive(Debug, Clone)]
pub struct VaryKey {
    name: String,
    target: Target,
    how: How,
    rank: usize,
}

impl PartialEq for VaryKey {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

impl VaryKey {
    /// Every key `base` offers, in drawing order.
    pub fn all(base: &Scenario) -> Vec<Self> {
        let mut out: Vec<Self> = Vec::new();
        let mut push = |name: String, target, how| {
            let rank = out.len();
            out.push(Self {
                name,
                target,
                how,
                rank,
            });
        };
        for key in registry::vary_order() {
            if let Some((name, how)) = key.vary {
                push(name.to_string(), Target::Core(key), how);
            }
        }
        for (section, key) in registry::all() {
            if key.vary.is_none() && matches!(key.param.field, Field::Number { .. }) {
                push(
                    registry::dotted(section, key),
                    Target::Core(key),
                    How::Replace,
                );
            }
        }
        let reference = base.reference.params();
        for name in reference.names() {
            if reference.number(name).is_some() {
                push(
                    format!("reference.{name}"),
                    Target::Reference(name),
                    How::Replace,
                );
            }
        }
        let controller = base.controller.params();
        for d in controller.docs() {
            if controller.number(d.key).is_some() {
                push(
                    format!("controller.{}", d.key),
                    Target::Controller(d.key),
                    How::Replace,
                );
            }
        }
        for (i, t) in base.thrusters.iter().enumerate() {
            for key in THRUSTER_NUMBERS {
                push(
                    format!("vessel.{THRUSTER_TABLE}.{}.{key}", t.name),
                    Target::Thruster(i, key),
                    How::Replace,
                );
            }
        }
        out
    }

    /// The key called `name` in `base`.
    pub fn from_name(name: &str, base: &Scenario) -> Option<Self> {
        Self::all(base).into_iter().find(|k| k.name == name)
    }

    /// The name in `[vary]` and in the `runs.csv` header.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Whether it is a key of the controller family's own parameters (`controller.<key>`;
    /// not the core `controller.z0`, the tracking task's).
    pub fn is_controller_param(&self) -> bool {
        matches!(self.target, Target::Controller(_))
    }

    /// The scenario table of a core key (`""` for the top level, `"actuator"`, …; `"vessel"`
    /// for a thruster's key, which its file gives; `None` for a controller or path key).
    pub fn section(&self) -> Option<&'static str> {
        let key = match self.target {
            Target::Core(key) => key,
            Target::Thruster(..) => return Some("vessel"),
            _ => return None,
        };
        // By content: a table of keys may be a `const`, so the same key can sit at two
        // addresses.
        let same = |k: &Key| {
            k.param.key == key.param.key
                && k.param.doc == key.param.doc
                && k.vary.map(|v| v.0) == key.vary.map(|v| v.0)
        };
        registry::all()
            .find(|(_, k)| same(k))
            .map(|(section, _)| section)
    }

    /// Whether a value replaces the scenario's (not a scale or shift of it).
    pub fn replaces(&self) -> bool {
        matches!(self.how, How::Replace)
    }

    /// The position in drawing order.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// The base value the `relative_*` distributions multiply: 1 for a scale, 0 for a shift,
    /// the scenario's value otherwise.
    pub fn base_value(&self, s: &Scenario) -> f64 {
        match self.how {
            How::Scale => 1.0,
            How::Shift => 0.0,
            How::Replace => self.value(s).unwrap_or(f64::NAN),
        }
    }

    fn value(&self, s: &Scenario) -> Option<f64> {
        match self.target {
            Target::Core(key) => match key.param.field {
                Field::Number { get, .. } => Some(get(s)),
                _ => None,
            },
            Target::Controller(k) => s.controller.params().number(k),
            Target::Reference(k) => s.reference.params().number(k),
            Target::Thruster(i, k) => {
                let mut spec = *s.thrusters.get(i)?;
                thruster_number(&mut spec, k).map(|v| *v)
            }
        }
    }

    /// Applies the drawn `value` to `s`: replaced, multiplied (a scale) or added (a shift).
    /// Plant parameters change the plant only: the controller keeps its nominal inertia.
    pub fn apply(&self, s: &mut Scenario, value: f64) {
        let Some(current) = self.value(s) else {
            return;
        };
        let new = match self.how {
            How::Replace => value,
            How::Scale => current * value,
            How::Shift => current + value,
        };
        match self.target {
            Target::Core(key) => {
                if let Field::Number { set, .. } = key.param.field {
                    set(s, new);
                }
            }
            Target::Controller(k) => {
                s.controller.set_number(k, new);
            }
            Target::Reference(k) => {
                s.reference.params_mut().set_number(k, new);
            }
            Target::Thruster(i, k) => {
                if let Some(v) = s.thrusters.get_mut(i).and_then(|t| thruster_number(t, k)) {
                    *v = new;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Otter's thrusters (vessels/otter.toml) offer their numbers by name: a value drawn
    /// for `vessel.thruster.left.n_max` replaces that thruster's limit and no other, and the
    /// key belongs to the plant (the vessel), not the task.
    #[test]
    fn thruster_keys_vary_their_thruster() {
        let file = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/otter-alos.toml"
        );
        let text = std::fs::read_to_string(file).unwrap();
        let dir = std::path::Path::new(file).parent().unwrap();
        let mut s = crate::scenario::parse_in(&text, "otter-alos", dir).unwrap();
        let right = s.thrusters[1];
        let key = VaryKey::from_name("vessel.thruster.left.n_max", &s).unwrap();
        assert_eq!(key.base_value(&s), s.thrusters[0].n_max);
        assert_eq!(key.section(), Some("vessel"));
        key.apply(&mut s, 50.0);
        assert_eq!(s.thrusters[0].n_max, 50.0);
        assert_eq!(s.thrusters[1], right);
        for k in THRUSTER_NUMBERS {
            assert!(VaryKey::from_name(&format!("vessel.thruster.right.{k}"), &s).is_some());
        }
        assert!(VaryKey::from_name("vessel.thruster.middle.n_max", &s).is_none());
    }
}
