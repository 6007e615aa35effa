"""flexdrive: flexible dynamics of wind-turbine drive trains, from Python.

The Python face of the flexdrive Rust toolkit. Every check and every number
comes from the Rust crates (``drivetrain``, ``fatigue``); the JSON summaries
are the documents that ``drivetrain modal|gears|simulate --json`` print.

>>> import flexdrive
>>> m = flexdrive.Model.load("li2019-1p5mw")
>>> m.modal(12).frequencies          # Hz                     # doctest: +SKIP
>>> r = m.simulate("all", duration=5.0, progress=True)       # doctest: +SKIP
>>> r.summary["channels"]["gear4.theta_z"]["amplitude"]      # rad  # doctest: +SKIP

Units are SI throughout (s, Hz, rad, m, N, N·m) except rotor speeds (rpm).
Errors raise :class:`FlexdriveError` (a :class:`ValueError`) carrying the
whole chain of Rust messages; descriptions give ``file:line:col``.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import FlexdriveError

__all__ = [
    "FlexdriveError",
    "Model",
    "Modal",
    "Simulation",
    "Rainflow",
    "Sweep",
    "builtin_models",
    "rainflow",
    "sweep",
    "__version__",
]

__version__: str = _native.__version__

PathLike = Union[str, "os.PathLike[str]"]
Excitation = Union[str, Sequence[str]]


def builtin_models() -> List[str]:
    """The names of the built-in model descriptions (``Model.load(name)``)."""
    return list(_native.builtin_models())


def _excitation(excitation: Excitation) -> str:
    """``"all"``, ``"tvms,ts"`` or ``["tvms", "ts"]`` as the CLI's list."""
    if isinstance(excitation, str):
        return excitation
    names = list(excitation)
    if not all(isinstance(n, str) for n in names):
        raise FlexdriveError(f"excitation = {excitation!r}: expected names (str)")
    return ",".join(names)


def _pandas() -> Any:
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "to_dataframe() needs pandas, which is not installed: "
            "pip install pandas (or pip install 'flexdrive[pandas]')"
        ) from e
    return pandas


@dataclass(frozen=True)
class Modal:
    """A modal analysis (mean mesh stiffness, no damping).

    Attributes:
        model: ``"reduced"`` (Craig–Bampton) or ``"full"``.
        dofs: number of model coordinates.
        frequencies: natural frequencies (Hz), ascending, shape ``(n,)``.
        shapes: mode shapes on the kept physical DOFs, shape
            ``(n, len(shape_dofs))``: row ``k`` is mode ``k`` (m, rad).
        shape_dofs: the global DOF of each column, ``6·node + direction``
            (directions 0–5: x, y, z, θx, θy, θz).
        summary: the JSON document of ``drivetrain modal --json``.
    """

    model: str
    dofs: int
    frequencies: np.ndarray
    shapes: np.ndarray
    shape_dofs: np.ndarray
    summary: Dict[str, Any] = field(repr=False)

    def __repr__(self) -> str:
        freqs = ", ".join(f"{f:.3f}" for f in self.frequencies)
        return (
            f"Modal({self.model} model, {self.dofs} coordinates, "
            f"{len(self.frequencies)} modes: [{freqs}] Hz)"
        )


@dataclass(frozen=True)
class Simulation:
    """A time-domain simulation.

    Attributes:
        time: output times (s), shape ``(samples,)``.
        channels: every output channel by name (``gear4.theta_z`` in rad,
            ``mesh.gear1-gear2.force`` in N, displacements in m, …), each of
            shape ``(samples,)``.
        summary: the JSON document of ``drivetrain simulate --json``
            (options, sizes, wall times in s, warnings, per-channel
            statistics after the skipped transient and largest spectral
            lines).
    """

    time: np.ndarray
    channels: Dict[str, np.ndarray] = field(repr=False)
    summary: Dict[str, Any] = field(repr=False)

    def to_dataframe(self) -> Any:
        """The channels as a pandas DataFrame indexed by ``time_s`` (the
        columns of the CLI's ``timeseries.csv``). Needs pandas."""
        pd = _pandas()
        df = pd.DataFrame(self.channels, index=pd.Index(self.time, name="time_s"))
        return df


