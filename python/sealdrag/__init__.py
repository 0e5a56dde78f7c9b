"""sealdrag for Python: sweeps and Monte Carlo of the disc-brake drag assessment on Dask.

Every point runs in the Rust closed loop of ``sealdrag assess`` (the compiled ``_core``
extension); this package builds the parameter sets, distributes them and analyses the table.

    import sealdrag
    df = sealdrag.sweep(grid={"seal_squeeze": [0.15, 0.20, 0.25]})
    df = sealdrag.sweep(samples=sealdrag.latin_hypercube(200), scheduler="tcp://host:8786")
    sealdrag.ranking(df); sealdrag.plot(df, "out/sweep")
"""

from ._sweep import conditions_json, grid_rows, param_names, point_defaults, sweep
from .analysis import parameters, plot, ranking
from .sampling import DEFAULT_TOLERANCES, TOLERANCE_SOURCES, latin_hypercube, monte_carlo

__all__ = [
    "DEFAULT_TOLERANCES",
    "TOLERANCE_SOURCES",
    "conditions_json",
    "grid_rows",
    "latin_hypercube",
    "monte_carlo",
    "param_names",
    "parameters",
    "plot",
    "point_defaults",
    "ranking",
    "sweep",
]
