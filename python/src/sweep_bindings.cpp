// bopbop.SweepPoint and the engine's threads for a list of gaits (study::run_sweep, the GIL
// released), with the command line's JSON and CSV of the results. The pure-Python bopbop.sweep()
// and bopbop.distributed build on these.
#include "bindings.hpp"

#include "study/study_io.hpp"

#include "engine/solution_io.hpp"
#include "study/sweep_runner.hpp"

#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <cstring>
#include <sstream>
#include <type_traits>

namespace bopbop::python {

namespace {

/// One point of a sweep as Python holds it: the result without samples, and the solved gait with
/// them (shared with its Result's arrays) when the sweep kept them.
struct PySweepPoint {
  study::SweepResult result;
  std::optional<PyResult> solved;
};

// A summary travels between processes as its bytes: exact, and workers run the same build.
static_assert(std::is_trivially_copyable_v<Summary>);
py::bytes summary_bytes(const Summary& s) { return {reinterpret_cast<const char*>(&s), sizeof(Summary)}; }
Summary summary_of_bytes(const py::bytes& b) {
  const std::string text = b;
  if (text.size() != sizeof(Summary)) throw py::value_error("a summary from another build of bopbop");
  Summary s;
  std::memcpy(&s, text.data(), sizeof(Summary));
  return s;
}

py::tuple point_state(const PySweepPoint& p) {
  const study::SweepResult& r = p.result;
  return py::make_tuple(r.gait, r.solution ? py::object(summary_bytes(r.solution->summary)) : py::object(py::none()),
                        r.error_code, r.error_message, r.error_field);
}

PySweepPoint point_from_state(const py::tuple& state) {
  PySweepPoint p;
  p.result.gait = state[0].cast<GaitParameters>();
  if (!state[1].is_none()) {
    p.result.solution = Solution{};
    p.result.solution->gait = p.result.gait;
    p.result.solution->summary = summary_of_bytes(state[1].cast<py::bytes>());
  }
  p.result.error_code = state[2].cast<std::string>();
  p.result.error_message = state[3].cast<std::string>();
  p.result.error_field = state[4].cast<std::string>();
  return p;
}

std::vector<study::SweepResult> results_of(const std::vector<PySweepPoint>& points) {
  std::vector<study::SweepResult> results;
  results.reserve(points.size());
  for (const PySweepPoint& p : points) results.push_back(p.result);
  return results;
}

std::vector<study::GridAxis> axes_of(const py::object& grid) {
  return grid.is_none() ? std::vector<study::GridAxis>{} : grid.cast<const study::GaitGrid&>().axes;
}

void bind_point(py::module_& m) {
  py::class_<PySweepPoint>(m, "SweepPoint",
                           R"(One gait of a sweep: its gait, and its summary (a dict, as bopbop.Result.summary) or its
error ({'code', 'message', 'field'}: the engine's refusal). `result` is the solved gait with its
samples when the sweep kept them (samples=True), else None. Pickled exactly (summaries as their
bytes), so that points travel between processes of the same build.)")
      .def_property_readonly("gait", [](const PySweepPoint& p) { return p.result.gait; })
      .def_property_readonly("ok", [](const PySweepPoint& p) { return p.result.solution.has_value(); })
      .def_property_readonly("summary",
                             [](const PySweepPoint& p) -> py::object {
                               if (!p.result.solution) return py::none();
                               return to_python(summary_to_json(p.result.solution->summary));
                             })
      .def_property_readonly(
          "error",
          [](const PySweepPoint& p) -> py::object {
            if (p.result.solution) return py::none();
            py::dict error(py::arg("code") = p.result.error_code, py::arg("message") = p.result.error_message);
            error["field"] =
                p.result.error_field.empty() ? py::object(py::none()) : py::object(py::str(p.result.error_field));
            return std::move(error);
          })
      .def_property_readonly(
          "result",
          [](const PySweepPoint& p) -> py::object { return p.solved ? py::cast(*p.solved) : py::object(py::none()); })
      .def(py::pickle(&point_state, &point_from_state))
      .def("__repr__", [](const PySweepPoint& p) {
        std::ostringstream out;
        out << "<bopbop.SweepPoint T=" << p.result.gait.step_period << " s L=" << p.result.gait.step_length << " m "
            << (p.result.solution ? "solved" : p.result.error_code) << ">";
        return out.str();
      });
}

}  // namespace

void bind_sweep(py::module_& m) {
  bind_point(m);
  m.attr("WARM_CHAIN") = study::kWarmChain;
  m.def(
      "solve_many",
      [](const std::vector<GaitParameters>& gaits, const py::object& jobs, double rate, const py::object& model,
         bool samples) {
        const PyModel robot = model_or_reference(model);
        study::SweepOptions options;
        options.threads = threads_of(jobs);
        options.rate = check_range("rate", rate, SolveOptions::kRate, "Hz");
        options.keep_samples = samples;
        std::vector<study::SweepResult> results;
        {
          py::gil_scoped_release release;
          results = study::run_sweep(*robot.robot, gaits, options);
        }
        std::vector<PySweepPoint> points;
        points.reserve(results.size());
        for (study::SweepResult& r : results) {
          PySweepPoint point{std::move(r), std::nullopt};
          if (samples && point.result.solution) {
            point.solved = PyResult{std::make_shared<const Solution>(std::move(*point.result.solution)), robot};
            point.result.solution = *point.solved->solution;  // its summary; the samples stay in `solved` alone
            point.result.solution->samples = Samples{};
          }
          points.push_back(std::move(point));
        }
        return points;
      },
      py::arg("gaits"), py::arg("jobs") = py::none(), py::arg("rate") = 250.0, py::arg("model") = py::none(),
      py::arg("samples") = false,
      R"(Solves a list of gaits on `jobs` threads (None: every core) with the GIL released, in warm-start
chains of WARM_CHAIN consecutive gaits: a list of SweepPoint in the same order. A gait the engine
refuses is a point with an error; it does not stop the others.)");
  m.def(
      "sweep_json",
      [](const std::vector<PySweepPoint>& points, const py::object& grid) {
        return study::sweep_json(axes_of(grid), results_of(points)).dump();
      },
      py::arg("points"), py::arg("grid") = py::none(),
      "The JSON text of `bopbop sweep --format json` for these points (point i of `grid`, if given).");
  m.def(
      "sweep_csv",
      [](const std::vector<PySweepPoint>& points, const py::object& grid) {
        std::ostringstream out;
        study::write_sweep_csv(axes_of(grid), results_of(points), out);
        return out.str();
      },
      py::arg("points"), py::arg("grid") = py::none(), "The CSV of `bopbop sweep --format csv` for these points.");
}

}  // namespace bopbop::python
