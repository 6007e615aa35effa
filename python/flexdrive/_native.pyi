"""Type stubs of the native module ``flexdrive._native`` (Rust, pyo3).

The public API is the package ``flexdrive``; these low-level functions
return raw parts (numpy arrays, JSON text) that it wraps.
"""

from typing import Any, Dict, List, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

class FlexdriveError(ValueError):
    """An invalid description, option or series, or a failed analysis; the
    message is the whole chain of Rust causes (``file:line:col``)."""

def builtin_models() -> List[str]:
    """The names of the built-in descriptions."""

def rainflow(
    series: npt.NDArray[np.float64],
    method: str = "three-point",
    gate: float = 0.0,
    n_eq: Optional[float] = None,
    exponents: List[float] = [3.0, 6.6, 10.0],
    bins: Optional[int] = None,
) -> Dict[str, Any]:
    """Rainflow count: ``range``, ``mean``, ``count`` (arrays),
    ``total_count``, with ``n_eq`` also ``del`` (``[(m, DEL)]``), with
    ``bins`` also ``matrix``, ``range_edges``, ``mean_edges``."""

class Model:
    """A loaded description; drive train and linear models built on first use."""

    @staticmethod
    def load(source: str, cache: bool = True, cache_dir: Optional[str] = None) -> "Model":
        """A built-in name or a TOML description path; reductions cached in
        ``cache_dir`` (default the command line's folder) unless ``cache`` is false."""
    @property
    def source(self) -> str:
        """``<built-in NAME>`` or the path."""
    @property
    def rated_rpm(self) -> float:
        """Rated rotor speed (rpm)."""
    def to_toml(self) -> str:
        """The description as TOML without comments."""
    def modal(self, n: int = 12, model: str = "reduced") -> Dict[str, Any]:
        """``model``, ``dofs``, ``frequencies`` (Hz), ``shapes``
        (n × kept DOFs), ``shape_dofs``, ``summary`` (JSON text)."""
    def gears(self, rpm: Optional[float] = None) -> str:
        """The gear-train document (JSON text); rpm default rated."""
    def simulate(
        self,
        excitation: Optional[str] = None,
        duration: Optional[float] = None,
        dt: Optional[float] = None,
        rpm: Optional[float] = None,
        seed: Optional[int] = None,
        wind: Optional[float] = None,
        model: str = "reduced",
        progress: bool = False,
        openfast: Optional[str] = None,
        start: float = 0.0,
        tooth_contact: str = "linear",
        modal_cutoff: Union[float, str, None] = None,
    ) -> Dict[str, Any]:
        """``time`` (s), ``names``, ``channels`` (arrays), ``summary`` (JSON text)."""
    def sweep(
        self,
        rpm: str,
        excitation: str,
        duration: float,
        skip: float,
        dt: Optional[float],
        jobs: Optional[int],
        folder: str,
        progress: bool = False,
    ) -> str:
        """The speed results (JSON text of a list) of a sweep into ``folder``."""
