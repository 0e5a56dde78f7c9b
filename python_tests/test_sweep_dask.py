"""The sealdrag Python package (python/, issue 15): sweeps of the Rust closed loop on a 2-worker
dask LocalCluster, each point checked against `sealdrag assess --json` for the same settings;
the CLI on a running scheduler (`--scheduler`); parameter-name errors; the samplers; the
ranking and the figure.

A closed-loop condition costs seconds of CPU, so the sweeps here are a few points of one short
condition (test_closed_loop's: 0.8 s of braking, settle limit 1 s)."""

import json
import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import fmuhelp as fh
import sealdrag

SHORT = {
    "source": "python_tests: a short condition for the sweep tests",
    "conditions": [
        {
            "name": "short apply",
            "initial_speed_kmh": 30.0,
            "final_speed_kmh": 20.0,
            "speed_range_kmh": 10.0,
            "max_decel_mps2": 0.6,
            "max_pedal_mm": 14.52,
            "avg_pedal_rate_mmps": 48.4,
            "braking_time_s": 0.8,
            "apply_cycles": 1,
        }
    ],
}
MAX_SETTLE_S = 1.0
# Two squeezes, one dragging (10 %: the inner pad stays loaded) and one not, at a warm seal
# (temperature_c is the CLI's --temperature, not an FMU parameter: that mapping is checked too).
# Two points with opposite verdicts under the paper's rule (`sealdrag assess` on SHORT at
# 60 degC: soft pads, K_p = 1.2e7 N/m, drag by 2.2 um of advance; Table 1's 3.4e7 N/m clear by
# 38 um), so both are compared with the CLI below.
GRID = {"pad_contact_stiffness": [1.2e7, 3.4e7], "seal_squeeze": [0.25], "temperature_c": [60.0]}


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as c:
        yield c


@pytest.fixture(scope="module")
def cond_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("sweep") / "short.json"
    p.write_text(json.dumps(SHORT))
    return p


@pytest.fixture(scope="module")
def grid_df(cluster):
    from dask.distributed import Client

    with Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        return sealdrag.sweep(grid=GRID, conditions=SHORT, scheduler=client,
                              max_settle_s=MAX_SETTLE_S, progress=False)


def _cli(settings, cond_file, out):
    args = [str(fh.SEALDRAG_BIN), "assess", "--json", "--no-map", "--conditions", str(cond_file),
            "--max-settle", repr(MAX_SETTLE_S), "--out", str(out)]
    for name, v in settings.items():
        if name == "temperature_c":
            args += ["--temperature", repr(v)]
        else:
            args += ["--set", f"{name}={v!r}"]
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_grid_table(grid_df):
    assert len(grid_df) == 2  # 2 x 1 grid points x 1 condition
    for c in ("sample", "pad_contact_stiffness", "seal_squeeze", "temperature_c", "condition", "drag", "drag_reason",
              "drag_torque_nm", "clearance_double_mm", "error"):
        assert c in grid_df.columns, c
    assert grid_df["error"].isna().all(), grid_df["error"].tolist()
    assert sorted(grid_df["pad_contact_stiffness"]) == [1.2e7, 3.4e7]
    assert grid_df["drag"].tolist() == [True, False]  # both verdicts are checked below
    assert (grid_df["condition"] == "short apply").all()


def test_each_point_matches_the_cli(grid_df, cond_file, tmp_path):
    """The CLI runs through the packaged FMUs, the sweep in-process: the same physics, so the
    same numbers (to round-off)."""
    if not fh.SEALDRAG_BIN.is_file():
        pytest.fail(f"{fh.SEALDRAG_BIN} missing: `cargo build --release` first")
    procs = [(row, _cli({n: row[n] for n in GRID}, cond_file, tmp_path / f"o{k}"))
             for k, row in grid_df.iterrows()]
    for row, p in procs:
        out, err = p.communicate(timeout=600)
        assert p.returncode == 0, err[-2000:]
        rust = json.loads(out)["conditions"][0]
        assert rust["name"] == row["condition"]
        assert bool(row["drag"]) == rust["drag"]
        assert row["drag_reason"] == rust["drag_reason"]
        for k in ("drag_torque_nm", "clearance_double_mm", "piston_advance_mm"):
            assert row[k] == pytest.approx(rust[k], rel=1e-9, abs=1e-12), k


