// Stores: a shape database made by `shapeprint db init` (an SQLite file or a PostgreSQL URI),
// with add, query, names and remove as the `db` commands do them, and duplicates as
// `shapeprint duplicates --db` finds them.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <map>

#include "bindings.h"
#include "shapeprint/applications/evaluate_collection.h"
#include "shapeprint/applications/find_duplicates.h"
#include "shapeprint/applications/shape_space.h"
#include "shapeprint/applications/shape_store.h"

namespace py = pybind11;

namespace shapeprint::python {
namespace {

/// An item to store or query: a Fingerprint (checked against the store), a Surface or a path
/// (fingerprinted under the store's parameters). `source` gets the path, if any.
Fingerprint fingerprint_of(const py::handle& item, const FingerprintStore& store,
                           std::string& source) {
  if (py::isinstance<Fingerprint>(item)) {
    const Fingerprint& fp = item.cast<const Fingerprint&>();
    require_storable(fp, store);
    return fp;
  }
  if (py::isinstance<Surface>(item)) {
    const Surface& surface = item.cast<const Surface&>();
    const py::gil_scoped_release release;
    return fingerprint_for_store(surface, store);
  }
  source = path_of(item);
  const py::gil_scoped_release release;
  return fingerprint_for_store(source, store);
}

py::dict scores_dict(const RetrievalScores& s) {
  py::dict d;  // the fields of `evaluate --json`
  d["nn"] = s.nn;
  d["first_tier"] = s.first_tier;
  d["second_tier"] = s.second_tier;
  d["e_measure"] = s.e_measure;
  d["dcg"] = s.dcg;
  d["queries"] = s.queries;
  return d;
}

py::dict record_dict(const ShapeRecord& r) {
  py::dict d;
  d["name"] = r.name;
  d["label"] = r.label;
  d["source"] = r.source;
  return d;
}

class Store {
 public:
  explicit Store(const py::object& location) {
    const std::string where = py::str(location);  // a str, or a pathlib.Path to an SQLite file
    const py::gil_scoped_release release;
    store_ = open_store(where);
  }

  py::list add(const py::iterable& items, const std::string& label,
               const std::map<std::string, std::string>& labels) {
    require_list(items, "Store.add");
    std::vector<Fingerprint> fingerprints;
    std::vector<std::string> sources;
    for (const py::handle item : items) {
      sources.emplace_back();
      fingerprints.push_back(fingerprint_of(item, *store_, sources.back()));
    }
    AddOptions options;
    options.label = label;
    options.labels = labels;
    std::vector<ShapeRecord> added;
    {
      const py::gil_scoped_release release;
      added = add_to_store(*store_, fingerprints, sources, options);
    }
    py::list out;
    for (const ShapeRecord& r : added) out.append(record_dict(r));
    return out;
  }

  py::list query(const py::handle& item, std::size_t top, double min_resemblance,
                 const std::string& method) {
    const SearchOptions options{top, min_resemblance, query_method_from_string(method)};
    std::string source;
    const Fingerprint query = fingerprint_of(item, *store_, source);
    StoreSearch result;
    {
      const py::gil_scoped_release release;
      result = search_store(*store_, query, options);
    }
    py::list out;  // the fields of `db query --json`
    for (const SearchHit& hit : result.hits) out.append(from_json(to_json(hit)));
    return out;
  }

  Fingerprint fingerprint(const py::handle& item) {
    std::string source;
    return fingerprint_of(item, *store_, source);
  }

  std::vector<std::string> names() {
    std::vector<std::string> out;
    for (const ShapeRecord& r : store_->list()) out.push_back(r.name);
    return out;
  }

  py::list resemblance_block(StoreRange rows, StoreRange columns, double min_resemblance) {
    std::vector<ResemblancePair> pairs;
    {
      const py::gil_scoped_release release;
      pairs = shapeprint::resemblance_block(*store_, rows, columns, min_resemblance);
    }
    py::list out;
    for (const ResemblancePair& p : pairs) out.append(py::make_tuple(p.a, p.b, p.resemblance));
    return out;
  }

  void remove(const std::vector<std::string>& names) {
    const py::gil_scoped_release release;
    store_->remove(names);
  }

  py::dict embed(const std::vector<std::string>& excluded_labels,
                 const std::map<std::string, std::string>& labels) {
    ShapeSpace space;
    {
      const py::gil_scoped_release release;
      space =
          embed_collection(load_collection(*store_, labels), excluded_labels, store_->location());
    }
    py::list names, shape_labels;
    for (const ShapeRecord& r : space.shapes) names.append(r.name), shape_labels.append(r.label);
    py::dict d;
    d["names"] = names;
    d["labels"] = shape_labels;
    d["xy"] = space.xy;
    return d;
  }

