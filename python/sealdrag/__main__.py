"""``python -m sealdrag``: sweeps and Monte Carlo of the drag assessment on Dask.

    python -m sealdrag sweep --grid seal_squeeze=0.15,0.2,0.25 --out out/sweep
    python -m sealdrag sweep --lhs 200 --scheduler tcp://host:8786 --out out/mc
    python -m sealdrag params

``sweep`` writes sweep.parquet (one row per sample and condition), ranking.csv (what decides
drag) and sweep_drag.svg/.png (drag probability and torque against each parameter).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from . import _sweep, analysis, sampling


def _axis(text: str) -> tuple[str, list[float]]:
    name, sep, values = text.partition("=")
    try:
        vs = [float(v) for v in values.split(",") if v.strip()]
    except ValueError:
        vs = []
    if not sep or not vs:
        raise argparse.ArgumentTypeError(f"{text!r}: expected NAME=V1,V2,...")
    return name.strip(), vs


def _samples(args) -> pd.DataFrame | None:
    tol = dict(args.tolerance) if args.tolerance else None
    if args.samples:
        p = Path(args.samples)
        return pd.read_parquet(p) if p.suffix == ".parquet" else pd.read_csv(p)
    if args.monte_carlo:
        return sampling.monte_carlo(args.monte_carlo, tol, seed=args.seed)
    if args.lhs:
        return sampling.latin_hypercube(args.lhs, tol, seed=args.seed)
    return None


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m sealdrag", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    sub.add_parser("params", help="list the names a sweep may set")
    s = sub.add_parser("sweep", help="run a grid or a sample table on Dask")
    s.add_argument("--grid", action="append", type=_axis, default=[], metavar="NAME=V1,V2,...",
                   help="a full-factorial axis (repeatable)")
    src = s.add_mutually_exclusive_group()
    src.add_argument("--samples", metavar="FILE", help="a CSV or Parquet table of parameter sets")
    src.add_argument("--monte-carlo", type=int, metavar="N", help="N random tolerance draws")
    src.add_argument("--lhs", type=int, metavar="N", help="N Latin hypercube tolerance points")
    s.add_argument("--tolerance", action="append", type=_tolerance, metavar="NAME=KIND:A:B",
                   help="a tolerance for --monte-carlo/--lhs (repeatable; default: "
                        + ", ".join(sampling.DEFAULT_TOLERANCES) + ")")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--conditions", metavar="FILE.json",
                   help="a conditions file (default: the paper's Table 5)")
    s.add_argument("--scheduler", metavar="tcp://HOST:8786",
                   help="a running Dask scheduler (default: a LocalCluster)")
    s.add_argument("--workers", type=int, help="LocalCluster workers (default: CPU count)")
    d = _sweep.point_defaults()
    s.add_argument("--step", type=float,
                   help=f"communication step [s] (default {d['step_s']:g})")
    s.add_argument("--max-settle", type=float,
                   help=f"longest settle time [s] (default {d['max_settle_s']:g})")
    s.add_argument("--temperature", type=float,
                   help=f"seal temperature [degC] (default {d['temperature_c']:g})")
    s.add_argument("--backend", choices=["in-process", "fmu"], default="in-process")
    s.add_argument("--fmu-dir", help="folder of the packaged FMUs (--backend fmu)")
    s.add_argument("--out", default="out/sweep", help="output folder (default out/sweep)")
    s.add_argument("--no-progress", action="store_true")
    return ap


def _tolerance(text: str):
    try:
        return sampling.parse_tolerance(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e))


def run_sweep(args) -> int:
    df = _sweep.sweep(grid=dict(args.grid) or None, samples=_samples(args),
                      conditions=args.conditions, scheduler=args.scheduler,
                      n_workers=args.workers, step_s=args.step, max_settle_s=args.max_settle,
                      temperature_c=args.temperature, backend=args.backend,
                      fmu_dir=args.fmu_dir, progress=not args.no_progress)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    df.to_parquet(out / "sweep.parquet", index=False)
    written = [out / "sweep.parquet"]
    rank = analysis.ranking(df)
    rank.to_csv(out / "ranking.csv", index=False, float_format="%.4f")
    written.append(out / "ranking.csv")
    if analysis.parameters(df):
        written += analysis.plot(df, out)
    failed = int(df["error"].notna().sum())
    summary = df.groupby("condition", sort=False).agg(
        runs=("drag", "size"), drag=("drag", "sum"), torque_max_nm=("drag_torque_nm", "max"))
    print(summary.to_string())
    if not rank.empty:
        print("\nwhat decides drag (PRCC, Spearman):")
        print(rank.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    print(f"\n{len(df)} runs, {failed} failed; wrote " + ", ".join(map(str, written)))
    return 1 if failed else 0


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "params":
            print("\n".join(_sweep.param_names()))
            return 0
        return run_sweep(args)
    except (ValueError, OSError) as e:  # a user's mistake: one line, no traceback
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
