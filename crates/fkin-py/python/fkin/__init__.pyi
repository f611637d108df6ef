"""Type stubs of fkin: forward kinematics from DH tables, products of exponentials and URDF."""

import os
from collections.abc import Mapping, Sequence
from typing import Literal, Optional, Union, final, overload

import numpy as np
import numpy.typing as npt

from ._errors import (
    CalibrationError as CalibrationError,
    ConfigurationError as ConfigurationError,
    ConversionError as ConversionError,
    DhFileError as DhFileError,
    Error as Error,
    FileError as FileError,
    ModelError as ModelError,
    NonFiniteError as NonFiniteError,
    PoeFileError as PoeFileError,
    ShapeError as ShapeError,
    UnknownNameError as UnknownNameError,
    UrdfError as UrdfError,
    WorkspaceError as WorkspaceError,
    XacroError as XacroError,
)
from ._report import (
    CalibrationObservability as CalibrationObservability,
    CalibrationParam as CalibrationParam,
    CalibrationPrediction as CalibrationPrediction,
    CalibrationReport as CalibrationReport,
    CalibrationStats as CalibrationStats,
)

__version__: str

_FloatArray = npt.NDArray[np.float64]
_Float32Array = npt.NDArray[np.float32]

_Configuration = Union[npt.ArrayLike, Mapping[str, float]]
_PathLike = Union[str, "os.PathLike[str]"]
_DhRowLike = Union[Sequence[float], Mapping[str, Union[float, str]]]

