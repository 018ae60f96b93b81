#!/usr/bin/env python3
"""A controller driving the srm rule engine through a pipe (`srmc decide`),
as one in any language can: a state written as a JSON line, the decision read
back as one, each control step.

    python3 examples/pipe/controller.py stdlib/apriori.srm
    python3 examples/pipe/controller.py stdlib/apriori.srm --round-trips 2000

The readings are made up, as in capi/examples/robot.c: a wall and a target
ahead; the target closer, with a robot beside it; the target in the gripper.
With --round-trips N it sends the first state N times and prints the time a
round trip takes.
"""
import argparse
import json
import subprocess
import time


def state(stall, in_gripper, tracks):
    """A state as `srmc decide` reads it: own sensors and the tracks."""
    return {
        "state": {
            "Stall": stall,
            "Target_in_gripper": in_gripper,
            "No_of_tracks": len(tracks),
            "tracks": [
                {"Range": r, "Bearing": b, "Orientation": 0, "Identity": i}
                for r, b, i in tracks
            ],
        }
    }


STEPS = [
    state(False, False, [(3.5, 10, "Obstacle"), (2.0, -20, "Target")]),
    state(False, False, [(0.9, 25, "Robot"), (0.5, -5, "Target")]),
    state(False, True, []),
]


class Engine:
    """`srmc decide RULES` as a child process: one state in, one answer out."""

    def __init__(self, srmc, rules):
        self.child = subprocess.Popen(
            [srmc, "decide", rules],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
        )

    def decide(self, step):
        self.child.stdin.write(json.dumps(step) + "\n")
        self.child.stdin.flush()
        answer = json.loads(self.child.stdout.readline())
        if "errors" in answer:
            raise ValueError(answer["errors"])
        return answer

    def close(self):
        self.child.stdin.close()
        return self.child.wait()


def describe(answer):
    """What the robot would do, as capi/examples/robot.c prints it."""
    d = answer["decision"]
    if d is None:
        return "no rule matches: stand still"
    params = ", ".join(f"{k} = {v:g}" for k, v in d["params"].items())
    text = f"{d['rule']}: {d['action']}" + (f" ({params})" if params else "")
    if "track" in d:
        t = answer["state"]["tracks"][d["track"]]
        text += f", by the track {t['Range']:g} m away at {t['Bearing']:g} deg"
    return text


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("rules", help="a rule file or a .srmb")
    parser.add_argument("--srmc", default="srmc", help="the srmc binary")
    parser.add_argument("--round-trips", type=int, default=0, metavar="N")
    args = parser.parse_args()
    engine = Engine(args.srmc, args.rules)
    for step in STEPS:
        print(describe(engine.decide(step)))
    if args.round_trips:
        start = time.perf_counter()
        for _ in range(args.round_trips):
            engine.decide(STEPS[0])
        took = (time.perf_counter() - start) / args.round_trips
        print(f"{took * 1e6:.1f} us per round trip ({args.round_trips})")
    return engine.close()


if __name__ == "__main__":
    raise SystemExit(main())
