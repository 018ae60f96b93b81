"""The srm rule engine for robot controllers in Python (ROS nodes, say).

A thin ctypes wrapper of libsrm; it needs nothing but the standard library.
``pip install capi/python`` (from a checkout, with cargo) builds libsrm and
installs it beside the module; in the source tree, ``cargo build --release
-p srm-capi`` builds ``target/release/libsrm.so``, which the module finds
there; else pass ``library=`` or set ``SRM_LIBRARY``. The decisions are the Rust engine's, tie breaks included::

    from srm_robot import Robot

    robot = Robot("rules.srmb", seed=1)  # the libsrm found (see above), or library=...
    stall = robot.sensor("Stall")
    rng, identity = robot.track_attr("Range"), robot.track_attr("Identity")
    target = robot.track_value(identity, "Target")

    # Every control step:
    robot.set_sensor(stall, 0)
    robot.clear_tracks()
    track = [0.0] * robot.n_track_attrs
    track[rng], track[identity] = 1.2, target
    robot.push_track(track)
    robot.sort_tracks_by(rng)              # nearest first
    d = robot.decide()                     # None: no rule matches, stand still
    if d:
        print(robot.rule_name(d.rule), robot.action_name(d.action), d.params, d.witness)
    # Optionally, for `srmc replay` (recording = open("run.jsonl", "w")):
    recording.write(robot.record(d, robot=0, step=k))

Names the rules' vocabulary lacks raise ``KeyError`` at binding; bad ids and
lengths raise ``ValueError``; a file that is no program raises ``SrmError``
with the loader's reason. A ``Robot`` is used by one thread at a time.
"""

import ctypes
import importlib.machinery
import os
import sys
from typing import NamedTuple, Optional, Sequence, Tuple

__all__ = ["Robot", "Decision", "SrmError"]


class SrmError(Exception):
    """A program that could not be loaded."""


class Decision(NamedTuple):
    """What fired: the rule, its action, its parameters, and the index of
    the track it steers by (in percept order, after sorting), or None."""

    rule: int
    action: int
    params: Tuple[float, ...]
    witness: Optional[int]


class _Decision(ctypes.Structure):
    _fields_ = [
        ("rule", ctypes.c_int32),
        ("action", ctypes.c_int32),
        ("witness", ctypes.c_int32),
        ("n_params", ctypes.c_int32),
        ("params", ctypes.POINTER(ctypes.c_double)),
    ]


_P = ctypes.c_void_p
_STR = ctypes.c_char_p
_I32 = ctypes.c_int32
_DOUBLES = ctypes.POINTER(ctypes.c_double)
_SIGNATURES = {
    "srm_robot_open": (_P, [_STR, ctypes.c_uint64, ctypes.c_char_p, ctypes.c_size_t]),
    "srm_robot_free": (None, [_P]),
    "srm_sensor": (_I32, [_P, _STR]),
    "srm_track_attr": (_I32, [_P, _STR]),
    "srm_action": (_I32, [_P, _STR]),
    "srm_sensor_value": (_I32, [_P, _I32, _STR]),
    "srm_track_value": (_I32, [_P, _I32, _STR]),
    "srm_n_sensors": (_I32, [_P]),
    "srm_n_track_attrs": (_I32, [_P]),
    "srm_n_actions": (_I32, [_P]),
    "srm_n_params": (_I32, [_P, _I32]),
    "srm_action_name": (_STR, [_P, _I32]),
    "srm_param_name": (_STR, [_P, _I32, _I32]),
    "srm_vocab_hash": (ctypes.c_uint64, [_P]),
    "srm_n_rules": (_I32, [_P]),
    "srm_rule_name": (_STR, [_P, _I32]),
    "srm_strength": (ctypes.c_double, [_P, _I32]),
    "srm_set_strengths": (ctypes.c_int, [_P, _DOUBLES, ctypes.c_size_t]),
    "srm_set_sensor": (ctypes.c_int, [_P, _I32, ctypes.c_double]),
    "srm_clear_tracks": (None, [_P]),
    "srm_push_track": (ctypes.c_int, [_P, _DOUBLES, ctypes.c_size_t]),
    "srm_sort_tracks_by": (ctypes.c_int, [_P, _I32]),
    "srm_n_tracks": (_I32, [_P]),
    "srm_track": (ctypes.c_double, [_P, _I32, _I32]),
    "srm_decide": (ctypes.c_int, [_P, ctypes.POINTER(_Decision)]),
    "srm_is_active": (ctypes.c_int, [_P, _I32]),
    "srm_record": (
        ctypes.c_int64,
        [_P, ctypes.c_uint64, ctypes.c_uint64, ctypes.POINTER(_Decision), ctypes.c_char_p, ctypes.c_size_t],
    ),
}


