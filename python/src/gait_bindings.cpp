// bopbop.Gait (the engine's GaitParameters), bopbop.Grid (study::GaitGrid) and bopbop.span.
#include "bindings.hpp"

#include "study/gait_grid.hpp"

#include "engine/solution_io.hpp"

#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <numeric>
#include <sstream>

namespace bopbop::python {

namespace {

const char* const kGaitFields[] = {"step_period", "step_length", "zmp_schedule"};

bool is_gait_field(const std::string& name) {
  for (const char* field : kGaitFields)
    if (name == field) return true;
  return false;
}

// `changes` (the names of the JSON form, or of a grid's parameters) over `base`, checked by the
// engine with the command line's wording.
GaitParameters changed_gait(const GaitParameters& base, const py::dict& changes) {
  nlohmann::json fields = nlohmann::json::object();
  for (const auto& [key, value] : changes)
    if (is_gait_field(key.cast<std::string>()) && !value.is_none()) fields[key.cast<std::string>()] = to_json(value);
  GaitParameters gait = gait_from_json(fields, base);
  for (const auto& [key, value] : changes) {
    const std::string name = key.cast<std::string>();
    if (is_gait_field(name)) continue;
    study::parameter_value(gait, name);  // a name of the list, of a segment the schedule has
    const nlohmann::json number = to_json(value);
    if (!number.is_number()) throw ParameterError(name, name + " must be a number, got " + number.type_name());
    study::set_parameter(gait, name, number.get<double>());
  }
  validate(gait);
  return gait;
}

// Gait(step_period=0.8, ...): Python's own repr of each number, which reads back to the same double.
py::str gait_repr(const GaitParameters& g) {
  return py::str("Gait(step_period={!r}, step_length={!r}, zmp_schedule={!r})")
      .format(g.step_period, g.step_length, to_python(gait_to_json(g).at("zmp_schedule")));
}

bool same_gait(const GaitParameters& a, const GaitParameters& b) {
  if (a.step_period != b.step_period || a.step_length != b.step_length) return false;
  if (a.zmp_schedule.size() != b.zmp_schedule.size()) return false;
  for (std::size_t i = 0; i < a.zmp_schedule.size(); ++i) {
    const ZmpSegment &s = a.zmp_schedule[i], &t = b.zmp_schedule[i];
    if (s.until != t.until || s.x != t.x || s.y != t.y) return false;
  }
  return true;
}

// Pickled as plain numbers: (T, L, ((until, x, y), ...)).
py::tuple gait_state(const GaitParameters& g) {
  py::list schedule;
  for (const ZmpSegment& s : g.zmp_schedule) schedule.append(py::make_tuple(s.until, s.x, s.y));
  return py::make_tuple(g.step_period, g.step_length, py::tuple(schedule));
}

GaitParameters gait_from_state(const py::tuple& state) {
  GaitParameters g;
  g.step_period = state[0].cast<double>();
  g.step_length = state[1].cast<double>();
  g.zmp_schedule.clear();
  for (const auto& s : state[2].cast<py::tuple>()) {
    const auto segment = s.cast<py::tuple>();
    g.zmp_schedule.push_back({segment[0].cast<double>(), segment[1].cast<double>(), segment[2].cast<double>()});
  }
  return g;  // as pickled: a grid's point outside the ranges stays one, for its sweep to report
}

std::size_t grid_size(const study::GaitGrid& g) {
  const std::vector<std::size_t> shape = study::grid_shape(g);
  return std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
}

// {"step_period": [...], ...} or [("step_period", [...]), ...]: the axes in their order.
std::vector<study::GridAxis> axes_of(const py::object& axes) {
  std::vector<study::GridAxis> out;
  const py::object items = py::isinstance<py::dict>(axes) ? axes.attr("items")() : axes;
  for (const auto& item : items) {
    const auto pair = item.cast<py::sequence>();
    if (pair.size() != 2) throw py::type_error("a grid axis is a pair (parameter, values)");
    out.push_back({pair[0].cast<std::string>(), pair[1].cast<std::vector<double>>()});
  }
  return out;
}

void bind_gait_class(py::module_& m) {
  py::class_<GaitParameters>(m, "Gait",
                             R"(One gait: step period T (s), step length L (m) and the ZMP schedule, a list of
{"until": phase, "x": m, "y": m} segments in the support-foot frame (+y inwards; y optional, 0).
Fields left out (None) take the paper's reference values (T = 0.75 s, L = 0.204 m, the paper's
ZMP table). Checked at once against the accepted ranges, with the command line's messages
(ParameterError naming the field); whether the points are inside a sole is checked when a body
solves it (or by check()). Immutable: replace() makes a changed copy. The points of a Grid are
not checked (a sweep reports those outside the ranges as refused, as bopbop sweep does).)")
      .def(py::init([](const py::object& step_period, const py::object& step_length, const py::object& zmp_schedule) {
             py::dict fields;
             fields["step_period"] = step_period;
             fields["step_length"] = step_length;
             fields["zmp_schedule"] = zmp_schedule;
             return changed_gait(GaitParameters{}, fields);
           }),
           py::kw_only(), py::arg("step_period") = py::none(), py::arg("step_length") = py::none(),
           py::arg("zmp_schedule") = py::none())
      .def_readonly("step_period", &GaitParameters::step_period, "s")
      .def_readonly("step_length", &GaitParameters::step_length, "m")
      .def_property_readonly(
          "zmp_schedule", [](const GaitParameters& g) { return to_python(gait_to_json(g).at("zmp_schedule")); },
          "[{'until', 'x', 'y'}, ...]: phase, m, m (support-foot frame, +y inwards)")
      .def(
          "replace", [](const GaitParameters& g, const py::kwargs& changes) { return changed_gait(g, changes); },
          "A copy with fields changed: step_period=, step_length=, zmp_schedule=, or a grid's parameter names, "
          "**{'zmp_schedule[1].x': 0.01}.")
      .def(
          "__getitem__",
          [](const GaitParameters& g, const std::string& name) { return study::parameter_value(g, name); },
          "The value of a grid's parameter: 'step_period', 'step_length', 'zmp_schedule[i].x' or '.y'.")
      .def(
          "to_dict", [](const GaitParameters& g) { return to_python(gait_to_json(g)); },
          "The JSON form of the REST API and the command line.")
      .def(
          "check",
          [](const GaitParameters& g, const py::object& model) {
            validate(g, model_or_reference(model).robot->model.sole);
          },
          py::arg("model") = py::none(),
          "Checks the gait against the ranges and the sole of `model` (None: the reference robot), as a solve does; "
          "ParameterError naming the field.")
      .def_static(
          "from_dict",
          [](const py::object& d) {
            GaitParameters g = gait_from_json(to_json(d));
            validate(g);
            return g;
          },
          "From the JSON form of the REST API (absent fields: the reference's; unknown ones refused).")
      .def("__eq__",
           [](const GaitParameters& g, const py::object& other) -> py::object {
             if (!py::isinstance<GaitParameters>(other)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
             return py::bool_(same_gait(g, other.cast<const GaitParameters&>()));
           })
      .def("__repr__", gait_repr)
      .def(py::pickle(&gait_state, &gait_from_state));
}

void bind_grid_class(py::module_& m) {
  py::class_<study::GaitGrid>(m, "Grid",
                              R"(A grid of gaits: the product of axes over a base gait. `axes` maps each parameter
('step_period', 'step_length', 'zmp_schedule[i].x', 'zmp_schedule[i].y') to its values (a dict, or
pairs, in order); the points are in C order, the last axis fastest, as numpy reshapes to shape.)")
      .def(py::init([](const py::object& axes, const py::object& base) {
             study::GaitGrid grid{base.is_none() ? GaitParameters{} : base.cast<GaitParameters>(), axes_of(axes)};
             study::grid_gaits(grid);  // names, segments, no axis twice, none empty
             return grid;
           }),
           py::arg("axes"), py::arg("base") = py::none())
      .def_readonly("base", &study::GaitGrid::base)
      .def_property_readonly("parameters",
                             [](const study::GaitGrid& g) {
                               py::list names;
                               for (const auto& axis : g.axes) names.append(axis.parameter);
                               return names;
                             })
      .def_property_readonly(
          "axes",
          [](const study::GaitGrid& g) {
            py::list axes;
            for (const auto& axis : g.axes)
              axes.append(py::make_tuple(axis.parameter, py::array(py::cast(axis.values))));
            return axes;
          },
          "[(parameter, values), ...]")
      .def_property_readonly("shape",
                             [](const study::GaitGrid& g) { return py::tuple(py::cast(study::grid_shape(g))); })
      .def("__len__", grid_size)
      .def("gaits", &study::grid_gaits, "Every point's gait, in C order.")
      .def(
          "coordinates",
          [](const study::GaitGrid& g, std::size_t index) {
            if (index >= grid_size(g)) throw py::index_error("no such point of the grid");
            return py::tuple(py::cast(study::grid_coordinates(g, index)));
          },
          py::arg("index"), "The axes' values at point `index` of the C order.")
      .def("__repr__", [](const study::GaitGrid& g) {
        py::list parameters;
        for (const auto& axis : g.axes) parameters.append(axis.parameter);
        return py::str("<bopbop.Grid {!r} of shape {!r}>")
            .format(parameters, py::tuple(py::cast(study::grid_shape(g))));
      });
}

}  // namespace

void bind_gait(py::module_& m) {
  bind_gait_class(m);
  bind_grid_class(m);
  m.def(
      "span",
      [](double start, double stop, double step) {
        return py::array(py::cast(study::range_values("span", start, stop, step, 1'000'000)));
      },
      py::arg("start"), py::arg("stop"), py::arg("step"),
      "START, START + STEP, ... up to STOP inclusive (within a thousandth of STEP): the command line's A:B:STEP.");
  // The text forms of the command line's flags, for `python3 -m bopbop sweep`.
  const auto pairs = [](const std::vector<study::GridAxis>& axes) {
    py::list out;
    for (const auto& axis : axes) out.append(py::make_tuple(axis.parameter, axis.values));
    return out;
  };
  m.def("_axis_from_text", [pairs](const std::string& parameter, const std::string& text, std::size_t max_points) {
    return pairs({study::axis_from_text(parameter, text, max_points)});
  });
  m.def("_zmp_axes_from_text",
        [pairs](const std::string& field, char coordinate, const std::string& text, std::size_t max_points) {
          return pairs(study::zmp_axes_from_text(field, coordinate, text, max_points));
        });
  m.def("_parse_number", [](const std::string& text) { return parse_number(text); });
  m.def(
      "parameter_range",
      [](const std::string& parameter, const py::object& model) {
        const Range r = study::parameter_range(parameter, model_or_reference(model).robot->model.sole);
        return py::make_tuple(r.min, r.max);
      },
      py::arg("parameter"), py::arg("model") = py::none(),
      "(min, max) a grid's parameter may take on the body (s or m).");
}

}  // namespace bopbop::python
