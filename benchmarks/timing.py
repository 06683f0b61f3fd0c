"""Timing shared by the benchmarks."""

import time


def best(fn, repeat: int, warm_up: bool = False) -> float:
    """Shortest wall time of ``repeat`` calls of ``fn`` (the machine is shared), after one
    untimed call when ``warm_up`` (a first call that compiles or fills caches)."""
    if warm_up:
        fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)
