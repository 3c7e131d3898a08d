"""shapeprint: probabilistic fingerprints of 3D shapes, and their resemblance.

    import shapeprint
    a = shapeprint.fingerprint("bunny.ply")
    b = shapeprint.fingerprint(shapeprint.Surface(vertices, faces))   # numpy arrays
    a.resemblance(b)

Errors are FileNotFoundError (a missing file), OSError (a file that cannot be opened) or
ValueError (bad input, bad parameters, incomparable fingerprints, a store that refuses), chosen by
the library's error kind, with the one-line messages of the command line.
"""
from ._shapeprint import (  # noqa: F401
    AlignmentOptions,
    Fingerprint,
    RefinementOptions,
    RegistrationOptions,
    Store,
    Surface,
    __version__,
    align,
    fingerprint,
    fragments,
    is_server_location,
    load,
    matrix,
    overlap,
    read,
    set_max_threads,
    verify,
    version_line,
)
