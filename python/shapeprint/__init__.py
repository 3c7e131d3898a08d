"""shapeprint: probabilistic fingerprints of 3D shapes, and their resemblance.

    import shapeprint
    a = shapeprint.fingerprint("bunny.ply")
    b = shapeprint.fingerprint(shapeprint.Surface(vertices, faces))   # numpy arrays
    a.resemblance(b)

Errors are FileNotFoundError (a missing file), OSError (a file that cannot be opened) or
ValueError (bad input, bad parameters, incomparable fingerprints, a store that refuses), chosen by
the library's error kind, with the one-line messages of the command line; TypeError for an
argument of the wrong type, also on one line.
"""
import functools as _functools
import re as _re

from ._shapeprint import (  # noqa: F401
    AlignmentOptions,
    Fingerprint,
    RefinementOptions,
    RegistrationOptions,
    Store,
    Surface,
    __version__,
    align,
    duplicates,
    fingerprint,
    fragments,
    is_server_location,
    load,
    matrix,
    overlap,
    read,
    read_parts,
    set_max_threads,
    verify,
    version_line,
)


def _one_line_type_errors(function, name):
    """pybind11 explains an argument of the wrong type over several lines (every overload, then
    the arguments given, whole arrays included): keep the call and what it takes on one line."""

    @_functools.wraps(function)
    def call(*args, **kwargs):
        try:
            return function(*args, **kwargs)
        except TypeError as error:
            text = str(error)
            if "incompatible" not in text:
                raise
            takes = _re.search(r"1\. (\(.*?\))(?: -> |\n|$)", text)
            raise TypeError(
                f"{name}(): an argument of the wrong type; it takes "
                f"{takes.group(1) if takes else 'other arguments (see help)'}"
            ) from None

    return call


for _name in ("align", "duplicates", "fingerprint", "fragments", "load", "matrix", "overlap",
              "read", "read_parts", "verify", "set_max_threads", "is_server_location"):
    globals()[_name] = _one_line_type_errors(globals()[_name], _name)
for _class in (Surface, Store, AlignmentOptions, RegistrationOptions, RefinementOptions):
    _class.__init__ = _one_line_type_errors(_class.__init__, _class.__name__)
for _method in ("add", "query", "fingerprint", "remove", "embed", "evaluate"):
    setattr(Store, _method, _one_line_type_errors(getattr(Store, _method), "Store." + _method))
Fingerprint.resemblance = _one_line_type_errors(Fingerprint.resemblance, "Fingerprint.resemblance")
