"""``trainbridge reproduce``: the registry, and cheap figures written as valid PNG + CSV."""

from __future__ import annotations

import csv
import importlib

import numpy as np
import pytest
from _cli import run_trainbridge

from trainbridge import paper
from trainbridge.analysis import dimensionless as D
from trainbridge.errors import InputError
from trainbridge.plotting.paper import is_png


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_registry_covers_the_paper():
    assert set(paper.IDS) == {
        "fig1",
        "fig2",
        "fig5",
        "fig6",
        "fig7",
        "fig8",
        "fig9",
        "fig10",
        "fig11",
        "table2",
    }
    for fid in paper.IDS:
        mod = importlib.import_module(paper.REGISTRY[fid])
        assert mod.ID == fid and callable(mod.run) and mod.TITLE
    assert paper.resolve_ids(["all"]) == list(paper.IDS)
    assert paper.resolve_ids(["fig7", "FIG6", "fig7"]) == ["fig7", "fig6"]
    with pytest.raises(InputError) as e:
        paper.resolve_ids(["fig3"])
    assert e.value.field == "ids"


@pytest.mark.slow
def test_reproduce_cheap_figures(tmp_path):
    out = tmp_path / "figs"
    res = paper.reproduce(["fig6", "table2", "fig9"], out, progress=False)
    assert [r.id for r in res] == ["fig6", "table2", "fig9"]
    for fid in ("fig6", "table2", "fig9"):
        assert is_png(out / f"{fid}.png") and (out / f"{fid}.png").stat().st_size > 10_000
        assert (out / f"{fid}.csv").stat().st_size > 100
    # fig6: the full 10 x 11 grid, values equal to the API's, and some negatives (paper §3.2)
    rows = _rows(out / "fig6.csv")
    assert len(rows) == 110 and {float(r["ld"]) for r in rows} == {0.75}
    r = rows[57]
    # the figure takes the resonance peak (largest bridge response, alpha searched
    # within d/L -/+ 15 %), and the CSV says which alpha that was
    from trainbridge.paper._common import RESONANCE_POINTS, RESONANCE_SEARCH

    found = D.contact_minimum(
        float(r["eta"]), float(r["mu"]), ld=0.75, search=RESONANCE_SEARCH,
        search_points=RESONANCE_POINTS, search_target="response",
    )
    assert float(r["min_contact_force_ratio_axle_15"]) == pytest.approx(
        found.min_contact_force_ratio, abs=1e-12
    )
    assert float(r["alpha"]) == pytest.approx(found.alpha, abs=1e-12)
    assert abs(float(r["alpha"]) * 0.75 - 1.0) <= RESONANCE_SEARCH + 1e-12
    assert any(float(r["min_contact_force_ratio_axle_15"]) < 0 for r in rows)
    # table2: 27 bridges of the paper with the derived ratios
    t2 = _rows(out / "table2.csv")
    assert len(t2) == 27
    slab10 = [x for x in t2 if x["type"] == "Concrete slab" and float(x["span_m"]) == 10.0][0]
    assert float(slab10["mu_eurostar"]) == pytest.approx(2900 / (17664 * 10))
    assert float(slab10["eta_talgo"]) == pytest.approx(9.64 / 14.32)
    # fig9: realistic points (27 bridges x 5 trains on the Talgo-Eurostar line) and loss pairs
    f9 = _rows(out / "fig9.csv")
    real = [x for x in f9 if x["series"] == "realistic"]
    assert len(real) == 27 * 5
    loss = [x for x in f9 if x["series"].startswith("loss")]
    assert loss and all(float(x["mu"]) >= 0.01 for x in loss)
    # paper §3.2: the realistic pairs are far from the dangerous values
    assert "times the mu" in res[2].summary
    # a second run reuses the stored cases
    again = paper.reproduce(["fig6"], out, progress=False)
    assert again[0].summary == res[0].summary


@pytest.mark.slow
def test_cli_reproduce(tmp_path):
    out = tmp_path / "o"
    p = run_trainbridge("reproduce", "fig8", "--out", out, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "[1/1] fig8 done" in p.stderr
    assert is_png(out / "fig8.png")
    vals = np.array([float(r["min_contact_force_ratio_axle_15"]) for r in _rows(out / "fig8.csv")])
    assert vals.size == 110 and vals.min() > 0.0  # paper: no loss of contact at L/d = 2
    bad = run_trainbridge("reproduce", "fig4", "--out", out)
    assert bad.returncode == 2 and "fig4" in bad.stderr and "Traceback" not in bad.stderr


def test_figures_in_two_processes_are_the_files_of_one(tmp_path):
    """``jobs=2`` (the default: figures in two processes) writes the bytes ``jobs=1`` writes."""
    ids = ["fig5", "table2"]
    one = paper.reproduce(ids, tmp_path / "one", progress=False, jobs=1)
    two = paper.reproduce(ids, tmp_path / "two", progress=False, jobs=2)
    assert [r.id for r in two] == ids and [r.summary for r in two] == [r.summary for r in one]
    for fid in ids:
        for ext in ("csv", "png"):
            assert (tmp_path / "two" / f"{fid}.{ext}").read_bytes() == (tmp_path / "one" / f"{fid}.{ext}").read_bytes()


def test_fig5_contact_forces_grow_towards_the_rear(tmp_path):
    """Paper §3.2 / conclusion 2, Fig. 5: rear wheelsets oscillate more (about +/-8 %)."""
    res = paper.reproduce(["fig5"], tmp_path, progress=False)
    assert is_png(tmp_path / "fig5.png")
    rows = _rows(tmp_path / "fig5.csv")
    ratios = np.array(
        [[float(v) if v else np.nan for k, v in r.items() if k != "time_s"] for r in rows]
    )
    dev = np.nanmax(np.abs(ratios - 1.0), axis=0)
    assert ratios.shape[1] == 48
    assert dev[0] < 0.02 < dev[-6:].max() and 0.04 < dev.max() < 0.12
    assert "largest" in res[0].summary
