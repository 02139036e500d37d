"""Self-collision pair filtering: adjacent, rigid, always and never pairs are dropped; cached."""

import json

from _motion_scene import JOINTS, PANDA

from ltlmanip.collision import checked_pairs
from ltlmanip.collision._self import adjacent_pairs
from ltlmanip.robot import load_robot


def test_filtering_and_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LTLMANIP_CACHE_DIR", str(tmp_path))
    model = load_robot(
        PANDA, ee_link="panda_tcp", joints=JOINTS, fixed_joints={"panda_finger_joint1": 0.04}
    )
    pairs = checked_pairs(model, samples=300)
    adjacent = adjacent_pairs(model)
    assert frozenset(("panda_link7", "panda_hand")) in adjacent  # link8 has no geometry
    assert all(frozenset(p) not in adjacent for p in pairs)
    assert ("panda_hand", "panda_leftfinger") not in pairs  # rigid together
    assert ("panda_link3", "panda_link5") in pairs or ("panda_link2", "panda_link4") in pairs
    files = list(tmp_path.glob("selfcollision-*-300.json"))
    assert len(files) == 1
    data = json.loads(files[0].read_text())
    assert [tuple(p) for p in data["checked"]] == list(pairs)
    data["checked"] = [["panda_link0", "panda_link6"]]
    files[0].write_text(json.dumps(data))
    assert checked_pairs(model, samples=300) == (("panda_link0", "panda_link6"),)
