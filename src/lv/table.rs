//! The tables of the L/V commands (`lv --sweep`, `climb`, `criteria`) held
//! as values, so the command line writes them as CSV and the Python package
//! hands them over as DataFrames, from one construction.

use crate::number::push_opt;

/// One field of a table row.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number; `None` is undefined (an empty CSV field, NaN in a DataFrame).
    Number(Option<f64>),
    /// A word (a criterion or channel name).
    Text(&'static str),
    /// A yes/no flag, written `1` or `0`.
    Flag(bool),
}

/// A table: column names, rows of [`Cell`]s, and the notes the command
/// prints beside it (standard error on the command line).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Column names, with their units as suffixes (`t_s`, `gamma_c_deg`).
    pub names: Vec<&'static str>,
    /// The rows, each with one cell per name.
    pub rows: Vec<Vec<Cell>>,
    /// What the command says about the result.
    pub notes: Vec<String>,
}

impl Table {
    /// An empty table with these columns.
    pub fn new(names: &[&'static str]) -> Table {
        Table {
            names: names.to_vec(),
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Appends a row of numbers.
    pub fn push_numbers(&mut self, values: &[Option<f64>]) {
        self.rows
            .push(values.iter().map(|&v| Cell::Number(v)).collect());
    }

    /// The CSV text: the header, then one line per row.
    pub fn to_csv(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.rows.len() * self.names.len() * 20 + 200);
        out.extend_from_slice(self.names.join(",").as_bytes());
        out.push(b'\n');
        for row in &self.rows {
            for (i, cell) in row.iter().enumerate() {
                if i > 0 {
                    out.push(b',');
                }
                match cell {
                    Cell::Number(v) => push_opt(&mut out, *v),
                    Cell::Text(t) => out.extend_from_slice(t.as_bytes()),
                    Cell::Flag(f) => out.push(if *f { b'1' } else { b'0' }),
                }
            }
            out.push(b'\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_leaves_undefined_fields_empty_and_writes_flags_as_digits() {
        let mut t = Table::new(&["criterion", "peak", "violation"]);
        t.rows.push(vec![
            Cell::Text("nadal"),
            Cell::Number(Some(0.25)),
            Cell::Flag(true),
        ]);
        t.rows.push(vec![
            Cell::Text("aar"),
            Cell::Number(None),
            Cell::Flag(false),
        ]);
        assert_eq!(
            String::from_utf8(t.to_csv()).unwrap(),
            "criterion,peak,violation\nnadal,0.25,1\naar,,0\n"
        );
    }
}
