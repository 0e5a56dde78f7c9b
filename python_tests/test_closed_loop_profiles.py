"""Closed loops of the two packaged FMUs over pedal profiles (issue 11, item 3b): apply rates
2-50 mm/s, releases 0.1-5 s, maximum travel 10-60 mm, pedal ratio 2-6, seal at 23 and 80 degC,
h = 0.1 ms, in three Python-driven masters:

- fmpy FMU2Slave, Gauss-Seidel (hydraulics first, the seal sees the hydraulics' outputs of
  t_k + h: the order of the project's master, src/cosim);
- fmpy FMU2Slave, Jacobi (both step from t_k with each other's outputs of t_k; the order of
  issue 11's report, where SealDrag discarded at t = 8.245 s);
- libcosim (OSP's fixed-step algorithm, Jacobi as well).

The profiles are in tests/data/pedal_profiles.json, shared with tests/cosim_profiles.rs (the
project's master). A loop must reach its end time with every step fmi2OK (or fmi2Warning);
a discard fails the test with the time, the seal's inputs and the FMU's log. Each run records
the peak caliper pressure, how far the piston came back from its furthest extension by the end
(from the hydraulics' piston_displacement; the seal's own `retraction` output restarts with any
re-extension, so it is printed too but says little at the end of a settle) and the final inner
pad clearance (printed with -s).
"""

import json

import numpy as np
import pytest

import fmuhelp as fh

PROFILES_FILE = fh.REPO / "tests" / "data" / "pedal_profiles.json"
SPEC = json.loads(PROFILES_FILE.read_text())
H = SPEC["step_s"]
LEAD_IN = SPEC["lead_in_s"]
PROFILES = {p["name"]: p for p in SPEC["profiles"]}
LONG = {p["name"]: p for p in SPEC["long_profiles"]}

HYD_RECORD = ["caliper_pressure", "brake_clearance", "piston_velocity", "piston_displacement"]


def knots(p):
    """(t, pedal travel [m]) knots of a profile and its end time."""
    t_apply = p["max_travel_mm"] / p["apply_rate_mmps"]
    x = p["max_travel_mm"] * 1e-3
    ts = [0.0, LEAD_IN, LEAD_IN + t_apply, LEAD_IN + t_apply + p["hold_s"],
          LEAD_IN + t_apply + p["hold_s"] + p["release_s"]]
    xs = [0.0, 0.0, x, x, 0.0]
    return np.array(ts), np.array(xs), ts[-1] + p["settle_s"]


def n_steps(p):
    return int(round(knots(p)[2] / H))


def test_profiles_cover_the_envelope():
    """The design reaches both ends of every range of issue 11 item 3b."""
    ps = SPEC["profiles"]
    for key, lo, hi in (("apply_rate_mmps", 2, 50), ("release_s", 0.1, 5),
                        ("max_travel_mm", 10, 60), ("pedal_ratio", 2, 6)):
        vals = [p[key] for p in ps]
        assert min(vals) == lo and max(vals) == hi, key
        assert all(lo <= v <= hi for v in vals), key
    assert {p["temperature_c"] for p in ps} == {23.0, 80.0}


class Run:
    """What one closed loop did."""

    def __init__(self, n):
        self.n = n
        self.steps = 0
        self.peak_pressure = -np.inf
        self.retraction = np.nan   # the seal's output at the end
        self.clearance = np.nan
        self.x_max = -np.inf       # piston displacement: furthest, and at the end
        self.x_end = np.nan

    def track(self, pres, x):
        self.peak_pressure = max(self.peak_pressure, pres)
        self.x_max = max(self.x_max, x)
        self.x_end = x
        self.steps += 1

    def row(self, master, name):
        return (f"{name:<26} {master:<17} completed {self.steps == self.n!s:<5} "
                f"steps {self.steps:>6}/{self.n:<6} peak {self.peak_pressure / 1e6:7.3f} MPa  "
                f"piston back {(self.x_max - self.x_end) * 1e6:8.2f} um  "
                f"seal retraction {self.retraction * 1e6:7.2f} um  "
                f"clearance {self.clearance * 1e6:8.2f} um")


def _fail(what, k, t, seal_in, log):
    pytest.fail(f"{what} at step {k} (t = {t:.4f} s), seal inputs v = {seal_in[0]:.6g} m/s, "
                f"p = {seal_in[1]:.6g} Pa: {log.text()[-3000:]}")


