"""A minimal raw-ctypes FMI 2.0 co-simulation host for the robustness tests (issue 13): one
loaded library, any number of instances, no fmpy between the test and the C ABI. ctypes
releases the GIL for every foreign call, so instances stepped from Python threads really run
in parallel.

Run as a script it is the second process of the cross-process state test:
    python robust_raw.py continue <so> <guid> <blob file> <inputs json>
prints the outputs of the continued steps as JSON (hex of the float bits).
"""

from __future__ import annotations

import ctypes as C
import json
import sys
from pathlib import Path

OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3


class Callbacks(C.Structure):
    _fields_ = [("logger", C.c_void_p), ("allocateMemory", C.c_void_p),
                ("freeMemory", C.c_void_p), ("stepFinished", C.c_void_p),
                ("componentEnvironment", C.c_void_p)]


class Lib:
    """The FMU binary, loaded once (RTLD_LOCAL), with the signatures the tests call."""

    def __init__(self, so: str | Path):
        self.so = str(so)
        L = C.CDLL(self.so)
        self.L = L
        comp, st = C.c_void_p, C.c_int
        L.fmi2Instantiate.restype = comp
        L.fmi2Instantiate.argtypes = [C.c_char_p, C.c_int, C.c_char_p, C.c_char_p,
                                      C.POINTER(Callbacks), C.c_int, C.c_int]
        L.fmi2FreeInstance.argtypes = [comp]
        L.fmi2FreeInstance.restype = None
        L.fmi2SetupExperiment.argtypes = [comp, C.c_int, C.c_double, C.c_double, C.c_int, C.c_double]
        for f in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate"):
            getattr(L, f).argtypes = [comp]
        L.fmi2SetReal.argtypes = [comp, C.POINTER(C.c_uint), C.c_size_t, C.POINTER(C.c_double)]
        L.fmi2GetReal.argtypes = [comp, C.POINTER(C.c_uint), C.c_size_t, C.POINTER(C.c_double)]
        L.fmi2DoStep.argtypes = [comp, C.c_double, C.c_double, C.c_int]
        L.fmi2GetFMUstate.argtypes = [comp, C.POINTER(C.c_void_p)]
        L.fmi2SetFMUstate.argtypes = [comp, C.c_void_p]
        L.fmi2FreeFMUstate.argtypes = [comp, C.POINTER(C.c_void_p)]
        L.fmi2SerializedFMUstateSize.argtypes = [comp, C.c_void_p, C.POINTER(C.c_size_t)]
        L.fmi2SerializeFMUstate.argtypes = [comp, C.c_void_p, C.c_char_p, C.c_size_t]
        L.fmi2DeSerializeFMUstate.argtypes = [comp, C.c_char_p, C.c_size_t, C.POINTER(C.c_void_p)]
        for f in ("fmi2SetupExperiment", "fmi2SetReal", "fmi2GetReal", "fmi2DoStep",
                  "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
                  "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                  "fmi2DeSerializeFMUstate", "fmi2EnterInitializationMode",
                  "fmi2ExitInitializationMode", "fmi2Terminate"):
            getattr(L, f).restype = st
        self.cb = Callbacks()  # NULL logger: the FMU must work without one


class Inst:
    """One instance on a loaded Lib."""

    def __init__(self, lib: Lib, guid: str, name: str = "raw"):
        self.lib, self.L = lib, lib.L
        self.c = self.L.fmi2Instantiate(name.encode(), 1, guid.encode(), b"file:///nonexistent",
                                        C.byref(lib.cb), 0, 0)
        if not self.c:
            raise RuntimeError("fmi2Instantiate returned NULL")

    def init(self, start: dict[int, float] | None = None, t0: float = 0.0) -> None:
        assert self.L.fmi2SetupExperiment(self.c, 0, 0.0, t0, 0, 0.0) == OK
        for vr, x in (start or {}).items():
            assert self.set(vr, x) == OK
        assert self.L.fmi2EnterInitializationMode(self.c) == OK
        assert self.L.fmi2ExitInitializationMode(self.c) == OK

    def set(self, vr: int, x: float) -> int:
        return self.L.fmi2SetReal(self.c, (C.c_uint * 1)(vr), 1, (C.c_double * 1)(x))

    def get(self, vrs: list[int]) -> list[float]:
        out = (C.c_double * len(vrs))()
        assert self.L.fmi2GetReal(self.c, (C.c_uint * len(vrs))(*vrs), len(vrs), out) <= WARNING
        return list(out)

    def step(self, t: float, h: float) -> int:
        return self.L.fmi2DoStep(self.c, t, h, 1)

    def serialize(self) -> bytes:
        st = C.c_void_p()
        assert self.L.fmi2GetFMUstate(self.c, C.byref(st)) == OK
        n = C.c_size_t()
        assert self.L.fmi2SerializedFMUstateSize(self.c, st, C.byref(n)) == OK
        buf = C.create_string_buffer(n.value)
        assert self.L.fmi2SerializeFMUstate(self.c, st, buf, n.value) == OK
        assert self.L.fmi2FreeFMUstate(self.c, C.byref(st)) == OK
        return buf.raw

    def restore(self, blob: bytes) -> int:
        st = C.c_void_p()
        s = self.L.fmi2DeSerializeFMUstate(self.c, blob, len(blob), C.byref(st))
        if s != OK:
            return s
        s = self.L.fmi2SetFMUstate(self.c, st)
        self.L.fmi2FreeFMUstate(self.c, C.byref(st))
        return s

    def free(self) -> None:
        if self.c:
            self.L.fmi2FreeInstance(self.c)
            self.c = None


def run_inputs(inst: Inst, t: float, rows: list[tuple[float, dict[int, float]]],
               out_vrs: list[int]) -> list[list[str]]:
    """Set each row's inputs, step by its h; the outputs after each step as float hex."""
    res = []
    for h, inputs in rows:
        for vr, x in inputs.items():
            assert inst.set(vr, x) == OK
        s = inst.step(t, h)
        assert s <= WARNING, f"step at t = {t}: status {s}"
        t += h
        res.append([x.hex() for x in inst.get(out_vrs)])
    return res


def _continue_main(so: str, guid: str, blob_file: str, inputs_json: str) -> None:
    spec = json.loads(Path(inputs_json).read_text())
    inst = Inst(Lib(so), guid, "process-b")
    assert inst.restore(Path(blob_file).read_bytes()) == OK, "state refused in process B"
    rows = [(h, {int(k): v for k, v in d.items()}) for h, d in spec["rows"]]
    print(json.dumps(run_inputs(inst, spec["t"], rows, spec["out_vrs"])))
    inst.free()


if __name__ == "__main__":
    if len(sys.argv) == 6 and sys.argv[1] == "continue":
        _continue_main(*sys.argv[2:])
    else:
        sys.exit(__doc__)
