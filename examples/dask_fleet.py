"""A fleet assessment as a Dask map/reduce (dask.distributed).

map    = one retrofit comparison per task log (wbv.fleet_task), on the workers;
reduce = operators' days and the fleet summary (wbv.fleet_reduce), on the client.

The result is identical to `wbv fleet FLEET.toml --format json` on one machine.
Run from the repository root after `pip install ./python "dask[distributed]"`:

    python examples/dask_fleet.py                      # examples/fleet.toml, local cluster
    python examples/dask_fleet.py FLEET.toml tcp://scheduler:8786

See docs/scale.md for the measured per-log cost and the same map/reduce as
Slurm or Kubernetes array jobs with the CLI alone.
"""

import sys
import time

from dask.distributed import Client, LocalCluster

import wbv


def main(fleet_path="examples/fleet.toml", scheduler=None):
    cluster = None
    if scheduler is None:
        # processes, one thread each: wbv releases the GIL, so threads would
        # also run in parallel; processes show the multi-machine case
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True)
        scheduler = cluster
    with Client(scheduler) as client:
        plan = wbv.fleet_plan(fleet_path)
        print(f"{len(plan)} tasks on {client}")
        t0 = time.perf_counter()
        futures = client.map(
            wbv.fleet_task, [fleet_path] * len(plan), [t["index"] for t in plan], pure=False
        )
        results = client.gather(futures)  # small dicts, a few kB per seat x mass
        fleet = wbv.fleet_reduce(fleet_path, results)
        print(f"map + reduce in {time.perf_counter() - t0:.1f} s")
    if cluster is not None:
        cluster.close()
    for s in sorted(fleet["summary"], key=lambda s: s["rank"]):
        print(
            f"#{s['rank']} {s['seat']:<12} mean A(8) {s['mean_a8']:.3f} m/s^2, "
            f"{s['at_or_above_eav']}/{s['operators']} shifts at or above the EAV"
        )
    return fleet


if __name__ == "__main__":
    main(*sys.argv[1:3])
