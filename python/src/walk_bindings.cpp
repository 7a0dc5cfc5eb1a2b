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

// A numpy copy of an Eigen vector (the readings are the instant's, not a buffer to view).
template <int N>
py::array vector_array(const Eigen::Matrix<double, N, 1>& v) {
  py::array_t<double> array(N);
  std::copy(v.data(), v.data() + N, array.mutable_data());
  return std::move(array);
}

// The readings as a controller in Python gets them: /controller's message, with numpy arrays in
// the actuated order (api.md, "WebSocket: /controller").
py::dict readings_dict(const SensorReadings& r) {
  const Eigen::Quaterniond& o = r.trunk_orientation;
  py::dict sole(py::arg("cop") = vector_array<2>(r.cop), py::arg("normal_force") = r.normal_force);
  py::dict imu(py::arg("orientation") = vector_array<4>(Eigen::Vector4d(o.w(), o.x(), o.y(), o.z())),
               py::arg("rate") = vector_array<3>(r.trunk_rate));
  py::dict reference(py::arg("q") = vector_array<kActuated>(r.reference_q),
                     py::arg("qd") = vector_array<kActuated>(r.reference_qd),
                     py::arg("torque") = vector_array<kActuated>(r.feed_forward));
  return py::dict(py::arg("time") = r.time, py::arg("step") = r.step, py::arg("support_foot") = side_name(r.support),
                  py::arg("q") = vector_array<kActuated>(r.q), py::arg("qd") = vector_array<kActuated>(r.qd),
                  py::arg("sole") = sole, py::arg("imu") = imu, py::arg("reference") = reference);
}

// A controller's answer: 8 numbers in the actuated order, or {joint name: N m}, each within
// kMaxControllerTorque (controller_torques_from_json). @throws ParameterError naming the joint.
VecA torques_of(const py::handle& answer) {
  if (py::isinstance<py::dict>(answer)) return controller_torques_from_json(to_json(answer));
  const py::sequence values = answer.cast<py::sequence>();
  if (values.size() != kActuated) throw ParameterError("torque", "torque must be 8 numbers or {joint: N m}");
  nlohmann::json by_name = nlohmann::json::object();
  for (int j = 0; j < kActuated; ++j) by_name[kActuatedNames[j]] = to_json(values[j]);
  return controller_torques_from_json(by_name);
}

// A controller in this process, in lock-step: each instant calls it with the GIL taken. What it
// raises, or a refused answer, lets it go and is raised again from advance().
class PythonControllerPort : public ControllerPort {
 public:
  explicit PythonControllerPort(py::object controller) : controller_(std::move(controller)) {}
  ~PythonControllerPort() override {
    py::gil_scoped_acquire gil;  // the Director may let go of it on its loop, without the GIL
    controller_ = py::object();
  }

  ControllerAnswer exchange(const SensorReadings& readings, double) override {
    py::gil_scoped_acquire gil;
    try {
      return {ControllerAnswer::torques, ExternalTorque{torques_of(controller_(readings_dict(readings))), true}, ""};
    } catch (py::error_already_set& e) {
      error_ = std::make_exception_ptr(std::move(e));
      return {ControllerAnswer::released, {}, "the controller raised an exception"};
    } catch (const std::exception& e) {
      error_ = std::current_exception();
      return {ControllerAnswer::released, {}, std::string("the controller was refused: ") + e.what()};
    }
  }
  void fell(const std::string&) override {}  // the frames and the status say it

  /// What it raised, once (then null).
  std::exception_ptr take_error() { return std::exchange(error_, nullptr); }

 private:
  py::object controller_;
  std::exception_ptr error_;
};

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
    if (controller_)
      if (std::exception_ptr error = controller_->take_error()) std::rethrow_exception(error);
    return frames(log, static_cast<py::ssize_t>(ticks));
  }

  // An in-process controller takes charge (lock-step at `rate`), or with None the built-in control.
  void take_control(const py::object& controller, double rate, bool feedback, const py::object& noise) {
    Command c;
    c.kind = Command::take_control;
    if (!controller.is_none()) {
      controller_ = std::make_shared<PythonControllerPort>(controller);
      c.controller = controller_;
      c.controller_settings.rate = rate;
      c.controller_settings.feedback = feedback;
      if (!noise.is_none()) c.controller_settings.noise = noise_from_json(to_json(noise));
    }
    post(c);
  }

  void set_mismatch(const py::object& mismatch) {
    const ModelMismatch m = mismatch.is_none() ? ModelMismatch{} : mismatch_from_json(to_json(mismatch));
    post(set_mismatch_command(model_.robot->model, m));
  }

  void set_noise(const py::object& noise) {
    if (noise.is_none()) return post(set_noise_command(nullptr));
    const SensorNoise n = noise_from_json(to_json(noise));
    post(set_noise_command(&n));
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
    out["controller"] = py::dict(py::arg("in_charge") = s.controller.external ? "external" : "built-in",
                                 py::arg("answers") = s.controller.answers, py::arg("misses") = s.controller.misses,
                                 py::arg("released") = s.controller.released);
    out["mismatch"] = s.mismatch ? to_python(mismatch_to_json(*s.mismatch)) : py::list();
    out["noise"] = s.noise ? to_python(noise_to_json(*s.noise)) : py::object(py::none());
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
  std::shared_ptr<PythonControllerPort> controller_;  // the last in-process controller given
  std::mutex mutex_;                                  // one tick or post at a time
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
      .def("take_control", &PyWalk::take_control, py::arg("controller"), py::kw_only(), py::arg("rate") = 200.0,
           py::arg("feedback") = true, py::arg("noise") = py::none(),
           "Your controller takes charge from the next tick, in lock-step: at `rate` Hz of simulated time (50 Hz to\n"
           "the motion rate, dividing it) controller(readings) is called with the sensors' readings (a dict as\n"
           "/controller's readings message, numpy arrays in the actuated order) and returns the torques added to\n"
           "the solved ones: 8 numbers or {joint: N m}, each within 500 N m. feedback=False switches the built-in\n"
           "feedback off; noise={...} as /controller's hello (api.md). What it raises ends its charge and is raised\n"
           "again from advance(). None gives the torques back to the built-in control.")
      .def("set_noise", &PyWalk::set_noise, py::arg("noise"),
           "From the next tick, the built-in feedback reads its sensors with this noise ({encoder_angle,\n"
           "encoder_rate, encoder_resolution, cop, seed, ...} as /controller's hello, api.md; None: the true\n"
           "state); a reset restarts the seeded numbers.")
      .def("set_mismatch", &PyWalk::set_mismatch, py::arg("mismatch"),
           "From the next tick, the robot simulated differs from the model as `mismatch` says ([] or None: it does "
           "not).")
      .def_property_readonly("status", &PyWalk::status,
                             "{'time', 'step', 'support_foot', 'tipping', 'tipping_reason', 'gait', 'pending',\n"
                             "'controller': {'in_charge', 'answers', 'misses', 'released'}, 'mismatch', 'noise'}");
}

}  // namespace bopbop::python
