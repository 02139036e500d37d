"""One error hierarchy for everything a user can get wrong or run into.

Only :mod:`ltlmanip.cli` turns these into messages and exit codes; library
code raises them and never prints or exits. Each error carries the exit code
the CLI uses for it, one of :data:`EXIT_CODES` (``ltlmanip --help``, the README
and ``docs/exit-codes.md`` say the same; ``tests/test_cli_main.py`` holds them to it).
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from pathlib import Path

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_NO_PLAN = 3
EXIT_TIMEOUT = 4
EXIT_INVALID_PLAN = 5
EXIT_BATCH_FAILED = 6
EXIT_MEMORY = 7
EXIT_CLUSTER_LOST = 8
EXIT_INTERRUPTED = 130

EXIT_CODES: dict[int, str] = {
    EXIT_OK: "ok",
    EXIT_INTERNAL: "internal error",
    EXIT_BAD_INPUT: "bad input",
    EXIT_NO_PLAN: "no plan exists",
    EXIT_TIMEOUT: "timed out",
    EXIT_INVALID_PLAN: "invalid plan",
    EXIT_BATCH_FAILED: "batch failed",
    EXIT_MEMORY: "search memory budget reached",
    EXIT_CLUSTER_LOST: "Dask cluster lost",
    EXIT_INTERRUPTED: "interrupted",
}
"""Every exit code of ``ltlmanip`` -> what it means, in a few words."""


def exit_code_summary() -> str:
    """``'0 ok, 1 internal error, ..., 130 interrupted'``: the table in one line."""
    return ", ".join(f"{code} {meaning}" for code, meaning in EXIT_CODES.items())


def did_you_mean(name: str, choices: Iterable[str]) -> str:
    """Return ' (did you mean X?)' for the closest choice, or ''."""
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def not_utf8(err: UnicodeDecodeError) -> str:
    """Where a file's bytes stop being UTF-8, for a message naming the file:
    ``'byte 0xe9 on line 9 (offset 580) is not UTF-8 text'``."""
    data = err.object
    line = data[: err.start].count(b"\n") + 1
    return f"byte {data[err.start]:#04x} on line {line} (offset {err.start}) is not UTF-8 text"


def list_names(choices: Iterable[str]) -> str:
    """Format valid names for an error message: 'a, b, c' or '(none)'."""
    names = sorted(set(choices))
    return ", ".join(names) if names else "(none)"


def _plural(word: str) -> str:
    return word + ("es" if word.endswith(("s", "sh", "ch", "x")) else "s")


class LtlManipError(Exception):
    """Base of every error ltlmanip raises on purpose."""

    exit_code: int = EXIT_INTERNAL


class InputError(LtlManipError):
    """Something a user gave (file, option, formula) is wrong."""

    exit_code = EXIT_BAD_INPUT


class SpecSyntaxError(InputError):
    """A spec does not parse; carries file, line and column (1-based)."""

    def __init__(self, message: str, *, source: str, text: str, line: int, column: int):
        self.source = source
        self.text = text
        self.line = line
        self.column = column
        lines = text.splitlines() or [""]
        shown = lines[line - 1] if 0 < line <= len(lines) else ""
        caret = " " * (column - 1) + "^"
        super().__init__(f"{source}:{line}:{column}: {message}\n  {shown}\n  {caret}")


class NotCoSafeError(InputError):
    """A formula is not syntactically co-safe, so no finite plan can witness it."""


class UnknownNameError(InputError):
    """A name (object, label, planner, ...) is not one of the valid choices."""

    def __init__(self, what: str, name: str, choices: Iterable[str], *, where: str = ""):
        choices = list(choices)
        prefix = f"{where}: " if where else ""
        super().__init__(
            f"{prefix}unknown {what} {name!r}{did_you_mean(name, choices)}; "
            f"valid {_plural(what)}: {list_names(choices)}"
        )


class FileKeyError(InputError):
    """An input file is wrong at one key path; the message starts ``FILE: KEY:``."""

    def __init__(self, path: Path | str, key: str, message: str):
        self.path = str(path)
        self.key = key
        where = f"{path}: {key}" if key else f"{path}"
        super().__init__(f"{where}: {message}")


class SceneError(FileKeyError):
    """A scene file is malformed or inconsistent; names the file and key path."""


class RobotError(InputError):
    """The robot (URDF, links, joints, start configuration) is unusable."""


class UnknownRobotPartError(UnknownNameError, RobotError):
    """A link or joint name that the robot's URDF does not have."""


