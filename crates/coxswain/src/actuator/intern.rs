//! Names made at run time that live as long as the program: a thruster's name and the
//! columns and metrics named after it (`n_left`, `time_saturated_left`). Each distinct name
//! is stored once, however many runs use it, so a sweep's memory does not grow with its runs.

use std::collections::BTreeSet;
use std::sync::Mutex;

static NAMES: Mutex<BTreeSet<&'static str>> = Mutex::new(BTreeSet::new());

/// `name` as a `&'static str`, stored on its first use and shared afterwards.
pub fn intern(name: &str) -> &'static str {
    // A poisoned lock still holds a valid set (insertion does not panic half-way).
    let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(known) = names.get(name) {
        return known;
    }
    let stored: &'static str = Box::leak(name.to_owned().into_boxed_str());
    names.insert(stored);
    stored
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_is_stored_once() {
        let a = intern("n_c_port");
        let b = intern(&String::from("n_c_port"));
        assert_eq!(a, "n_c_port");
        assert!(std::ptr::eq(a, b));
    }
}
