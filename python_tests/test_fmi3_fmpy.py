"""The FMI 3.0 FMUs (`sealdrag package` writes them to <FMU_DIR>/fmi3/, issue 24) in fmpy, an
importer that is not ours: fmpy.validation.validate_fmu finds no problem in either, and
fmpy.simulate_fmu runs each on the same inputs as its FMI 2.0 twin with the same results (one
library behind both APIs), to 1e-12 of each output's range over the run."""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import fmuhelp as fh

FMI3_DIR = fh.FMU_DIR / "fmi3"
MODELS = ["SealDrag", "BrakeHydraulics"]


def fmu3(model):
    path = FMI3_DIR / f"{model}.fmu"
    # Packaged with the FMI 2.0 FMUs by every `sealdrag package`: missing is a failure.
    assert path.is_file(), f"{path} missing: run `sealdrag package`"
    return path


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_validates_the_fmi3_fmu(model):
    problems = validate_fmu(str(fmu3(model)))
    assert problems == [], "\n".join(problems)
    md = read_model_description(str(fmu3(model)), validate=True)
    assert md.fmiVersion == "3.0"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    # One declaration: every FMI 2.0 variable with its value reference, plus `time` and the
    # arrays (modelDescription/fmi3/: SealDrag's contact fields).
    md2 = read_model_description(str(fh.FMU_DIR / f"{model}.fmu"))
    vrs2 = {v.name: v.valueReference for v in md2.modelVariables}
    vrs3 = {v.name: v.valueReference for v in md.modelVariables}
    assert vrs3.pop("time") not in vrs2.values()
    arrays = [v for v in md.modelVariables if v.dimensions]
    for a in arrays:
        assert vrs3.pop(a.name) not in vrs2.values()
    assert vrs3 == vrs2
    # SealDrag returns early at its stick/slip event; BrakeHydraulics declares no event.
    assert md.coSimulation.mightReturnEarlyFromDoStep == (model == "SealDrag")
    assert len(arrays) == (3 if model == "SealDrag" else 0)
    for a in arrays:
        (dim,) = a.dimensions
        assert dim.variable.name == "grid_ny"
        assert (dim.variable.causality, dim.variable.type) == ("structuralParameter", "UInt64")


def _same_run(model, **kwargs):
    """simulate_fmu on the FMI 2.0 and the FMI 3.0 FMU of `model` with the same arguments;
    returns the largest difference relative to each output's range and the rows."""
    r2 = simulate_fmu(str(fh.FMU_DIR / f"{model}.fmu"), validate=True, **kwargs)
    r3 = simulate_fmu(str(fmu3(model)), validate=True, **kwargs)
    assert r2.dtype.names == r3.dtype.names
    assert len(r2) == len(r3)
    worst = 0.0
    for name in r2.dtype.names:
        a, b = r2[name].astype(float), r3[name].astype(float)
        span = a.max() - a.min()
        worst = max(worst, float(np.max(np.abs(a - b)) / (span if span > 0 else 1.0)))
    return worst, r3


def test_hydraulics_fmi3_in_fmpy_equals_fmi2():
    # The FMU alone (its internal seal spring), a 10 mm pedal ramp up and down over 0.1 s.
    t = np.linspace(0.0, 0.1, 11)
    pedal = 10e-3 * (1.0 - np.abs(t - 0.05) / 0.05)
    table = np.array(list(zip(t, pedal)), dtype=[("time", float), ("pedal_travel", float)])
    worst, r3 = _same_run("BrakeHydraulics", stop_time=0.1, output_interval=1e-3, input=table,
                          start_values={"use_internal_seal_spring": True},
                          output=fh.HYD_OUTPUTS)
    print(f"BrakeHydraulics FMI 3.0 vs 2.0 in fmpy: {len(r3)} rows, largest difference "
          f"{worst:.3e} of the range")
    assert worst <= 1e-12
    # The ramp reached the pads: a braking torque was produced (not a run of zeros).
    assert r3["braking_torque"].max() > 0
    assert r3["time"][-1] == pytest.approx(0.1)


def test_seal_fmi3_in_fmpy_equals_fmi2():
    # Extension at 2 mm/s under a 2 MPa pulse, then retraction, coarse grid, 0.1 s.
    t = np.linspace(0.0, 0.1, 101)
    v = np.where(t < 0.05, 2e-3, -2e-3)
    p = 2e6 * np.sin(np.pi * t / 0.1)
    table = np.array([(a, b, c, 333.15) for a, b, c in zip(t, v, p)],
                     dtype=[("time", float), ("piston_velocity", float),
                            ("seal_pressure", float), ("seal_temperature", float)])
    worst, r3 = _same_run("SealDrag", stop_time=0.1, output_interval=1e-3, input=table,
                          start_values={"grid_nx": 8, "grid_ny": 4},
                          output=fh.SEAL_REAL_OUTPUTS + fh.SEAL_OTHER_OUTPUTS)
    print(f"SealDrag FMI 3.0 vs 2.0 in fmpy: {len(r3)} rows, largest difference "
          f"{worst:.3e} of the range")
    assert worst <= 1e-12
    # The seal gripped and then slid (stick/slip went through the FMI 3.0 Boolean output).
    assert r3["stuck"].any() and not r3["stuck"].all()


def test_seal_fmi3_arrays_in_fmpy():
    # fmpy records the contact-field arrays (sized by grid_ny's declared start value, 20).
    # At rest under 2 MPa the film pressure rises from the air side (0) to the fluid side
    # (p_cyl), the Dirichlet conditions of Reynolds' equation (eq. 29): every cell-centre
    # value lies strictly between them and increases across the width (maximum principle
    # of the steady 1-D equation d/dy(k dp/dy) = 0 with k > 0).
    p_cyl = 2e6
    r = simulate_fmu(str(fmu3("SealDrag")), validate=True, stop_time=0.05, output_interval=1e-3,
                     start_values={"grid_nx": 8, "seal_pressure": p_cyl},
                     output=["film_pressure", "asperity_pressure", "film_thickness"])
    pf, h = r["film_pressure"][-1], r["film_thickness"][-1]
    assert pf.shape == (20,) and h.shape == (20,)
    assert np.all(h > 0)
    assert np.all(np.diff(pf) > 0) and 0 < pf[0] and pf[-1] < p_cyl
    print(f"fmpy arrays: film pressure {pf[0]:.4g}..{pf[-1]:.4g} Pa over 20 cells, "
          f"film thickness {h.min():.4g}..{h.max():.4g} m")