def test_cli_on_a_running_scheduler(cluster, cond_file, grid_df, tmp_path):
    """`python -m sealdrag sweep --scheduler ADDRESS`: the same table as the API's, as Parquet,
    with the ranking and the figure."""
    out = tmp_path / "cli"
    axes = [f"{n}={','.join(map(repr, v))}" for n, v in GRID.items()]
    cmd = [sys.executable, "-m", "sealdrag", "sweep", "--scheduler", cluster.scheduler_address,
           "--conditions", str(cond_file), "--max-settle", repr(MAX_SETTLE_S), "--out", str(out)]
    for a in axes:
        cmd += ["--grid", a]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    df = pd.read_parquet(out / "sweep.parquet")
    pd.testing.assert_frame_equal(df, grid_df, check_dtype=False)
    assert (out / "ranking.csv").is_file()
    for f in ("sweep_drag.svg", "sweep_drag.png"):
        assert (out / f).stat().st_size > 1000, f


def test_run_defaults_are_the_commands():
    """The package's run defaults (None in sweep and in the sweep command) are the ones
    `sealdrag assess --help` prints: both read `PointOptions::default()`, so a change there
    reaches both; the help of `python -m sealdrag sweep` shows them too."""
    text = subprocess.run([str(fh.SEALDRAG_BIN), "assess", "--help"], capture_output=True,
                          text=True, check=True).stdout

    def cli_default(flag):
        block = text.split(f"  {flag} <", 1)[1].split("\n  -", 1)[0]
        return float(block.split("[default: ", 1)[1].split("]", 1)[0])

    d = sealdrag.point_defaults()
    assert d == {"step_s": cli_default("--step"), "max_settle_s": cli_default("--max-settle"),
                 "temperature_c": cli_default("--temperature")}
    help_text = subprocess.run([sys.executable, "-m", "sealdrag", "sweep", "--help"],
                               capture_output=True, text=True, check=True).stdout
    assert f"(default {d['step_s']:g})" in help_text


