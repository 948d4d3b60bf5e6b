"""A study: its name, kind and list of cases, from a TOML file or built in Python."""

from __future__ import annotations

import itertools
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

from ...errors import InputError
from ...io.store import case_key
from .grid import expand_values, flatten
from .kinds import KINDS, check_kind, cost_limits

MAX_CASES = 1_000_000
"""Most cases one study may hold."""


@dataclass(frozen=True)
class Study:
    """A named list of cases of one kind.

    Parameters
    ----------
    name : str
        Study name (key of the study in the store).
    kind : str
        ``"dimensionless"`` or ``"passage"`` (see :data:`KINDS`).
    cases : list of dict
        Parameters of each case (flat dicts; dotted names for passages).
    definition : dict
        The TOML definition, stored with the study for the record.
    base_dir : str
        Directory relative train files are resolved against.
    """

    name: str
    kind: str
    cases: list
    definition: dict = field(default_factory=dict)
    base_dir: str = "."
    _validated: tuple | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError("study.name", "must be a non-empty string")
        check_kind(self.kind)
        if not self.cases:
            raise InputError("grid", "the study has no cases")
        if len(self.cases) > MAX_CASES:
            raise InputError("grid", f"{len(self.cases)} cases, more than {MAX_CASES}")

    def keyed_cases(self) -> list[tuple[str, dict]]:
        """``[(key, params), ...]`` in grid order, duplicates removed."""
        seen, out = set(), []
        for c in self.cases:
            k = case_key(self.kind, c)
            if k not in seen:
                seen.add(k)
                out.append((k, c))
        return out

    def validate(self, *, max_work=None, max_memory=None) -> None:
        """Validate every case without running any (InputError naming the parameter and,
        in a study of several cases, which case).

        The estimated cost of each case is checked against ``max_work`` [time steps x
        DOFs] and ``max_memory`` [bytes] (default: the limits of the case's model, see
        ``docs/limits.md``).
        """
        limits = cost_limits(max_work, max_memory)
        if self._validated == tuple(limits.values()):
            return
        check = KINDS[self.kind][0]
        n = len(self.cases)
        for i, c in enumerate(self.cases):
            try:
                check(c, limits)
            except InputError as exc:
                if n == 1:
                    raise
                raise InputError(exc.field, f"{exc.reason} (case {i + 1} of {n})") from None
        object.__setattr__(self, "_validated", tuple(limits.values()))


def _grid_size(names, values) -> int:
    return math.prod(len(v) for v in values) if names else 0


def study_from_dict(data: dict, base_dir: str = ".", *, max_work=None, max_memory=None) -> Study:
    """A validated :class:`Study` from the parsed TOML tables ``study``, ``fixed``, ``grid``,
    ``cases``; ``max_work`` and ``max_memory`` as in :meth:`Study.validate`."""
    unknown = set(data) - {"study", "fixed", "grid", "cases"}
    if unknown:
        raise InputError(sorted(unknown)[0], "unknown table (expected study, fixed, grid, cases)")
    head = data.get("study", {})
    if not isinstance(head, dict):
        raise InputError("study", "must be a table")
    extra = set(head) - {"name", "kind", "description"}
    if extra:
        raise InputError(
            f"study.{sorted(extra)[0]}", "unknown key (expected name, kind, description)"
        )
    if "name" not in head:
        raise InputError("study.name", "missing")
    kind = head.get("kind", "passage")
    for t in ("fixed", "grid"):
        if not isinstance(data.get(t, {}), dict):
            raise InputError(t, "must be a table")
    fixed = flatten(data.get("fixed", {}))
    grid = flatten(data.get("grid", {}))
    both = set(fixed) & set(grid)
    if both:
        raise InputError(f"grid.{sorted(both)[0]}", "given both in [fixed] and [grid]")
    names = list(grid)
    values = [expand_values(f"grid.{n}", grid[n]) for n in names]
    explicit = data.get("cases", [])
    if not isinstance(explicit, list):
        raise InputError("cases", "must be an array of tables [[cases]]")
    total = _grid_size(names, values) + len(explicit)
    if total > MAX_CASES:
        raise InputError("grid", f"{total:.3g} cases, more than {MAX_CASES}")
    cases = []
    if names or not explicit:
        for combo in itertools.product(*values):
            cases.append({**fixed, **dict(zip(names, combo))})
    for i, c in enumerate(explicit):
        if not isinstance(c, dict):
            raise InputError(f"cases[{i}]", "must be a table")
        cases.append({**fixed, **flatten(c)})
    if kind == "passage":
        for c in cases:  # resolve relative mode, train and profile files against the study file
            for k in ("bridge.file", "train.file", "track.profile"):
                if isinstance(c.get(k), str) and not os.path.isabs(c[k]):
                    c[k] = str(Path(base_dir) / c[k])
    study = Study(str(head["name"]), kind, cases, definition=data, base_dir=str(base_dir))
    study.validate(max_work=max_work, max_memory=max_memory)
    return study


def load_study(path, *, max_work=None, max_memory=None) -> Study:
    """Read and validate a study TOML file (schema: ``docs/studies.md``); ``max_work`` and
    ``max_memory`` raise the limits of the cost of a case (:meth:`Study.validate`)."""
    from ...inputfiles import read_toml

    p = Path(path)
    return study_from_dict(read_toml(p, "study"), base_dir=str(p.parent), max_work=max_work,
                           max_memory=max_memory)
