"""What the independent probe of issue 13 proved, kept as tests (raw ctypes on the FMU binary):
threads, flat memory, and an FMU state continued in another process."""

import json
import subprocess
import sys
import threading
from pathlib import Path

import pytest

import fmuhelp as fh
from robust_raw import Inst, Lib

HERE = Path(__file__).resolve().parent


def so_of(model):
    return str(Path(model.dir) / "binaries" / "linux64" / f"{model.md.coSimulation.modelIdentifier}.so")


def seal_rows(seal, n, k0=0):
    """n steps of 1 ms: 2 mm/s oscillating at 20 Hz under a rising pressure (stick, slip and
    reversal within a few steps)."""
    import math
    v, p = seal.vr("piston_velocity"), seal.vr("seal_pressure")
    return [(1e-3, {v: 2e-3 * math.sin(2 * math.pi * 20 * (k + k0) * 1e-3),
                    p: 2e4 * (k + k0)}) for k in range(n)]


def hyd_rows(hyd, n):
    pt = hyd.vr("pedal_travel")
    return [(1e-3, {pt: 0.02 * min(1.0, k / 20)}) for k in range(n)]


def outputs(model):
    return [model.vr(n) for n in fh.real_outputs(model)]


def run(lib, model, rows):
    inst = Inst(lib, model.md.guid)
    try:
        inst.init()
        from robust_raw import run_inputs
        return run_inputs(inst, 0.0, rows, outputs(model))
    finally:
        inst.free()


def test_eight_threads_of_two_instances_equal_a_sequential_run(seal, hyd):
    """8 threads, each stepping one SealDrag and one BrakeHydraulics instance of the same loaded
    binary (ctypes releases the GIL, so they run at once), give bit for bit the outputs of one
    sequential run of each."""
    lib_s, lib_h = Lib(so_of(seal)), Lib(so_of(hyd))
    rs, rh = seal_rows(seal, 30), hyd_rows(hyd, 30)
    want = (run(lib_s, seal, rs), run(lib_h, hyd, rh))
    got, errors = [None] * 8, []

    def worker(i):
        try:
            a, b = Inst(lib_s, seal.md.guid, f"s{i}"), Inst(lib_h, hyd.md.guid, f"h{i}")
            a.init()
            b.init()
            from robust_raw import OK, WARNING
            ra, rb = [], []
            t = 0.0
            for (h, ia), (_, ib) in zip(rs, rh):  # interleaved: both instances live at once
                for vr, x in ia.items():
                    assert a.set(vr, x) == OK
                for vr, x in ib.items():
                    assert b.set(vr, x) == OK
                assert a.step(t, h) <= WARNING and b.step(t, h) <= WARNING
                t += h
                ra.append([x.hex() for x in a.get(outputs(seal))])
                rb.append([x.hex() for x in b.get(outputs(hyd))])
            a.free()
            b.free()
            got[i] = (ra, rb)
        except Exception as e:  # reported below, with the thread
            errors.append((i, repr(e)))

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(8)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors, errors
    for i, g in enumerate(got):
        assert g == want, f"thread {i} differs from the sequential run"


def rss_kib():
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise RuntimeError("no VmRSS")


@pytest.mark.parametrize("which", ["seal", "hyd"])
def test_memory_is_flat_over_1000_instantiate_step_free_cycles(which, seal, hyd):
    """RSS after 1,000 cycles of instantiate, initialise, one step, free stays within 1 MiB of
    the RSS after the first 10 (the first ones build process-wide tables and warm the
    allocator)."""
    model = seal if which == "seal" else hyd
    lib = Lib(so_of(model))
    rows = seal_rows(seal, 1, k0=3) if which == "seal" else hyd_rows(hyd, 1)

    def cycle():
        inst = Inst(lib, model.md.guid)
        inst.init()
        for vr, x in rows[0][1].items():
            assert inst.set(vr, x) == 0
        assert inst.step(0.0, rows[0][0]) <= 1
        inst.free()

    for _ in range(10):
        cycle()
    after10 = rss_kib()
    for _ in range(990):
        cycle()
    after1000 = rss_kib()
    assert after1000 - after10 <= 1024, f"RSS grew {after1000 - after10} KiB ({after10} -> {after1000})"


def test_state_serialized_here_continues_bitwise_in_another_process(seal, tmp_path):
    """A SealDrag state saved mid-stroke (sliding, with wear) and continued here gives bit for
    bit the outputs of the same state continued in a fresh Python process."""
    lib = Lib(so_of(seal))
    inst = Inst(lib, seal.md.guid, "process-a")
    inst.init()
    from robust_raw import run_inputs
    first = seal_rows(seal, 25)
    run_inputs(inst, 0.0, first, outputs(seal))
    blob = inst.serialize()
    rest = seal_rows(seal, 25, k0=25)
    here = run_inputs(inst, 0.025, rest, outputs(seal))
    inst.free()
    (tmp_path / "state.bin").write_bytes(blob)
    (tmp_path / "inputs.json").write_text(json.dumps({
        "t": 0.025, "out_vrs": outputs(seal),
        "rows": [(h, {str(k): v for k, v in d.items()}) for h, d in rest]}))
    r = subprocess.run([sys.executable, str(HERE / "robust_raw.py"), "continue", so_of(seal),
                        seal.md.guid, str(tmp_path / "state.bin"), str(tmp_path / "inputs.json")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    there = json.loads(r.stdout)
    assert there == here
