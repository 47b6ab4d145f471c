//! The one serialisation path: a library result struct is serialised with
//! serde exactly as `wbv ... --format json` does (`serde_json`, so a NaN is
//! `null` in both) and the JSON value tree becomes plain Python objects.
//! Time-series keys become numpy arrays; everything else stays dict / list /
//! float / int / str / None, with the CLI's JSON keys.

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde::Serialize;
use serde_json::Value;

/// Keys whose value is a time series (one number per sample or per second):
/// returned as 1-D float64 numpy arrays instead of lists.
pub const SERIES_KEYS: &[&str] = &["running_rms_1s"];

/// Serialise `v` as the CLI's JSON would and convert it to Python.
pub fn to_py<'py, T: Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(v)
        .map_err(|e| PyValueError::new_err(format!("serialising the result: {e}")))?;
    value_to_py(py, &value, false)
}

fn value_to_py<'py>(py: Python<'py>, v: &Value, series: bool) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_u64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            if series && items.iter().all(|x| x.is_number() || x.is_null()) {
                let data: Vec<f64> = items
                    .iter()
                    .map(|x| x.as_f64().unwrap_or(f64::NAN))
                    .collect();
                PyArray1::from_vec(py, data).into_any()
            } else {
                let list = PyList::empty(py);
                for x in items {
                    list.append(value_to_py(py, x, false)?)?;
                }
                list.into_any()
            }
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, x) in map {
                dict.set_item(k, value_to_py(py, x, SERIES_KEYS.contains(&k.as_str()))?)?;
            }
            dict.into_any()
        }
    })
}