class PlanFileError(InputError):
    """A plan or manifest file cannot be read or is of the wrong version."""


class OutputExistsError(InputError):
    """Refusing to overwrite an existing output file without --force."""

    def __init__(self, path: Path | str, *, alternative: str | None = None):
        self.path = str(path)
        hint = f", or {alternative}" if alternative else ""
        super().__init__(f"{path} exists; pass --force to overwrite it{hint}")


class ManifestError(FileKeyError):
    """A batch manifest is malformed; names the file and the key path."""


class BatchFailedError(LtlManipError):
    """A batch finished but a ``--fail-on`` condition (error, timeout, regression) held."""

    exit_code = EXIT_BATCH_FAILED


class UnsatisfiableError(LtlManipError):
    """The reachable product has no accepting node: no plan exists in this scene."""

    exit_code = EXIT_NO_PLAN


class PlanningTimeoutError(LtlManipError):
    """The global time limit ran out before a full plan was found."""

    exit_code = EXIT_TIMEOUT


class PlanInvalidError(LtlManipError):
    """Independent validation of a plan failed."""

    exit_code = EXIT_INVALID_PLAN


class TimingError(LtlManipError):
    """A validated path could not be turned into a limit-respecting, collision-free
    timed trajectory (a bug or a numerical corner case: report it)."""


class ClusterError(LtlManipError):
    """The Dask cluster failed a batch: its scheduler went away, or a task failed on a worker
    outside its run. The rows already received are kept; rerunning finishes the rest."""

    exit_code = EXIT_CLUSTER_LOST


class SimUnavailableError(InputError):
    """A physics replay was asked for but MuJoCo (the ``sim`` extra) is missing or broken."""

    def __init__(self, problem: str = "which is not installed"):
        super().__init__(
            f"the physics replay needs MuJoCo, {problem}; install it with "
            "pip install 'ltlmanip[sim]'"
        )


class OutputDirectoryError(InputError):
    """An output file's directory does not exist (checked before any long computation)."""

    def __init__(self, path: Path | str):
        self.path = str(path)
        super().__init__(f"{path}: directory {Path(path).parent} does not exist; create it first")


class SearchMemoryError(LtlManipError):
    """A product search reached its memory budget (``--max-memory``) before finding a guide."""

    exit_code = EXIT_MEMORY


class NoPlanError(UnsatisfiableError):
    """The synergy loop proved that no plan exists: every guide left needs a banned move.

    ``iterations`` (the loop's :class:`~ltlmanip.synergy.IterationStats`) and
    ``banned_pairs`` ((object, location) pairs without a controller) say how.
    """

    def __init__(self, message: str, *, iterations: tuple = (), banned_pairs: tuple = ()):
        super().__init__(message)
        self.iterations = iterations
        self.banned_pairs = banned_pairs


class DfaTooLargeError(SearchMemoryError):
    """Building a minimal DFA passed its size budget (``ltlmanip dfa --max-size``).

    Exit 7 like the searches' memory budget: the spec is valid, the automaton is
    only too large to build whole (``plan`` then steps it lazily instead).
    """

    def __init__(self, message: str, *, size: int, budget: int):
        super().__init__(message)
        self.size = size
        """Size reached when the build stopped (states + diagram nodes, or + guard cubes)."""
        self.budget = budget
        """The budget it passed."""
