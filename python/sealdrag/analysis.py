"""What decides drag in a sweep: rank correlations and figures of a :func:`sealdrag.sweep`
table. Only the table's numbers are used; nothing is run again."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd
from scipy import stats

from ._sweep import EXTRA_COLUMNS

_NOT_PARAMS = {"sample", "condition", "drag", "drag_reason", "drag_torque_nm", "error",
               *EXTRA_COLUMNS}


def parameters(df: pd.DataFrame) -> list[str]:
    """The parameter columns of a sweep table that vary."""
    return [c for c in df.columns if c not in _NOT_PARAMS and df[c].nunique(dropna=True) > 1]


def _prcc(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Partial rank correlation of each column of ``x`` with ``y``: the Pearson correlation of
    the rank residuals after a linear fit on the other columns' ranks (Marino et al. 2008)."""
    r = np.column_stack([stats.rankdata(c) for c in x.T])
    ry = stats.rankdata(y)
    out = np.full(r.shape[1], np.nan)
    if np.ptp(ry) == 0:
        return out
    for j in range(r.shape[1]):
        others = np.column_stack([np.ones(len(ry)), np.delete(r, j, axis=1)])
        res_x = r[:, j] - others @ np.linalg.lstsq(others, r[:, j], rcond=None)[0]
        res_y = ry - others @ np.linalg.lstsq(others, ry, rcond=None)[0]
        if np.std(res_x) > 0 and np.std(res_y) > 0:
            out[j] = np.corrcoef(res_x, res_y)[0, 1]
    return out


def ranking(df: pd.DataFrame, by_condition: bool = False) -> pd.DataFrame:
    """Which parameters decide drag: for each varying parameter, Spearman's rank correlation
    and the PRCC with the verdict (``drag`` as 0/1) and with ``drag_torque_nm``, over all
    rows (or per condition), strongest first by |PRCC with drag|, then with torque. Failed
    runs (``error``) are left out. NaN where an output does not vary."""
    ok = df[df["error"].isna()] if "error" in df else df
    params = parameters(ok)
    groups = ok.groupby("condition", sort=False) if by_condition else [("all", ok)]
    rows = []
    for cond, g in groups:
        if len(g) < 3 or not params:
            continue
        x = g[params].to_numpy(float)
        for target in ("drag", "drag_torque_nm"):
            y = g[target].astype(float).to_numpy()
            prcc = _prcc(x, y) if len(g) > len(params) + 1 else np.full(len(params), np.nan)
            for j, p in enumerate(params):
                rho = (stats.spearmanr(x[:, j], y).statistic
                       if np.ptp(y) > 0 and np.ptp(x[:, j]) > 0 else np.nan)
                rows.append({"condition": cond, "parameter": p, "target": target,
                             "spearman": rho, "prcc": prcc[j]})
    if not rows:
        return pd.DataFrame(columns=["condition", "parameter", "spearman_drag", "prcc_drag",
                                     "spearman_drag_torque_nm", "prcc_drag_torque_nm"])
    long = pd.DataFrame(rows)
    wide = long.pivot_table(index=["condition", "parameter"], columns="target",
                            values=["spearman", "prcc"], dropna=False)
    wide.columns = [f"{a}_{b}" for a, b in wide.columns]
    wide = wide.reset_index()
    for c in ("spearman_drag", "prcc_drag", "spearman_drag_torque_nm", "prcc_drag_torque_nm"):
        if c not in wide:
            wide[c] = np.nan
    key = (wide["prcc_drag"].abs().fillna(-1), wide["prcc_drag_torque_nm"].abs().fillna(-1))
    wide = wide.assign(_k1=key[0], _k2=key[1]).sort_values(
        ["condition", "_k1", "_k2"], ascending=[True, False, False])
    return wide.drop(columns=["_k1", "_k2"]).reset_index(drop=True)[
        ["condition", "parameter", "prcc_drag", "spearman_drag", "prcc_drag_torque_nm",
         "spearman_drag_torque_nm"]]


def _binned(g: pd.DataFrame, p: str, bins: int) -> pd.DataFrame:
    """Drag probability and mean torque against ``p``: per value on a grid (few distinct
    values), else per quantile bin (Monte Carlo)."""
    x = g[p].astype(float)
    key = x if x.nunique() <= bins else pd.qcut(x, bins, duplicates="drop")
    s = g.assign(_k=key, _d=g["drag"].astype(float)).groupby("_k", observed=True)
    return pd.DataFrame({"x": s[p].mean(), "p_drag": s["_d"].mean(),
                         "torque": s["drag_torque_nm"].mean(), "n": s.size()})


def plot(df: pd.DataFrame, out_dir, params: Sequence[str] | None = None, bins: int = 8,
         formats: Sequence[str] = ("svg", "png"), torque_limit_nm: float = 5.0) -> list[Path]:
    """One figure, a panel per parameter: drag probability (left axis, per condition) and
    mean drag torque (right axis, dashed, with the 5 N.m verdict limit) against the
    parameter. Written as ``sweep_drag.<fmt>`` into ``out_dir``; returns the paths."""
    import matplotlib
    import matplotlib.ticker

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = df[df["error"].isna()] if "error" in df else df
    params = list(params or parameters(ok))
    if not params:
        raise ValueError("plot: no parameter varies in this table")
    ncol = min(3, len(params))
    nrow = -(-len(params) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 3.4 * nrow), squeeze=False,
                             layout="constrained")
    twins = []
    for ax, p in zip(axes.flat, params):
        tx = ax.twinx()
        twins.append(tx)
        for k, (cond, g) in enumerate(ok.groupby("condition", sort=False)):
            b = _binned(g, p, bins)
            color = f"C{k % 10}"
            ax.plot(b["x"], b["p_drag"], "o-", color=color, label=f"{cond}: P(drag)")
            tx.plot(b["x"], b["torque"], "s--", color=color, alpha=0.6, ms=3,
                    label=f"{cond}: torque")
        tx.axhline(torque_limit_nm, color="0.4", lw=0.8, ls=":")
        tx.set_ylim(bottom=0.0)
        ax.set_ylim(-0.05, 1.05)
        ax.set_xlabel(p)
        # metre-sized tolerances (4e-4 m) would print as long, overlapping decimals
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(5))
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 4), useOffset=False)
        ax.set_ylabel("drag probability")
        tx.set_ylabel("mean drag torque [N·m]")
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(params):]:
        ax.set_visible(False)
    h1, l1 = axes.flat[0].get_legend_handles_labels()
    h2, l2 = twins[0].get_legend_handles_labels()
    fig.legend(h1 + h2, l1 + l2, loc="outside lower center", ncol=min(4, len(l1)), fontsize="small",
               frameon=False)
    fig.suptitle("Drag verdict against each parameter "
                 "(dashed: mean torque, dotted: 5 N·m limit)")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        path = out / f"sweep_drag.{fmt}"
        fig.savefig(path, dpi=120)
        paths.append(path)
    plt.close(fig)
    return paths
