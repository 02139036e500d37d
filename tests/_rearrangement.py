"""The rearrangement family of issue 20, written with the scene generator's pieces.

k objects ``o1..ok`` and k bins ``B1..Bk`` (labels ``b1..bk``, one each);
object i starts on bin i+1 (cyclic), or on the bin a permutation gives it;
k free unlabelled spots ``S1..Sk``. No robot (task-only), one area ``I``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ltlmanip.scene._generate import _location, _object


def rearrangement_scene(k: int, start: Sequence[int] | None = None) -> str:
    """Scene text; ``start[i]`` is the bin (0-based) object i starts on (default i+1 mod k)."""
    start = [(i + 1) % k for i in range(k)] if start is None else list(start)
    if sorted(start) != list(range(k)):
        raise ValueError("start must be a permutation of the k bins")
    names = [f"B{i + 1}" for i in range(k)] + [f"S{i + 1}" for i in range(k)]
    cols = max(2, math.ceil(math.sqrt(len(names))))
    text = [
        f'name = "rearrange_k{k}"\n',
        f'description = "Rearrangement: {k} objects onto their {k} bins, {k} free spots"\n',
        "labels = [" + ", ".join(f'"b{i + 1}"' for i in range(k)) + "]\n",
    ]
    for i, name in enumerate(names):
        xy = (0.3 + 0.6 * (i % cols) / (cols - 1), -0.5 + 1.0 * (i // cols) / (cols - 1))
        text.append(_location(name, xy, [f"b{i + 1}"] if i < k else []))
    text += [_object(f"o{i + 1}", f"B{start[i] + 1}") for i in range(k)]
    text.append('\n[graph]\nstart = "I"\narea_positions = { I = [0.5, 0.0, 0.35] }\n')
    return "".join(text)


def final_spec(k: int) -> str:
    """``F(o1@b1 & … & ok@bk)``: the final arrangement."""
    return "F(" + " & ".join(f"o{i}@b{i}" for i in range(1, k + 1)) + ")"


def eventually_spec(k: int) -> str:
    """``F o1@b1 & … & F ok@bk``: each object on its bin at some point."""
    return " & ".join(f"F o{i}@b{i}" for i in range(1, k + 1))


def ordered_spec(k: int) -> str:
    """``F(o1@b1 & F(o2@b2 & … F ok@bk))``: in order."""
    text = f"o{k}@b{k}"
    for i in range(k - 1, 0, -1):
        text = f"o{i}@b{i} & F({text})"
    return f"F({text})"
