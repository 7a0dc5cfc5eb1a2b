// bopbop._bopbop: the extension module, its exceptions and the conversions every binding uses.
#include "bindings.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::python {

namespace {

// The exception classes, made once at import (the module is never unloaded).
PyObject* g_gait_error = nullptr;
PyObject* g_parameter_error = nullptr;
PyObject* g_infeasible_gait = nullptr;
PyObject* g_model_error = nullptr;

// A new exception class bopbop.<name>, with `field` and `code` None until an error sets them.
PyObject* new_exception(py::module_& m, const char* name, PyObject* base, const char* doc) {
  py::dict attributes;
  attributes["field"] = py::none();
  attributes["code"] = py::none();
  PyObject* type = PyErr_NewExceptionWithDoc((std::string("bopbop.") + name).c_str(), doc, base, attributes.ptr());
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

// Raises `type(message)` with its `field` and `code` attributes set.
void raise(PyObject* type, const char* message, const std::string& field, const char* code) {
  py::object error = py::reinterpret_borrow<py::object>(type)(message);
  error.attr("field") = field.empty() ? py::object(py::none()) : py::object(py::str(field));
  error.attr("code") = code;
  PyErr_SetObject(type, error.ptr());
}

// By value: pybind11's ExceptionTranslator is void (*)(std::exception_ptr).
void translate(std::exception_ptr thrown) {  // NOLINT(performance-unnecessary-value-param)
  try {
    if (thrown) std::rethrow_exception(thrown);
  } catch (const ParameterError& e) {
    raise(g_parameter_error, e.what(), e.field(), "invalid_parameter");
  } catch (const InfeasibleGait& e) {
    raise(g_infeasible_gait, e.what(), "", "infeasible");
  } catch (const ModelError& e) {
    raise(g_model_error, e.what(), "", "model");
  }
}

}  // namespace

void bind_errors(py::module_& m) {
  g_gait_error = new_exception(m, "GaitError", PyExc_ValueError,
                               "A gait (or a request about one) the engine refuses: `field` names the refused field "
                               "(None when none is to blame), `code` is the REST API's error code, the message is "
                               "the command line's.");
  g_parameter_error = new_exception(m, "ParameterError", g_gait_error,
                                    "A value out of its range, of the wrong type or unknown: `field` names it and the "
                                    "message gives the accepted range (code 'invalid_parameter').");
  g_infeasible_gait = new_exception(m, "InfeasibleGait", g_gait_error,
                                    "A well-formed gait with no periodic solution, or whose trunk leaves its joint "
                                    "limits (code 'infeasible'); the message is the solver's reason.");
  g_model_error = new_exception(m, "ModelError", PyExc_ValueError,
                                "A model file that cannot be read or is not BopBop's body; the message starts with "
                                "the path and names every problem.");
  py::register_exception_translator(translate);
}

py::object to_python(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return py::int_(value.get<long long>());
    case nlohmann::json::value_t::number_float: return py::float_(value.get<double>());
    case nlohmann::json::value_t::string: return py::str(value.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : value) list.append(to_python(item));
      return std::move(list);
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items()) dict[py::str(key)] = to_python(item);
      return std::move(dict);
    }
    default: throw py::type_error("a JSON value with no Python form");
  }
}

nlohmann::json to_json(py::handle value) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<long long>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [key, item] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) throw py::type_error("a dict's keys must be str");
      object[key.cast<std::string>()] = to_json(item);
    }
    return object;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json array = nlohmann::json::array();
    for (const auto& item : value) array.push_back(to_json(item));
    return array;
  }
  if (py::hasattr(value, "dtype") && py::hasattr(value, "item")) return to_json(value.attr("item")());  // numpy scalar
  throw py::type_error("cannot take a value of type " + std::string(py::str(value.get_type().attr("__name__"))));
}

py::array view(const double* data, std::size_t rows, std::size_t columns, py::handle owner) {
  const auto d = static_cast<py::ssize_t>(sizeof(double));
  py::array array = columns == 0 ? py::array(py::dtype::of<double>(), {rows}, {d}, data, owner)
                                 : py::array(py::dtype::of<double>(), {rows, columns},
                                             {static_cast<py::ssize_t>(columns) * d, d}, data, owner);
  array.attr("flags").attr("writeable") = false;  // the engine's buffer: read it, do not change it
  return array;
}

int threads_of(const py::object& jobs) {
  constexpr Range kJobs{1.0, 256.0};  // threads
  if (jobs.is_none()) return 0;
  if (!py::isinstance<py::int_>(jobs) || py::isinstance<py::bool_>(jobs))
    throw ParameterError("jobs", "jobs must be None (every core) or a whole number " + range_text(kJobs, "threads"));
  return static_cast<int>(check_range("jobs", jobs.cast<double>(), kJobs, "threads"));
}

}  // namespace bopbop::python

PYBIND11_MODULE(_bopbop, m) {
  namespace python = bopbop::python;
  m.doc() = "BopBop's engine and studies, for Python: use the package bopbop, which re-exports these.";
  python::bind_errors(m);
  python::bind_gait(m);
  python::bind_solve(m);
  python::bind_sweep(m);
  python::bind_walk(m);
  python::bind_optimize(m);
}
