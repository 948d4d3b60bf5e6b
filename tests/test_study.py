"""Parametric studies: TOML grids, SQLite store, local/Dask runs, kill and resume, export."""

from __future__ import annotations

import csv
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

import numpy as np
import pytest
from _cli import run_trainbridge

from trainbridge.analysis import study as S
from trainbridge.errors import InputError
from trainbridge.io.store import Store, case_key

DIMLESS = """
[study]
name = "small"
kind = "dimensionless"
[fixed]
mu1 = 1.3333333333333333
axles = 6
[grid]
ld = [0.75, 2.0]
eta = {start = 0.5, stop = 1.5, step = 0.5}
mu = {geomspace = [0.005, 0.04, 3]}
"""


STUDY_CLI = [sys.executable, "-m", "trainbridge", "study"]  # Popen in the kill test


def _study_cli(*args, timeout=60):
    return run_trainbridge("study", *args, timeout=timeout)


def _stored(db, name):
    with Store(db) as s:
        return {r["key"]: r["results"] for r in s.records(name)}


# -- definition ------------------------------------------------------------------
def test_grid_expansion_and_keys(write_case):
    st = S.load_study(write_case(DIMLESS))
    assert st.kind == "dimensionless" and len(st.cases) == 2 * 3 * 3
    etas = sorted({c["eta"] for c in st.cases})
    assert etas == [0.5, 1.0, 1.5]
    mus = sorted({c["mu"] for c in st.cases})
    assert mus == pytest.approx([0.005, 0.01414213562, 0.04])  # geomspace: sqrt(0.005 x 0.04)
    assert all(c["axles"] == 6 for c in st.cases)
    # keys: same parameters (int vs float) -> same key; any change -> another key
    assert case_key("dimensionless", {"ld": 1, "eta": 2}) == case_key(
        "dimensionless", {"eta": 2.0, "ld": 1.0}
    )
    assert case_key("dimensionless", {"ld": 1, "eta": 2}) != case_key(
        "dimensionless", {"ld": 1, "eta": 2.0001}
    )
    assert case_key("passage", {"ld": 1}) != case_key("dimensionless", {"ld": 1})
    assert len({k for k, _ in st.keyed_cases()}) == len(st.cases)


@pytest.mark.parametrize(
    "text,field",
    [
        ('[study]\nname="x"\nkind="dimensionless"\n[grid]\neta=[1]\nmu=[0.1]\n', "ld"),
        (
            '[study]\nname="x"\nkind="dimensionless"\n[grid]\neta=[1]\nmu=[0.1]\nld=[1]\nspeed=[2]\n',
            "speed",
        ),
        (
            '[study]\nname="x"\nkind="dimensionless"\n[fixed]\nld=1\n[grid]\nld=[1]\neta=[1]\nmu=[0.1]\n',
            "grid.ld",
        ),
        ('[study]\nname="x"\nkind="dimensionless"\n[grid]\nld=[1]\neta=[-1]\nmu=[0.1]\n', "eta"),
        ('[study]\nname="x"\nkind="nope"\n[grid]\nld=[1]\n', "study.kind"),
        ('[study]\nkind="dimensionless"\n[grid]\nld=[1]\n', "study.name"),
        (
            '[study]\nname="x"\nkind="dimensionless"\n[grid]\nld={linspace=[1,2]}\n',
            "grid.ld.linspace",
        ),
        (
            '[study]\nname="x"\n[grid]\nspeed_kmh=[300]\n"bridge.span"=[10]\n',
            "bridge.mass_per_length",
        ),
        ('[study]\nname="x"\n[bogus]\na=1\n', "bogus"),
    ],
)
def test_bad_studies_name_the_field(text, field, write_case):
    with pytest.raises(InputError) as e:
        S.load_study(write_case(text))
    assert e.value.field == field


# -- running -------------------------------------------------------------------
TLM_STUDY = """
[study]
name = "tlm"
kind = "passage"
[fixed.bridge]
span = 25.0
mass_per_length = 22000.0
frequency = 6.0
damping = 0.01
[fixed]
"train.name" = "eurostar"
"train.model" = "tlm"
axles = [44]
[grid]
speed_kmh = [380.0, 417.0]
"output.position" = [0.5, 0.25]
"""


def test_cost_limits_of_a_study_are_checked_first_and_reach_the_cases(tmp_path, write_case):
    path = write_case(TLM_STUDY)
    with pytest.raises(InputError) as e:  # checked while the file is read: before any work
        S.load_study(path, max_work=10.0)
    assert "DOF-steps" in e.value.reason and "above the limit of 10" in e.value.reason
    assert "--max-work" in e.value.reason and e.value.reason.endswith("(case 1 of 4)")
    st = S.load_study(path)
    db = tmp_path / "c.sqlite"
    with pytest.raises(InputError) as e:
        S.run_study(st, db, workers=1, progress=False, max_memory=1.0)
    assert "GB of memory" in e.value.reason and "--max-memory" in e.value.reason
    with pytest.raises(InputError) as e:
        S.run_study(st, db, workers=1, progress=False, max_work=-1.0)
    assert e.value.field == "max_work"
    assert not db.exists()  # refused before the store was opened
    params = st.cases[0]
    for limits in ({"max_work": 10.0, "max_memory": None}, {"max_work": None, "max_memory": 1.0}):
        with pytest.raises(InputError):  # the limits reach the case as it runs, too
            S.run_case("passage", params, limits)
    raised = S.run_case("passage", params, {"max_work": 1e12, "max_memory": 1e10})
    assert raised == S.run_case("passage", params)  # a raised limit changes no number


