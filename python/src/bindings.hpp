#pragma once
// The C++ side of the Python package `bopbop` (pybind11): what the binding files share. Each
// bind_*() adds one group of names to the extension module bopbop._bopbop; the package's
// __init__.py re-exports them. The engine and the study room do the work; these files convert.
#include "engine/offline_stage.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json_fwd.hpp>

#include <memory>
#include <string>

namespace bopbop::python {

namespace py = pybind11;

/// A robot as Python holds it: the body and the human gait data, shared by every result made on it.
struct PyModel {
  std::shared_ptr<const Robot> robot;
  std::string path;  // the models folder or the URDF it was loaded from ("" for a body)
  std::string body;  // the body parameters it was made from, as JSON text ("" for a file)
};

/// A solved gait as Python holds it (bopbop.Result), shared with the numpy arrays that view its samples.
struct PyResult {
  std::shared_ptr<const Solution> solution;
  PyModel model;  // the body it was solved on, for its joint names
};

/// A bopbop.Result of `solution`, solved on `model`.
py::object result_object(Solution solution, const PyModel& model);

/// The robot of a `model` argument: the reference one (the package's models folder) for None.
/// @throws ModelError when the reference robot cannot be loaded.
PyModel model_or_reference(const py::object& model);

/// A JSON value as the Python value json.loads() would give (dicts keep the key order).
py::object to_python(const nlohmann::json& value);
/// A Python value (None, bool, int, float or a number type numpy has, str, list, tuple, dict with
/// str keys) as JSON. @throws py::type_error for anything else.
nlohmann::json to_json(py::handle value);

/// A read-only numpy view of `rows` x `columns` doubles at `data` (row-major), kept alive by `owner`:
/// no copy. `columns` 0 gives a one-dimensional array.
py::array view(const double* data, std::size_t rows, std::size_t columns, py::handle owner);

/// A number of worker threads from Python: None for every core (0), else 1 to 256.
/// @throws ParameterError naming "jobs" otherwise.
int threads_of(const py::object& jobs);

void bind_errors(py::module_& m);
void bind_gait(py::module_& m);
void bind_solve(py::module_& m);
void bind_sweep(py::module_& m);
void bind_walk(py::module_& m);
void bind_optimize(py::module_& m);

}  // namespace bopbop::python