@dataclass(frozen=True)
class Rainflow:
    """A rainflow count (ASTM E1049-85; residue as half cycles).

    Attributes:
        range: cycle ranges (load units), one entry per cycle.
        mean: cycle means (load units).
        count: cycle counts (1 or 0.5).
        total_count: sum of the counts.
        dels: damage-equivalent load per Wöhler exponent ``m`` (load
            units), when ``n_eq`` was given; else empty.
        matrix: the ``bins × bins`` range–mean count matrix (ranges along
            the rows), when ``bins`` was given; else ``None``.
        range_edges: the range bin edges of ``matrix`` (``bins + 1``).
        mean_edges: the mean bin edges of ``matrix`` (``bins + 1``).
    """

    range: np.ndarray
    mean: np.ndarray
    count: np.ndarray
    total_count: float
    dels: Dict[float, float]
    matrix: Optional[np.ndarray] = None
    range_edges: Optional[np.ndarray] = None
    mean_edges: Optional[np.ndarray] = None


@dataclass(frozen=True)
class Sweep:
    """A speed sweep: the table of ``drivetrain sweep``'s ``sweep.csv``.

    Attributes:
        rpm: rotor speeds (rpm), ascending.
        mesh_frequencies: every stage's mesh frequency (Hz) by its output
            name (``f_e12``, …), each of shape ``(speeds,)``.
        amplitudes: every channel's amplitude after the transient (half
            the peak-to-peak; m, rad, N) by name, each ``(speeds,)``.
        means: every channel's mean after the transient, each ``(speeds,)``.
        speeds: the speed results as the JSON documents of ``speeds/``.
    """

    rpm: np.ndarray
    mesh_frequencies: Dict[str, np.ndarray] = field(repr=False)
    amplitudes: Dict[str, np.ndarray] = field(repr=False)
    means: Dict[str, np.ndarray] = field(repr=False)
    speeds: List[Dict[str, Any]] = field(repr=False)

    def to_dataframe(self) -> Any:
        """The table as a pandas DataFrame indexed by ``rpm``: the mesh
        frequencies (``NAME_hz``) and the amplitudes, the columns of
        ``sweep.csv``. Needs pandas."""
        pd = _pandas()
        cols: Dict[str, np.ndarray] = {f"{k}_hz": v for k, v in self.mesh_frequencies.items()}
        cols.update(self.amplitudes)
        return pd.DataFrame(cols, index=pd.Index(self.rpm, name="rpm"))


