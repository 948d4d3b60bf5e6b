"""Parametric studies: a grid of cases, run in parallel, stored case by case, resumable.

A *study* is a list of *cases*; a case is a flat dict of parameters of one
*kind* (:mod:`.kinds`):

* ``"dimensionless"``: the dimensionless SIM of paper §3.1
  (:mod:`trainbridge.analysis.dimensionless`); parameters ``eta, mu, ld`` and
  optionally ``mu1, alpha, zeta, zeta_t, axles, axle, search, search_target,
  search_points, steps_per_period``; results ``min_contact_force_ratio``,
  ``axle``, ``alpha``, ``max_response`` (and the search fields).
* ``"passage"``: one train at one speed over one bridge
  (:func:`trainbridge.analysis.passage.passage`); parameters named as in a
  case file, ``bridge.<key>``, ``train.name`` (or ``train.file``),
  ``train.model``, ``analysis.<key>``, ``output.position``, plus
  ``speed_kmh`` and optionally ``axles`` (a list of axle numbers whose own
  minimum ``F/P`` is added as ``min_contact_force_ratio_axle_<k>``); results
  the result row (docs/results.md).

Studies are written in TOML (schema in ``docs/studies.md``) or built in Python
(:class:`Study`). :func:`run_study` validates every case, then runs the cases
not yet in the store on local processes (default), in this process
(``workers=1``) or on an existing Dask distributed cluster
(``scheduler="tcp://host:8786"``); each finished case is committed at once to
the SQLite store (:mod:`trainbridge.io.store`), keyed by the hash of its
parameters, so a killed study resumes without recomputing or losing a case,
and local workers end with the process that started them.

Modules, by concern: :mod:`.grid` (values of a grid parameter),
:mod:`.definition` (the study and its TOML file), :mod:`.kinds` with
:mod:`.dimensionless_case` and :mod:`.passage_case` (validating and computing
one case), :mod:`.execution` (:func:`run_study`), :mod:`.workers` (local
processes and Dask), :mod:`.results` (:class:`StudyRun`, :func:`study_table`).
"""

from .definition import MAX_CASES, Study, load_study, study_from_dict
from .dimensionless_case import KEYS as DIMENSIONLESS_KEYS
from .execution import run_study
from .grid import expand_values
from .kinds import KINDS, run_case, validate_case
from .passage_case import SCALARS as PASSAGE_SCALARS
from .passage_case import TABLES as PASSAGE_TABLES
from .results import StudyRun, study_table

__all__ = [
    "DIMENSIONLESS_KEYS",
    "KINDS",
    "MAX_CASES",
    "PASSAGE_SCALARS",
    "PASSAGE_TABLES",
    "Study",
    "StudyRun",
    "expand_values",
    "load_study",
    "run_case",
    "run_study",
    "study_from_dict",
    "study_table",
    "validate_case",
]
