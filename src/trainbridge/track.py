"""Vertical rail profiles (track irregularities) under the wheels.

Conventions
--------------------------
* ``x`` [m] is the position along the track, ``x = 0`` at the bridge entry
  (the left support), increasing in the direction of travel; axle ``k`` is at
  ``x_k(t) = V t - d_k``.
* ``r(x)`` [m] is the vertical deviation of the rail top from its nominal
  (straight) position, **positive downward** like every displacement. A wheel
  in permanent contact follows ``z_w = w(x_k) + r(x_k)``, so ``z_w'`` gains
  ``V r'(x_k)`` and ``z_w''`` gains ``V^2 r''(x_k)``.
* A profile is a :class:`RailProfile`: a C2 cubic spline through samples
  ``(x_j, r_j)``, identically zero outside ``[x_min, x_max]``. Its vectorised
  methods :meth:`~RailProfile.elevation`, :meth:`~RailProfile.slope` and
  :meth:`~RailProfile.curvature` give ``r``, ``r'`` [-] and ``r''`` [1/m].

Sources
-------
* File profiles: two-column CSV (header row, then position [m] and deviation
  [m]), natural cubic spline.
* Random profiles: spectral representation (Shinozuka & Jan 1972,
  "Digital simulation of random processes and its applications", J. Sound
  Vib. 25(1):111-128): ``r(x) = sum_j a_j cos(Omega_j x + theta_j)`` with
  ``a_j = sqrt(2 S(Omega_j) dOmega)``, independent uniform phases ``theta_j``,
  ``S`` a **one-sided** PSD in m^2/(rad/m) (variance ``= int_0^inf S dOmega``),
  evaluated on a uniform grid with an inverse FFT and then splined.
* Spectra (``Omega`` wavenumber [rad/m]); see :data:`SPECTRA` and
  ``docs/contact-and-track.md``:

  - German high-speed track spectra, low and high irregularity level
    ("German low/high interference" spectra, as reproduced e.g. in
    W. Zhai, *Vehicle-Track Coupled Dynamics*, Springer 2020, ch. 3, and in
    X. Lei, *High Speed Railway Track Dynamics*, Springer 2017, ch. 5):
    ``S(Omega) = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))``,
    ``Omega_c = 0.8246``, ``Omega_r = 0.0206`` rad/m,
    ``A_v = 4.032e-7`` (low) / ``1.080e-6`` (high) m rad.
  - US FRA track classes 1-6 (Hamid & Yang 1981; as reproduced in Lei 2017,
    ch. 5): ``S(Omega) = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2))``
    [cm^2/(rad/m)], ``k = 0.25``, ``Omega_c = 0.8245`` rad/m,
    ``A_v = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339`` cm^2 rad/m for
    classes 1..6 (class 6 is the best track).

  The constants were cross-checked against independent open-source
  implementations (see ``docs/contact-and-track.md``). Default wavelength
  band: 3 m to 80 m (German) or 304.8 m (FRA); see :data:`DEFAULT_BAND_GERMAN`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InputError, check_array

# ---------------------------------------------------------------------------
# spectra
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Spectrum:
    """A one-sided vertical-profile PSD ``S(Omega)`` [m^2/(rad/m)].

    Parameters
    ----------
    name : str
        Name used in case files (``[track] spectrum``).
    kind : {"german", "fra"}
        Analytical form (see the module docstring).
    a_v : float
        Roughness constant ``A_v`` [m rad] (already in SI for FRA: cm^2 -> m^2).
    omega_c : float
        Cut-off wavenumber ``Omega_c`` [rad/m].
    omega_r : float
        Second cut-off ``Omega_r`` [rad/m] (German spectra only).
    k : float
        Multiplier of the FRA form (0.25), 1 for the German form.
    wavelengths : tuple of float
        Default wavelength band ``(min, max)`` [m].
    source : str
        Where the constants come from.
    """

    name: str
    kind: str
    a_v: float
    omega_c: float
    omega_r: float = 0.0
    k: float = 1.0
    wavelengths: tuple = (1.0, 80.0)
    source: str = ""

    def __call__(self, omega):
        """PSD at wavenumbers ``omega`` [rad/m] -> [m^2/(rad/m)] (one-sided)."""
        w2 = np.asarray(omega, dtype=float) ** 2
        c2 = self.omega_c**2
        if self.kind == "german":
            return self.a_v * c2 / ((w2 + self.omega_r**2) * (w2 + c2))
        with np.errstate(divide="ignore"):
            return self.k * self.a_v * c2 / (w2 * (w2 + c2))

    def variance(self, wavelengths=None) -> float:
        """Variance [m^2] of the profile restricted to a wavelength band [m] (numerical integral)."""
        lo, hi = self.wavelengths if wavelengths is None else wavelengths
        om = np.geomspace(2 * math.pi / hi, 2 * math.pi / lo, 20001)
        s = self(om)
        return float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(om)))


_GERMAN_SRC = (
    "German high-speed track spectrum (Zhai 2020, Vehicle-Track Coupled Dynamics, ch. 3; "
    "Lei 2017, High Speed Railway Track Dynamics, ch. 5)"
)
_FRA_SRC = "FRA track class spectrum (Hamid & Yang 1981; Lei 2017, ch. 5)"
_FRA_AV_CM2 = (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339)

DEFAULT_BAND_GERMAN = (3.0, 80.0)
"""Default wavelength band [m] of the German spectra. The spectra are used for 1-80 m in the
literature; the default starts at 3 m (the shortest wavelength of EN 13848-1 band D1) because
the contact model has no track flexibility (rail pads, ballast) to filter shorter waves."""
DEFAULT_BAND_FRA = (3.0, 304.8)
"""Default wavelength band [m] of the FRA spectra (defined for 1.524-304.8 m; 3 m lower bound as above)."""

SPECTRA: dict[str, Spectrum] = {
    "german-low": Spectrum(
        "german-low", "german", 4.032e-7, 0.8246, 0.0206, 1.0, DEFAULT_BAND_GERMAN, _GERMAN_SRC
    ),
    "german-high": Spectrum(
        "german-high", "german", 1.080e-6, 0.8246, 0.0206, 1.0, DEFAULT_BAND_GERMAN, _GERMAN_SRC
    ),
}
for _i, _av in enumerate(_FRA_AV_CM2, start=1):
    SPECTRA[f"fra-{_i}"] = Spectrum(
        f"fra-{_i}", "fra", _av * 1e-4, 0.8245, 0.0, 0.25, DEFAULT_BAND_FRA, _FRA_SRC
    )
"""Built-in spectra by case-file name: ``german-low``, ``german-high``, ``fra-1`` .. ``fra-6``."""


def spectrum(name: str) -> Spectrum:
    """A built-in spectrum by name (case-insensitive), InputError ``track.spectrum`` otherwise."""
    key = str(name).strip().lower()
    if key not in SPECTRA:
        raise InputError(
            "track.spectrum", f"unknown spectrum {name!r}; built-in: {', '.join(SPECTRA)}"
        )
    return SPECTRA[key]


# ---------------------------------------------------------------------------
# profiles
# ---------------------------------------------------------------------------

DEFAULT_START = -500.0
"""Default start [m] of generated random profiles (covers a 386.67 m Eurostar before the bridge)."""
DEFAULT_LENGTH = 2000.0
"""Default length [m] of generated random profiles."""
POINTS_PER_WAVELENGTH = 24
MAX_PROFILE_POSITION = 1e7
"""Largest |position| of a rail profile [m] (10 000 km; beyond, float trouble)."""
MAX_DEVIATION = 1.0
"""Largest |deviation| of a rail profile [m]."""
"""Grid points per shortest wavelength of a generated profile (spline error < 0.1 % in r)."""


class RailProfile:
    """Vertical rail profile ``r(x)`` [m], positive downward, zero outside ``[x_min, x_max]``.

    A natural cubic spline through the samples, so ``r'`` and ``r''`` exist
    (continuous inside the range).

    Parameters
    ----------
    positions : array_like
        Strictly increasing sample positions ``x_j`` [m] along the track (0 at the bridge entry).
    deviations : array_like
        Rail-top deviations ``r_j`` [m], positive downward.
    name : str
        Label (file name or spectrum and seed).
    field : str
        Case-file field named in errors (``track.profile``).
    recipe : dict or None
        For generated profiles: ``spectrum``, ``wavelengths``, ``start``,
        ``length``, ``seed``, so that :meth:`realizations` can draw more.
    """

    def __init__(
        self,
        positions,
        deviations,
        name: str = "profile",
        field: str = "track.profile",
        recipe: dict | None = None,
    ):
        from scipy.interpolate import CubicSpline

        x = check_array(field, positions)
        r = check_array(field, deviations)
        if x.size != r.size:
            raise InputError(field, f"{x.size} positions but {r.size} deviations")
        if x.size < 2:
            raise InputError(field, "a profile needs at least two points")
        if np.any(np.diff(x) <= 0.0):
            raise InputError(field, "positions must be strictly increasing")
        if np.max(np.abs(x)) > MAX_PROFILE_POSITION:
            raise InputError(field, f"a position beyond ±{MAX_PROFILE_POSITION:g} m")
        if np.max(np.abs(r)) > MAX_DEVIATION:
            raise InputError(field, f"a deviation of {np.max(np.abs(r)):.3g} m, above {MAX_DEVIATION:g} m: "
                                    "rail irregularities are millimetres")
        self.name = name
        self.recipe = recipe
        self.x = x
        self.r = r
        self._spline = CubicSpline(x, r, bc_type="natural", extrapolate=False)
        self._d1 = self._spline.derivative(1)
        self._d2 = self._spline.derivative(2)

    @property
    def x_min(self) -> float:
        """First sample position [m]."""
        return float(self.x[0])

    @property
    def x_max(self) -> float:
        """Last sample position [m]."""
        return float(self.x[-1])

    @staticmethod
    def _eval(f, x):
        out = np.nan_to_num(f(np.asarray(x, dtype=float)), nan=0.0)
        return float(out) if out.ndim == 0 else out

    def elevation(self, x):
        """``r(x)`` [m] at positions ``x`` [m] (any shape); zero outside the range."""
        return self._eval(self._spline, x)

    def slope(self, x):
        """``r'(x)`` [-]; zero outside the range."""
        return self._eval(self._d1, x)

    def curvature(self, x):
        """``r''(x)`` [1/m]; zero outside the range."""
        return self._eval(self._d2, x)

    def realizations(self, n: int, seed: int | None = None) -> list["RailProfile"]:
        """``n`` independent realizations of the same spectrum, band and extent (generated profiles only).

        ``seed`` [int] defaults to this profile's seed; the seeds of the
        realizations are spawned from it (``numpy.random.SeedSequence``), so
        the list is reproducible.
        """
        if self.recipe is None:
            raise InputError(
                "track.spectrum", "realizations need a profile generated from a spectrum"
            )
        if isinstance(n, bool) or int(n) != n or n < 1:
            raise InputError("track.realizations", f"must be a positive integer, got {n!r}")
        rec = dict(self.recipe)
        base = rec["seed"] if seed is None else _check_seed(seed)
        if isinstance(base, np.random.SeedSequence):  # a fresh copy: spawn() is stateful
            base = np.random.SeedSequence(entropy=base.entropy, spawn_key=base.spawn_key)
        else:
            base = np.random.SeedSequence(base)
        out = []
        for i, ss in enumerate(base.spawn(int(n))):
            out.append(
                random_profile(
                    rec["spectrum"],
                    seed=ss,
                    wavelengths=rec["wavelengths"],
                    start=rec["start"],
                    length=rec["length"],
                    name=f"{self.name}.{i}",
                )
            )
        return out

    def __repr__(self):
        return (
            f"RailProfile({self.name!r}, {self.x.size} points, [{self.x_min:g}, {self.x_max:g}] m)"
        )


