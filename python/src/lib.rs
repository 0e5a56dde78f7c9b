//! `sealdrag._core`: the few library calls the Python package needs. A sweep point runs in
//! the Rust closed loop (`sealdrag::assess::point::run_point`); Python only distributes the
//! points (dask) and collects the rows.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use sealdrag::assess::point::{PointOptions, param_names as all_names, run_point_with, setup_with};
use sealdrag::assess::{AssessError, Backend, JsonRow, builtin_conditions, conditions_from_json};
use sealdrag::cosim::fmu::FmuLoader;
use std::sync::Mutex;

/// The loaders of this process, each holding the FMUs it loaded (`backend="fmu"`): a point
/// takes one (or a new one) and puts it back, so a worker loads the FMUs once, not per point,
/// and threads that run points at once do not wait for each other. Python's `atexit` empties
/// it ([`release_fmus`]), which unloads the FMUs and removes their unzipped copies.
static LOADERS: Mutex<Vec<FmuLoader>> = Mutex::new(Vec::new());
/// Loads done by loaders that were released.
static RELEASED_LOADS: Mutex<usize> = Mutex::new(0);

fn take_loader() -> FmuLoader {
    LOADERS.lock().map_or_else(
        |_| FmuLoader::default(),
        |mut v| v.pop().unwrap_or_default(),
    )
}

fn put_loader(l: FmuLoader) {
    if let Ok(mut v) = LOADERS.lock() {
        v.push(l);
    }
}

/// How many times this process unzipped and loaded the FMU pair for `run_point`.
#[pyfunction]
fn fmu_loads() -> usize {
    let held: usize = LOADERS
        .lock()
        .map_or(0, |v| v.iter().map(FmuLoader::loads).sum());
    held + RELEASED_LOADS.lock().map_or(0, |n| *n)
}

/// Unload the FMUs `run_point` holds and remove their unzipped copies (registered with
/// `atexit` by the package; safe to call at any time: the next FMU point loads again).
#[pyfunction]
fn release_fmus() {
    let loaders = LOADERS
        .lock()
        .map(|mut v| std::mem::take(&mut *v))
        .unwrap_or_default();
    let loads: usize = loaders.iter().map(FmuLoader::loads).sum();
    drop(loaders);
    if let Ok(mut n) = RELEASED_LOADS.lock() {
        *n += loads;
    }
}

