"""The shape of the report that Robot.calibrate returns, for type checkers.

The report is a plain dict; these TypedDicts name its keys and their types
(metres and radians throughout).
"""

from typing import Literal, Optional, TypedDict


class CalibrationStats(TypedDict):
    """A fit's residuals over its measurements (metres, radians)."""

    count: int
    position_rms: float
    position_max: float
    rotation_rms: Optional[float]
    rotation_max: Optional[float]


class CalibrationObservability(TypedDict):
    """Observability indices of the identification Jacobian."""

    o1: float
    o2: float
    o3: float
    o4: float
    o5: float
    condition: float


class CalibrationPrediction(TypedDict):
    """The predicted position error over the workspace (metres)."""

    rms: float
    max: float
    samples: int


class CalibrationParam(TypedDict):
    """One kinematic parameter of the fit."""

    name: str
    status: Literal["identified", "unobservable", "redundant"]
    reason: str
    correction: float
    sigma: float


class CalibrationReport(TypedDict):
    """The report Robot.calibrate returns beside the calibrated robot."""

    model: str
    frame: str
    left_out: list[str]
    before: CalibrationStats
    registered: CalibrationStats
    after: CalibrationStats
    rank: int
    iterations: int
    variance_factor: float
    outliers: list[int]
    singular_values: list[float]
    urdf: Optional[str]
    urdf_note: Optional[str]
    observability: CalibrationObservability
    predicted: CalibrationPrediction
    params: list[CalibrationParam]
