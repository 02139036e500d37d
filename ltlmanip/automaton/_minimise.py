"""Moore partition refinement over symbolic transition functions.

Each state's transition function is a reduced ordered decision diagram whose
leaves are state numbers. Relabelling the leaves with block numbers (and
reducing again) gives a canonical int, so a state's signature is
``(block, relabelled diagram)`` and no letter is ever enumerated.
"""

from __future__ import annotations

from collections.abc import Sequence

from ltlmanip.automaton._diagram import Diagrams


def coarsest_partition(
    diagrams: Diagrams, functions: Sequence[int], accepting: Sequence[bool]
) -> list[int]:
    """Block number of each state in the coarsest partition respecting acceptance.

    ``functions[s]`` is the diagram of state ``s`` (leaves = state numbers).
    Blocks are numbered in order of their first state.
    """
    first: dict[bool, int] = {}
    block = [first.setdefault(a, len(first)) for a in accepting]
    count = len(first)
    while True:
        memo: dict[int, int] = {}
        signatures: dict[tuple[int, int], int] = {}
        refined = [
            signatures.setdefault(
                (block[s], diagrams.relabel(f, block.__getitem__, memo)), len(signatures)
            )
            for s, f in enumerate(functions)
        ]
        if len(signatures) == count:
            return refined
        block, count = refined, len(signatures)
