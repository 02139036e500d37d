"""The replay's findings: what exceeded the settings' tolerances, in words."""

from __future__ import annotations

from ltlmanip.sim._report import ActionTrack, Contact, ObjectEnd
from ltlmanip.sim._settings import SimSettings


def findings_of(
    st: SimSettings,
    tracks: tuple[ActionTrack, ...],
    contacts: tuple[Contact, ...],
    objects: tuple[ObjectEnd, ...],
) -> list[str]:
    """One line per action that tracked badly, unplanned contact (naming the two robots of a
    contact between robots), and misplaced object."""
    findings = []
    for a in tracks:
        if a.max_error > st.tracking_tolerance:
            findings.append(
                f"action {a.index} ({a.kind}): TCP tracking error {a.max_error * 1000:.1f} mm"
                f" > {st.tracking_tolerance * 1000:.1f} mm"
            )
    for c in contacts:
        who = f"robots {' and '.join(c.robots)} collide: " if c.between_robots else ""
        findings.append(
            f"action {c.action}: {who}{c.first} touches {c.second} "
            f"(t = {c.start:.2f}-{c.end:.2f} s, {c.depth * 1000:.1f} mm deep), not allowed"
        )
    for o in objects:
        if o.fell:
            findings.append(
                f"object {o.name} fell off the scene (ends at z = {o.simulated[2]:.3g} m, "
                "below every obstacle)"
            )
        elif o.error > st.rest_tolerance:
            where = f"at {o.location}" if o.location else "in the gripper"
            findings.append(
                f"object {o.name} ends {o.error * 1000:.1f} mm from its planned pose {where}"
                f" (> {st.rest_tolerance * 1000:.1f} mm)"
            )
    return findings
