// bopbop.Model, bopbop.Result and bopbop.solve: the off-line stage, its samples as numpy views of
// the engine's own buffers.
#include "bindings.hpp"

#include "engine/solution_io.hpp"
#include "engine/urdf.hpp"

#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

namespace bopbop::python {

namespace {

// The folder of the package's copy of models/: next to this extension module.
std::string package_models() {
  const auto file = py::module_::import("bopbop._bopbop").attr("__file__").cast<std::string>();
  return file.substr(0, file.find_last_of('/')) + "/models";
}

// A models folder (as the command line's --models), or a URDF file with the package's human gait data.
PyModel load(const std::string& path) {
  const bool urdf = path.size() > 5 && path.compare(path.size() - 5, 5, ".urdf") == 0;
  if (!urdf) return {std::make_shared<const Robot>(load_robot(path)), path, ""};
  return {std::make_shared<const Robot>(robot_from_urdf(package_models(), path)), path, ""};
}

// A body of Winter's proportions from its parameters (api.md "Body").
PyModel made(const nlohmann::json& parameters) {
  const BodyParameters body = body_from_json(parameters);
  return {std::make_shared<const Robot>(make_robot(package_models(), body)), "", body_to_json(body).dump()};
}

const PyModel& reference_model() {
  static const PyModel reference = load(package_models());  // loaded once, on first use
  return reference;
}

}  // namespace

PyModel model_or_reference(const py::object& model) {
  return model.is_none() ? reference_model() : model.cast<PyModel>();
}

namespace {

// A column of joint values (one JointValues per sample) as an n x 8 view.
template <std::size_t N>
py::array rows_view(const std::vector<std::array<double, N>>& rows, py::handle owner) {
  return view(rows.empty() ? nullptr : rows.front().data(), rows.size(), N, owner);
}

py::list joint_names(const Model& model) {
  py::list names;
  for (const Joint& j : model.joints) names.append(j.name);
  return names;
}

void bind_model(py::module_& m) {
  py::class_<PyModel>(m, "Model",
                      R"(A robot: Model() is the reference body shipped with the package; Model(path) loads a
models folder (bopbop.urdf and human_gait/, as the command line's --models) or a .urdf file of
your own (with the package's human gait data); Model(body={"height": 1.6, "mass": 60}) makes a
body of Winter's proportions (api.md "Body": height, mass, hip_width, foot_length, foot_width,
trunk_mass_share; unset ones scale with the height). ModelError names what is wrong with a file,
ParameterError the body's field out of its range.)")
      .def(py::init([](const py::object& path, const py::object& body) {
             if (!body.is_none()) {
               if (!path.is_none()) throw ParameterError("body", "give a path or a body, not both");
               return made(to_json(body));
             }
             return path.is_none() ? reference_model() : load(path.cast<std::string>());
           }),
           py::arg("path") = py::none(), py::kw_only(), py::arg("body") = py::none())
      .def_property_readonly(
          "urdf", [](const PyModel& p) { return p.robot->urdf; }, "the body's URDF text")
      .def_readonly("path", &PyModel::path)
      .def_property_readonly("description", [](const PyModel& p) { return p.robot->model.description; })
      .def_property_readonly(
          "mass", [](const PyModel& p) { return p.robot->model.mass; }, "kg")
      .def_property_readonly(
          "joints", [](const PyModel& p) { return joint_names(p.robot->model); },
          "the actuated joints, in the order of every joint column")
      .def_property_readonly("links",
                             [](const PyModel& p) {
                               py::list names;
                               for (const Link& l : p.robot->model.links) names.append(l.name);
                               return names;
                             })
      .def_property_readonly(
          "sole",
          [](const PyModel& p) {
            return py::dict(py::arg("length") = p.robot->model.sole.length,
                            py::arg("width") = p.robot->model.sole.width);
          },
          "{'length', 'width'} (m)")
      .def_property_readonly(
          "body",
          [](const PyModel& p) { return p.body.empty() ? py::none() : to_python(nlohmann::json::parse(p.body)); },
          "the body parameters it was made from (a dict), or None for a file")
      .def(
          py::pickle(  // by path or body; the reference robot as the other process's own reference (its package's copy)
              [](const PyModel& p) { return py::make_tuple(p.robot == reference_model().robot ? "" : p.path, p.body); },
              [](const py::tuple& state) {
                const auto path = state[0].cast<std::string>(), body = state[1].cast<std::string>();
                if (!body.empty()) return made(nlohmann::json::parse(body));
                return path.empty() ? reference_model() : load(path);
              }))
      .def("__repr__",
           [](const PyModel& p) { return p.body.empty() ? "Model('" + p.path + "')" : "Model(body=" + p.body + ")"; });
}

void bind_result(py::module_& m) {
  py::class_<PyResult> result(m, "Result",
                              R"(A solved periodic gait: its gait, its summary (the command line's numbers, named alike)
and its samples at constant intervals from t = 0 to T, positions in the support-foot frame.
The sample arrays are read-only numpy views of the engine's buffers (no copy): t (n,), and
q, qd, qdd, torque, power (n, 8) in the order of `joints`, zmp (n, 2), com and pen (n, 3).)");
  result.def_property_readonly("gait", [](const PyResult& r) { return r.solution->gait; })
      .def_property_readonly(
          "summary", [](const PyResult& r) { return to_python(summary_to_json(r.solution->summary)); },
          "converged, iterations, residual, mean_power (W), ... as `bopbop solve` names them")
      .def_property_readonly("support_foot", [](const PyResult& r) { return side_name(r.solution->support); })
      .def_property_readonly("frame", [](const PyResult&) { return "support_foot"; })
      .def_property_readonly("joints", [](const PyResult& r) { return joint_names(r.model.robot->model); })
      .def_property_readonly("model", [](const PyResult& r) { return r.model; })
      .def_property_readonly(
          "t",
          [](const py::object& self) {
            const Samples& s = self.cast<const PyResult&>().solution->samples;
            return view(s.t.data(), s.t.size(), 0, self);
          },
          "s");
  const std::pair<const char*, std::vector<JointValues> Samples::*> joint_columns[] = {{"q", &Samples::q},
                                                                                       {"qd", &Samples::qd},
                                                                                       {"qdd", &Samples::qdd},
                                                                                       {"torque", &Samples::torque},
                                                                                       {"power", &Samples::power}};
  for (const auto& [name, member] : joint_columns)
    result.def_property_readonly(name, [member = member](const py::object& self) {
      return rows_view(self.cast<const PyResult&>().solution->samples.*member, self);
    });
  result
      .def_property_readonly(
          "zmp",
          [](const py::object& self) { return rows_view(self.cast<const PyResult&>().solution->samples.zmp, self); },
          "m, (x, y)")
      .def_property_readonly(
          "com",
          [](const py::object& self) { return rows_view(self.cast<const PyResult&>().solution->samples.com, self); },
          "m")
      .def_property_readonly(
          "pen",
          [](const py::object& self) { return rows_view(self.cast<const PyResult&>().solution->samples.pen, self); },
          "m")
      .def(
          "to_dict", [](const PyResult& r) { return to_python(solution_to_json(*r.solution, r.model.robot->model)); },
          "The JSON of `bopbop solve --format json`.")
      .def("__repr__", [](const PyResult& r) {
        return "<bopbop.Result T=" + std::to_string(r.solution->gait.step_period) +
               " s L=" + std::to_string(r.solution->gait.step_length) + " m, " +
               std::to_string(r.solution->samples.size()) + " samples>";
      });
}

}  // namespace

py::object result_object(Solution solution, const PyModel& model) {
  return py::cast(PyResult{std::make_shared<const Solution>(std::move(solution)), model});
}

void bind_solve(py::module_& m) {
  bind_model(m);
  bind_result(m);
  m.def(
      "solve",
      [](const py::object& gait, const py::object& model, double rate) {
        const GaitParameters g = gait.is_none() ? GaitParameters{} : gait.cast<GaitParameters>();
        const PyModel robot = model_or_reference(model);
        SolveOptions options;
        options.rate = rate;
        Solution solution;
        {
          py::gil_scoped_release release;
          solution = solve_gait(robot.robot->model, robot.robot->human, g, options);
        }
        return result_object(std::move(solution), robot);
      },
      py::arg("gait") = py::none(), py::arg("model") = py::none(), py::arg("rate") = 250.0,
      R"(Solves one periodic gait (the paper's off-line stage) on `model` (None: the reference robot) and
samples it at `rate` (10 to 5000 Hz): bopbop solve. ParameterError for a bad gait or rate,
InfeasibleGait when no periodic gait exists.)");
}

}  // namespace bopbop::python