@pytest.mark.slow
def test_serial_and_process_runs_agree_and_resume_computes_nothing(tmp_path, write_case):
    st = S.load_study(write_case(DIMLESS))
    a, b = tmp_path / "a.sqlite", tmp_path / "b.sqlite"
    ra = S.run_study(st, a, workers=1, progress=False)
    assert (ra.computed, ra.already_done, ra.backend) == (18, 0, "serial")
    rb = S.run_study(st, b, workers=2, chunk_size=3, progress=False)
    assert rb.computed == 18 and rb.backend.startswith("processes")
    assert _stored(a, "small") == _stored(b, "small")
    again = S.run_study(st, a, workers=2, progress=False)
    assert (again.computed, again.already_done) == (0, 18)
    # values are the dimensionless API's
    from trainbridge.analysis.dimensionless import min_contact_force_ratio

    c = st.cases[5]
    res = _stored(a, "small")[case_key("dimensionless", c)]
    assert res["min_contact_force_ratio"] == min_contact_force_ratio(
        c["eta"], c["mu"], c["mu1"], c["ld"], n_axles=6
    )


@pytest.mark.slow
def test_dask_local_cluster_gives_the_local_results(tmp_path, write_case):
    import distributed
    path = write_case(DIMLESS)
    st = S.load_study(path)
    local = tmp_path / "local.sqlite"
    S.run_study(st, local, workers=1, progress=False)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        res = S.run_study(
            st,
            tmp_path / "dask.sqlite",
            scheduler=cluster.scheduler_address,
            chunk_size=2,
            progress=False,
        )
        cli = _study_cli("run", path, "--db", tmp_path / "cli.sqlite", "--scheduler",
                         cluster.scheduler_address, "--json", "--no-progress", timeout=120)
    assert res.computed == 18 and res.backend.startswith("dask(")
    assert _stored(tmp_path / "dask.sqlite", "small") == _stored(local, "small")
    assert cli.returncode == 0, cli.stderr
    assert json.loads(cli.stdout)["backend"].startswith("dask(")
    assert _stored(tmp_path / "cli.sqlite", "small") == _stored(local, "small")


def test_a_cluster_without_dask_installed_is_refused_naming_the_scheduler(tmp_path, write_case,
                                                                          monkeypatch):
    """Dask is an optional extra: without it, --scheduler is one line naming the field."""
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    st = S.load_study(write_case(DIMLESS))
    with pytest.raises(InputError) as err:
        S.run_study(st, tmp_path / "x.sqlite", scheduler="tcp://127.0.0.1:8786", progress=False)
    assert err.value.field == "scheduler" and "trainbridge[cluster]" in str(err.value)
    assert not (tmp_path / "x.sqlite").exists() or not _stored(tmp_path / "x.sqlite", "small")


