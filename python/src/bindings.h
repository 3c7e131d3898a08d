// The Python bindings, one file per layer of the C++ library (as Open3D's bindings mirror its
// tree): each adds its classes and functions to the module.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "shapeprint/applications/fingerprint_batch.h"

namespace shapeprint::python {

void bind_geometry(pybind11::module_& m);     // Surface, read
void bind_fingerprint(pybind11::module_& m);  // Fingerprint, fingerprint, load
void bind_store(pybind11::module_& m);        // Store
void bind_alignment(pybind11::module_& m);    // options, overlap, align, fragments, verify
void bind_duplicates(pybind11::module_& m);   // duplicates

/// A JSON document as the Python objects json.loads makes of it (as the CLI's --json prints it).
pybind11::object from_json(const nlohmann::json& document);

/// The options of shapeprint.fingerprint().
struct FingerprintRequest {
  std::optional<double> delta, rho;
  int m = 1000;
  std::uint64_t seed = 1;
  std::string preset = "auto";  ///< auto, shape, scan or fragile
  bool allow_large = false;
};

/// The batch options of `r`, starting from `request` (a command's preset); std::invalid_argument
/// for an unknown preset name.
BatchOptions batch_options_of(const FingerprintRequest& r, ParameterRequest request = {});

/// Fingerprints of surfaces with parameters shared by all of them, resolved as the CLI resolves
/// several inputs (resolve_batch), starting from `request` (a command's preset).
std::vector<Fingerprint> fingerprints_of(const std::vector<Surface>& surfaces,
                                         const FingerprintRequest& r,
                                         ParameterRequest request = {});
/// The same for an iterable of Surfaces or paths.
std::vector<Fingerprint> fingerprints_of(const pybind11::handle& items, const FingerprintRequest& r,
                                         const ParameterRequest& request = {});
/// A str or os.PathLike as a path; TypeError naming the type of anything else (a numpy array
/// would otherwise become a file name).
std::string path_of(const pybind11::handle& item);
/// Surfaces of an iterable of Surfaces or paths (files read without the GIL).
std::vector<Surface> surfaces_of(const pybind11::handle& items);
/// Refuses (ValueError) one path where `call` takes a list: a str is iterable, and its
/// characters would be read as file names.
void require_list(const pybind11::handle& items, const std::string& call);

}  // namespace shapeprint::python
