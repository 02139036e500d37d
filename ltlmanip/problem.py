"""A loaded (scene file, spec file) problem and its first guide.

Kept apart from :mod:`ltlmanip.api` (which re-exports both) so that the
commands that only load and search (``plan --task-only``, ``check``,
``export-pddl``) import neither the synergy loop nor the plan model:
about a third of a small ``plan --task-only`` run's start-up.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ltlmanip.automaton import DEFAULT_MAX_SIZE, Dfa, LazyDfa
from ltlmanip.errors import UnsatisfiableError
from ltlmanip.ltl import Formula
from ltlmanip.planning import DEFAULT_MAX_MEMORY
from ltlmanip.scene import Scene

if TYPE_CHECKING:
    from ltlmanip.planning import SearchResult


@dataclass(frozen=True)
class Problem:
    """A loaded (scene, spec) pair with its DFA."""

    scene: Scene
    formula: Formula
    """The parsed, co-safe formula (negation normal form)."""
    dfa: Dfa | LazyDfa
    """The minimal DFA of the formula, or, when that passes :data:`LAZY_ABOVE`, the
    lazy progression automaton (same language, states built as the search visits them)."""
    inputs: dict
    """Paths and SHA-256 of the scene and spec files, and the formula text."""


def _sha256(path: Path) -> str:
    import hashlib  # here, not at the top: a task-only run has no other use for it

    return hashlib.sha256(path.read_bytes()).hexdigest()


LAZY_ABOVE = DEFAULT_MAX_SIZE
"""Size budget (states plus guard cubes, as :func:`ltlmanip.automaton.build_dfa` counts it)
up to which a problem's minimal DFA is built; past it the product steps a ``LazyDfa``.
The same budget as ``ltlmanip dfa``'s: the per-object bound and ``gbfs`` read the minimal
DFA's guards, so it is built wherever it can be (the in-order spec of 30 objects, 31
states, needs more exploring than a smaller budget allows). The build stops after work
proportional to the budget. :data:`LAZY_STATES` bounds the states as well: ``F a1 & … &
F ak`` (2^k minimal states) is built up to k = 6 and stepped lazily from k = 7."""


LAZY_STATES = 64
"""Most states (residuals found while exploring) of a minimal DFA a problem builds; past it
the product steps a ``LazyDfa``. The guarded per-object bound's first pass costs the DFA's
states times its cubes (``F a1 & … & F ak``: 2^k states, 3^k cubes), while on such specs
the residual bound of the lazy DFA is as tight and costs nothing up front (measured in
``docs/benchmarks.md``, "Rearrangement"); the ordered specs, whose guarded bound is the
tighter one, have few states (k + 1 for k objects in order)."""


def problem_dfa(
    formula: Formula,
    *,
    source: str,
    lazy_above: int | None = LAZY_ABOVE,
    lazy_states: int | None = LAZY_STATES,
) -> Dfa | LazyDfa:
    """The minimal DFA of ``formula`` if it fits ``lazy_above`` and ``lazy_states``, else a
    :class:`LazyDfa`."""
    import logging

    from ltlmanip.automaton import build_dfa
    from ltlmanip.errors import DfaTooLargeError

    try:
        return build_dfa(formula, source=source, max_size=lazy_above, max_states=lazy_states)
    except DfaTooLargeError as err:
        logging.getLogger(__name__).info("%s: stepping the DFA lazily (%s)", source, err)
        return LazyDfa(formula, source=source)


def load_problem(
    scene_path: str | Path, spec_path: str | Path, *, minimal: bool = False
) -> Problem:
    """Load and check a scene and a spec: names in the spec must exist in the scene.

    The DFA is chosen by :func:`problem_dfa`; with ``minimal`` it is always the
    minimal one, within :data:`ltlmanip.automaton.DEFAULT_MAX_SIZE` (past it
    :class:`~ltlmanip.errors.DfaTooLargeError`, exit 7), as ``export-pddl`` needs.
    """
    from ltlmanip.automaton import build_dfa
    from ltlmanip.ltl import check_cosafe, check_names, parse_file
    from ltlmanip.scene import load_scene

    scene_path, spec_path = Path(scene_path), Path(spec_path)
    scene = load_scene(scene_path)
    formula = parse_file(spec_path)
    check_names(formula, [o.name for o in scene.objects], scene.labels, source=str(spec_path))
    formula = check_cosafe(formula)
    source = str(spec_path)
    dfa = build_dfa(formula, source=source) if minimal else problem_dfa(formula, source=source)
    inputs = {
        "scene": str(scene_path),
        "scene_sha256": _sha256(scene_path),
        "spec": str(spec_path),
        "spec_sha256": _sha256(spec_path),
        "formula": str(formula),
    }
    return Problem(scene, formula, dfa, inputs)


def first_guide(
    problem: Problem,
    *,
    abstraction: str,
    search: str,
    weight: float | None = None,
    max_memory: float | None = DEFAULT_MAX_MEMORY,
) -> SearchResult:
    """The first guide at initial weights, checked; UnsatisfiableError if none exists."""
    from ltlmanip.planning import plan_task

    result = plan_task(
        problem.scene,
        problem.formula,
        abstraction=abstraction,
        search=search,
        dfa=problem.dfa,
        weight=weight,
        max_memory=max_memory,
    )
    if result.guide is None:
        raise UnsatisfiableError(
            f"{problem.inputs['spec']}: unsatisfiable in this scene {problem.inputs['scene']}: "
            f"the whole reachable product ({result.stats.generated} nodes, {abstraction} "
            "abstraction) has no accepting node"
        )
    return result
