"""FMI Cross-Check export (`sealdrag package --cross-check DIR`, issue 14): the layout of the
modelica/fmi-cross-check repository passes fmpy's vendor-repository validator, and importing each
FMU in fmpy and in libcosim over its `_in.csv` gives an `_out.csv` that fmpy's
`validate_result` accepts against our `_ref.csv`. The results are written where the rules put
an importing tool's results: results/2.0/cs/<platform>/<tool>/<version>/sealdrag/<version>/<Model>/.
"""

import zipfile

import numpy as np
import pytest

import fmuhelp as fh

from fmpy import simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import read_csv, validate_test_fmu
from fmpy.util import read_ref_opt_file, write_csv

MODELS = ["SealDrag", "BrakeHydraulics"]


@pytest.fixture(scope="module")
def repo(tmp_path_factory):
    if not fh.SEALDRAG_BIN.is_file():
        pytest.fail(f"{fh.SEALDRAG_BIN} missing: `cargo build --release` first")
    d = tmp_path_factory.mktemp("cross-check")
    p = fh.run_subprocess([str(fh.SEALDRAG_BIN), "package", "--no-win64", "--out",
                           str(d / "fmu"), "--cross-check", str(d)])
    assert p.returncode == 0, p.stdout + p.stderr
    return d


def model_dirs(repo, model):
    dirs = sorted((repo / "fmus" / "2.0" / "cs").glob(f"*/sealdrag/*/{model}"))
    assert dirs, f"no {model} in the cross-check layout"
    return dirs


@pytest.mark.parametrize("model", MODELS)
def test_layout_passes_fmpy_validator(repo, model):
    for d in model_dirs(repo, model):
        problems = validate_test_fmu(str(d))
        assert problems == [], "\n".join(problems)
        names = {p.name for p in d.iterdir()}
        assert names == {f"{model}.fmu", f"{model}_in.csv", f"{model}_ref.csv",
                         f"{model}_ref.opt", "ReadMe.txt", "LICENSE.txt"}
        # the platform folder is one the FMU carries
        platform = d.parts[-4]
        with zipfile.ZipFile(d / f"{model}.fmu") as z:
            assert any(n.startswith(f"binaries/{platform}/") for n in z.namelist())


def held_inputs(in_csv):
    """The input table as the FMU sees it: the value that holds from each row's time (the later
    of two rows at one time wins, as at an event)."""
    traj = read_csv(str(in_csv))
    names = traj.dtype.names[1:]
    t = traj[traj.dtype.names[0]]

    def at(time):
        i = int(np.searchsorted(t, time + 1e-12, side="right")) - 1
        return [float(traj[n][max(i, 0)]) for n in names]

    return list(names), at


def run_fmpy(fmu, opt, in_csv):
    traj = read_csv(str(in_csv))
    return simulate_fmu(str(fmu), start_time=opt["StartTime"], stop_time=opt["StopTime"],
                        step_size=opt["StepSize"], output_interval=opt["StepSize"],
                        input=traj)


def run_libcosim(fmu, opt, in_csv, outputs):
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    m = fh.Model(fmu)
    try:
        exe, _ = fh.cosim_execution(opt["StepSize"])
        i = fh.cosim_slave(exe, fmu, "cc")
        obs = CosimObserver.create_last_value()
        man = CosimManipulator.create_override()
        assert exe.add_observer(obs) and exe.add_manipulator(man)
        names, at = held_inputs(in_csv)
        ivr = [m.vr(n) for n in names]
        ovr = [m.vr(n) for n in outputs]
        h = opt["StepSize"]
        n = int(round((opt["StopTime"] - opt["StartTime"]) / h))
        rows = []
        for k in range(n):
            assert man.slave_real_values(i, ivr, at(k * h))
            assert exe.step(), f"libcosim step {k}: {fh.cosim_last_error()}"
            rows.append(tuple([(k + 1) * h] + list(obs.last_real_values(i, ovr))))
    finally:
        m.close()
    return np.array(rows, dtype=[("time", float)] + [(o, float) for o in outputs])


@pytest.mark.parametrize("importer", ["fmpy", "libcosim"])
@pytest.mark.parametrize("model", MODELS)
def test_imported_result_validates_against_reference(repo, model, importer):
    d = model_dirs(repo, model)[0]
    opt = read_ref_opt_file(str(d / f"{model}_ref.opt"))
    reference = read_csv(str(d / f"{model}_ref.csv"))
    if importer == "fmpy":
        result = run_fmpy(d / f"{model}.fmu", opt, d / f"{model}_in.csv")
        version = __import__("fmpy").__version__
    else:
        result = run_libcosim(d / f"{model}.fmu", opt, d / f"{model}_in.csv",
                              list(reference.dtype.names[1:]))
        version = "0.0.6"
    out_dir = (repo / "results" / "2.0" / "cs" / d.parts[-4] / importer / version / "sealdrag"
               / d.parts[-2] / model)
    out_dir.mkdir(parents=True, exist_ok=True)
    cols = ["time"] + list(reference.dtype.names[1:])
    write_csv(str(out_dir / f"{model}_out.csv"), result[cols])
    written = read_csv(str(out_dir / f"{model}_out.csv"))
    # libcosimpy shows a slave's values only after a step (it initialises in the first one), so
    # its result starts at t = h; it is validated from there, fmpy's from the start time.
    t_start = opt["StartTime"] if importer == "fmpy" else float(written["time"][0])
    problem = validate_result(result=written, reference=reference, t_start=t_start,
                              t_stop=opt["StopTime"])
    assert problem is None, f"{importer} on {model}: {problem}"
    # not trivially equal: the reference moves
    assert any(np.ptp(reference[n]) > 0 for n in reference.dtype.names[1:])