@final
class Robot:
    """A compiled robot model; immutable and shareable between threads."""

    @property
    def name(self) -> str: ...
    @property
    def nq(self) -> int: ...
    @property
    def nv(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def frame_names(self) -> list[str]: ...
    @property
    def link_names(self) -> list[str]: ...
    @property
    def lower(self) -> _FloatArray: ...
    @property
    def upper(self) -> _FloatArray: ...
    @property
    def end_effector(self) -> str: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def source(self) -> str: ...
    def neutral(self) -> _FloatArray: ...
    def random(self, n: Optional[int] = None, seed: int = 0) -> _FloatArray: ...
    # numpy's float32 and float64 are one generic class to mypy, so the two
    # overloads look overlapping; they are not.
    @overload
    def fk(  # type: ignore[overload-overlap]
        self,
        q: _Configuration,
        frame: Optional[str] = None,
        *,
        frames: Union[Literal["all"], Sequence[str], None] = None,
        out: Optional[_FloatArray] = None,
        threads: Optional[int] = None,
        dtype: Union[type[np.float64], Literal["float64"], None] = None,
    ) -> _FloatArray: ...
    @overload
    def fk(
        self,
        q: _Configuration,
        frame: Optional[str] = None,
        *,
        frames: Union[Literal["all"], Sequence[str], None] = None,
        out: Optional[_Float32Array] = None,
        threads: Optional[int] = None,
        dtype: Union[type[np.float32], Literal["float32"]],
    ) -> _Float32Array: ...
    # numpy's float32 and float64 are one generic class to mypy, so the two
    # overloads look overlapping; they are not.
    @overload
    def positions(  # type: ignore[overload-overlap]
        self,
        q: _Configuration,
        frame: Optional[str] = None,
        *,
        frames: Union[Literal["all"], Sequence[str], None] = None,
        out: Optional[_FloatArray] = None,
        threads: Optional[int] = None,
        dtype: Union[type[np.float64], Literal["float64"], None] = None,
    ) -> _FloatArray: ...
    @overload
    def positions(
        self,
        q: _Configuration,
        frame: Optional[str] = None,
        *,
        frames: Union[Literal["all"], Sequence[str], None] = None,
        out: Optional[_Float32Array] = None,
        threads: Optional[int] = None,
        dtype: Union[type[np.float32], Literal["float32"]],
    ) -> _Float32Array: ...
    def jacobian(
        self,
        q: _Configuration,
        frame: Optional[str] = None,
        *,
        reference: Literal["aligned", "space", "body"] = "aligned",
        columns: Literal["velocity", "configuration"] = "velocity",
        out: Optional[_FloatArray] = None,
        threads: Optional[int] = None,
    ) -> _FloatArray: ...
    @overload
    def manipulability(
        self,
        q: Union[Sequence[float], Mapping[str, float]],
        frame: Optional[str] = None,
        *,
        axes: Literal["all", "trans", "rot"] = "trans",
        out: None = None,
        threads: Optional[int] = None,
    ) -> float: ...
    @overload
    def manipulability(
        self,
        q: npt.ArrayLike,
        frame: Optional[str] = None,
        *,
        axes: Literal["all", "trans", "rot"] = "trans",
        out: Optional[_FloatArray] = None,
        threads: Optional[int] = None,
    ) -> Union[float, _FloatArray]: ...
    def workspace(
        self,
        samples: int | float = 1000000,
        *,
        voxel: Optional[float] = None,
        seed: int = 0,
        dexterity: bool = False,
        threads: Optional[int] = None,
        frame: Optional[str] = None,
        point: Optional[Sequence[float]] = None,
        ranges: Optional[Mapping[str, tuple[float, float]]] = None,
        hull: bool = True,
        points: bool = True,
        until_stable: Optional[float] = None,
    ) -> Workspace: ...
    def to_dh(
        self,
        convention: Literal["modified", "standard", "mdh", "craig", "sdh", "dh"] = "modified",
        *,
        base: Optional[str] = None,
        tip: Optional[str] = None,
    ) -> Robot: ...
    def calibrate(
        self,
        q: npt.ArrayLike,
        positions: npt.ArrayLike,
        orientations: Optional[npt.ArrayLike] = None,
        *,
        model: Literal["poe", "mdh-hayati", "dh"] = "poe",
        robust: bool = True,
        sigma_position: float = 2e-05,
        sigma_rotation: Optional[float] = None,
        frame: Optional[str] = None,
        accept_implausible: bool = False,
    ) -> tuple[Robot, CalibrationReport]: ...
    def to_urdf(self) -> str: ...
    def to_toml(self) -> str: ...

@final
class Workspace:
    """The result of Robot.workspace: samples, volumes, hull, convergence, dexterity."""

    @property
    def points(self) -> _FloatArray: ...
    @property
    def samples(self) -> int: ...
    @property
    def requested(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def voxel(self) -> float: ...
    @property
    def frame(self) -> int: ...
    @property
    def frame_name(self) -> str: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def voxel_volume(self) -> Optional[float]: ...
    @property
    def interior_volume(self) -> Optional[float]: ...
    @property
    def hull_volume(self) -> Optional[float]: ...
    @property
    def plane(self) -> Optional[tuple[int, float, float, float, Optional[float]]]: ...
    @property
    def reach(self) -> tuple[float, float]: ...
    @property
    def bbox(self) -> _FloatArray: ...
    @property
    def convergence(self) -> list[tuple[int, int, float, Optional[float]]]: ...
    @property
    def dexterous_volume(self) -> Optional[float]: ...
    @property
    def mean_coverage(self) -> Optional[float]: ...
    def to_ply(self, path: _PathLike, *, binary: bool = True) -> None: ...

@final
class Detection:
    """Which reading of a DH table explains reference poses (fkin.detect)."""

    @property
    def explained(self) -> bool: ...
    @property
    def convention(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def position_error(self) -> float: ...
    @property
    def rotation_error(self) -> Optional[float]: ...
    @property
    def robot(self) -> Robot: ...

def load(
    path: _PathLike,
    *,
    package_dirs: Optional[Union[_PathLike, Sequence[_PathLike]]] = None,
    floating_base: bool = False,
    xacro_args: Optional[Mapping[str, Union[str, int, float]]] = None,
) -> Robot: ...
def check(
    path: _PathLike,
    *,
    package_dirs: Optional[Union[_PathLike, Sequence[_PathLike]]] = None,
    xacro_args: Optional[Mapping[str, Union[str, int, float]]] = None,
) -> list[str]: ...
def robot(name: str) -> Robot: ...
def robots() -> list[tuple[str, str]]: ...
def DH(
    rows: Union[Sequence[_DhRowLike], npt.NDArray[np.float64]],
    convention: Literal["modified", "standard", "mdh", "craig", "sdh", "dh"] = "modified",
    *,
    name: str = "dh",
    base: Optional[npt.ArrayLike] = None,
    tool: Optional[npt.ArrayLike] = None,
) -> Robot: ...
def POE(
    screws: npt.ArrayLike,
    home: npt.ArrayLike,
    frame: Literal["space", "body"] = "space",
    *,
    name: str = "poe",
    joint_names: Optional[Sequence[str]] = None,
    lower: Optional[Sequence[float]] = None,
    upper: Optional[Sequence[float]] = None,
) -> Robot: ...
def detect(table: Robot, q: npt.ArrayLike, poses: npt.ArrayLike, *, tolerance: float = 1e-06) -> Detection: ...
def rpy(t: npt.ArrayLike) -> _FloatArray: ...
def quaternion(t: npt.ArrayLike) -> _FloatArray: ...

__all__ = [
    "DH",
    "POE",
    "CalibrationError",
    "CalibrationObservability",
    "CalibrationParam",
    "CalibrationPrediction",
    "CalibrationReport",
    "CalibrationStats",
    "ConfigurationError",
    "ConversionError",
    "Detection",
    "DhFileError",
    "Error",
    "FileError",
    "ModelError",
    "NonFiniteError",
    "PoeFileError",
    "Robot",
    "ShapeError",
    "UnknownNameError",
    "UrdfError",
    "Workspace",
    "WorkspaceError",
    "XacroError",
    "__version__",
    "check",
    "detect",
    "load",
    "quaternion",
    "robot",
    "robots",
    "rpy",
]
