"""Independent guide checker: replays a guide through the abstraction rules and the DFA.

It reads only the scene, the DFA and the guide's decoded states, and writes
the rules of DESIGN.md out again (it shares no code with the abstractions or
the searches), so a bug in either shows up as a rejected guide.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NoReturn

from ltlmanip.abstraction import GRIPPER, AbstractState, Action
from ltlmanip.errors import PlanInvalidError
from ltlmanip.planning._guide import Guide
from ltlmanip.planning._product import SteppableDfa
from ltlmanip.scene import Scene

_MANIP_EDGES = {
    (Action.MOVE, Action.MOVE),
    (Action.MOVE, Action.GRASP),
    (Action.GRASP, Action.HOLD),
    (Action.HOLD, Action.HOLD),
    (Action.HOLD, Action.PLACE),
    (Action.PLACE, Action.MOVE),
}


def check_guide(scene: Scene, dfa: SteppableDfa, guide: Guide, *, abstraction: str) -> None:
    """Raise :class:`PlanInvalidError` unless ``guide`` is legal and accepted.

    ``abstraction`` is 'manip' or 'naive' and selects the rules replayed.
    """
    states = guide.states
    if not states:
        _fail("the guide has no nodes")
    _check_start(scene, states[0], abstraction)
    for k, state in enumerate(states):
        _check_consistent(scene, state, k)
    rule = _manip_step if abstraction == "manip" else _naive_step
    for k in range(1, len(states)):
        problem = rule(scene, states[k - 1], states[k])
        if problem:
            _fail(f"step {k - 1} -> {k}: {problem}")
    _check_word(scene, dfa, guide)
    _check_actions(scene, guide)


def letter_mask(scene: Scene, state: AbstractState, propositions: Sequence[str]) -> int:
    """Bit mask of the propositions ``obj@label`` true in ``state``."""
    labels = {loc.name: loc.labels for loc in scene.locations}
    true = {
        f"{obj.name}@{label}"
        for obj, where in zip(scene.objects, state.objects, strict=True)
        if where != GRIPPER
        for label in labels[where]
    }
    return sum(1 << i for i, prop in enumerate(propositions) if prop in true)


def _fail(message: str) -> NoReturn:
    raise PlanInvalidError(f"invalid guide: {message}")


def _check_start(scene: Scene, state: AbstractState, abstraction: str) -> None:
    want = AbstractState(
        objects=tuple(o.initial for o in scene.objects),
        ee=scene.start_area,
        grasped=None,
        action=Action.MOVE if abstraction == "manip" else None,
    )
    if state != want:
        _fail(f"starts at {state}, not at the scene's start {want}")


def _check_consistent(scene: Scene, state: AbstractState, k: int) -> None:
    names = [o.name for o in scene.objects]
    locations = {loc.name for loc in scene.locations}
    held = [n for n, w in zip(names, state.objects, strict=True) if w == GRIPPER]
    placed = [w for w in state.objects if w != GRIPPER]
    if any(w not in locations for w in placed):
        _fail(f"node {k}: an object is at a non-location: {state.objects}")
    if len(set(placed)) != len(placed):
        _fail(f"node {k}: two objects share a location: {state.objects}")
    if held != ([state.grasped] if state.grasped else []):
        _fail(f"node {k}: grasped {state.grasped!r} but in the gripper: {held}")


def _neighbours(scene: Scene, a: str, b: str) -> bool:
    return (a, b) in scene.graph.edges or (b, a) in scene.graph.edges


def _manip_step(scene: Scene, a: AbstractState, b: AbstractState) -> str:
    locations = {loc.name for loc in scene.locations}
    if (a.action, b.action) not in _MANIP_EDGES:
        return f"no action-graph edge {a.action} -> {b.action}"
    same_world = a.objects == b.objects and a.grasped == b.grasped
    if a.action is b.action:  # move -> move or hold -> hold
        ok = same_world and _neighbours(scene, a.ee, b.ee)
        return "" if ok else f"{a.ee} -> {b.ee} is not a location-graph edge (or world changed)"
    if b.action in (Action.GRASP, Action.PLACE):
        ok = same_world and a.ee == b.ee and a.ee in locations
        return "" if ok else f"{b.action.value} away from a location or changing the world"
    if a.ee != b.ee:
        return "the end effector moved during a grasp/place"
    if a.action is Action.GRASP:
        return _picked(scene, a, b)
    return _dropped(scene, a, b)


def _naive_step(scene: Scene, a: AbstractState, b: AbstractState) -> str:
    locations = {loc.name for loc in scene.locations}
    if a.action is not None or b.action is not None:
        return "naive nodes carry no action"
    if a.ee != b.ee:
        ok = a.objects == b.objects and a.grasped == b.grasped and b.ee in locations
        return "" if ok else f"move {a.ee} -> {b.ee} changed the world or left the locations"
    if a.grasped is None:
        return _picked(scene, a, b)
    return _dropped(scene, a, b)


def _picked(scene: Scene, a: AbstractState, b: AbstractState) -> str:
    names = [o.name for o in scene.objects]
    if a.grasped is not None or b.grasped is None:
        return "a grasp needs an empty gripper before and a grasped object after"
    i = names.index(b.grasped)
    if a.objects[i] != a.ee:
        return f"grasped {b.grasped} is at {a.objects[i]}, not at the end effector {a.ee}"
    want = tuple(GRIPPER if j == i else w for j, w in enumerate(a.objects))
    return "" if b.objects == want else "a grasp moved other objects"


def _dropped(scene: Scene, a: AbstractState, b: AbstractState) -> str:
    names = [o.name for o in scene.objects]
    if a.grasped is None or b.grasped is not None:
        return "a place needs a grasped object before and an empty gripper after"
    i = names.index(a.grasped)
    if any(w == a.ee for j, w in enumerate(a.objects) if j != i):
        return f"placing {a.grasped} at occupied {a.ee}"
    want = tuple(a.ee if j == i else w for j, w in enumerate(a.objects))
    return "" if b.objects == want else "a place moved other objects"


def _check_word(scene: Scene, dfa: SteppableDfa, guide: Guide) -> None:
    n = len(guide.states)
    if not (len(guide.letters) == len(guide.dfa_states) == len(guide.nodes) == n):
        _fail("nodes, letters and DFA states differ in length")
    q = dfa.initial
    for k, state in enumerate(guide.states):
        letter = letter_mask(scene, state, dfa.propositions)
        if letter != guide.letters[k]:
            _fail(f"node {k}: letter {guide.letters[k]:#b} but the scene gives {letter:#b}")
        q = dfa.step_mask(q, letter)
        if q != guide.dfa_states[k]:
            _fail(f"node {k}: DFA state {guide.dfa_states[k]!r} but the run gives {q!r}")
        if k < n - 1 and dfa.is_accepting(q):
            _fail(f"node {k}: accepted before the guide ends")
    if not dfa.is_accepting(q):
        _fail(f"the word ends in DFA state {q!r}, which is not accepting")


def _check_actions(scene: Scene, guide: Guide) -> None:
    """Replay the action list on the world and compare with the states it spans."""
    where = {o.name: o.initial for o in scene.objects}
    robot, held, k = scene.start_area, None, 0
    for act in guide.actions:
        if not k <= act.start < act.end <= len(guide.states) - 1:
            _fail(f"action {act.describe()!r} spans nodes {act.start}..{act.end} out of order")
        for idle in guide.states[k : act.start + 1]:
            world = tuple(where[o.name] for o in scene.objects)
            if (idle.objects, idle.ee, idle.grasped) != (world, robot, held):
                _fail(f"the world changes before {act.describe()!r} with no action for it")
        if act.kind == "grasp":
            if (
                act.obj is None
                or held
                or where.get(act.obj) != act.location
                or robot != act.location
            ):
                _fail(f"{act.describe()!r} is not possible here")
            held, where[act.obj] = act.obj, GRIPPER
        elif act.kind == "place":
            if (
                act.obj is None
                or held != act.obj
                or robot != act.location
                or act.location in where.values()
            ):
                _fail(f"{act.describe()!r} is not possible here")
            held, where[act.obj] = None, act.location
        else:
            if act.source != robot or (act.kind == "hold") != (held is not None):
                _fail(f"{act.describe()!r} does not start where the robot is")
            robot = act.location
        k = act.end
        end = guide.states[k]
        world = tuple(where[o.name] for o in scene.objects)
        if (end.objects, end.ee, end.grasped) != (world, robot, held):
            _fail(f"after {act.describe()!r} the guide's node {k} disagrees with the replay")
    final = guide.states[-1]
    if (final.objects, final.grasped) != (tuple(where[o.name] for o in scene.objects), held):
        _fail("the actions do not account for every change of the world")