def read_profile_csv(path, field: str = "track.profile") -> RailProfile:
    """Profile from a CSV file: position [m] and deviation [m] (positive down), one sample a line.

    Columns are separated by commas, semicolons or tabs, as in a modes file (the first
    of them found in the first line that is not a comment; with semicolons or tabs a
    decimal comma is read as a point). A first line that is not two numbers is the
    header (optional); blank lines and lines starting with ``#`` are skipped. An empty file, a binary file or a row that
    is not two numbers is refused naming ``field`` and the line.
    """
    from .inputfiles import MAX_PROFILE_BYTES, read_text

    p = Path(path)
    text = read_text(p, field, MAX_PROFILE_BYTES)
    rows = []
    first = _first_line(text)
    head = text.splitlines()[first - 1] if first else ""
    sep = next((d for d in (",", ";", "\t") if d in head), ",")
    for number, line in enumerate(text.splitlines(), start=1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        cells = [c.strip() for c in line.split(sep)]
        if sep != ",":
            cells = [c.replace(",", ".") if "." not in c else c for c in cells]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if not rows and number == _first_line(text):
                continue  # the header
            raise InputError(field, f"{p.name!r} line {number}: expected two numbers, got {line[:60]!r}") from None
        if len(values) != 2:
            raise InputError(field, f"{p.name!r} line {number}: expected two columns, found {len(values)}")
        rows.append(values)
    if not rows:
        raise InputError(field, f"{p.name!r} has no samples (expected lines of position, deviation in m)")
    data = np.array(rows, dtype=float)
    return RailProfile(data[:, 0], data[:, 1], name=p.name, field=field)


def _first_line(text: str) -> int:
    """Number of the first line that is neither blank nor a comment."""
    for number, line in enumerate(text.splitlines(), start=1):
        if line.strip() and not line.strip().startswith("#"):
            return number
    return 0


def _check_band(wavelengths, field="track.wavelengths"):
    w = check_array(field, wavelengths, positive=True)
    if w.size != 2:
        raise InputError(field, f"expected [min, max] in m, got {list(wavelengths)!r}")
    if not w[0] < w[1]:
        raise InputError(field, f"min must be smaller than max, got {list(wavelengths)!r}")
    return float(w[0]), float(w[1])


def _check_seed(seed):
    if isinstance(seed, np.random.SeedSequence):
        return seed
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError("track.seed", f"must be a non-negative integer, got {seed!r}")
    return int(seed)


def random_profile(
    spec,
    seed=0,
    wavelengths=None,
    start: float = DEFAULT_START,
    length: float = DEFAULT_LENGTH,
    name: str | None = None,
) -> RailProfile:
    """One seeded realization of a random rail profile with one-sided PSD ``spec``.

    Parameters
    ----------
    spec : str or Spectrum
        Spectrum name (see :data:`SPECTRA`) or object.
    seed : int or numpy.random.SeedSequence
        Seed; the same seed gives the same profile.
    wavelengths : (float, float) or None
        Band ``[min, max]`` [m] of the harmonics kept; default the spectrum's band.
    start, length : float
        The profile covers ``[start, start + length]`` [m]; zero outside.
    name : str, optional
        Label.

    Notes
    -----
    Spectral representation (Shinozuka & Jan 1972) on the wavenumbers
    ``Omega_m = m dOmega`` of the grid, ``dOmega = 2 pi / (N dx)``, summed by
    an inverse real FFT (exactly the cosine sum sampled at ``x_j``), sampled
    at ``POINTS_PER_WAVELENGTH`` points per shortest wavelength and splined.
    Both ends are tapered to zero over one longest wavelength (cosine
    window) so the profile meets the smooth rail without a step; the taper
    lowers the variance only within that distance of the ends.
    """
    sp = spec if isinstance(spec, Spectrum) else spectrum(spec)
    lo, hi = sp.wavelengths if wavelengths is None else _check_band(wavelengths)
    seed = _check_seed(seed)
    length = float(length)
    if not length > 2.0 * hi:
        raise InputError(
            "track.wavelengths",
            f"the longest wavelength {hi} m needs a profile longer than {2 * hi} m",
        )
    dx = lo / POINTS_PER_WAVELENGTH
    n = int(math.ceil(length / dx))
    n += n % 2
    dx = length / n
    k = np.arange(n // 2 + 1)
    omega = 2.0 * math.pi * k / (n * dx)
    d_omega = 2.0 * math.pi / (n * dx)
    band = (omega >= 2.0 * math.pi / hi) & (omega <= 2.0 * math.pi / lo) & (k > 0) & (k < n // 2)
    rng = np.random.default_rng(seed)
    phases = rng.uniform(0.0, 2.0 * math.pi, omega.size)
    amp = np.zeros(omega.size)
    amp[band] = np.sqrt(2.0 * sp(omega[band]) * d_omega)
    # r_j = sum_m amp_m cos(omega_m x_j + theta_m), x_j = j dx (phase relative to start)
    coef = amp * np.exp(1j * phases) * (n / 2.0)
    r = np.fft.irfft(coef, n)
    x = float(start) + dx * np.arange(n)
    taper = np.ones(n)
    m = int(round(hi / dx))
    ramp = 0.5 * (1.0 - np.cos(math.pi * np.arange(m) / m))
    taper[:m] = ramp
    taper[n - m :] = ramp[::-1]
    label = name or f"{sp.name}#{seed if isinstance(seed, int) else 'spawned'}"
    recipe = {
        "spectrum": sp,
        "wavelengths": (lo, hi),
        "start": float(start),
        "length": length,
        "seed": seed,
    }
    return RailProfile(x, r * taper, name=label, field="track.spectrum", recipe=recipe)


# ---------------------------------------------------------------------------
# case files
# ---------------------------------------------------------------------------

TRACK_KEYS = ("profile", "spectrum", "seed", "wavelengths")


def profile_from_table(table: dict, base_dir=None) -> RailProfile | None:
    """The rail profile of a case file's ``[track]`` table.

    Keys: ``profile = "FILE.csv"`` (relative to ``base_dir``), or
    ``spectrum = NAME`` with optional ``seed`` (default 0) and
    ``wavelengths = [min, max]`` [m] (default the spectrum's band).
    An empty table gives ``None`` (smooth rails). Bad values raise
    ``InputError("track.<key>", ...)``.
    """
    if table is None:
        return None
    if not isinstance(table, dict):
        raise InputError("track", "must be a table")
    for key in table:
        if key not in TRACK_KEYS:
            raise InputError(
                f"track.{key}", f"unknown key {key!r} in [track] (allowed: {', '.join(TRACK_KEYS)})"
            )
    if not table:
        return None
    has_file = "profile" in table
    has_spec = "spectrum" in table
    if has_file == has_spec:
        raise InputError("track.profile", "give exactly one of profile (a CSV file) and spectrum")
    if has_file:
        for key in ("seed", "wavelengths"):
            if key in table:
                raise InputError(f"track.{key}", "only meaningful with spectrum, not with profile")
        f = table["profile"]
        if not isinstance(f, str) or not f.strip():
            raise InputError("track.profile", f"expected a file name, got {f!r}")
        p = Path(f)
        if not p.is_absolute() and base_dir is not None:
            p = Path(base_dir) / p
        return read_profile_csv(p)
    name = table["spectrum"]
    if not isinstance(name, str):
        raise InputError("track.spectrum", f"expected a spectrum name, got {name!r}")
    sp = spectrum(name)
    seed = _check_seed(table.get("seed", 0))
    band = None
    if "wavelengths" in table:
        w = table["wavelengths"]
        if not isinstance(w, (list, tuple)):
            raise InputError("track.wavelengths", f"expected [min, max] in m, got {w!r}")
        band = _check_band(w)
    return random_profile(sp, seed=seed, wavelengths=band)