class Model:
    """A drive-train model: a built-in description or a TOML file.

    The drive train and its linear models are built on first use and kept,
    so that several analyses of one model build it once. Every analysis
    first runs the command line's checks (options, resource estimate).
    """

    __slots__ = ("_native",)

    def __init__(self, native: "_native.Model") -> None:
        """Wrap a native model; use :meth:`Model.load`."""
        self._native = native

    @classmethod
    def load(
        cls,
        source: PathLike = "li2019-1p5mw",
        cache: bool = True,
        cache_dir: Optional[PathLike] = None,
    ) -> "Model":
        """Load and validate a description: a built-in name
        (:func:`builtin_models`) or the path of a TOML description.

        With ``cache`` (the default) the Craig–Bampton reductions of the
        reduced model are kept in ``cache_dir`` (default: the command
        line's folder, ``$FLEXDRIVE_CACHE_DIR`` or
        ``~/.cache/flexdrive/reductions``) and read back by later loads of
        the same model; ``cache=False`` neither reads nor writes it.

        Raises:
            FlexdriveError: unknown name, unreadable file or invalid
                description (the message gives ``file:line:col``).
        """
        folder = None if cache_dir is None else os.fspath(cache_dir)
        return cls(_native.Model.load(os.fspath(source), cache, folder))

    @property
    def source(self) -> str:
        """Where the description came from (``<built-in NAME>`` or the path)."""
        return self._native.source

    @property
    def rated_rpm(self) -> float:
        """The rated rotor speed (rpm)."""
        return self._native.rated_rpm

    def to_toml(self) -> str:
        """The description as TOML, without comments."""
        return self._native.to_toml()

    def __repr__(self) -> str:
        return f"flexdrive.Model({self.source!r})"

    def modal(self, n: int = 12, model: str = "reduced") -> Modal:
        """The lowest ``n`` natural frequencies (Hz) and mode shapes of the
        ``"reduced"`` (Craig–Bampton) or ``"full"`` model, as
        ``drivetrain modal --modes n --model MODEL``."""
        d = self._native.modal(n, model)
        return Modal(
            model=d["model"],
            dofs=d["dofs"],
            frequencies=d["frequencies"],
            shapes=d["shapes"],
            shape_dofs=d["shape_dofs"],
            summary=json.loads(d["summary"]),
        )

    def gears(self, rpm: Optional[float] = None) -> Dict[str, Any]:
        """The gear train at rotor speed ``rpm`` (default: rated): overall
        ratio, member speeds (rpm), and per stage its ratio, mesh frequency
        (Hz) and meshes (contact and overlap ratios, mean, least and largest
        stiffness in N/m); the document of ``drivetrain gears --json``."""
        return json.loads(self._native.gears(rpm))

    def simulate(
        self,
        excitation: Optional[Excitation] = None,
        duration: Optional[float] = None,
        dt: Optional[float] = None,
        rpm: Optional[float] = None,
        seed: Optional[int] = None,
        wind: Optional[float] = None,
        model: str = "reduced",
        progress: bool = False,
        openfast: Optional[Union[str, "os.PathLike[str]"]] = None,
        start: float = 0.0,
        tooth_contact: str = "linear",
        modal_cutoff: Union[float, str, None] = None,
    ) -> Simulation:
        """Simulate the drive train, as ``drivetrain simulate``.

        Args:
            excitation: ``"all"``, or names among ``tvms`` (mesh stiffness),
                ``wt`` (wind turbulence), ``ws`` (wind shear), ``ts`` (tower
                shadow), ``pitch``, ``surge``, ``heave`` (platform motions):
                a comma-separated string or a list.
            duration: simulated time (s); default: the description's.
            dt: time step (s); default: the description's.
            rpm: rotor speed (rpm); default: rated.
            seed: turbulence seed; default: the description's.
            wind: mean free wind speed (m/s); default: the description's.
            model: ``"reduced"`` or ``"full"``.
            progress: show a progress bar on stderr (when it is a terminal).
            openfast: an OpenFAST output file (``.out`` or ``.outb``) that
                drives the run (``drivetrain simulate --openfast``): shaft
                torque and loads, generator torque, rotor speed and platform
                motion from the file, from file time ``start`` (s) to its
                end or for ``duration``; ``excitation`` then defaults to
                ``"tvms"``, the only source allowed besides the file's, and
                ``rpm``, ``wind`` and ``seed`` are refused.
            start: file time (s) at which an ``openfast`` run starts.
            tooth_contact: ``"linear"`` (default), ``"separation"`` (one-sided
                meshes) or ``"backlash:<m>"``.
            modal_cutoff: modal truncation of the reduced model: keep the
                system modes below this multiple of the highest mesh
                frequency, with static-correction modes for the dropped ones
                (``drivetrain simulate --modal-cutoff``); ``"none"`` keeps
                every mode; default: the description's
                ``simulation.modal_cutoff`` (none in the built-ins).

        Default ``excitation``: ``"all"`` (``"tvms"`` with ``openfast``).

        The computation releases the GIL.
        """
        d = self._native.simulate(
            None if excitation is None else _excitation(excitation),
            duration,
            dt,
            rpm,
            seed,
            wind,
            model,
            progress,
            None if openfast is None else os.fspath(openfast),
            start,
            tooth_contact,
            modal_cutoff,
        )
        return Simulation(
            time=d["time"],
            channels=dict(zip(d["names"], d["channels"])),
            summary=json.loads(d["summary"]),
        )

    def sweep(
        self,
        rpm: Union[str, Tuple[float, float], Tuple[float, float, float]] = "5:20:0.25",
        excitation: Excitation = "tvms",
        duration: float = 2.0,
        skip: float = 1.0,
        dt: Optional[float] = None,
        jobs: Optional[int] = None,
        progress: bool = False,
    ) -> Sweep:
        """See :func:`sweep` (this model)."""
        return sweep(self, rpm, excitation, duration, skip, dt, jobs, progress)


