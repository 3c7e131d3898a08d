"""shapeprint: probabilistic fingerprints of 3D shapes, and their resemblance.

    import shapeprint
    a = shapeprint.fingerprint("bunny.ply")
    b = shapeprint.fingerprint(shapeprint.Surface(vertices, faces))   # numpy arrays
    a.resemblance(b)

Errors are ValueError (bad input, incomparable fingerprints) or OSError (a file that cannot be
opened), with the one-line messages of the command line.
"""
from ._shapeprint import (  # noqa: F401
    Fingerprint,
    Store,
    Surface,
    __version__,
    align,
    fingerprint,
    load,
    overlap,
    read,
    set_max_threads,
    verify,
    version_line,
)
