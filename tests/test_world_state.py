"""The world state: one rule for applying an action, for one robot or several."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlmanip.world import SOLE_ROBOT, Holding, World, WorldState

LOCATIONS = ("A", "B", "C", "D")


class _Labels:
    """Each location carries its own name as its one label."""

    def true_propositions(self, placements):
        return frozenset(f"{o}@{loc}" for o, loc in placements.items())


def start() -> World:
    return World.initial([("cup", "A"), ("can", "B")])


def test_a_grasp_takes_the_object_off_its_location_into_the_hand():
    world = start().apply("grasp", "cup", "A", grasp="top")
    assert world.placements == (("can", "B"),)
    assert world.holding() == Holding(SOLE_ROBOT, "cup", "top")
    assert world.holder("cup") == Holding(SOLE_ROBOT, "cup", "top")
    assert world.view() == WorldState((("can", "B"),), "cup", "top")


def test_a_place_puts_the_held_object_down_and_empties_the_hand():
    world = start().apply("grasp", "cup", "A", grasp="top").apply("place", "cup", "C")
    assert world.placements == (("can", "B"), ("cup", "C"))
    assert world.holdings == () and world.view() == WorldState(world.placements, None, None)


def test_moves_and_holds_change_nothing():
    world = start()
    assert world.apply("move", None, "C") is world
    held = world.apply("grasp", "cup", "A")
    assert held.apply("hold", "cup", "D") is held


def test_held_objects_make_no_proposition_true():
    props = ("can@B", "cup@A", "cup@C")
    world = start()
    assert world.letter(_Labels(), props) == ("can@B", "cup@A")
    assert world.apply("grasp", "cup", "A").letter(_Labels(), props) == ("can@B",)


def test_problems_name_what_is_wrong_with_an_action():
    world = start()
    assert world.problems("grasp", "cup", "A") == ()
    assert world.problems("grasp", "cup", "B") == ("grasps 'cup' at 'B' but it is at 'A'",)
    holding = world.apply("grasp", "cup", "A", grasp="top")
    assert holding.problems("grasp", "can", "B") == ("grasps 'can' while holding 'cup'",)
    assert holding.problems("move", None, "C") == ("moves with an empty gripper but 'cup' is held",)
    assert holding.problems("hold", "can", "C") == ("holds 'can' but the gripper holds 'cup'",)
    assert holding.problems("hold", "cup", "C", grasp="side") == (
        "holds by grasp 'side' but grasped by 'top'",
    )
    assert holding.problems("place", "cup", "B") == ("places 'cup' at 'B', occupied by 'can'",)
    assert holding.problems("place", "cup", "C", grasp="side") == (
        "places by grasp 'side' but 'cup' was grasped by 'top'",
    )
    assert world.problems("place", "cup", "C") == ("places 'cup' but the gripper holds None",)


def test_two_robots_hand_an_object_over_through_a_location():
    world = start().apply("grasp", "cup", "A", robot="left")
    assert world.problems("grasp", "cup", "A", robot="right") == (
        "grasps 'cup' but robot 'left' holds it",
    )
    world = world.apply("grasp", "can", "B", robot="right")
    assert [h.robot for h in world.holdings] == ["left", "right"]
    assert world.view("right") == WorldState((), "can", None)
    world = world.apply("place", "cup", "C", robot="left")
    assert world.problems("grasp", "cup", "C", robot="left") == ()
    world = world.apply("place", "can", "D", robot="right").apply(
        "grasp", "cup", "C", robot="right"
    )
    assert world.holdings == (Holding("right", "cup", None),)
    assert world.placements == (("can", "D"),)


actions = st.lists(
    st.tuples(
        st.sampled_from(["grasp", "place", "move", "hold"]),
        st.sampled_from(["cup", "can", "box"]),
        st.sampled_from(LOCATIONS),
        st.sampled_from(["left", "right"]),
    ),
    max_size=30,
)


@given(actions)
@settings(max_examples=200, deadline=None)
def test_every_object_rests_somewhere_or_is_held_by_one_robot(steps):
    """Whatever valid actions are applied, each object is in exactly one place and each
    robot holds at most one object; an action with problems is never applied here."""
    world = World.initial([("cup", "A"), ("can", "B"), ("box", "C")])
    for kind, obj, loc, robot in steps:
        if world.problems(kind, obj, loc, robot=robot):
            continue
        world = world.apply(kind, obj, loc, robot=robot)
        resting = [o for o, _ in world.placements]
        held = [h.obj for h in world.holdings]
        assert sorted(resting + held) == ["box", "can", "cup"]
        assert len({h.robot for h in world.holdings}) == len(world.holdings)
        assert len({at for _, at in world.placements}) == len(world.placements)
