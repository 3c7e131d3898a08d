// shapeprint._shapeprint: the C++ library's errors become Python exceptions with the same
// one-line messages, by their kind: a missing file FileNotFoundError, one that cannot be opened
// OSError, everything else ValueError.
#include <pybind11/pybind11.h>
#include <tbb/global_control.h>

#include <memory>

#include "bindings.h"
#include "shapeprint/pipeline/resource_limits.h"
#include "shapeprint/util/error.h"
#include "shapeprint/version.h"

namespace py = pybind11;

PYBIND11_MODULE(_shapeprint, m) {
  m.doc() = "probabilistic fingerprints of 3D shapes (Mitra, Guibas, Giesen, Pauly, SGP 2006)";
  m.attr("__version__") = shapeprint::kVersion;
  m.attr("version_line") = shapeprint::version_line();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const shapeprint::Error& e) {
      // A missing or unreadable file is an OSError, as Python's own open() raises.
      switch (e.kind()) {
        case shapeprint::ErrorKind::MissingFile:
          PyErr_SetString(PyExc_FileNotFoundError, e.what());
          break;
        case shapeprint::ErrorKind::UnreadableFile:
          PyErr_SetString(PyExc_OSError, e.what());
          break;
        default:
          PyErr_SetString(PyExc_ValueError, e.what());
      }
    }
  });
  m.def(
      "set_max_threads",
      [](int threads) {
        if (threads < 1) throw std::invalid_argument("threads must be at least 1");
        static std::unique_ptr<tbb::global_control> limit;
        limit.reset();
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      threads);
      },
      py::arg("threads"),
      "Limits the threads every later call of this process uses (default: all cores), e.g. one "
      "per Dask worker process on a machine shared by several workers.");
  shapeprint::python::bind_geometry(m);
  shapeprint::python::bind_fingerprint(m);
  shapeprint::python::bind_store(m);
  shapeprint::python::bind_alignment(m);
  shapeprint::python::bind_duplicates(m);
}