def fmpy_loop(seal, hyd, p, jacobi):
    ts, xs, t_end = knots(p)
    n = int(round(t_end / H))
    log = fh.LogCapture()
    temp = seal.temperature_value(p["temperature_c"])
    s = seal.start(log, start={"seal_temperature": temp}, name="seal")
    y = hyd.start(log, start={"pedal_ratio": p["pedal_ratio"]}, name="hyd")
    sv = [seal.vr("piston_velocity"), seal.vr("seal_pressure")]
    so = [seal.vr("friction_force"), seal.vr("retraction")]
    pv = [hyd.vr("pedal_travel"), hyd.vr("seal_force")]
    ov = [hyd.vr(k) for k in HYD_RECORD]
    run = Run(n)
    pedal = np.interp((np.arange(n) + 1) * H, ts, xs).tolist()
    force, _ = s.getReal(so)
    pres, clear, vel, x = y.getReal(ov)
    ok = fh.FMI_WARNING
    try:
        for k in range(n):
            t = k * H
            y.setReal(pv, [pedal[k], force])
            if jacobi:
                # the seal steps on the hydraulics' outputs of t_k, like the hydraulics on its
                s.setReal(sv, [vel, pres])
                st = fh.do_step_status(s, t, H)
                if st > ok:
                    _fail(f"seal status {fh.STATUS_NAMES[st]}", k, t, (vel, pres), log)
            st = fh.do_step_status(y, t, H)
            if st > ok:
                _fail(f"hydraulics status {fh.STATUS_NAMES[st]}", k, t, (vel, pres), log)
            pres, clear, vel, x = y.getReal(ov)
            if not jacobi:
                s.setReal(sv, [vel, pres])
                st = fh.do_step_status(s, t, H)
                if st > ok:
                    _fail(f"seal status {fh.STATUS_NAMES[st]}", k, t, (vel, pres), log)
            force, run.retraction = s.getReal(so)
            run.track(pres, x)
        run.clearance = clear
        assert np.isfinite(force) and np.isfinite(pres)
    finally:
        s.freeInstance()
        y.freeInstance()
    return run


def libcosim_loop(seal, hyd, p):
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    ts, xs, t_end = knots(p)
    n = int(round(t_end / H))
    exe, step_ns = fh.cosim_execution(H)
    ih = fh.cosim_slave(exe, hyd.path, "hyd")
    isl = fh.cosim_slave(exe, seal.path, "seal")
    for a, va, b, vb in ((ih, hyd.vr("piston_velocity"), isl, seal.vr("piston_velocity")),
                         (ih, hyd.vr("caliper_pressure"), isl, seal.vr("seal_pressure")),
                         (isl, seal.vr("friction_force"), ih, hyd.vr("seal_force"))):
        assert exe.connect_real_variables(a, va, b, vb) == 0, fh.cosim_last_error()
    assert exe.real_initial_value(isl, seal.vr("seal_temperature"),
                                  seal.temperature_value(p["temperature_c"]))
    assert exe.real_initial_value(ih, hyd.vr("pedal_ratio"), p["pedal_ratio"])
    obs = CosimObserver.create_last_value()
    man = CosimManipulator.create_override()
    assert exe.add_observer(obs) and exe.add_manipulator(man)
    ov = [hyd.vr(k) for k in HYD_RECORD]
    pedal = np.interp((np.arange(n) + 1) * H, ts, xs).tolist()
    pv = [hyd.vr("pedal_travel")]
    rv = [seal.vr("retraction")]
    run = Run(n)
    for k in range(n):
        assert man.slave_real_values(ih, pv, [pedal[k]])
        if not exe.step():
            pres, _, vel, _ = obs.last_real_values(ih, ov)
            pytest.fail(f"libcosim step {k} (t = {k * H:.4f} s) failed, last seal inputs "
                        f"v = {vel:.6g} m/s, p = {pres:.6g} Pa: {fh.cosim_last_error()}")
        pres, clear, _, x = obs.last_real_values(ih, ov)
        run.track(pres, x)
    assert exe.status().current_time == n * step_ns
    run.clearance = clear
    run.retraction = obs.last_real_values(isl, rv)[0]
    return run


MASTERS = ["fmpy-gauss-seidel", "fmpy-jacobi", "libcosim"]


@pytest.mark.parametrize("master", MASTERS)
@pytest.mark.parametrize("name", list(PROFILES))
def test_closed_loop_completes(seal, hyd, name, master):
    p = PROFILES[name]
    if master == "libcosim":
        run = libcosim_loop(seal, hyd, p)
    else:
        run = fmpy_loop(seal, hyd, p, jacobi=master == "fmpy-jacobi")
    print("\n" + run.row(master, name))
    assert run.steps == run.n == n_steps(p)
    assert np.isfinite(run.retraction) and np.isfinite(run.clearance) and np.isfinite(run.x_end)
    # the loop really closed: the pedal built pressure (not in the free-play corner)
    if p["builds_pressure"]:
        assert run.peak_pressure > 1e5, run.peak_pressure


def test_issue_11_reported_run_in_fmpy_jacobi(seal, hyd):
    """The run of issue 11's report, unreduced (6 mm/s to 30 mm, hold 3 s, release in 1 s,
    23 degC, h = 0.1 ms) in the master that reported it: an fmpy FMU2Slave Jacobi loop, where
    SealDrag returned fmi2Discard at t = 8.245 s (v = -2.33 mm/s, p = 2.19 MPa)."""
    p = LONG["issue-11-reported-full"]
    run = fmpy_loop(seal, hyd, p, jacobi=True)
    print("\n" + run.row("fmpy-jacobi", p["name"]))
    assert run.steps == run.n == n_steps(p)
    assert knots(p)[2] > 8.245 + 1.0  # the run goes well past the reported discard
    assert run.peak_pressure > 2e6
