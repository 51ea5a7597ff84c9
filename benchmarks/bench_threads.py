"""BLAS threads against problem size: eig, solve and matmul at 1 and at N threads.

    python benchmarks/bench_threads.py                 # the machine as it is
    python benchmarks/bench_threads.py --load 2        # with 2 busy processes beside it

Times each dense operation on n × n matrices, n = 50 ... 2000, with the BLAS pool limited
(threadpoolctl) to 1 thread and to each larger count up to the cores available, and prints
the ratio of each to the 1-thread time measured in the same run (below 1: threads help).
``--load K`` starts K processes that spin on the CPU for the whole run, the situation of a
machine shared with other work (a test suite, other users), where a BLAS pool as large as
the machine waits on cores it does not get. Wall time is the measure (the best of several
repeats); CPU time is printed beside it, as its rise with threads is the cost to the others.
The numbers behind `flexloads.threads.SERIAL_BELOW` are in that module's docstring.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import time

import numpy as np
import scipy.linalg
from threadpoolctl import threadpool_limits

SIZES = (50, 100, 200, 400, 800, 1200, 2000)


def _spin(stop):  # a busy process: the load of another job on the machine
    while not stop.is_set():
        sum(i * i for i in range(10_000))


def _operations(n: int, rng: np.random.Generator):
    A = rng.standard_normal((n, n))
    S = A @ A.T + n * np.eye(n)
    b = rng.standard_normal((n, 4))
    return {
        "eig": lambda: scipy.linalg.eig(A, right=True),
        "eigh": lambda: scipy.linalg.eigh(S, np.eye(n) + 0.1 * np.diag(np.arange(n) / n)),
        "solve": lambda: scipy.linalg.solve(A, b),
        "matmul": lambda: A @ A,
    }


def _best(function, budget: float) -> tuple[float, float]:
    """Best wall and CPU time of repeated calls within about `budget` seconds."""
    wall, cpu = np.inf, np.inf
    start = time.perf_counter()
    repeats = 0
    while repeats < 3 or (time.perf_counter() - start < budget and repeats < 50):
        w0, c0 = time.perf_counter(), time.process_time()
        function()
        wall = min(wall, time.perf_counter() - w0)
        cpu = min(cpu, time.process_time() - c0)
        repeats += 1
    return wall, cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--load", type=int, default=0, help="busy processes beside (0)")
    parser.add_argument("--sizes", default=",".join(map(str, SIZES)), help="n, comma-separated")
    parser.add_argument("--budget", type=float, default=0.5, help="s per measurement (0.5)")
    args = parser.parse_args()
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    counts = list(range(1, (cores or 1) + 1))
    stop = multiprocessing.Event()
    workers = [multiprocessing.Process(target=_spin, args=(stop,)) for _ in range(args.load)]
    for w in workers:
        w.start()
    try:
        print(f"{cores} cores, {args.load} busy processes beside, load average "
              f"{os.getloadavg()[0]:.2f} at the start")  # fmt: skip
        head = "  ".join(f"{f'{c} thr':>8}" for c in counts[1:])
        print(f"{'op':<7}{'n':>5} {'1 thread':>10}  {head}   (wall ratio to 1 thread; CPU ratio)")
        rng = np.random.default_rng(0)
        for n in (int(s) for s in args.sizes.split(",")):
            for name, function in _operations(n, rng).items():
                times = {}
                for c in counts:
                    with threadpool_limits(limits=c, user_api="blas"):
                        function()  # warm: first-call costs are not the point
                        times[c] = _best(function, args.budget)
                wall1, cpu1 = times[1]
                ratios = "  ".join(f"{times[c][0] / wall1:8.2f}" for c in counts[1:])
                cpu = "  ".join(f"{times[c][1] / cpu1:.2f}" for c in counts[1:])
                print(f"{name:<7}{n:>5} {wall1 * 1e3:8.2f}ms  {ratios}   ({cpu})", flush=True)
        print(f"load average {os.getloadavg()[0]:.2f} at the end")
    finally:
        stop.set()
        for w in workers:
            w.join()


if __name__ == "__main__":
    main()
