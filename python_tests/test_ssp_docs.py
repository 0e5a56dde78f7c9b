"""The user-facing examples run as written and do what they say (issue 14): the README's fmpy
example (step inputs, so the seal breaks away) and the closed-loop example shipped in each FMU's
documentation; and documentation/index.html holds what a user needs to wire the FMU: the
connections with units, the communication step, what a discard means, the paper's citation."""

import html
import re
import subprocess
import sys
import zipfile

import pytest

import fmuhelp as fh

SEED_TITLE = ("Piston Retraction-Induced Braking Drag Mechanism of Commercial Vehicle Disc Brake "
              "Under Dynamic Working Conditions")


def readme_fmpy_example() -> str:
    text = (fh.REPO / "README.md").read_text()
    m = re.search(r"### fmpy example\n\n```python\n(.*?)```", text, re.S)
    assert m, "README has no fmpy example block"
    return m.group(1)


def run_python(code: str, cwd) -> str:
    p = subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def test_readme_fmpy_example_does_what_its_comment_says():
    if fh.FMU_DIR != fh.REPO / "target" / "fmu":
        pytest.skip("the README example reads target/fmu/SealDrag.fmu")
    if not fh.SEAL_FMU.is_file():
        pytest.skip("SealDrag.fmu not packaged")
    out = run_python(readme_fmpy_example(), fh.REPO)
    m = re.search(r"sliding in (\d+) of (\d+) steps; friction (\S+) to (\S+) N; "
                  r"stuck at the end: (\w+); retraction (\S+) mm", out)
    assert m, out
    sliding, steps = int(m[1]), int(m[2])
    fmin, fmax, stuck_end, retraction = float(m[3]), float(m[4]), m[5], float(m[6])
    # "breaks away and slides during the extension": some steps slide, not all.
    assert 0 < sliding < steps, out
    # "grips it again on retraction (the friction changes sign)".
    assert stuck_end == "True" and fmin < 0 < fmax, out
    # 60 ms back at 10 mm/s: retraction is the travel back from the furthest point, 0.6 mm.
    assert abs(retraction - 0.6) < 0.005, out


def documentation(fmu) -> tuple[str, str]:
    with zipfile.ZipFile(fmu) as z:
        return (z.read("documentation/index.html").decode(),
                z.read("documentation/closed_loop_example.py").decode())


@pytest.mark.parametrize("fmu", [fh.SEAL_FMU, fh.HYD_FMU], ids=lambda p: p.stem)
def test_documentation_tells_how_to_wire_step_and_cite(fmu):
    if not fmu.is_file():
        pytest.skip(f"{fmu} not packaged")
    page, example = documentation(fmu)
    text = html.unescape(re.sub(r"<[^>]+>", " ", page))
    text = re.sub(r"\s+", " ", text)
    # The three connections with their unit, as the SSP declares them.
    for a, b, unit in [("BrakeHydraulics.piston_velocity", "SealDrag.piston_velocity", "m/s"),
                       ("BrakeHydraulics.caliper_pressure", "SealDrag.seal_pressure", "Pa"),
                       ("SealDrag.friction_force", "BrakeHydraulics.seal_force", "N")]:
        assert f"{a} {b} {unit} " in text, (a, b)
    assert "<svg" in page, "a diagram"
    assert "positive towards the disc" in text
    assert "Use 0.1 ms (0.0001 s)" in text
    assert "fmi2Discard" in text and "fmi2SetFMUstate" in text
    # The example shown is the example shipped.
    shown = re.search(r"<pre><code>(.*?)</code></pre>", page, re.S)
    assert shown and html.unescape(shown[1]) == example
    # The paper's citation: the title as the seed file gives it.
    assert SEED_TITLE in text


def test_closed_loop_example_in_the_fmu_runs_as_written(tmp_path):
    for fmu in (fh.SEAL_FMU, fh.HYD_FMU):
        if not fmu.is_file():
            pytest.skip(f"{fmu} not packaged")
        (tmp_path / fmu.name).write_bytes(fmu.read_bytes())
    _, example = documentation(fh.SEAL_FMU)
    assert example == documentation(fh.HYD_FMU)[1]
    out = run_python(example, tmp_path)
    m = re.search(r"extension (\S+) mm, came back (\S+) mm, left (\S+) mm, "
                  r"drag torque (\S+) N\.m", out)
    assert m, out
    extension, back, left, drag = map(float, m.groups())
    # The pedal pushed the piston out; after the release the seal pulled it part of the way back.
    assert extension > 0.01, out
    assert 0 < back < extension and abs(back + left - extension) < 1e-3, out
    assert drag >= 0, out
