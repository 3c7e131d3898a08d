// Stores: a shape database made by `shapeprint db init` (an SQLite file or a PostgreSQL URI),
// with add, query, names and remove as the `db` commands do them.
#include <pybind11/stl.h>

#include <map>

#include "bindings.h"
#include "shapeprint/store/fingerprint_for_store.h"
#include "shapeprint/store/query_store.h"

namespace py = pybind11;

namespace shapeprint::python {
namespace {

/// An item to store or query: a Fingerprint (checked against the store), a Surface or a path
/// (fingerprinted under the store's parameters). `source` gets the path, if any.
Fingerprint fingerprint_of(const py::handle& item, const FingerprintStore& store,
                           std::string& source) {
  if (py::isinstance<Fingerprint>(item)) {
    const Fingerprint& fp = item.cast<const Fingerprint&>();
    store.require_compatible(fp);
    return fp;
  }
  if (py::isinstance<Surface>(item)) {
    const Surface& surface = item.cast<const Surface&>();
    const py::gil_scoped_release release;
    return fingerprint_for_store(surface, store);
  }
  source = py::str(item);
  const py::gil_scoped_release release;
  return fingerprint_for_store(source, store);
}

QueryMethod query_method(const std::string& name) {
  if (name == "index") return QueryMethod::Index;
  if (name == "exhaustive") return QueryMethod::Exhaustive;
  if (name == "auto") return QueryMethod::Auto;
  throw std::invalid_argument("method must be 'auto', 'index' or 'exhaustive', not '" + name + "'");
}

class Store {
 public:
  explicit Store(const py::object& location) {
    const std::string where = py::str(location);  // a str, or a pathlib.Path to an SQLite file
    const py::gil_scoped_release release;
    store_ = open_store(where);
  }

  void add(const py::iterable& items, const std::string& label,
           const std::map<std::string, std::string>& labels) {
    std::vector<StoredShape> shapes;
    for (const py::handle item : items) {
      StoredShape s;
      s.fingerprint = fingerprint_of(item, *store_, s.record.source);
      s.record.name = s.fingerprint.name;
      const auto it = labels.find(s.record.name);
      s.record.label = it != labels.end() ? it->second : label;
      shapes.push_back(std::move(s));
    }
    const py::gil_scoped_release release;
    store_->add(shapes);
  }

  py::list query(const py::handle& item, std::size_t top, double min_resemblance,
                 const std::string& method) {
    const QueryMethod how = query_method(method);
    std::string source;
    const Fingerprint query = fingerprint_of(item, *store_, source);
    StoreQueryResult result;
    std::map<std::int64_t, ShapeRecord> records;
    {
      const py::gil_scoped_release release;
      result = query_store(*store_, min_hash_keys(query), top, min_resemblance, how);
      std::vector<std::int64_t> ids;
      for (const Match& m : result.matches) ids.push_back(m.id);
      for (StoredShape& s : store_->load(ids)) records[s.record.id] = std::move(s.record);
    }
    py::list out;  // the fields of `db query --json`
    for (const Match& m : result.matches) {
      const ShapeRecord& r = records.at(m.id);
      py::dict d;
      d["name"] = r.name;
      d["resemblance"] = m.resemblance;
      d["matches"] = m.matches;
      d["label"] = r.label;
      d["source"] = r.source;
      out.append(d);
    }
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

  void remove(const std::vector<std::string>& names) {
    const py::gil_scoped_release release;
    store_->remove(names);
  }

  const std::string& location() const { return store_->location(); }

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
           "label is labels[name], else `label`.")
      .def("query", &Store::query, py::arg("query"), py::arg("top") = 10,
           py::arg("min_resemblance") = 0.0, py::arg("method") = "auto",
           "The stored shapes most resembling a Fingerprint, Surface or file, best first, as "
           "dicts with the fields of `db query --json`.")
      .def("fingerprint", &Store::fingerprint, py::arg("item"),
           "The fingerprint `add` would store for a Surface or file (normalised and fingerprinted "
           "under the store's parameters), or a Fingerprint checked against them.")
      .def("names", &Store::names, "The stored shapes' names, in the order they were added.")
      .def("remove", &Store::remove, py::arg("names"),
           "Removes the named shapes in one transaction (ValueError, nothing removed, when one "
           "is not stored).")
      .def("__len__", [](Store& s) { return s.names().size(); })
      .def_property_readonly("location", &Store::location);
}

}  // namespace shapeprint::python
