// bopbop.Walk: the online stage for scripted experiments. The Director is ticked from Python (no
// wall clock: as fast as the machine, the same on every run, as `bopbop walk` does), and the
// frames it draws come back as numpy arrays.
#include "bindings.hpp"

#include "engine/director.hpp"
#include "engine/model_mismatch.hpp"
#include "engine/solution_io.hpp"

#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <mutex>

namespace bopbop::python {

namespace {

constexpr Range kAdvance{1e-6, 3600.0};  // s of simulated time one advance() may take

// The frames of one advance(), gathered while the GIL is released.
struct FrameLog {
  std::vector<long> index, step;
  std::vector<double> time, power;
  std::vector<std::string> support;
  std::vector<bool> tipping;
  std::vector<double> q, joint_power, zmp, com, pen, link_position, link_orientation;  // row-major blocks

  void add(const Frame& f) {
    index.push_back(f.index);
    step.push_back(f.step);
    time.push_back(f.time);
    power.push_back(f.power);
    support.emplace_back(side_name(f.support));
    tipping.push_back(f.tipping);
    append(q, f.q);
    append(joint_power, f.joint_power);
    append(zmp, f.zmp);
    append(com, f.com);
    append(pen, f.pen);
    for (const LinkPose& p : f.links) {
      append(link_position, p.position);
      append(link_orientation, p.orientation);
    }
  }

 private:
  template <class Values>
  static void append(std::vector<double>& to, const Values& values) {
    to.insert(to.end(), values.begin(), values.end());
  }
};

// A new numpy array of `shape` holding a copy of `values` (the frames are the walk's, not a buffer to view).
template <class T>
py::array block(const std::vector<T>& values, std::vector<py::ssize_t> shape) {
  py::array_t<T> array(shape);
  std::copy(values.begin(), values.end(), array.mutable_data());
  return std::move(array);
}

/// The Director and the robot it walks, one advance at a time; any thread, one call at a time.
class PyWalk {
 public:
  PyWalk(const py::object& gait, const py::object& model, const DirectorRates& rates, const py::object& mismatch)
      : model_(model_or_reference(model)),
        solve_rate_(std::min(rates.motion, SolveOptions::kRate.max)),  // samples at the motion rate where it can
        mismatch_(mismatch.is_none() ? ModelMismatch{} : mismatch_from_json(to_json(mismatch))),
        simulated_(mismatched(model_.robot->model, mismatch_)) {
    const GaitParameters g = gait.is_none() ? GaitParameters{} : gait.cast<GaitParameters>();
    SolveOptions solve;
    solve.rate = solve_rate_;
    py::gil_scoped_release release;
    auto solved = std::make_shared<const Solution>(solve_gait(model_.robot->model, model_.robot->human, g, solve));
    director_ = std::make_unique<Director>(*model_.robot, solved, rates, Control::balance,
                                           mismatch_.empty() ? nullptr : &simulated_);
  }

  py::object advance(double seconds) {
    check_range("seconds", seconds, kAdvance, "s");
    const auto ticks = std::max<long>(1, std::lround(seconds * director_->rates().display));
    FrameLog log;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      for (long i = 0; i < ticks; ++i) log.add(director_->tick());
    }
    return frames(log, static_cast<py::ssize_t>(ticks));
  }

  void post(Command command) {
    std::lock_guard<std::mutex> lock(mutex_);
    director_->post(std::move(command));
  }

  // Solved warm from the latest gait accepted, then walked from the next step boundary (from the
  // start, for a robot lying fallen).
  py::object change_gait(const GaitParameters& gait) {
    const SimStatus status = director_->status();
    const std::shared_ptr<const Solution> latest = status.next ? status.next : status.gait;
    SolveOptions solve;
    solve.rate = solve_rate_;
    solve.warm_start = latest.get();
    std::shared_ptr<const Solution> solved;
    {
      py::gil_scoped_release release;
      solved = std::make_shared<const Solution>(solve_gait(model_.robot->model, model_.robot->human, gait, solve));
    }
    Command command;  // one change at the next step boundary (PUT /api/gait plans intermediate gaits instead)
    command.kind = status.walk == WalkState::fallen ? Command::restart : Command::set_gait;
    command.plan = {solved};
    post(command);
    return py::cast(PyResult{solved, model_});
  }

  py::dict status() const {
    const SimStatus s = director_->status();
    py::dict out(py::arg("time") = s.time, py::arg("step") = s.step, py::arg("support_foot") = side_name(s.support),
                 py::arg("tipping") = s.tipping, py::arg("tipping_reason") = s.tipping_reason,
                 py::arg("gait") = s.gait->gait);
    out["pending"] = s.next ? py::cast(s.next->gait) : py::object(py::none());
    return out;
  }

