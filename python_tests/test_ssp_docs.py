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


def test_readme_fmpy_example_does_what_its_comment_says(tmp_path):
    if not fh.SEAL_FMU.is_file():
        pytest.skip("SealDrag.fmu not packaged")
    # The example reads target/fmu/SealDrag.fmu from where it runs: give it the FMU under test
    # there, wherever SEALDRAG_FMU_DIR points.
    (tmp_path / "target" / "fmu").mkdir(parents=True)
    (tmp_path / "target" / "fmu" / "SealDrag.fmu").write_bytes(fh.SEAL_FMU.read_bytes())
    out = run_python(readme_fmpy_example(), tmp_path)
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
    # The step and the longest fixed step the models' stiffnesses allow (cosim::step_advice).
    assert "uses 0.1 ms (0.0001 s); a fixed step up to 1 ms gives its answers" in text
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
    extension, back, _left, drag = map(float, m.groups())
    # The pedal pushed the piston out, by hand: more than the two pad clearances 2c = 0.24 mm a
    # floating caliper closes before pressure builds, less than the volume the master cylinder
    # swept past its 1 mm free travel, (20 mm / 4 - 1 mm) * pi/4 * 23.81^2 mm^2 = 1.781 cm^3,
    # spread over the pi/4 * 66.7^2 = 3494 mm^2 piston: 0.510 mm (Table 1; the lines, the hose
    # and the other wheels take some of it).
    assert 0.24 < extension < 0.510, out
    # After the release the seal pulled it part of the way back (left = extension - back by
    # the example's own arithmetic, so only `back` is checked).
    assert 0 < back < extension, out
    # Eq. 2's bound with the pedal at rest: faces*mu*R_e*(p*A + |F_seal| + 2 f_s + f_x), the
    # seal's force at most its breakaway at p = 0 (58.7 N, eq. 19 by hand, test_ssp.py) and
    # p the 2.5 kPa reservoir head on the piston (8.7 N): 2*0.38*0.1*(8.7 + 58.7 + 32) N*m.
    assert 0 <= drag <= 2 * 0.38 * 0.1 * (8.7 + 58.7 + 32), out
