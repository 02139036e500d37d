"""Cutting guides into actions and motion segments (pure core, hand-built states)."""

from ltlmanip.abstraction._protocol import GRIPPER, AbstractState, Action
from ltlmanip.synergy._segments import GuideAction, Segment, cut_guide

NAMES = ("can", "snack")


def s(can, snack, ee, grasped=None, action=Action.MOVE):
    return AbstractState((can, snack), ee, grasped, action)


def test_manipulation_guide_cuts_into_move_grasp_hold_place():
    states = [
        s("T1", "T2", "I"),
        s("T1", "T2", "T1"),
        s("T1", "T2", "T1", action=Action.GRASP),
        s(GRIPPER, "T2", "T1", "can", Action.HOLD),
        s(GRIPPER, "T2", "I", "can", Action.HOLD),
        s(GRIPPER, "T2", "trash", "can", Action.HOLD),
        s(GRIPPER, "T2", "trash", "can", Action.PLACE),
        s("trash", "T2", "trash", None, Action.MOVE),
        s("trash", "T2", "I", None, Action.MOVE),
    ]
    nodes = list(range(10, 10 + len(states)))
    items = cut_guide(NAMES, nodes, states)
    kinds = [type(x).__name__ if isinstance(x, Segment) else x.kind for x in items]
    assert kinds == ["Segment", "grasp", "Segment", "place"]
    first, grasp, hold, place = items
    assert first.before is None and first.after is grasp
    assert first.transitions == ((10, 11), (11, 12))
    assert first.world.held is None and dict(first.world.placements) == {"can": "T1", "snack": "T2"}
    assert (grasp.obj, grasp.location, grasp.transition) == ("can", "T1", (12, 13))
    assert hold.held == "can" and dict(hold.world.placements) == {"snack": "T2"}
    assert hold.transitions == ((13, 14), (14, 15), (15, 16))
    assert (place.obj, place.location) == ("can", "trash")
    # the trailing move after the last place is dropped
    assert isinstance(items[-1], GuideAction)


def test_naive_guide_infers_actions_from_state_changes():
    none = None
    states = [
        AbstractState(("T1", "T2"), "start", none, none),
        AbstractState(("T1", "T2"), "T1", none, none),
        AbstractState((GRIPPER, "T2"), "T1", "can", none),
        AbstractState((GRIPPER, "T2"), "trash", "can", none),
        AbstractState(("trash", "T2"), "trash", none, none),
    ]
    items = cut_guide(NAMES, [0, 1, 2, 3, 4], states)
    assert [getattr(x, "kind", "seg") for x in items] == ["seg", "grasp", "seg", "place"]
    assert items[2].transitions == ((2, 3),)


def test_back_to_back_actions_give_an_empty_segment():
    states = [
        AbstractState(("T1",), "T1", None, None),
        AbstractState((GRIPPER,), "T1", "can", None),
        AbstractState(("T1",), "T1", None, None),
    ]
    items = cut_guide(("can",), [0, 1, 2], states)
    assert isinstance(items[2], Segment) and items[2].transitions == ()
    assert items[2].before.location == items[2].after.location == "T1"
