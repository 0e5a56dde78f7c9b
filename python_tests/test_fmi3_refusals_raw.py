"""The FMI 3.0 refusals our importer cannot send (tests/fmi3_refusals.rs has the rest): the raw
fmi3 functions of the packaged FMI 3.0 FMUs, through fmpy's ctypes bindings, with a NULL
instance, an instance already freed, and nValues different from nValueReferences. Each
returns fmi3Error and the host (this pytest process) survives; where there is an instance to
log through, the message names the function and both counts. The FMU knows its live
instances, so a freed one is refused like NULL (FMI 3.0 leaves such calls undefined; this FMU
checks them)."""

import ctypes

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave, fmi3LogMessageCallback

import fmuhelp as fh

MODELS = ["SealDrag", "BrakeHydraulics"]
ERROR = 3


class Fmu:
    def __init__(self, model, tmp_path):
        path = fh.FMU_DIR / "fmi3" / f"{model}.fmu"
        assert path.is_file(), f"{path} missing: run `sealdrag package`"
        self.md = read_model_description(str(path))
        self.messages = []

        def log(env, status, category, message):
            self.messages.append(message.decode())

        self.slave = FMU3Slave(guid=self.md.instantiationToken,
                               unzipDirectory=extract(str(path), str(tmp_path / model)),
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName="raw")
        self.slave.instantiate(loggingOn=True, logMessage=log)
        self.slave.enterInitializationMode(startTime=0.0)
        self.slave.exitInitializationMode()

    def vr(self, causality):
        return next(v.valueReference for v in self.md.modelVariables
                    if v.causality == causality and v.type == "Float64")


def status_of(call):
    try:
        return call()
    except FMICallException as e:
        return e.status


@pytest.mark.parametrize("model", MODELS)
def test_null_and_freed_instances_are_refused(model, tmp_path):
    fmu = Fmu(model, tmp_path)
    s = fmu.slave
    vr = (ctypes.c_uint32 * 1)(fmu.vr("output"))
    val = (ctypes.c_double * 1)()
    state = ctypes.c_void_p()
    ev, term, early, last = (ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(),
                             ctypes.c_double())
    calls = {
        "fmi3DoStep": lambda c: s.fmi3DoStep(c, 0.0, 1e-4, True, ctypes.byref(ev),
                                             ctypes.byref(term), ctypes.byref(early),
                                             ctypes.byref(last)),
        "fmi3GetFloat64": lambda c: s.fmi3GetFloat64(c, vr, 1, val, 1),
        "fmi3SetFloat64": lambda c: s.fmi3SetFloat64(c, vr, 1, val, 1),
        "fmi3GetFMUState": lambda c: s.fmi3GetFMUState(c, ctypes.byref(state)),
        "fmi3EnterInitializationMode": lambda c: s.fmi3EnterInitializationMode(
            c, False, 0.0, 0.0, False, 0.0),
        "fmi3Terminate": lambda c: s.fmi3Terminate(c),
        "fmi3Reset": lambda c: s.fmi3Reset(c),
    }
    n0 = len(fmu.messages)
    for name, call in calls.items():
        assert status_of(lambda: call(None)) == ERROR, f"{name}(NULL)"
    # no instance, so no callback to log through: nothing reaches this instance's logger
    assert fmu.messages[n0:] == []
    # freed: the old pointer is no instance any more
    freed = s.component
    s.fmi3FreeInstance(freed)  # not freeInstance(): that also unloads the library
    for name, call in calls.items():
        assert status_of(lambda: call(freed)) == ERROR, f"{name}(freed instance)"
    s.fmi3FreeInstance(freed)  # a second free changes nothing
    s.fmi3FreeInstance(None)
    s.freeLibrary()


@pytest.mark.parametrize("model", MODELS)
def test_nvalues_mismatch_is_refused_and_named(model, tmp_path):
    fmu = Fmu(model, tmp_path)
    s = fmu.slave
    vals = (ctypes.c_double * 3)()
    for fname, call, causality in [("fmi3GetFloat64", s.fmi3GetFloat64, "output"),
                                   ("fmi3SetFloat64", s.fmi3SetFloat64, "input")]:
        vr = (ctypes.c_uint32 * 2)(fmu.vr(causality), fmu.vr(causality))
        n0 = len(fmu.messages)
        assert status_of(lambda: call(s.component, vr, 2, vals, 3)) == ERROR
        text = " | ".join(fmu.messages[n0:])
        # Two scalar value references hold two values (a getter counts an array output's
        # length; what a setter reaches is scalar).
        held = {"fmi3GetFloat64": "the 2 value references hold 2 values",
                "fmi3SetFloat64": "nValueReferences = 2"}[fname]
        assert f"{fname}: nValues = 3 but {held}" in text, text
        n0 = len(fmu.messages)
        assert status_of(lambda: call(s.component, vr, 2, vals, 1)) == ERROR
        text = " | ".join(fmu.messages[n0:])
        assert f"nValues = 1 but {held}" in text, text
    # still usable
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-4)
    s.terminate()
    s.freeInstance()