  py::object duplicates(double min_resemblance, double copy_resemblance) {
    DuplicateOptions options;
    options.min_resemblance = min_resemblance;
    options.copy_resemblance = copy_resemblance;
    Duplicates found;
    {
      const py::gil_scoped_release release;
      found = find_duplicates(*store_, options);
    }
    return from_json(to_json(found));
  }

  py::dict evaluate(const std::map<std::string, std::string>& labels) {
    RetrievalEvaluation e;
    {
      const py::gil_scoped_release release;
      e = evaluate_collection(load_collection(*store_, labels), store_->location());
    }
    py::dict out = scores_dict(e.overall);
    py::dict per_class;
    for (const auto& [name, s] : e.per_class) per_class[py::str(name)] = scores_dict(s);
    out["per_class"] = per_class;
    return out;
  }

  const std::string& location() const { return store_->location(); }
  const StoreHeader& header() const { return store_->header(); }

 private:
  std::unique_ptr<FingerprintStore> store_;
};

}  // namespace

void bind_store(py::module_& m) {
  py::class_<Store>(m, "Store", "A shape database made by `shapeprint db init`.")
      .def(py::init<const py::object&>(), py::arg("location"),
           "Opens the store at an SQLite path or a PostgreSQL URI (postgresql://...).")
      .def("add", &Store::add, py::arg("items"), py::arg("label") = "",
           py::arg("labels") = std::map<std::string, std::string>{},
           "Stores Fingerprints, Surfaces or files in one transaction (all or none); a shape's "
           "label is labels[name], else `label`. Returns what it stored: a dict {name, label, "
           "source} per shape, in order.")
      .def("query", &Store::query, py::arg("query"), py::arg("top") = 10,
           py::arg("min_resemblance") = 0.0, py::arg("method") = "auto",
           "The stored shapes most resembling a Fingerprint, Surface or file, best first, as "
           "dicts with the fields of `db query --json`.")
      .def("fingerprint", &Store::fingerprint, py::arg("item"),
           "The fingerprint `add` would store for a Surface or file (normalised and fingerprinted "
           "under the store's parameters), or a Fingerprint checked against them.")
      .def("names", &Store::names, "The stored shapes' names, in the order they were added.")
      .def("resemblance_block", &Store::resemblance_block, py::arg("rows"), py::arg("columns"),
           py::arg("min_resemblance") = 0.0,
           "[(a, b, resemblance)]: the stored pairs, one at a position in rows = (first, end) "
           "and one at a later position in columns, resembling at least min_resemblance (one "
           "block of the matrix shapeprint.distributed.matrix tiles).")
      .def("remove", &Store::remove, py::arg("names"),
           "Removes the named shapes in one transaction (ValueError, nothing removed, when one "
           "is not stored).")
      .def("embed", &Store::embed, py::arg("exclude_labels") = std::vector<std::string>{},
           py::arg("labels") = std::map<std::string, std::string>{},
           "The shape space as `shapeprint embed` draws it: classical MDS of 1 - resemblance. "
           "Returns {names, labels, xy (n x 2)}; `labels` override stored labels by name.")
      .def("duplicates", &Store::duplicates,
           py::arg("min_resemblance") = DuplicateOptions{}.min_resemblance,
           py::arg("copy_resemblance") = DuplicateOptions{}.copy_resemblance,
           "Copies and variants among the stored fingerprints, as `shapeprint duplicates --db` "
           "finds them (named by their stored names; a store holds one scale, so no parts): "
           "what shapeprint.duplicates() returns.")
      .def("evaluate", &Store::evaluate, py::arg("labels") = std::map<std::string, std::string>{},
           "Leave-one-out retrieval scores as `shapeprint evaluate --json` prints them.")
      .def("__len__", [](Store& s) { return s.names().size(); })
      .def_property_readonly("location", &Store::location)
      .def("__repr__", [](Store& s) {
        const StoreHeader& h = s.header();
        return "<shapeprint.Store '" + s.location() + "': " + std::to_string(s.names().size()) +
               " shapes, m " + std::to_string(h.params.m) + ", normalisation " +
               to_string(h.normalization) + ">";
      });
  m.def("is_server_location", &is_server_location, py::arg("location"),
        "True when `location` names a PostgreSQL store (a postgresql:// or postgres:// URI, or a "
        "key=value DSN with dbname= or host=), False for an SQLite file.");
}

}  // namespace shapeprint::python
