//! An in-memory time series of one run, column by column, as `timeseries.csv` holds it.

/// The columns of `timeseries.csv`, in order. This list is a contract (issue 2): names and order
/// are relied on by users and tools.
pub const COLUMNS: [&str; 25] = [
    "t", "x", "y", "phi", "u", "v", "r", "x_d", "y_d", "z_e", "theta_e", "u_e", "r_e", "alpha_u",
    "alpha_r", "tau_u", "tau_r", "D_u", "D_u_hat", "D_r", "D_r_hat", "W_u_norm", "W_r_norm", "E_u",
    "E_r",
];

/// One run's logged signals, stored column-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Scenario name.
    pub scenario: String,
    /// Controller name (`ft-ordcl` or `ft-nn`).
    pub controller: String,
    /// One vector per entry of [`COLUMNS`], all of the same length.
    pub columns: Vec<Vec<f64>>,
}

impl Trace {
    /// An empty trace for the named run.
    pub fn new(scenario: impl Into<String>, controller: impl Into<String>) -> Self {
        Self {
            scenario: scenario.into(),
            controller: controller.into(),
            columns: vec![Vec::new(); COLUMNS.len()],
        }
    }

    /// Appends one row, in the order of [`COLUMNS`].
    pub fn push_row(&mut self, row: &[f64; 25]) {
        for (column, value) in self.columns.iter_mut().zip(row) {
            column.push(*value);
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns[0].len()
    }

    /// Whether the trace has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column called `name`.
    ///
    /// # Panics
    /// If `name` is not one of [`COLUMNS`]: that is a programming error, never user input.
    pub fn col(&self, name: &str) -> &[f64] {
        let index = COLUMNS
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("unknown trace column {name:?}"));
        &self.columns[index]
    }

    /// The column called `name`, or `None` if the trace does not have it: `name` is not one of
    /// [`COLUMNS`], or the trace holds no vector for it, or that vector is empty while the trace
    /// has rows (a signal its controller does not compute).
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        let index = COLUMNS.iter().position(|c| *c == name)?;
        let column = self.columns.get(index)?;
        let rows = self.columns.first().map_or(0, Vec::len);
        (!column.is_empty() || rows == 0).then_some(column.as_slice())
    }
}
