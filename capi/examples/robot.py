"""A robot controller in Python on the srm rule engine, the twin of
robot.c: bind the vocabulary by name once, then each control step fill the
percept and decide.

    cargo run --release -p srmc -- build stdlib/apriori.srm -o apriori.srmb
    pip install capi/python && python3 capi/examples/robot.py apriori.srmb [run.jsonl]

or, without installing: `cargo build --release -p srm-capi`, then
`PYTHONPATH=capi/python python3 capi/examples/robot.py apriori.srmb` (or
`--library PATH` for a libsrm elsewhere).

Given a recording's file, each decision is recorded there with its percept
(Robot.record), for `srmc replay OTHER.srm run.jsonl`.

The readings are made up (a real controller reads them from its laser,
camera and bumpers): a wall and a target ahead; the target closer, with a
robot beside it; the target in the gripper.
"""

import argparse
import sys
from typing import Optional

from srm_robot import Robot, SrmError


def main(rules: str, library: Optional[str], recording: Optional[str] = None) -> int:
    try:
        robot = Robot(rules, seed=1, library=library)
        stall, in_gripper = robot.sensor("Stall"), robot.sensor("Target_in_gripper")
        n_tracks = robot.sensor("No_of_tracks")
        rng, bearing = robot.track_attr("Range"), robot.track_attr("Bearing")
        identity = robot.track_attr("Identity")
        kind = {k: robot.track_value(identity, k) for k in ("Robot", "Target", "Obstacle")}
    except (SrmError, KeyError) as e:
        print(f"error: {e.args[0]}", file=sys.stderr)
        return 1
    print(f"{robot.n_rules} rules")
    recorded = open(recording, "w", encoding="utf-8") if recording else None
    steps = 0

    def step(stalled, holding, seen):
        """One control step: the percept in, the action out (here: printed),
        and with a recording, the decision and its percept as a line of it."""
        nonlocal steps
        robot.set_sensor(stall, stalled)
        robot.set_sensor(in_gripper, holding)
        robot.set_sensor(n_tracks, len(seen))
        robot.clear_tracks()
        for distance, direction, what in seen:
            track = [0.0] * robot.n_track_attrs
            track[rng], track[bearing], track[identity] = distance, direction, kind[what]
            robot.push_track(track)
        robot.sort_tracks_by(rng)
        d = robot.decide()
        if recorded:
            recorded.write(robot.record(d, robot=0, step=steps))
        steps += 1
        if d is None:
            print("no rule matches: stand still")
            return
        line = f"{robot.rule_name(d.rule)}: {robot.action_name(d.action)}"
        params = zip(robot.param_names(d.action), d.params)
        if d.params:
            line += " (" + ", ".join(f"{name} = {value:g}" for name, value in params) + ")"
        # The track that made the rule match: the one to steer to or away from.
        if d.witness is not None:
            line += (f", by the track {robot.track(d.witness, rng):g} m away"
                     f" at {robot.track(d.witness, bearing):g} deg")
        print(line)

    step(0, 0, [(3.5, 10, "Obstacle"), (2.0, -20, "Target")])
    step(0, 0, [(0.9, 25, "Robot"), (0.5, -5, "Target")])
    step(0, 1, [])
    robot.close()
    if recorded:
        recorded.close()
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="Drive by RULES.srmb on made-up percepts.")
    parser.add_argument("rules", metavar="RULES.srmb")
    parser.add_argument("recording", metavar="RECORDING.jsonl", nargs="?")
    parser.add_argument("--library", metavar="LIBSRM", help="libsrm, if not the module's own")
    args = parser.parse_intermixed_args()
    sys.exit(main(args.rules, args.library, args.recording))