/// A parameter or condition the caller got wrong is a ValueError; a loop that failed is a
/// RuntimeError. Both carry the library's one-line message.
fn py_err(e: AssessError) -> PyErr {
    match e {
        AssessError::Parameter(_) | AssessError::Condition(_) => {
            PyValueError::new_err(e.to_string())
        }
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// Every settable name: seal, hydraulics, vehicle parameters and `temperature_c`.
#[pyfunction]
fn param_names() -> Vec<String> {
    all_names().into_iter().map(String::from).collect()
}

/// The built-in conditions (the paper's Table 5, condition 3 released fast) as the JSON text
/// of a conditions file, `release_rate_mmps` included, so Python can show and pass them back.
#[pyfunction]
fn builtin_conditions_json() -> PyResult<String> {
    let conditions: Vec<serde_json::Value> = builtin_conditions()
        .into_iter()
        .map(|s| {
            let mut v = serde_json::to_value(&s.condition)?;
            if let (Some(m), Some(r)) = (v.as_object_mut(), s.release_rate_mmps) {
                m.insert("release_rate_mmps".into(), r.into());
            }
            Ok(v)
        })
        .collect::<Result<_, serde_json::Error>>()
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let file = serde_json::json!({"source": "sealdrag built-in (paper Table 5)", "conditions": conditions});
    Ok(file.to_string())
}

/// The assessment's stated tolerances (`sealdrag::assess::tolerance::DEFAULT_TOLERANCES`, their
/// one home) placed at the library's default values, as JSON text: a list of `{name, nominal,
/// low, high, kind ("uniform" or "normal"), sd, source}`.
#[pyfunction]
fn default_tolerances_json() -> PyResult<String> {
    let setup = sealdrag::assess::point::setup_of(&PointOptions::default());
    let placed: Vec<_> = sealdrag::assess::tolerance::DEFAULT_TOLERANCES
        .iter()
        .map(|t| {
            setup.value(t.name).map(|x| t.at(x)).ok_or_else(|| {
                PyRuntimeError::new_err(format!("tolerance of unknown parameter {}", t.name))
            })
        })
        .collect::<PyResult<_>>()?;
    serde_json::to_string(&placed).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// Check `settings` (name, value) the way a point applies them, before any cluster work: an
/// unknown name raises ValueError with the close matches, an out-of-range value with the range.
#[pyfunction]
fn check_settings(settings: Vec<(String, f64)>) -> PyResult<()> {
    setup_with(&PointOptions::default(), &settings)
        .map(drop)
        .map_err(py_err)
}

/// Check a conditions file's JSON text; returns the condition names in order.
#[pyfunction]
fn condition_names(conditions_json: &str) -> PyResult<Vec<String>> {
    let specs = conditions_from_json(conditions_json).map_err(py_err)?;
    Ok(specs.into_iter().map(|s| s.condition.name).collect())
}

/// The run defaults of `sealdrag assess` (`PointOptions::default()`, their one home):
/// `step_s` [s], `max_settle_s` [s] and `temperature_c` [°C].
#[pyfunction]
fn point_defaults() -> std::collections::BTreeMap<&'static str, f64> {
    let o = PointOptions::default();
    [
        ("step_s", o.step_s),
        ("max_settle_s", o.max_settle_s),
        ("temperature_c", o.temperature_c),
    ]
    .into()
}

/// Run condition `index` of `conditions_json` with `settings` (name, value) applied in order;
/// returns the `sealdrag assess --json` row of it as JSON text, plus `steady` and `t_end_s`.
/// The GIL is released while the loop runs. With `backend="fmu"` the FMUs are loaded once per
/// process (and again when `fmu_dir` changes or its FMUs are packaged again).
#[pyfunction]
#[pyo3(signature = (settings, conditions_json, index, step_s=PointOptions::default().step_s, max_settle_s=PointOptions::default().max_settle_s, temperature_c=PointOptions::default().temperature_c, backend="in-process", fmu_dir=None))]
#[allow(clippy::too_many_arguments)] // one Python keyword each
fn run_point(
    py: Python<'_>,
    settings: Vec<(String, f64)>,
    conditions_json: &str,
    index: usize,
    step_s: f64,
    max_settle_s: f64,
    temperature_c: f64,
    backend: &str,
    fmu_dir: Option<std::path::PathBuf>,
) -> PyResult<String> {
    let specs = conditions_from_json(conditions_json).map_err(py_err)?;
    let spec = specs.get(index).ok_or_else(|| {
        PyValueError::new_err(format!("condition index {index} of {}", specs.len()))
    })?;
    let mut o = PointOptions {
        step_s,
        max_settle_s,
        temperature_c,
        ..PointOptions::default()
    };
    o.backend = match backend {
        "in-process" => Backend::InProcess,
        "fmu" => Backend::Fmu,
        other => {
            return Err(PyValueError::new_err(format!(
                "backend '{other}': expected 'in-process' or 'fmu'"
            )));
        }
    };
    if let Some(d) = fmu_dir {
        o.fmu_dir = d;
    }
    let r = py
        .detach(|| {
            let mut loader = take_loader();
            let r = run_point_with(&mut loader, &o, &settings, spec);
            put_loader(loader);
            r
        })
        .map_err(py_err)?;
    let mut v = serde_json::to_value(JsonRow::of(&r))
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    if let Some(m) = v.as_object_mut() {
        m.insert("steady".into(), r.steady.into());
        m.insert("t_end_s".into(), r.t_end_s.into());
    }
    Ok(v.to_string())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(param_names, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_conditions_json, m)?)?;
    m.add_function(wrap_pyfunction!(condition_names, m)?)?;
    m.add_function(wrap_pyfunction!(check_settings, m)?)?;
    m.add_function(wrap_pyfunction!(default_tolerances_json, m)?)?;
    m.add_function(wrap_pyfunction!(point_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(run_point, m)?)?;
    m.add_function(wrap_pyfunction!(fmu_loads, m)?)?;
    m.add_function(wrap_pyfunction!(release_fmus, m)?)?;
    Ok(())
}