def test_unknown_parameter_lists_close_matches():
    with pytest.raises(ValueError, match=r"seal_sqeeze.*did you mean.*seal_squeeze"):
        sealdrag.sweep(grid={"seal_sqeeze": [0.2]}, progress=False)
    with pytest.raises(ValueError, match=r"seal_squeeze"):  # out of the declared [0, 0.5]
        sealdrag.sweep(samples=[{"seal_squeeze": 0.9}], progress=False)
    p = subprocess.run([sys.executable, "-m", "sealdrag", "sweep", "--grid", "dry_frction=0.1"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    assert p.stderr.startswith("error: ") and "dry_friction_coefficient" in p.stderr
    assert "Traceback" not in p.stderr


def test_every_tolerance_name_is_a_parameter():
    names = set(sealdrag.param_names())
    assert set(sealdrag.DEFAULT_TOLERANCES) <= names
    assert set(sealdrag.TOLERANCE_SOURCES) == set(sealdrag.DEFAULT_TOLERANCES)


def test_tolerances_are_the_assessments():
    """The Python bands are the ones `sealdrag assess` samples (their one home is Rust's
    assess::tolerance): the seal temperature 23-50 degC, the squeeze normal at 0.20 with sd
    0.015, the vehicle 2750-3500 kg, each with a source or "assumed"."""
    tol = sealdrag.DEFAULT_TOLERANCES
    assert tol["temperature_c"] == ("uniform", 23.0, 50.0)
    assert tol["seal_squeeze"] == ("normal", 0.2, 0.015)
    assert tol["vehicle_mass_kg"] == ("uniform", 2750.0, 3500.0)
    for name, src in sealdrag.TOLERANCE_SOURCES.items():
        assert src.startswith("assumed") or "paper" in src or "SAE" in src, (name, src)


def test_samplers():
    n = 50
    lhs = sealdrag.latin_hypercube(n, seed=3)
    mc = sealdrag.monte_carlo(n, seed=3)
    assert list(lhs.columns) == list(sealdrag.DEFAULT_TOLERANCES) == list(mc.columns)
    assert len(lhs) == len(mc) == n
    pd.testing.assert_frame_equal(lhs, sealdrag.latin_hypercube(n, seed=3))
    lo, hi = 23.0, 50.0  # temperature_c is uniform(23, 50): one LHS point per stratum
    strata = np.floor((lhs["temperature_c"] - lo) / (hi - lo) * n).astype(int)
    assert sorted(strata) == list(range(n))
    sq = mc["seal_squeeze"]  # normal(0.20, 0.015) truncated at 3 sd
    assert sq.between(0.20 - 0.045, 0.20 + 0.045).all()
    with pytest.raises(ValueError, match="tolerance"):
        sealdrag.monte_carlo(3, {"seal_squeeze": ("normal", 0.2, -1.0)})


def test_ranking_and_plot(tmp_path):
    """On a table whose verdict is decided by squeeze alone, the ranking puts squeeze first
    and the figure is written."""
    rng = np.random.default_rng(1)
    n = 200
    df = pd.DataFrame({"sample": range(n), "seal_squeeze": rng.uniform(0.1, 0.3, n),
                       "dry_friction_coefficient": rng.uniform(0.05, 0.07, n),
                       "condition": "c"})
    df["drag"] = df["seal_squeeze"] > 0.22
    df["drag_reason"] = np.where(df["drag"], "piston_advance", "none")
    df["drag_torque_nm"] = 10 * df["seal_squeeze"] + rng.normal(0, 0.01, n)
    df["error"] = None
    r = sealdrag.ranking(df)
    assert r.iloc[0]["parameter"] == "seal_squeeze"
    assert r.iloc[0]["prcc_drag"] > 0.7
    assert abs(r.iloc[1]["prcc_drag"]) < 0.3
    paths = sealdrag.plot(df, tmp_path)
    assert [p.name for p in paths] == ["sweep_drag.svg", "sweep_drag.png"]
    assert all(p.stat().st_size > 1000 for p in paths)


def test_fmu_points_load_the_fmus_once_and_leave_nothing_behind(tmp_path):
    """`run_point(backend="fmu")` keeps its loaded FMUs for the next point: three points, one
    load; `release_fmus` (registered with atexit) unloads them and removes their unzipped
    copies, and the next point loads again. Run in a child with its own TMPDIR, where the
    importer unzips, so that what is left behind at its exit can be seen."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    script = f"""
import json, os, sys
from sealdrag import _core
text = {json.dumps(json.dumps(SHORT))}
opts = dict(max_settle_s={MAX_SETTLE_S!r}, fmu_dir={str(fh.FMU_DIR)!r})
def point(squeeze, backend):
    row = _core.run_point([("seal_squeeze", squeeze)], text, 0, backend=backend, **opts)
    return json.loads(row)
rows = [point(s, "fmu") for s in (0.20, 0.25, 0.20)]
loads = _core.fmu_loads()
unzipped = sorted(os.listdir({str(tmp)!r}))
_core.release_fmus()
after_release = os.listdir({str(tmp)!r})
again = point(0.25, "fmu")
print(json.dumps(dict(rows=rows, loads=loads, unzipped=unzipped, after_release=after_release,
                      again=again, loads_again=_core.fmu_loads(),
                      in_process=point(0.25, "in-process"))))
"""
    env = dict(os.environ, TMPDIR=str(tmp))
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       timeout=600, env=env)
    assert p.returncode == 0, p.stderr[-3000:]
    r = json.loads(p.stdout.strip().splitlines()[-1])
    assert r["loads"] == 1, r["loads"]
    assert len(r["unzipped"]) == 2 and all(d.startswith("sealdrag-fmu-") for d in r["unzipped"])
    assert r["after_release"] == []
    assert r["loads_again"] == 2
    # The same point on a reused load, on a fresh one and in-process: the same loop.
    assert r["rows"][0] == r["rows"][2]
    for k in ("drag_torque_nm", "piston_advance_mm", "clearance_double_mm"):
        assert r["again"][k] == r["rows"][1][k], k
        assert r["again"][k] == pytest.approx(r["in_process"][k], rel=1e-9, abs=1e-12), k
    # atexit unloaded the FMUs of the last point: nothing is left in the child's TMPDIR.
    assert os.listdir(tmp) == []
