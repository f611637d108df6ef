"""get_package_share_directory through folders listed in FKIN_XACRO_PACKAGES.

Each folder either holds packages (DIR/NAME) or is one (named NAME).
"""
import os


class PackageNotFoundError(KeyError):
    pass


def get_package_share_directory(name):
    for d in os.environ.get("FKIN_XACRO_PACKAGES", "").split(os.pathsep):
        if not d:
            continue
        if os.path.isdir(os.path.join(d, name)):
            return os.path.join(d, name)
        if os.path.basename(os.path.normpath(d)) == name and os.path.isdir(d):
            return d
    raise PackageNotFoundError("package '%s' not found" % name)
