"""The history files `sealdrag assess --trace` streams while its loop runs (docs/assessment.md,
"Time histories"; issue 23, item 6): the Parquet file read by an independent reader (pyarrow)
holds the CSV's columns and values, and the command's peak memory does not grow with the
trace's length.
"""

import random
import subprocess
import sys

import numpy as np
import pyarrow.parquet as pq
import pytest

import fmuhelp as fh

ROW_S = 0.01


def write_trace(path, seconds, seed=6):
    """A pressure trace with rows every 10 ms and a brake event in each 20 s slot: 1.5-4 s at
    0.3-3 MPa, ramps of at most 0.4 s up and 0.3 s down; seeded."""
    rng = random.Random(seed)
    events = []
    for k in range(int(seconds // 20)):
        d, p = rng.uniform(1.5, 4.0), rng.uniform(0.3, 3.0)
        events.append((20 * k + rng.uniform(2.0, 14.0), d, p))
    n = int(round(seconds / ROW_S))
    with open(path, "w") as f:
        f.write("time_s,pressure_mpa\n")
        for i in range(n + 1):
            t = i * ROW_S
            t0, d, p = events[min(int(t // 20), len(events) - 1)]
            up, down = min(0.4, d / 4), min(0.3, d / 4)
            if t < t0 or t > t0 + d:
                v = 0.0
            elif t < t0 + up:
                v = p * (t - t0) / up
            elif t > t0 + d - down:
                v = p * (t0 + d - t) / down
            else:
                v = p
            f.write(f"{t:.2f},{v:.4f}\n")
    return n + 1


def assess(trace, out, *extra):
    return [str(fh.SEALDRAG_BIN), "assess", "--trace", str(trace), "--adaptive", "--backend",
            "in-process", "--json", "--out", str(out), *extra]


@pytest.fixture(scope="module")
def sealdrag_bin():
    if not fh.SEALDRAG_BIN.is_file():
        pytest.fail(f"{fh.SEALDRAG_BIN} is missing: cargo build --release first")
    return fh.SEALDRAG_BIN


def test_parquet_has_the_csvs_columns_and_values(tmp_path, sealdrag_bin):
    trace = tmp_path / "t.csv"
    write_trace(trace, 40)
    out = tmp_path / "out"
    proc = fh.run_subprocess(assess(trace, out, "--history-format", "csv,parquet",
                                    "--history-every", "0"))
    assert proc.returncode == 0, proc.stderr
    with open(out / "t.csv") as f:
        header = f.readline().strip().split(",")
    csv = np.loadtxt(out / "t.csv", delimiter=",", skiprows=1)
    table = pq.read_table(out / "t.parquet")
    assert table.column_names == header
    assert all(str(t) == "double" for t in table.schema.types)
    assert table.num_rows == csv.shape[0] > 1000
    # The CSV rounds time to 6 decimals and the rest to 7 significant digits ("{:.6e}":
    # at most half a unit of the 6th decimal of the mantissa, 5e-7 relative); Parquet keeps
    # the f64 values.
    t = table.column("t_s").to_numpy()
    np.testing.assert_allclose(csv[:, 0], t, rtol=0, atol=5.0001e-7)
    assert np.all(np.diff(t) > 0)
    for j, name in enumerate(header[1:], start=1):
        np.testing.assert_allclose(csv[:, j], table.column(name).to_numpy(), rtol=5.0001e-7,
                                   atol=0, err_msg=name)


# Run in a fresh interpreter: RUSAGE_CHILDREN's maxrss is the largest of all the children a
# process has waited for, so pytest's own earlier children would hide these.
MEASURE = ("import resource, subprocess, sys; "
           "subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL, "
           "stderr=subprocess.DEVNULL, timeout=600); "
           "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")


def peak_kib(args):
    """Peak resident memory [KiB] of the command `args`."""
    p = subprocess.run([sys.executable, "-c", MEASURE, *args], capture_output=True, text=True,
                       timeout=900)
    assert p.returncode == 0, p.stderr
    return int(p.stdout.split()[-1])


def test_peak_memory_does_not_grow_with_the_traces_length(tmp_path, sealdrag_bin):
    """A trace 4x longer, every step written to CSV and Parquet: the peak grows by no more
    than what the trace's own rows take in memory. What may grow, per row of the trace file:
    its knots (16 B, in a Vec of up to twice that capacity), their copy in the loop's profile
    (16 B) and the tick each step must land on (8 B, up to 16), <= 64 B; 80 B are allowed,
    plus 2 MiB of allocator and page slack. The history the figures are drawn from is capped
    (`--history-cap`, here 2000 samples, so both runs are at the cap); the history files are
    streamed, and a writer that kept the extra ~90k rows (152 B each in Parquet) would take
    ~14 MB more."""
    runs = {}
    for name, seconds in [("short", 60), ("long", 240)]:
        trace = tmp_path / f"{name}.csv"
        rows = write_trace(trace, seconds)
        out = tmp_path / name
        kib = peak_kib(assess(trace, out, "--history-cap", "2000", "--history-format",
                              "csv,parquet", "--history-every", "0"))
        with open(out / f"{name}.csv") as f:
            written = sum(1 for _ in f) - 1
        runs[name] = (rows, kib, written)
    (rows_s, kib_s, written_s), (rows_l, kib_l, written_l) = runs["short"], runs["long"]
    # The long run did write about 4x the rows.
    assert written_l > 3.5 * written_s, runs
    allowed_kib = (80 * (rows_l - rows_s) + 2 * 2**20) / 1024
    assert kib_l - kib_s <= allowed_kib, (
        f"peak {kib_s} KiB for {rows_s} trace rows, {kib_l} KiB for {rows_l}: "
        f"grew {kib_l - kib_s} KiB, allowed {allowed_kib:.0f} KiB")
