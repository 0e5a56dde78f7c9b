"""Count the errors of a valgrind memcheck XML log whose stack holds our library (the FMU
binaries SealDrag.so / BrakeHydraulics.so, or libsealdrag.so); print both counts; exit 1 if
any error is ours. Errors entirely inside CPython, numpy or fmpy are reported, not failed on:
they are not this project's (scripts/valgrind-python.supp removes the known ones).

    python valgrind_ours.py memcheck.xml
"""

import sys
import xml.etree.ElementTree as ET

OURS = ("SealDrag.so", "BrakeHydraulics.so", "libsealdrag")


def main(path: str) -> int:
    root = ET.parse(path).getroot()
    errors = root.findall("error")
    ours = []
    for e in errors:
        objs = [f.findtext("obj") or "" for f in e.iter("frame")]
        if any(o.endswith(OURS) or any(x in o for x in OURS) for o in objs):
            ours.append(e)
    print(f"  robust: valgrind memcheck: {len(errors)} errors in the process, {len(ours)} with our library in the stack")
    for e in ours[:5]:
        what = e.findtext("kind"), e.findtext("what") or e.findtext("xwhat/text")
        fns = [f.findtext("fn") or "?" for f in e.iter("frame")][:8]
        print(f"    {what}: {' <- '.join(fns)}")
    return 1 if ours else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
