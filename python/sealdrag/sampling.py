"""Monte Carlo and Latin hypercube samples of parameter tolerances, as tables for
:func:`sealdrag.sweep`.

A tolerance is ``(kind, *args)``:

- ``("normal", mean, sd)``: normal, truncated at 3 sd (a drawing's tolerance is a band);
- ``("uniform", low, high)``;
- ``("triangular", low, mode, high)``.

Both samplers draw points in the unit cube (plain random or Latin hypercube, scipy.stats.qmc)
and map each column through the inverse CDF of its distribution.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats
from scipy.stats import qmc

# Default tolerances of the quantities issue 15 names, around the library's defaults
# (`sealdrag params`). They are assumptions for a first study, not a drawing's values:
# replace them with the caliper's own.
DEFAULT_TOLERANCES: dict[str, tuple] = {
    "seal_squeeze": ("normal", 0.20, 0.015),  # installation squeeze, 20 % +-4.5 % (3 sd)
    "groove_chamfer_width_m": ("uniform", 0.3e-3, 0.5e-3),  # roll-back chamfer 0.4 +-0.1 mm
    "seal_modulus_factor": ("normal", 1.0, 0.05),  # compound batch scatter of E(T)
    "dry_friction_coefficient": ("uniform", 0.05, 0.07),  # f_c 0.06 +-0.01
    "pad_contact_stiffness": ("normal", 3.4e7, 3.4e6),  # K_p 34 MN/m +-30 % (3 sd)
    "temperature_c": ("uniform", 23.0, 80.0),  # seal/fluid temperature, ambient to warm
}


def _dist(name: str, spec: Sequence):
    kind, *a = spec
    if kind == "normal" and len(a) == 2 and a[1] > 0:
        return stats.truncnorm(-3.0, 3.0, loc=a[0], scale=a[1])
    if kind == "uniform" and len(a) == 2 and a[1] > a[0]:
        return stats.uniform(loc=a[0], scale=a[1] - a[0])
    if kind == "triangular" and len(a) == 3 and a[0] <= a[1] <= a[2] and a[2] > a[0]:
        return stats.triang((a[1] - a[0]) / (a[2] - a[0]), loc=a[0], scale=a[2] - a[0])
    raise ValueError(
        f"tolerance {name}={tuple(spec)!r}: expected ('normal', mean, sd>0), "
        "('uniform', low, high>low) or ('triangular', low, mode, high)"
    )


def _map(u: np.ndarray, tolerances: Mapping[str, Sequence]) -> pd.DataFrame:
    cols = {n: _dist(n, spec).ppf(u[:, j]) for j, (n, spec) in enumerate(tolerances.items())}
    return pd.DataFrame(cols)


def monte_carlo(n: int, tolerances: Mapping[str, Sequence] | None = None,
                seed: int | None = 0) -> pd.DataFrame:
    """``n`` independent random draws of ``tolerances`` (default DEFAULT_TOLERANCES)."""
    tol = dict(tolerances or DEFAULT_TOLERANCES)
    u = np.random.default_rng(seed).random((n, len(tol)))
    return _map(u, tol)


def latin_hypercube(n: int, tolerances: Mapping[str, Sequence] | None = None,
                    seed: int | None = 0) -> pd.DataFrame:
    """``n`` Latin hypercube points of ``tolerances``: each parameter's range is cut into
    ``n`` equally likely strata with one point in each, so few runs cover every tolerance."""
    tol = dict(tolerances or DEFAULT_TOLERANCES)
    u = qmc.LatinHypercube(d=len(tol), rng=np.random.default_rng(seed)).random(n)
    return _map(u, tol)


def parse_tolerance(text: str) -> tuple[str, tuple]:
    """``NAME=normal:MEAN:SD`` / ``NAME=uniform:LOW:HIGH`` / ``NAME=triangular:LOW:MODE:HIGH``
    (the CLI's ``--tolerance``)."""
    name, sep, rest = text.partition("=")
    parts = rest.split(":")
    if not sep or len(parts) < 3:
        raise ValueError(f"--tolerance {text!r}: expected NAME=KIND:A:B[:C]")
    try:
        spec = (parts[0], *map(float, parts[1:]))
    except ValueError:
        raise ValueError(f"--tolerance {text!r}: the numbers after the kind must be numbers")
    _dist(name.strip(), spec)
    return name.strip(), spec