def _rpm_range(rpm: Union[str, Sequence[float]]) -> str:
    if isinstance(rpm, str):
        return rpm
    parts = [repr(float(x)) for x in rpm]
    if len(parts) not in (2, 3):
        raise FlexdriveError(f"rpm = {rpm!r}: expected (start, end) or (start, end, step)")
    return ":".join(parts)


def sweep(
    model: Union[Model, PathLike] = "li2019-1p5mw",
    rpm: Union[str, Tuple[float, float], Tuple[float, float, float]] = "5:20:0.25",
    excitation: Excitation = "tvms",
    duration: float = 2.0,
    skip: float = 1.0,
    dt: Optional[float] = None,
    jobs: Optional[int] = None,
    progress: bool = False,
) -> Sweep:
    """Response amplitudes against rotor speed, as ``drivetrain sweep``:
    one simulation of the reduced model per speed, in parallel.

    Args:
        model: a :class:`Model`, a built-in name or a description path.
        rpm: speeds ``"start:end:step"`` or ``(start, end[, step])`` (rpm;
            step default 0.25).
        excitation: as in :meth:`Model.simulate` (default ``tvms``).
        duration: simulated time per speed (s).
        skip: start-up transient skipped per speed (s).
        dt: time step (s); default: the description's.
        jobs: parallel simulations (default: all cores).
        progress: show a progress bar on stderr (when it is a terminal).

    The speeds are computed in a temporary folder, removed afterwards (the
    resumable, shardable folders are the command line's). The computation
    releases the GIL.
    """
    m = model if isinstance(model, Model) else Model.load(model)
    with tempfile.TemporaryDirectory(prefix="flexdrive-sweep-") as folder:
        text = m._native.sweep(
            _rpm_range(rpm),
            _excitation(excitation),
            float(duration),
            float(skip),
            dt,
            jobs,
            folder,
            progress,
        )
    speeds = json.loads(text)
    first = speeds[0] if speeds else {}
    names = first.get("mesh_frequency_names", [])
    mesh = {
        n: np.array([s["mesh_frequencies_hz"][k] for s in speeds]) for k, n in enumerate(names)
    }
    keys = list(first.get("amplitudes", {}))
    return Sweep(
        rpm=np.array([s["rpm"] for s in speeds], dtype=float),
        mesh_frequencies=mesh,
        amplitudes={k: np.array([s["amplitudes"][k] for s in speeds]) for k in keys},
        means={k: np.array([s["means"][k] for s in speeds]) for k in keys},
        speeds=speeds,
    )


def rainflow(
    series: Any,
    *,
    method: str = "three-point",
    gate: float = 0.0,
    n_eq: Optional[float] = None,
    exponents: Sequence[float] = (3.0, 6.6, 10.0),
    bins: Optional[int] = None,
) -> Rainflow:
    """Rainflow count of a load series with the ``fatigue`` crate, as
    ``drivetrain rainflow``.

    Args:
        series: the samples (any 1-D array-like of numbers, load units).
        method: ``"three-point"`` (ASTM E1049-85 §5.4.4) or ``"four-point"``.
        gate: hysteresis gate (load units, ≥ 0): smaller reversals are
            filtered out.
        n_eq: equivalent cycle count of the damage-equivalent loads (e.g.
            the series' duration in s for 1 Hz DELs); none without it.
        exponents: Wöhler exponents of the DELs (the CLI's 3, 6.6, 10).
        bins: also bin the cycles into a ``bins × bins`` range–mean matrix.

    Raises:
        FlexdriveError: a non-finite sample, a negative gate, a
            non-positive ``n_eq`` or exponent.
    """
    x = np.ascontiguousarray(series, dtype=np.float64)
    if x.ndim != 1:
        raise FlexdriveError(f"series: expected a 1-D array, got shape {x.shape}")
    d = _native.rainflow(x, method, float(gate), n_eq, [float(m) for m in exponents], bins)
    return Rainflow(
        range=d["range"],
        mean=d["mean"],
        count=d["count"],
        total_count=d["total_count"],
        dels={m: v for m, v in d.get("del", [])},
        matrix=d.get("matrix"),
        range_edges=d.get("range_edges"),
        mean_edges=d.get("mean_edges"),
    )
