"""The guarded numba decorator: the private option ``_nrt`` is used only where numba accepts it."""

from __future__ import annotations

import math

import numba
import pytest

from trainbridge.solvers import _compile


def _damped_cosine(t, omega, zeta):
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    return math.exp(-zeta * omega * t) * math.cos(wd * t)


def _closed_form(t, omega, zeta):
    # written out again, not taken from the function under test
    return math.exp(-zeta * omega * t) * math.cos(omega * math.sqrt(1.0 - zeta**2) * t)


def test_installed_numba_accepts_the_private_option_and_compiles_with_it():
    assert _compile.nrt_option_accepted()
    f = _compile.njit(cache=False, _nrt=False)(_damped_cosine)
    assert f(0.3, 2 * math.pi * 6.0, 0.01) == pytest.approx(_closed_form(0.3, 2 * math.pi * 6.0, 0.01), rel=1e-14)
    assert not f.targetoptions.get("_nrt", True)  # the option reached numba


def test_numba_refuses_an_option_it_does_not_know_at_the_first_call():
    """The failure the guard avoids: numba checks options only when it compiles."""
    f = numba.njit(cache=False, _no_such_option=False)(_damped_cosine)
    with pytest.raises(KeyError, match="_no_such_option"):
        f(0.3, 1.0, 0.01)
    assert not _compile._numba_knows("_no_such_option")


def test_a_release_without_the_option_gets_plain_compilation(monkeypatch):
    monkeypatch.setattr(_compile, "nrt_option_accepted", lambda: False)
    seen = {}
    real = numba.njit

    def spy(*args, **options):
        seen.update(options)
        return real(*args, **options)

    monkeypatch.setattr(_compile.numba, "njit", spy)
    f = _compile.njit(_nrt=False, cache=False)(_damped_cosine)
    assert "_nrt" not in seen and seen["cache"] is False
    assert f(1.7, 30.0, 0.05) == pytest.approx(_closed_form(1.7, 30.0, 0.05), rel=1e-14)


def test_kernels_are_cached_by_default_and_bare_use_works():
    g = _compile.njit(_damped_cosine)
    assert g._cache.__class__.__name__ == "FunctionCache"
    assert g(0.0, 5.0, 0.02) == 1.0


def test_every_kernel_module_goes_through_the_guarded_decorator():
    """No kernel module takes njit from numba itself (the private option would escape the guard)."""
    from pathlib import Path

    import trainbridge

    pkg = Path(trainbridge.__file__).parent
    direct = [str(p.relative_to(pkg)) for p in pkg.rglob("*.py")
              if p.name != "_compile.py" and any(
                  line.startswith("from numba import") and "njit" in line
                  for line in p.read_text().splitlines())]
    assert direct == []


def test_the_wheel_build_compiles_every_kernel_module_in_one_group():
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent / "build_support"
    if not root.exists():
        pytest.skip("not a source checkout")
    sys.path.insert(0, str(root))
    try:
        import kernel_signatures as ks
    finally:
        sys.path.remove(str(root))
    flat = [m for g in ks.GROUPS for m in g]
    assert len(set(flat)) == len(flat)
    listed = ks.read()
    assert {ks.group_of(m, f) for m, f, _ in listed} == set(range(len(ks.GROUPS)))  # no group idle
    for entry in (e for e in flat if ":" in e):  # a kernel apart from its module calls nothing of it
        module, function = entry.split(":")
        assert (module, function) in {(m, f) for m, f, _ in listed}, entry
        mod = __import__(module, fromlist=["_"])
        calls = {c.co_name for c in getattr(mod, function).py_func.__code__.co_consts
                 if hasattr(c, "co_name")}
        names = set(getattr(mod, function).py_func.__code__.co_names)
        own = {n for n, v in vars(mod).items() if getattr(v, "py_func", None) is not None}
        assert not (names & own) and not calls, (entry, names & own)
