"""The reference results inside each of the four FMUs (FMI 2.0 and FMI 3.0; FMI-LS-REF,
`extra/org.fmi-standard.fmi-ls-ref/`, issue 24): fmpy, an importer that is not ours, re-simulates
each FMU's default experiment from the shipped input CSV, and its outputs equal the shipped
output CSV (written at package time by our own importers) at every shipped time.

Tolerance: 1e-12 of each output's range over the run (plus 1e-12 absolute for an output that
does not move), the closed-loop tolerance of issue 24. Both runs execute the same binary on the
same held inputs at the same communication points; they differ only in that fmpy's step is the
difference of two grid points ((n+1)*h - n*h, off h by an ulp or a few) where ours is h itself,
and the model integrates with that step: the largest difference is about 1e-14 of the range.
This test found two ways an ulp of step size moved a result by far more: the hydraulics' number
of sub-steps (ceil(h/max_substep), now with a rounding margin; BrakeHydraulics was off by 0.3 %
of piston_velocity's range) and a 10 mm/s seal stroke that met the 50 um stroke hysteresis
exactly at a communication point (the experiment now uses 12 mm/s).
"""

import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.util import read_csv

import fmuhelp as fh

LS_DIR = "extra/org.fmi-standard.fmi-ls-ref"
NS = "{http://fmi-standard.org/fmi-ls-manifest}"
MODELS = ["SealDrag", "BrakeHydraulics"]
FMUS = [(v, m) for v in ("2.0", "3.0") for m in MODELS]
REL_TOL = 1e-12


def fmu_path(version, model):
    d = fh.FMU_DIR if version == "2.0" else fh.FMU_DIR / "fmi3"
    path = d / f"{model}.fmu"
    assert path.is_file(), f"{path} missing: run `sealdrag package`"
    return path


def shipped(fmu, tmp_path):
    """(input CSV, output CSV) paths extracted from the FMU, found through its manifest."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read(f"{LS_DIR}/fmi-ls-manifest.xml"))
        assert root.tag == "fmiReferences"
        assert root.get(f"{NS}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
        by_role = {r.get("role"): r.get("source") for r in root.findall("Related")}
        paths = []
        for role in ("testcase", "result"):
            name = f"{LS_DIR}/{by_role[role]}"
            out = tmp_path / by_role[role]
            out.write_bytes(z.read(name))
            paths.append(out)
    return paths


@pytest.mark.parametrize("version,model", FMUS)
def test_fmpy_reproduces_the_shipped_result(version, model, tmp_path):
    fmu = fmu_path(version, model)
    in_csv, out_csv = shipped(fmu, tmp_path)
    inputs = read_csv(str(in_csv))
    reference = read_csv(str(out_csv))
    outputs = list(reference.dtype.names[1:])
    de = read_model_description(str(fmu)).defaultExperiment
    result = simulate_fmu(str(fmu), start_time=float(de.startTime),
                          stop_time=float(de.stopTime), output_interval=float(de.stepSize),
                          input=inputs, output=outputs, validate=True)
    t_ref = reference["time"]
    # the shipped rows are every 10th communication point of fmpy's run, and the last one
    assert np.isclose(t_ref[-1], float(de.stopTime))
    idx = np.searchsorted(result["time"], t_ref - 1e-9)
    assert np.allclose(result["time"][idx], t_ref, rtol=0, atol=1e-9)
    worst = ("", 0.0)
    for name in outputs:
        a, b = reference[name], result[name][idx].astype(float)
        span = float(a.max() - a.min())
        d = float(np.max(np.abs(a - b)))
        rel = d / span if span > 0 else d / 1e-12 * REL_TOL
        assert d <= REL_TOL * span + 1e-12, (
            f"{model} FMI {version} {name}: fmpy differs from the shipped result by {d:g} "
            f"({rel:g} of its range {span:g})")
        worst = max(worst, (name, rel), key=lambda w: w[1])
    print(f"{model} FMI {version}: {len(t_ref)} rows, {len(outputs)} outputs, largest "
          f"difference {worst[1]:.3g} of the range ({worst[0]})")
    # not trivially equal: the reference moves, in several outputs
    assert sum(np.ptp(reference[n]) > 0 for n in outputs) >= 3
