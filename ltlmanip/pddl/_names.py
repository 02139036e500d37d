"""PDDL-safe, case-insensitively unique names for scene objects, nodes and labels."""

from __future__ import annotations

import re


class Names:
    """Maps scene names to PDDL names (lower case, ``[a-z0-9_-]``, starting with a letter)."""

    def __init__(self) -> None:
        self._out: dict[tuple[str, str], str] = {}
        self._taken: set[str] = set()

    def get(self, kind: str, name: str) -> str:
        """The PDDL name of ``name`` of ``kind`` ('obj', 'node', 'label'), assigned on first use."""
        key = (kind, name)
        found = self._out.get(key)
        if found is None:
            base = re.sub(r"[^a-z0-9_-]", "-", name.lower())
            if not base or not base[0].isalpha():
                base = f"{kind[0]}-{base}"
            found, i = base, 2
            while found in self._taken:
                found, i = f"{base}-{i}", i + 1
            self._taken.add(found)
            self._out[key] = found
        return found

    def legend(self) -> list[str]:
        """'pddl-name = scene name' lines for names that changed, for a comment header."""
        return [
            f"{pddl} = {name} ({kind})" for (kind, name), pddl in self._out.items() if pddl != name
        ]
