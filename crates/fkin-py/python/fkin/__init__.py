"""fkin: forward kinematics of robots from DH tables, products of exponentials and URDF.

>>> import fkin
>>> robot = fkin.robot("puma560")              # Craig's modified-DH Puma 560
>>> robot.fk([0.1, -0.5, 0.8, 0.2, 0.4, -0.3])[:3, 3].round(6)
array([ 0.254108,  0.175344, -0.212739])

Poses are 4x4 float64 numpy arrays ``world_from_frame``; batches of
configurations ``(N, nq)`` give ``(N, 4, 4)``. Units are radians and metres.
"""

from ._errors import (
    CalibrationError,
    ConfigurationError,
    ConversionError,
    DhFileError,
    Error,
    FileError,
    ModelError,
    NonFiniteError,
    PoeFileError,
    ShapeError,
    UnknownNameError,
    UrdfError,
    WorkspaceError,
    XacroError,
)
from ._report import (
    CalibrationObservability,
    CalibrationParam,
    CalibrationPrediction,
    CalibrationReport,
    CalibrationStats,
)
from ._fkin import (
    DH,
    POE,
    Detection,
    Robot,
    Workspace,
    __version__,
    check,
    detect,
    load,
    quaternion,
    robot,
    robots,
    rpy,
)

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