@pytest.mark.slow
def test_killed_study_resumes_with_every_case_once(tmp_path, write_case):
    """SIGKILL the CLI mid-way; the rerun computes only the missing cases."""
    text = DIMLESS.replace("axles = 6", "axles = 6\nsteps_per_period = 40000")
    path = write_case(text)
    db = tmp_path / "k.sqlite"
    cmd = [*STUDY_CLI, "run", str(path), "--db", str(db), "--workers", "1", "--chunk-size", "1",
           "--no-progress"]
    proc = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True
    )
    try:
        deadline = time.time() + 90
        n = 0
        while time.time() < deadline:
            if db.exists():
                try:
                    with sqlite3.connect(db) as con:
                        n = con.execute("SELECT COUNT(*) FROM cases").fetchone()[0]
                except sqlite3.OperationalError:
                    n = 0
            if n >= 3:
                break
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    with Store(db) as s:
        before = s.count()
    assert 3 <= before < 18
    out = subprocess.run(cmd + ["--json"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["already_done"] == before and summary["computed"] == 18 - before
    with sqlite3.connect(db) as con:
        assert con.execute("SELECT COUNT(*) FROM cases").fetchone()[0] == 18
        dup = con.execute(
            "SELECT key, COUNT(*) FROM cases GROUP BY key HAVING COUNT(*) > 1"
        ).fetchall()
        assert dup == []
    # nothing was corrupted: the resumed store equals a clean run
    clean = tmp_path / "clean.sqlite"
    S.run_study(S.load_study(path), clean, workers=1, progress=False)
    assert _stored(db, "small") == _stored(clean, "small")


def test_failed_cases_are_recorded_and_retried(tmp_path, monkeypatch):
    calls = []

    def run(params):
        calls.append(params["x"])
        if params["x"] == 2 and len(calls) < 4:
            raise RuntimeError("transient")
        return {"y": params["x"] ** 2}

    monkeypatch.setitem(S.KINDS, "toy", (lambda p, limits: None, lambda p, limits: run(p)))
    st = S.Study("toy-study", "toy", [{"x": 1}, {"x": 2}, {"x": 3}])
    db = tmp_path / "f.sqlite"
    r1 = S.run_study(st, db, workers=1, progress=False)
    assert (r1.computed, r1.failed) == (2, 1)
    with Store(db) as s:
        assert [f["error"] for f in s.failures("toy-study")] == ["RuntimeError: transient"]
    r2 = S.run_study(st, db, workers=1, progress=False)
    assert (r2.already_done, r2.computed, r2.failed) == (2, 1, 0)
    with Store(db) as s:
        assert s.failures() == []
        assert [r["results"]["y"] for r in s.records("toy-study")] == [1, 4, 9]


def test_passage_study_export(tmp_path, write_case):
    """A passage study (travelling loads, fast) through the case-file parser; CSV and DataFrame."""
    st = S.load_study(write_case(TLM_STUDY))
    db = tmp_path / "p.sqlite"
    S.run_study(st, db, workers=1, progress=False)
    from trainbridge import Bridge
    from trainbridge.analysis.passage import passage
    from trainbridge.options import AnalysisOptions

    ref = passage(
        Bridge(span=25.0, mass_per_length=22000.0, frequency=6.0, damping=0.01),
        "eurostar",
        417.0 / 3.6,
        "moving-loads",
        AnalysisOptions(position=0.25),
    ).row()
    out = tmp_path / "p.csv"
    exported = _study_cli("export", "--db", db, "--csv", out, "--study", "tlm", timeout=120)
    assert exported.returncode == 0, exported.stderr
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 4
    row = [
        r for r in rows if float(r["speed_kmh"]) == 417.0 and float(r["output.position"]) == 0.25
    ][0]
    assert float(row["max_acceleration"]) == pytest.approx(ref["max_acceleration"], rel=1e-12)
    assert float(row["min_contact_force_ratio_axle_44"]) == 1.0
    df = S.study_table(db, "tlm")
    assert len(df) == 4 and {"bridge.span", "train.name", "max_displacement"} <= set(df.columns)
    assert np.all(df["max_acceleration"] > 0)


@pytest.mark.slow
def test_cli_status_and_errors(tmp_path, write_case):
    path = write_case(DIMLESS)
    db = tmp_path / "c.sqlite"
    run = _study_cli("run", path, "--db", db, "--workers", "1", "--no-progress", timeout=120)
    assert run.returncode == 0 and "18 computed" in run.stdout
    st = _study_cli("status", "--db", db, "--json")
    assert json.loads(st.stdout) == [
        {"name": "small", "kind": "dimensionless", "cases": 18, "done": 18, "failed": 0}
    ]
    bad = _study_cli("run", tmp_path / "none.toml", "--db", db)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
    bad = _study_cli("status", "--db", tmp_path / "missing.sqlite")
    assert bad.returncode == 2 and "db" in bad.stderr


def test_edited_study_is_refused_unless_replaced(tmp_path):
    db = tmp_path / "e.sqlite"
    a = S.Study(
        "edit", "dimensionless", [{"eta": e, "mu": 0.01, "ld": 1.0, "axles": 3} for e in (1.0, 2.0)]
    )
    S.run_study(a, db, workers=1, progress=False)
    b = S.Study(
        "edit",
        "dimensionless",
        [{"eta": e, "mu": 0.01, "ld": 1.0, "axles": 3} for e in (2.0, 3.0, 4.0)],
    )
    with pytest.raises(InputError) as e:
        S.run_study(b, db, workers=1, progress=False)
    assert e.value.field == "study.name"
    assert "'edit'" in e.value.reason and "2 added, 1 removed" in e.value.reason
    with Store(db) as s:  # nothing computed, the stored definition untouched
        assert s.count() == 2
        assert [x["params"]["eta"] for x in s.records("edit")] == [1.0, 2.0]
    reordered = S.Study("edit", "dimensionless", list(reversed(a.cases)))
    with pytest.raises(InputError, match="same 2 cases in another order"):
        S.run_study(reordered, db, workers=1, progress=False)
    with Store(db) as s, pytest.raises(InputError, match="kind 'dimensionless'"):
        s.register_study("edit", "passage", {}, [(case_key("passage", {"x": 1}), {"x": 1})])
    # the same cases again (a resume) are accepted; --replace redefines on purpose
    assert S.run_study(a, db, workers=1, progress=False).already_done == 2
    r = S.run_study(b, db, workers=1, progress=False, replace=True)
    assert (r.already_done, r.computed) == (1, 2)
    with Store(db) as s:
        assert s.studies() == [
            {"name": "edit", "kind": "dimensionless", "cases": 3, "done": 3, "failed": 0}
        ]
        assert [x["params"]["eta"] for x in s.records("edit")] == [2.0, 3.0, 4.0]
        assert s.count() == 4  # the dropped case stays cached
