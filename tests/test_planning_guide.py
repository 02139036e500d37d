"""Actions inferred from guide states, the same for both abstractions."""

from __future__ import annotations

from ltlmanip.abstraction import GRIPPER, AbstractState, Action
from ltlmanip.planning import actions_of

M, G, H, P = Action.MOVE, Action.GRASP, Action.HOLD, Action.PLACE


def test_manipulation_states_merge_moves_through_the_area():
    states = [
        AbstractState(("T1",), "I", None, M),
        AbstractState(("T1",), "T1", None, M),
        AbstractState(("T1",), "T1", None, G),
        AbstractState((GRIPPER,), "T1", "can", H),
        AbstractState((GRIPPER,), "I", "can", H),
        AbstractState((GRIPPER,), "T3", "can", H),
        AbstractState((GRIPPER,), "T3", "can", P),
        AbstractState(("T3",), "T3", None, M),
    ]
    acts = actions_of(states)
    assert [a.describe() for a in acts] == [
        "move to T1",
        "grasp can at T1",
        "hold to T3",
        "place can at T3",
    ]
    hold = acts[2]
    assert (hold.source, hold.via, hold.start, hold.end) == ("T1", ("I",), 3, 5)


def test_naive_states_give_the_same_actions():
    states = [
        AbstractState(("T1",), "I", None, None),
        AbstractState(("T1",), "T1", None, None),
        AbstractState((GRIPPER,), "T1", "can", None),
        AbstractState((GRIPPER,), "T3", "can", None),
        AbstractState(("T3",), "T3", None, None),
    ]
    assert [a.describe() for a in actions_of(states)] == [
        "move to T1",
        "grasp can at T1",
        "hold to T3",
        "place can at T3",
    ]
