"""Replays a script of control steps through python/srm_robot.py, as
replay.c does through C (the script's format is described there), for
tests/foreign.rs to compare with the Rust engine.

Usage: python3 replay.py LIBSRM.so RULES.srmb SEED < SCRIPT
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "python"))
from srm_robot import Robot  # noqa: E402


def main(library: str, rules: str, seed: str) -> None:
    robot = Robot(rules, seed=int(seed), library=library)
    out = []
    last = None
    for line in sys.stdin:
        command, values = line[0], [float(v) for v in line[1:].split()]
        try:
            if command == "s":
                robot.set_sensor(int(values[0]), values[1])
            elif command == "c":
                robot.clear_tracks()
            elif command == "t":
                robot.push_track(values)
            elif command == "o":
                robot.sort_tracks_by(int(values[0]))
            elif command == "w":
                robot.set_strengths(values)
            elif command == "d":
                d = last = robot.decide()
                words = ["none"]
                if d:
                    witness = -1 if d.witness is None else d.witness
                    words = [str(d.rule), str(d.action), str(witness)]
                    words += [repr(p) for p in d.params]
                active = [str(r) for r in range(robot.n_rules) if robot.is_active(r)]
                out.append(" ".join(words + ["|"] + active))
            elif command == "r":
                out.append(robot.record(last, robot=int(values[0]), step=int(values[1])).rstrip("\n"))
            else:
                sys.exit(f"error: unknown command `{command}`")
        except ValueError:
            out.append("refused")
    robot.close()
    print("\n".join(out))


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: replay.py LIBSRM.so RULES.srmb SEED < SCRIPT")
    main(*sys.argv[1:])
