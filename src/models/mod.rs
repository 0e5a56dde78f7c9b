//! Binds FMU variables (declared once in `modelDescription/*.xml`, turned into tables by
//! build.rs) to the physics. Each model implements [`crate::fmi2::FmuModel`]; [`DESCRIPTORS`]
//! is the list lib.rs hands to the FMI layer (`export_fmi2!`), which picks one by GUID.

pub mod brake_hydraulics;
pub mod seal_drag;

use crate::fmi2::ModelDescriptor;

/// Every model this binary serves.
pub static DESCRIPTORS: &[&ModelDescriptor] =
    &[&seal_drag::DESCRIPTOR, &brake_hydraulics::DESCRIPTOR];

pub fn descriptor_by_identifier(id: &str) -> Option<&'static ModelDescriptor> {
    DESCRIPTORS
        .iter()
        .copied()
        .find(|d| d.model_identifier == id)
}

/// Name of the parameter with this value reference that the fmi2Get/Set functions of type
/// `ty` access (Integer ones also Enumerations), if it is one.
pub(crate) fn parameter_name(
    vars: &'static [crate::fmi2::VarInfo],
    vr: u32,
    ty: crate::fmi2::VarType,
) -> Option<&'static str> {
    vars.iter()
        .find(|v| {
            v.vr == vr && v.ty.access() == ty && v.causality == crate::fmi2::Causality::Parameter
        })
        .map(|v| v.name)
}

/// A table parameter (stored as an `f64` whole number, see `param_table`) as an fmi2Integer.
pub(crate) fn whole(name: &str, x: Option<f64>) -> Result<i32, String> {
    match x {
        Some(x) if x.fract() == 0.0 && x.abs() <= f64::from(i32::MAX) => Ok(x as i32),
        Some(x) => Err(format!("parameter '{name}' = {x} is not a 32-bit integer")),
        None => Err(format!("parameter '{name}' is not in the parameter table")),
    }
}

/// fmi2GetInteger of a table parameter (an Integer or an Enumeration): its value, which the
/// table stores as a whole `f64`.
pub(crate) fn get_integer_parameter(
    vars: &'static [crate::fmi2::VarInfo],
    vr: u32,
    get: impl Fn(&str) -> Option<f64>,
) -> Result<i32, String> {
    let name = parameter_name(vars, vr, crate::fmi2::VarType::Integer)
        .ok_or(format!("no Integer variable with value reference {vr}"))?;
    whole(name, get(name))
}

/// fmi2SetInteger of a table parameter, range-checked by the table's `set`.
pub(crate) fn set_integer_parameter<E: std::fmt::Display>(
    vars: &'static [crate::fmi2::VarInfo],
    vr: u32,
    value: i32,
    set: impl FnOnce(&str, f64) -> Result<(), E>,
) -> Result<(), String> {
    let name = parameter_name(vars, vr, crate::fmi2::VarType::Integer).ok_or(format!(
        "no settable Integer variable with value reference {vr}"
    ))?;
    set(name, f64::from(value)).map_err(|e| e.to_string())
}
