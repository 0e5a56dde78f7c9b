"""Misuse of the FMI interface: each call returns the documented status, logs a message that
says what was wrong, leaves the instance usable, and the host process (this pytest process)
survives. The statuses are those of the README's bad-input table and DESIGN §7; a crash of
the FMU would take pytest down and fail the run."""

import ctypes
import math
import re

import pytest

import fmuhelp as fh

H = 1e-3


@pytest.fixture(params=["seal", "hyd"])
def model(request):
    return request.getfixturevalue(request.param)


def _numbers(text):
    return [float(x) for x in re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", text)]


def _messages(log, n0=0):
    return " | ".join(r.message for r in log.since(n0))


def _step_ok(fmu, t=0.0):
    assert fh.do_step_status(fmu, t, H) == fh.FMI_OK


def test_do_step_before_initialisation(model, log):
    fmu = model.slave(log)
    try:
        assert fh.do_step_status(fmu, 0.0, H) == fh.FMI_ERROR
        assert "illegal call sequence" in _messages(log).lower(), log.text()
        # the instance is still usable: the normal sequence works afterwards
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        _step_ok(fmu)
    finally:
        fmu.freeInstance()


def test_exit_initialisation_without_enter(model, log):
    fmu = model.slave(log)
    try:
        assert fh.raw_status(fmu, "fmi2ExitInitializationMode", fmu.component) == fh.FMI_ERROR
        assert "illegal call sequence" in _messages(log).lower(), log.text()
    finally:
        fmu.freeInstance()


def test_set_fixed_parameter_after_initialisation(model, log):
    """Every fixed parameter (FMI 2.0 §4.2.4: settable only before Initialization Mode ends)."""
    fixed = model.parameters("fixed")
    assert fixed, "the FMU declares no fixed parameter"
    fmu = model.start(log)
    try:
        for p in fixed:
            vr = [p.valueReference]
            n0 = len(log.records)
            if p.type == "Real":
                before = fmu.getReal(vr)[0]
                new = before * 1.01 if before != 0 else 1e-3
                st = fh.set_real_status(fmu, vr, [new])
                after = fmu.getReal(vr)[0]
            elif p.type == "Boolean":
                before = fmu.getBoolean(vr)[0]
                st = fh.raw_status(fmu, "fmi2SetBoolean", fmu.component, (ctypes.c_uint32 * 1)(*vr),
                                   1, (ctypes.c_int * 1)(int(not before)))
                after = fmu.getBoolean(vr)[0]
            else:
                before = fmu.getInteger(vr)[0]
                st = fh.raw_status(fmu, "fmi2SetInteger", fmu.component, (ctypes.c_uint32 * 1)(*vr),
                                   1, (ctypes.c_int * 1)(before + 1))
                after = fmu.getInteger(vr)[0]
            assert st == fh.FMI_ERROR, f"{p.name}: status {st}"
            assert log.since(n0), f"{p.name}: no log message for the rejected set"
            assert after == before, f"{p.name} changed from {before} to {after}"
        _step_ok(fmu)
    finally:
        fmu.freeInstance()


def test_unknown_value_reference(model, log):
    bad = max(v.valueReference for v in model.md.modelVariables) + 1000
    fmu = model.start(log)
    try:
        st, _ = fh.get_real_status(fmu, [bad])
        assert st == fh.FMI_ERROR
        assert fh.set_real_status(fmu, [bad], [1.0]) == fh.FMI_ERROR
        assert str(bad) in _messages(log), log.text()
        _step_ok(fmu)
    finally:
        fmu.freeInstance()


def test_wrong_guid_returns_null(model, log):
    with pytest.raises(Exception, match="Failed to instantiate"):
        model.slave(log, guid="{00000000-0000-0000-0000-000000000000}")
    assert any(r.status >= fh.FMI_ERROR for r in log.records), "wrong GUID not logged"


@pytest.mark.parametrize("h", [0.0, -H])
def test_non_positive_step(model, log, h):
    fmu = model.start(log)
    try:
        assert fh.do_step_status(fmu, 0.0, h) == fh.FMI_ERROR
        assert log.records, "no log message for h <= 0"
        _step_ok(fmu)  # the rejected call did not advance time
    finally:
        fmu.freeInstance()


def test_wrong_communication_point(model, log):
    """currentCommunicationPoint must continue the last step (DESIGN §7)."""
    fmu = model.start(log)
    try:
        _step_ok(fmu, 0.0)
        assert fh.do_step_status(fmu, 5 * H, H) == fh.FMI_ERROR
        _step_ok(fmu, H)
    finally:
        fmu.freeInstance()


def _input_range(model, name):
    v = model.var(name)
    lo = float(v.min) if v.min is not None else None
    hi = float(v.max) if v.max is not None else None
    return lo, hi


@pytest.mark.parametrize("name", fh.SEAL_INPUTS)
def test_nan_input_rejected_previous_kept(seal, log, name):
    fmu = seal.start(log)
    try:
        vr = seal.vr(name)
        before = fmu.getReal([vr])[0]
        n0 = len(log.records)
        st = fh.set_real_status(fmu, [vr], [math.nan])
        assert st in (fh.FMI_WARNING, fh.FMI_ERROR), st
        msg = _messages(log, n0)
        assert name in msg, log.text()
        after = fmu.getReal([vr])[0]
        assert after == before, f"{name} changed from {before} to {after} by a rejected NaN"
        _step_ok(fmu)
        assert all(math.isfinite(x) for x in fmu.getReal([seal.vr(n) for n in fh.real_outputs(seal)]))
    finally:
        fmu.freeInstance()


@pytest.mark.parametrize("name", fh.SEAL_INPUTS)
def test_out_of_range_input(seal, log, name):
    """A value past the declared max: warning or error status, a message naming the variable
    and its range (min and max in the message); an error keeps the previous value, a warning
    may only clamp it into the range."""
    lo, hi = _input_range(seal, name)
    assert lo is not None and hi is not None, f"{name} declares no min/max"
    fmu = seal.start(log)
    try:
        vr = seal.vr(name)
        before = fmu.getReal([vr])[0]
        n0 = len(log.records)
        bad = hi + max(1.0, abs(hi))
        st = fh.set_real_status(fmu, [vr], [bad])
        assert st in (fh.FMI_WARNING, fh.FMI_ERROR), st
        msg = _messages(log, n0)
        assert name in msg, log.text()
        nums = _numbers(msg)
        for bound in (lo, hi):
            assert any(math.isclose(bound, x, rel_tol=1e-6, abs_tol=1e-12) for x in nums), \
                f"range bound {bound} of {name} not in message: {msg}"
        after = fmu.getReal([vr])[0]
        if st == fh.FMI_ERROR:
            assert after == before
        else:
            assert after in (before, hi), after
        _step_ok(fmu)
    finally:
        fmu.freeInstance()


def test_free_instance_after_errors_and_terminate(model, log):
    """After errors the instance still terminates and frees cleanly; a second instance works."""
    fmu = model.start(log)
    fh.do_step_status(fmu, 0.0, -1.0)
    fmu.terminate()
    assert fh.do_step_status(fmu, 0.0, H) == fh.FMI_ERROR  # terminated: illegal
    fmu.freeInstance()
    again = model.start(log)
    try:
        _step_ok(again)
    finally:
        again.freeInstance()


def test_temperature_outside_modulus_validity_warns(seal, log):
    """Inside the declared range but outside the 23-135 degC validity of E(T) (DESIGN §3): the
    value is accepted with a warning that names the variable (the physics clamps E(T))."""
    fmu = seal.start(log)
    try:
        vr = seal.vr("seal_temperature")
        value = seal.temperature_value(146.85)
        lo, hi = _input_range(seal, "seal_temperature")
        assert lo <= value <= hi, "test value outside the declared range"
        n0 = len(log.records)
        st = fh.set_real_status(fmu, [vr], [value])
        assert st == fh.FMI_WARNING, st
        assert "seal_temperature" in _messages(log, n0), log.text()
        assert fmu.getReal([vr])[0] == value
        _step_ok(fmu)
    finally:
        fmu.freeInstance()