 private:
  py::object frames(const FrameLog& log, py::ssize_t n) const {
    const Model& model = model_.robot->model;
    const auto links = static_cast<py::ssize_t>(model.links.size());
    py::list link_names, joint_names;
    for (const Link& l : model.links) link_names.append(l.name);
    for (const Joint& j : model.joints) joint_names.append(j.name);
    std::vector<unsigned char> tipping(log.tipping.begin(), log.tipping.end());
    return py::module_::import("types").attr("SimpleNamespace")(
        py::arg("index") = block(log.index, {n}), py::arg("time") = block(log.time, {n}),
        py::arg("step") = block(log.step, {n}), py::arg("support_foot") = py::array(py::cast(log.support)),
        py::arg("tipping") = block(tipping, {n}).attr("astype")("bool"), py::arg("power") = block(log.power, {n}),
        py::arg("q") = block(log.q, {n, kActuated}), py::arg("joint_power") = block(log.joint_power, {n, kActuated}),
        py::arg("zmp") = block(log.zmp, {n, 3}), py::arg("com") = block(log.com, {n, 3}),
        py::arg("pen") = block(log.pen, {n, 3}), py::arg("link_position") = block(log.link_position, {n, links, 3}),
        py::arg("link_orientation") = block(log.link_orientation, {n, links, 4}), py::arg("links") = link_names,
        py::arg("joints") = joint_names);
  }

  PyModel model_;
  double solve_rate_;       // Hz, samples of the gaits it walks
  ModelMismatch mismatch_;  // how the robot simulated differs from the model
  Model simulated_;         // the robot simulated: mismatched(model, mismatch_)
  std::unique_ptr<Director> director_;
  std::mutex mutex_;  // one tick or post at a time
};

}  // namespace

void bind_walk(py::module_& m) {
  py::class_<PyWalk>(m, "Walk",
                     R"(The live walk, stepped from Python: the gait is solved, then the Director runs the online
stage (forward dynamics with the solved torques and feedback, BopBop World, the Drawer's frames)
one display tick at a time, as `bopbop walk` does, with no wall clock. advance() returns the
frames as numpy arrays in the world frame (x forward, y left, z up): index, time (s), step,
support_foot, tipping, power (W), q and joint_power (n, 8), zmp, com, pen (n, 3), link_position
(n, links, 3) and link_orientation (n, links, 4; unit quaternions w, x, y, z). A push, a reset or a
gait change is posted to the Director's mailbox and applies at the next tick (a gait from the
next step boundary). mismatch=[{"link": "trunk", "mass_scale": 1.15, "com_shift": [0.02, 0, 0]}]
simulates a robot that differs from the model the gait was solved on and the feedback computes
with (api.md "Model uncertainty"); ParameterError names a bad field.)")
      .def(py::init([](const py::object& gait, const py::object& model, double display, double motion, double world,
                       const py::object& mismatch) {
             DirectorRates rates;
             rates.display = display;
             rates.motion = motion;
             rates.world = world;
             return std::make_unique<PyWalk>(gait, model, rates, mismatch);
           }),
           py::arg("gait") = py::none(), py::arg("model") = py::none(), py::kw_only(), py::arg("display_rate") = 60.0,
           py::arg("motion_rate") = 1000.0, py::arg("world_rate") = 100.0, py::arg("mismatch") = py::none())
      .def("advance", &PyWalk::advance, py::arg("seconds"),
           "Walks `seconds` of simulated time (display ticks, at least one) and returns their frames.")
      .def(
          "push",
          [](PyWalk& w, const std::array<double, 3>& force, double duration) {
            Command c;
            c.kind = Command::push;
            c.force = force;
            c.duration = duration;
            w.post(c);
          },
          py::arg("force"), py::arg("duration"),
          "Pushes the trunk's mass centre with `force` (N, world frame; |force| <= 1000) for `duration` (0 to 5 s).")
      .def(
          "change_gait", &PyWalk::change_gait, py::arg("gait"),
          "Solves `gait` (warm from the latest accepted) and walks it from the next step boundary, in one change (not\n"
          "through intermediate gaits as PUT /api/gait plans them), or from the start if the robot lies fallen;\n"
          "returns its Result.")
      .def(
          "reset",
          [](PyWalk& w) {
            Command c;
            c.kind = Command::reset;
            w.post(c);
          },
          "Back to the start of the current gait, at the origin.")
      .def_property_readonly("status", &PyWalk::status,
                             "{'time', 'step', 'support_foot', 'tipping', 'tipping_reason', 'gait', 'pending'}");
}

}  // namespace bopbop::python
