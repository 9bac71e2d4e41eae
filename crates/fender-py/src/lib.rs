//! The extension module `fender._fender` of the Python package `fender`: the command line run in
//! process ([`fender::run_in_memory`]), with the GIL released while it runs, a case given as a
//! Python dict written as case-file TOML, and the numeric CSV outputs read into columns of
//! native float64 bytes, which `numpy.frombuffer` takes as they are. The package's public
//! functions (`fender.simulate`, ...) are Python, in `python/fender/`.

use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyList, PyString, PyTuple};
use std::path::{Path, PathBuf};

pyo3::create_exception!(
    fender,
    FenderError,
    PyException,
    "A fender command refused its input or failed. The message is the one line the command \
     line prints after `fender: error: `: what is wrong, where (file, row, key) and how to fix it."
);

/// Runs the fender command line `args` (without the program name) in process and returns the
/// outputs it was asked to write below `<memory>/`, by path. `served` are files read from
/// memory, each a path and its text (a case given as a dict). Outputs elsewhere are written as
/// the command writes them. The GIL is released while the command runs.
#[pyfunction]
#[pyo3(signature = (args, served = Vec::new()))]
fn run<'py>(
    py: Python<'py>,
    args: Vec<String>,
    served: Vec<(PathBuf, String)>,
) -> PyResult<Bound<'py, PyDict>> {
    let command_line = std::iter::once("fender".to_string()).chain(args);
    let outcome = py.detach(move || fender::run_in_memory(command_line, served));
    let files = outcome.map_err(|failure| FenderError::new_err(failure.message()))?;
    let result = PyDict::new(py);
    for (path, bytes) in files {
        result.set_item(path.to_string_lossy(), PyBytes::new(py, &bytes))?;
    }
    Ok(result)
}

/// The text of a case file holding `case` (a dict with the case file's tables and keys), or
/// `FenderError` naming the first key whose value a case file cannot hold. `path` is where the
/// case will be served, for the message.
#[pyfunction]
fn case_toml(case: &Bound<'_, PyDict>, path: PathBuf) -> PyResult<String> {
    let table = toml_table(case, "", &path)?;
    toml::to_string(&table).map_err(|e| refused(&path, "the case", &e.to_string(), ""))
}

/// The dict `dict` as a TOML table; `prefix` is its dotted key (empty at the top).
fn toml_table(dict: &Bound<'_, PyDict>, prefix: &str, path: &Path) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (key, value) in dict.iter() {
        let Ok(key) = key.extract::<String>() else {
            let shown = key.repr().map_or_else(|_| "?".into(), |r| r.to_string());
            let at = if prefix.is_empty() {
                "the case"
            } else {
                prefix
            };
            return Err(refused(
                path,
                at,
                &format!("the key {shown} is not a string"),
                "give the case file's key names",
            ));
        };
        let dotted = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        table.insert(key, toml_value(&value, &dotted, path)?);
    }
    Ok(table)
}

/// One value of a case dict as TOML: bool, int, float, str (or a path), list, tuple or dict.
fn toml_value(value: &Bound<'_, PyAny>, key: &str, path: &Path) -> PyResult<toml::Value> {
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if let Ok(f) = value.cast::<PyFloat>() {
        return Ok(toml::Value::Float(f.value()));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_str()?.to_string()));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        return Ok(toml::Value::Table(toml_table(d, key, path)?));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items = value
            .try_iter()?
            .enumerate()
            .map(|(i, item)| toml_value(&item?, &format!("{key}[{i}]"), path))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    // Integers (also numpy's, through `__index__`), other reals, then path-like objects.
    if let Ok(i) = value.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(f) = value.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    let os = value.py().import("os")?;
    if let Ok(text) = os.call_method1("fspath", (value,)) {
        return Ok(toml::Value::String(text.extract::<String>()?));
    }
    let kind = value.get_type().name()?.to_string();
    Err(refused(
        path,
        key,
        &format!("a {kind} cannot be written in a case file"),
        "give a number, a string, a bool, a list or a dict, or leave the key out",
    ))
}

/// `FenderError` with the command line's located message (what, where, how to fix) for the
/// case served at `path`.
fn refused(path: &Path, key: &str, problem: &str, fix: &str) -> PyErr {
    FenderError::new_err(fender_core::InputError::at(path, key, problem, fix).to_string())
}

/// A CSV's comment lines and its columns, each a name and native float64 bytes.
type CsvColumns<'py> = (Vec<String>, Vec<(String, Bound<'py, PyBytes>)>);

/// The columns of a numeric CSV output of a command (a trace, a curve): its `#` comment lines
/// (without `# `) and, in the header's order, each column's name with its values as native
/// float64 bytes.
#[pyfunction]
fn csv_columns<'py>(py: Python<'py>, text: &[u8], name: PathBuf) -> PyResult<CsvColumns<'py>> {
    let bad = |what: String| FenderError::new_err(format!("{}: {what}", name.display()));
    let text = std::str::from_utf8(text).map_err(|e| bad(e.to_string()))?;
    let comments: Vec<String> = text
        .lines()
        .filter_map(|l| l.strip_prefix('#'))
        .map(|l| l.strip_prefix(' ').unwrap_or(l).to_string())
        .collect();
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| bad(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut columns: Vec<Vec<u8>> = vec![Vec::new(); header.len()];
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad(e.to_string()))?;
        for (column, cell) in columns.iter_mut().zip(record.iter()) {
            let value = cell
                .parse::<f64>()
                .map_err(|_| bad(format!("row {}: `{cell}` is not a number", row + 2)))?;
            column.extend_from_slice(&value.to_ne_bytes());
        }
    }
    let columns = header
        .into_iter()
        .zip(columns)
        .map(|(name, bytes)| (name, PyBytes::new(py, &bytes)))
        .collect();
    Ok((comments, columns))
}

/// The extension module: `run`, `case_toml`, `csv_columns`, `FenderError`, and the version of
/// the fender it runs.
#[pymodule]
fn _fender(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(case_toml, m)?)?;
    m.add_function(wrap_pyfunction!(csv_columns, m)?)?;
    m.add("FenderError", m.py().get_type::<FenderError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
