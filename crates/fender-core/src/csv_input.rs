//! Reading numeric CSV tables (QS curves, recordings) with errors that name the row and column.

use crate::error::{parse_finite, InputError, Result};
use crate::limits;
use std::path::Path;

/// A CSV table opened over text: the header and a reader positioned at the first data row.
pub struct CsvTable<'a> {
    /// The header names.
    pub headers: csv::StringRecord,
    /// Reader over the data rows.
    pub reader: csv::Reader<&'a [u8]>,
}

/// Opens CSV text (fields trimmed, `#` comment lines skipped) and reads its header.
pub fn open<'a>(path: &Path, text: &'a str) -> Result<CsvTable<'a>> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| InputError::new(path, format!("cannot read the header: {e}"), ""))?
        .clone();
    Ok(CsvTable { headers, reader })
}

impl CsvTable<'_> {
    /// Index of the column called `name`, if present.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// Index of the required column `name`; `fix` tells the user what the header must hold.
    pub fn require(&self, path: &Path, name: &str, fix: &str) -> Result<usize> {
        self.find(name).ok_or_else(|| {
            InputError::at(path, "header", format!("missing column `{name}`"), fix).into()
        })
    }

    /// Reads every data row's cells at `columns` as finite numbers within each column's
    /// physical range ([`limits::of_channel`]), row by row. A column read whose name appears
    /// twice in the header is refused (which one is meant cannot be known).
    pub fn numeric_rows(mut self, path: &Path, columns: &[(usize, &str)]) -> Result<Vec<Vec<f64>>> {
        for &(_, name) in columns {
            let mut at = self.headers.iter().enumerate().filter(|(_, h)| *h == name);
            if let (Some((i, _)), Some((j, _))) = (at.next(), at.next()) {
                return Err(InputError::at(
                    path,
                    "header",
                    format!(
                        "column `{name}` appears twice (columns {} and {})",
                        i + 1,
                        j + 1
                    ),
                    "keep one column of each name; remove or rename the duplicate",
                )
                .into());
            }
        }
        let mut rows = Vec::new();
        for (index, record) in self.reader.records().enumerate() {
            // The file's own line number (comment lines included), else the data row + header.
            let row = record
                .as_ref()
                .ok()
                .and_then(|r| r.position())
                .map_or(index + 2, |p| p.line() as usize);
            let record = record.map_err(|e| {
                InputError::at(
                    path,
                    format!("row {row}"),
                    format!("malformed CSV: {e}"),
                    "",
                )
            })?;
            let cells = columns
                .iter()
                .map(|&(col, name)| parse_cell(path, row, name, record.get(col).unwrap_or("")))
                .collect::<Result<Vec<f64>>>()?;
            rows.push(cells);
        }
        Ok(rows)
    }
}

/// Parses one numeric CSV cell; empty, non-numeric, non-finite and out-of-range cells are
/// errors.
pub fn parse_cell(path: &Path, row: usize, column: &str, text: &str) -> Result<f64> {
    let at = || format!("row {row}, column {column}");
    let fix = "every cell must hold a finite number in SI units";
    let refuse = |problem: String| InputError::at(path, at(), format!("the cell {problem}"), fix);
    if text.is_empty() {
        return Err(refuse("is empty".into()).into());
    }
    let value = parse_finite(path, text, at, fix)?;
    Ok(limits::of_channel(column).check(value).map_err(refuse)?)
}
