"""The exceptions fkin raises. Every one derives from :class:`fkin.Error`."""

from __future__ import annotations

from typing import Optional


class Error(Exception):
    """Base class of every error fkin raises."""


class FileError(Error, ValueError):
    """A robot file that cannot be read: the message is ``FILE:LINE:COL: error: ...``
    followed by the offending line and a caret, as the ``fkin`` command prints it.

    ``path``, ``line`` and ``column`` (1-based, in characters) say where;
    ``line`` and ``column`` are ``None`` when the file could not be opened.
    """

    path: Optional[str]
    line: Optional[int]
    column: Optional[int]

    def __init__(
        self,
        message: str,
        path: Optional[str] = None,
        line: Optional[int] = None,
        column: Optional[int] = None,
    ) -> None:
        super().__init__(message)
        self.path = path
        self.line = line
        self.column = column


class UrdfError(FileError):
    """A URDF file that is not valid XML or not a valid robot."""


class DhFileError(FileError):
    """A DH table file (TOML) with a syntax error, a missing or unknown key or a bad value."""


class PoeFileError(FileError):
    """A product-of-exponentials file (TOML) with a syntax error or a bad screw."""


class XacroError(FileError):
    """A xacro file that could not be expanded (``path``/``line``/``column`` of the fault)."""


class ModelError(Error, ValueError):
    """A robot description that does not give a valid model (bad limits, axes, rows)."""


class ShapeError(Error, ValueError):
    """An array of the wrong shape: a configuration of the wrong length, a wrong ``out=``."""


class ConfigurationError(Error, ValueError):
    """Joint values that do not give a pose (a floating base's zero quaternion)."""


class NonFiniteError(ConfigurationError):
    """A NaN or infinite joint value, or a result that overflows (a joint value far too large); the message names the configuration row and the joint."""


class UnknownNameError(Error, LookupError):
    """A robot, frame or joint name that does not exist; the message lists the known ones."""


class WorkspaceError(Error, ValueError):
    """A workspace analysis that cannot run (bad ranges, voxel size, sample count)."""


class ConversionError(Error, ValueError):
    """A model that cannot be written in the requested form (DH, URDF)."""


class CalibrationError(Error, ValueError):
    """A calibration that cannot run: a robot it cannot model, too few or inconsistent measurements, a fit that diverges."""


__all__ = [
    "CalibrationError",
    "ConfigurationError",
    "ConversionError",
    "DhFileError",
    "Error",
    "FileError",
    "ModelError",
    "NonFiniteError",
    "PoeFileError",
    "ShapeError",
    "UnknownNameError",
    "UrdfError",
    "WorkspaceError",
    "XacroError",
]
