"""Microseconds per control step through the Python module: three sensors
set, ten tracks pushed and sorted by range, a decision, on the rules given.

    cargo build --release -p srm-capi
    cargo run --release -p srmc -- build stdlib/apriori.srm -o apriori.srmb
    python3 capi/python/bench_step.py apriori.srmb target/release/libsrm.so
"""

import os
import sys
import timeit

sys.path.insert(0, os.path.dirname(__file__))
from srm_robot import Robot  # noqa: E402


def main(rules: str, library: str) -> None:
    robot = Robot(rules, seed=1, library=library)
    rng = robot.track_attr("Range")
    sensors = range(robot.n_sensors)
    tracks = [[0.5 + 0.3 * i, -80 + 17 * i, 0.0, i % 4] for i in range(10)]

    def step():
        for s in sensors:
            robot.set_sensor(s, 0)
        robot.clear_tracks()
        for t in tracks:
            robot.push_track(t)
        robot.sort_tracks_by(rng)
        return robot.decide()

    n = 20000
    best = min(timeit.repeat(step, number=n, repeat=5)) / n
    print(f"{best * 1e6:.1f} us per control step ({robot.n_rules} rules, 10 tracks)")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: bench_step.py RULES.srmb LIBSRM.so")
    main(*sys.argv[1:])