def _file_name() -> str:
    """The library's file name on this platform."""
    if sys.platform == "darwin":
        return "libsrm.dylib"
    return "srm.dll" if os.name == "nt" else "libsrm.so"


#: The file name, without its platform's suffix, of the library that
#: `pip install capi/python` builds and installs beside this module.
BUNDLED = "_srm_robot_libsrm"


def _find(path: Optional[str]) -> str:
    """libsrm: `path`, else $SRM_LIBRARY, else the one installed beside this
    module (`pip install capi/python`), else the release build of the source
    tree this module sits in (`cargo build --release -p srm-capi`), else the
    name alone, for the loader's search path."""
    if path or os.environ.get("SRM_LIBRARY"):
        return path or os.environ["SRM_LIBRARY"]
    here = os.path.dirname(os.path.abspath(__file__))
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        bundled = os.path.join(here, BUNDLED + suffix)
        if os.path.exists(bundled):
            return bundled
    built = os.path.join(here, "..", "..", "target", "release", _file_name())
    return built if os.path.exists(built) else _file_name()


def _library(path: Optional[str]) -> ctypes.CDLL:
    """libsrm (see `_find`), its functions typed."""
    lib = ctypes.CDLL(_find(path))
    for name, (restype, argtypes) in _SIGNATURES.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = restype, argtypes
    return lib


