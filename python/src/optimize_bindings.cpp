// bopbop.optimize and bopbop.Optimization: the search for the cheapest gait (study::optimize_gait),
// the GIL released while it runs.
#include "bindings.hpp"

#include "study/gait_optimizer.hpp"
#include "study/study_io.hpp"

#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

namespace bopbop::python {

namespace {

/// A search's result as Python holds it, its solved gaits shared with their Results.
struct PyOptimization {
  study::OptimizeResult result;
  PyResult optimum, start;
  std::optional<PyResult> reference;
};

// ["step_period", ...], {"step_period": (min, max) or None, ...} or [("step_period", (min, max)), ...].
std::vector<study::SearchBound> bounds_of(const py::object& vary, const Sole& sole) {
  std::vector<study::SearchBound> bounds;
  if (py::isinstance<py::str>(vary)) throw py::type_error("vary is a list of parameter names (or a dict of bounds)");
  const py::object items = py::isinstance<py::dict>(vary) ? vary.attr("items")() : vary;
  for (const auto& item : items) {
    const bool named = py::isinstance<py::str>(item);
    const auto pair = named ? py::tuple() : item.cast<py::tuple>();
    study::SearchBound bound = study::full_bound((named ? item : pair[0]).cast<std::string>(), sole);
    if (!named && !pair[1].is_none()) {
      const auto range = pair[1].cast<std::array<double, 2>>();
      bound.min = range[0];
      bound.max = range[1];
    }
    bounds.push_back(bound);
  }
  return bounds;
}

PyOptimization optimization_of(study::OptimizeResult result, const PyModel& model) {
  auto shared = [&](const Solution& s) { return PyResult{std::make_shared<const Solution>(s), model}; };
  PyOptimization out{std::move(result), {}, {}, std::nullopt};
  out.optimum = shared(out.result.optimum);
  out.start = shared(out.result.start);
  if (out.result.reference) out.reference = shared(*out.result.reference);
  return out;
}

py::list path_of(const study::OptimizeResult& r) {
  const nlohmann::json json_path = study::optimization_json(r).at("path");
  py::list path;
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    py::dict step = to_python(json_path[i]);
    step["gait"] = r.path[i].gait;
    path.append(step);
  }
  return path;
}

}  // namespace

void bind_optimize(py::module_& m) {
  py::class_<PyOptimization>(
      m, "Optimization", R"(The result of optimize(): the optimum, the start and the paper's reference gait (Results,
with their criterion values), the search's path (the incumbent after each move), its counts and
why it stopped. to_dict() is the JSON of `bopbop optimize --format json`.)")
      .def_property_readonly("criterion",
                             [](const PyOptimization& o) { return study::criterion_name(o.result.criterion); })
      .def_property_readonly("unit", [](const PyOptimization& o) { return study::criterion_unit(o.result.criterion); })
      .def_property_readonly(
          "speed", [](const PyOptimization& o) { return o.result.speed; }, "m/s, or None")
      .def_property_readonly(
          "bounds", [](const PyOptimization& o) { return to_python(study::optimization_json(o.result).at("vary")); })
      .def_readonly("optimum", &PyOptimization::optimum)
      .def_property_readonly("value", [](const PyOptimization& o) { return o.result.value; })
      .def_readonly("start", &PyOptimization::start)
      .def_property_readonly("start_value", [](const PyOptimization& o) { return o.result.start_value; })
      .def_readonly("reference", &PyOptimization::reference)
      .def_property_readonly("reference_value",
                             [](const PyOptimization& o) -> std::optional<double> {
                               if (!o.reference) return std::nullopt;
                               return o.result.reference_value;
                             })
      .def_property_readonly(
          "path", [](const PyOptimization& o) { return path_of(o.result); },
          "[{'evaluations', 'step', 'value', 'point', 'gait'}, ...]")
      .def_property_readonly("evaluations", [](const PyOptimization& o) { return o.result.evaluations; })
      .def_property_readonly("infeasible", [](const PyOptimization& o) { return o.result.infeasible; })
      .def_property_readonly("step", [](const PyOptimization& o) { return o.result.step; })
      .def_property_readonly("stop", [](const PyOptimization& o) { return o.result.stop; })
      .def("to_dict", [](const PyOptimization& o) { return to_python(study::optimization_json(o.result)); })
      .def("__repr__", [](const PyOptimization& o) {
        return "<bopbop.Optimization " + std::string(study::criterion_name(o.result.criterion)) + " " +
               std::to_string(o.result.value) + " " + study::criterion_unit(o.result.criterion) + ", " + o.result.stop +
               ">";
      });
  py::list criteria;
  for (const char* name : study::kCriterionNames) criteria.append(name);
  m.attr("CRITERIA") = criteria;
  m.def(
      "optimize",
      [](const py::object& vary, const std::string& criterion, const py::object& start, std::optional<double> speed,
         int max_evaluations, double tolerance, double rate, const py::object& model, const py::object& jobs) {
        const PyModel robot = model_or_reference(model);
        study::OptimizeOptions options;
        options.vary = bounds_of(vary, robot.robot->model.sole);
        options.criterion = study::criterion_from_name(criterion);
        options.speed = speed;
        options.max_evaluations = max_evaluations;
        options.tolerance = tolerance;
        options.rate = check_range("rate", rate, SolveOptions::kRate, "Hz");
        options.threads = threads_of(jobs);
        const GaitParameters from = start.is_none() ? GaitParameters{} : start.cast<GaitParameters>();
        study::OptimizeResult result;
        {
          py::gil_scoped_release release;
          result = study::optimize_gait(*robot.robot, from, options);
        }
        return optimization_of(std::move(result), robot);
      },
      py::arg("vary") = py::make_tuple("step_period"), py::kw_only(), py::arg("criterion") = "energy_per_metre",
      py::arg("start") = py::none(), py::arg("speed") = py::none(), py::arg("max_evaluations") = 1000,
      py::arg("tolerance") = 1e-3, py::arg("rate") = 250.0, py::arg("model") = py::none(), py::arg("jobs") = py::none(),
      R"(Searches the gait that minimises `criterion` (CRITERIA: energy_per_metre, mean_power, peak_power,
positive_work_per_metre) over the parameters of `vary` (names: their whole accepted range; or a
dict of (min, max) bounds, s or m), from `start` (None: the paper's reference gait), optionally at
a fixed `speed` L / T (m/s). Compass search with the extreme barrier: a gait the solver refuses is
never taken. bopbop optimize; ParameterError naming a bad field, InfeasibleGait for a start with
no periodic gait.)");
}

}  // namespace bopbop::python
