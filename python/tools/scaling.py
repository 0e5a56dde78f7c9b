"""Wall time of one Latin hypercube sweep on a LocalCluster of 1 and of 2 workers (issue 15:
"a sweep must scale with workers"). Run from the repository root with the package installed:

    .venv/bin/python python/tools/scaling.py --samples 40 --out out/scaling

Each sample runs one short condition (python_tests/test_sweep_dask.py's) so the measurement
takes minutes, not hours; prints the times and the ratio, writes scaling.json and scaling.png.
Beside the wall time it reports the CPU seconds each worker process used: on a machine whose
cores are busy with other work, the wall-time ratio shows what the machine granted, and the
CPU split shows whether the sweep itself divided the work.
"""

import argparse
import json
import time
from pathlib import Path

import psutil
from dask.distributed import Client, LocalCluster

import sealdrag

SHORT = [{
    "name": "short apply", "initial_speed_kmh": 30.0, "final_speed_kmh": 20.0,
    "speed_range_kmh": 10.0, "max_decel_mps2": 0.6, "max_pedal_mm": 14.52,
    "avg_pedal_rate_mmps": 48.4, "braking_time_s": 0.8, "apply_cycles": 1,
}]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=40)
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--max-settle", type=float, default=1.0)
    ap.add_argument("--out", default="out/scaling")
    a = ap.parse_args()
    samples = sealdrag.latin_hypercube(a.samples, seed=0)
    times, cpu = {}, {}
    for w in a.workers:
        t0 = time.perf_counter()
        with LocalCluster(n_workers=w, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            df = sealdrag.sweep(samples=samples, conditions=SHORT, scheduler=client,
                                max_settle_s=a.max_settle, progress=False)
            used = client.run(lambda: sum(psutil.Process().cpu_times()[:2]))
        times[w] = time.perf_counter() - t0  # cluster start and stop included
        cpu[w] = sorted(used.values())
        print(f"{w} worker(s): {times[w]:.1f} s wall for {len(df)} runs "
              f"({int(df['error'].notna().sum())} failed, {int(df['drag'].sum())} drag); "
              f"CPU per worker {', '.join(f'{c:.1f}' for c in cpu[w])} s")
    base = a.workers[0]
    for w in a.workers[1:]:
        print(f"speed-up {base} -> {w} workers: {times[base] / times[w]:.2f}x")
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "scaling.json").write_text(json.dumps({"samples": a.samples, "seconds": times,
                                                     "worker_cpu_s": cpu}))
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4.5, 3.2), layout="constrained")
    ax.bar([str(w) for w in times], list(times.values()), color="C0")
    for k, (w, t) in enumerate(times.items()):
        ax.text(k, t, f"{t:.0f} s", ha="center", va="bottom")
    ax.set_xlabel("dask workers (LocalCluster, 1 thread each)")
    ax.set_ylabel("wall time [s]")
    ax.set_title(f"{a.samples} LHS samples x 1 short condition")
    fig.savefig(out / "scaling.png", dpi=120)


if __name__ == "__main__":
    main()