class Robot:
    """One robot's rule engine: the program `srmc build` compiled, its
    percept, and the stream (seeded with `seed`) that breaks ties."""

    def __init__(self, path: str, seed: int = 1, library: Optional[str] = None):
        self._lib = _library(library)
        error = ctypes.create_string_buffer(512)
        self._robot = self._lib.srm_robot_open(os.fsencode(path), seed, error, len(error))
        if not self._robot:
            raise SrmError(error.value.decode())
        self.n_sensors = self._lib.srm_n_sensors(self._robot)
        self.n_track_attrs = self._lib.srm_n_track_attrs(self._robot)
        self.n_actions = self._lib.srm_n_actions(self._robot)
        self.n_rules = self._lib.srm_n_rules(self._robot)
        self.vocab_hash = self._lib.srm_vocab_hash(self._robot)
        self._decision = _Decision()
        self._track = (ctypes.c_double * self.n_track_attrs)()
        self._strengths = (ctypes.c_double * self.n_rules)()

    def close(self) -> None:
        """Frees the engine; the robot is not used again."""
        if getattr(self, "_robot", None):
            self._lib.srm_robot_free(self._robot)
            self._robot = None

    def __enter__(self) -> "Robot":
        return self

    def __exit__(self, *_) -> None:
        self.close()

    def __del__(self) -> None:
        self.close()

    # Binding the vocabulary by name, once at start.

    def _id(self, found: int, what: str) -> int:
        if found < 0:
            raise KeyError(f"the rules' vocabulary has no {what}")
        return found

    def sensor(self, name: str) -> int:
        """Own sensor `name`'s id."""
        return self._id(self._lib.srm_sensor(self._robot, name.encode()), f"sensor {name}")

    def track_attr(self, name: str) -> int:
        """Track attribute `name`'s id."""
        found = self._lib.srm_track_attr(self._robot, name.encode())
        return self._id(found, f"track attribute {name}")

    def action(self, name: str) -> int:
        """Action `name`'s id."""
        return self._id(self._lib.srm_action(self._robot, name.encode()), f"action {name}")

    def sensor_value(self, sensor: int, value: str) -> int:
        """The code of value `value` (true, or an enum value) of a sensor."""
        found = self._lib.srm_sensor_value(self._robot, sensor, value.encode())
        return self._id(found, f"value {value} of sensor {sensor}")

    def track_value(self, attr: int, value: str) -> int:
        """The code of value `value` of a track attribute."""
        found = self._lib.srm_track_value(self._robot, attr, value.encode())
        return self._id(found, f"value {value} of track attribute {attr}")

    def _name(self, name: Optional[bytes], what: str) -> str:
        if name is None:
            raise ValueError(f"no {what}")
        return name.decode()

    def rule_name(self, rule: int) -> str:
        return self._name(self._lib.srm_rule_name(self._robot, rule), f"rule {rule}")

    def action_name(self, action: int) -> str:
        return self._name(self._lib.srm_action_name(self._robot, action), f"action {action}")

    def param_names(self, action: int) -> Tuple[str, ...]:
        """The names of an action's parameters, in the order of its params."""
        n = self._lib.srm_n_params(self._robot, action)
        if n < 0:
            raise ValueError(f"no action {action}")
        return tuple(self._lib.srm_param_name(self._robot, action, p).decode() for p in range(n))

    # The strengths, which a robot that keeps learning may change.

    def strength(self, rule: int) -> float:
        if not 0 <= rule < self.n_rules:
            raise ValueError(f"no rule {rule}")
        return self._lib.srm_strength(self._robot, rule)

    def set_strengths(self, strengths: Sequence[float]) -> None:
        """Makes decisions fire by new strengths, one per rule."""
        if len(strengths) != self.n_rules:
            raise ValueError(f"{len(strengths)} strengths for {self.n_rules} rules")
        self._strengths[:] = strengths
        self._lib.srm_set_strengths(self._robot, self._strengths, self.n_rules)

    # A control step.

    def _check(self, status: int, what: str) -> None:
        if status != 0:
            raise ValueError(what)

    def set_sensor(self, sensor: int, value: float) -> None:
        """Sets an own sensor's reading (a bool is 0 or 1, an enum its code)."""
        self._check(self._lib.srm_set_sensor(self._robot, sensor, value), f"no sensor {sensor}")

    def clear_tracks(self) -> None:
        self._lib.srm_clear_tracks(self._robot)

    def push_track(self, values: Sequence[float]) -> None:
        """Appends a tracked object: one value per track attribute, by id."""
        if len(values) != self.n_track_attrs:
            raise ValueError(f"{len(values)} values for {self.n_track_attrs} track attributes")
        self._track[:] = values
        self._lib.srm_push_track(self._robot, self._track, self.n_track_attrs)

    def sort_tracks_by(self, attr: int) -> None:
        """Sorts the tracks ascending by an attribute: by range, nearest first."""
        status = self._lib.srm_sort_tracks_by(self._robot, attr)
        self._check(status, f"no track attribute {attr}")

    @property
    def n_tracks(self) -> int:
        """The tracks pushed since the last `clear_tracks`."""
        return self._lib.srm_n_tracks(self._robot)

    def track(self, track: int, attr: int) -> float:
        """An attribute of a track, in percept order (as a witness indexes it)."""
        if not (0 <= track < self.n_tracks and 0 <= attr < self.n_track_attrs):
            raise ValueError(f"no attribute {attr} of track {track}")
        return self._lib.srm_track(self._robot, track, attr)

    def decide(self) -> Optional[Decision]:
        """One decision on the percept as filled; None when no rule matches."""
        if self._lib.srm_decide(self._robot, ctypes.byref(self._decision)) != 1:
            return None
        d = self._decision
        return Decision(
            rule=d.rule,
            action=d.action,
            params=tuple(d.params[p] for p in range(d.n_params)),
            witness=None if d.witness < 0 else d.witness,
        )

    def record(self, d: Optional[Decision], robot: int = 0, step: int = 0) -> str:
        """The recording line (with its newline) of decision `d` (None: no
        rule matched) on the percept as filled, by robot `robot` at `step`:
        write it to a file for `srmc replay` to run other rules on."""
        c = None
        if d is not None:
            params = (ctypes.c_double * len(d.params))(*d.params)
            witness = -1 if d.witness is None else d.witness
            c = _Decision(d.rule, d.action, witness, len(d.params), params)
        size = 4096
        while True:
            buf = ctypes.create_string_buffer(size)
            n = self._lib.srm_record(self._robot, robot, step, ctypes.byref(c) if c else None, buf, size)
            if n < 0:
                raise ValueError(f"no decision {d} of these rules")
            if n < size:
                return buf.value.decode("utf-8")
            size = n + 1

    def is_active(self, rule: int) -> bool:
        """Whether a rule matched in the last decision (is in A(s))."""
        active = self._lib.srm_is_active(self._robot, rule)
        if active < 0:
            raise ValueError(f"no rule {rule}")
        return active == 1
