#include "routes.hpp"

#include "cached_body.hpp"
#include "figure_files.hpp"
#include "model_json.hpp"
#include "openapi.hpp"
#include "solution_io.hpp"

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <sstream>

namespace bopbop::server {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr Range kSpeed{0.1, 4.0};  // the Director's speed factors (director.hpp)

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 1;  // after the leading '/'
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    parts.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

// The {name} segments when `path` matches `pattern`, nothing otherwise.
std::optional<std::vector<std::string>> match(const std::vector<std::string>& pattern,
                                              const std::vector<std::string>& path) {
  if (pattern.size() != path.size()) return std::nullopt;
  std::vector<std::string> params;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i].front() == '{' && !path[i].empty())
      params.push_back(path[i]);
    else if (pattern[i] != path[i])
      return std::nullopt;
  }
  return params;
}

ApiError invalid(const std::string& field, const std::string& message) {
  return ApiError(400, "invalid_parameter", message, field);
}

void only_fields(const json& body, std::initializer_list<const char*> accepted) {
  for (const auto& item : body.items()) {
    if (std::any_of(accepted.begin(), accepted.end(), [&](const char* a) { return item.key() == a; })) continue;
    std::string list;
    for (const char* a : accepted) list += (list.empty() ? "" : ", ") + std::string(a);
    throw invalid(item.key(), "unknown field " + item.key() + " (accepted: " + list + ")");
  }
}

double number_in(const json& value, const std::string& field, const Range& range, const std::string& unit) {
  std::ostringstream out;
  out << field << " must be a number between " << range.min << " and " << range.max << (unit.empty() ? "" : " ")
      << unit;
  if (!value.is_number()) throw invalid(field, out.str() + ", got " + value.type_name());
  const double v = value.get<double>();
  if (!std::isfinite(v) || !range.contains(v)) {
    out << ", got " << v;
    throw invalid(field, out.str());
  }
  return v;
}

double finite_number(const json& value, const std::string& field) {
  if (!value.is_number()) throw invalid(field, field + " must be a number, got " + value.type_name());
  if (!std::isfinite(value.get<double>())) throw invalid(field, field + " must be finite");
  return value.get<double>();
}

// key=value pairs of a query; only the `accepted` keys.
std::vector<std::pair<std::string, std::string>> query_of(const std::string& query,
                                                          std::initializer_list<const char*> accepted) {
  std::vector<std::pair<std::string, std::string>> pairs;
  std::istringstream in(query);
  for (std::string item; std::getline(in, item, '&');) {
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq), value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (std::none_of(accepted.begin(), accepted.end(), [&](const char* a) { return key == a; }))
      throw invalid(key, "unknown query parameter " + key);
    pairs.emplace_back(key, value);
  }
  return pairs;
}

json sim_json(const SimStatus& s) {
  return {{"state", s.paused ? "paused" : "running"},
          {"paused", s.paused},
          {"speed", s.speed},
          {"time", s.time},
          {"step", s.step},
          {"support_foot", side_name(s.support)},
          {"tipping", s.tipping},
          {"tipping_reason", s.tipping_reason},
          {"gait_pending", s.next != nullptr}};
}

json module_json(const ModuleStats& m) {
  return {{"cpu_seconds", m.cpu_seconds},
          {"cycles", m.cycles},
          {"watch", m.watch},
          {"rate", m.watch > 0 ? static_cast<double>(m.cycles) / m.watch : 0.0}};
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

ApiResponse accepted(const json& command) {
  return json_response(202, {{"accepted", command}, {"applies", "at the next display tick"}});
}

}  // namespace

// The handlers, one per route. Each validates everything before it changes anything.
class Router::Handlers {
 public:
  explicit Handlers(ServerContext& c)
      : c_(c), model_body_(model_to_json(c.robot.model).dump()), figures_(paper_figures_body(c.robot), c.off_loop) {}

  std::atomic<long> requests{0};

  void health(Call& call) {
    call.respond(json_response(
        200, {{"status", "ok"}, {"version", BOPBOP_VERSION}, {"session", c_.session_id}, {"uptime", uptime()}}));
  }

  void model(Call& call) { call.respond(raw_json(model_body_)); }

  void get_gait(Call& call) { call.respond(raw_json(*c_.live.gait_body())); }

  // Partial bodies keep the fields of the latest gait accepted; the solve runs on a worker and
  // only a solved gait reaches the Director, so a refused one leaves the walk untouched.
  void put_gait(Call& call) {
    const std::shared_ptr<const Solution> latest = latest_gait();
    GaitParameters gait = gait_from_json(json_body(call.request, true), latest->gait);
    validate(gait, c_.robot.model.sole);
    solve_on_worker(call, [this, gait, latest] {
      Solution solution;
      try {
        solution = solve_warm(gait, *latest);
      } catch (const InfeasibleGait& e) {
        announce_error("infeasible", std::string("PUT /api/gait refused: ") + e.what());
        throw;
      }
      auto solved = std::make_shared<const Solution>(std::move(solution));
      Command command;
      command.kind = Command::set_gait;
      command.gait = solved;
      try {
        c_.live.post(command);
      } catch (const ParameterError& e) {
        // Solved, but not walkable live (say a ZMP segment shorter than a sample): the request was well-formed.
        throw ApiError(422, "infeasible", std::string("the solved gait cannot be walked live: ") + e.what());
      }
      json body = solved_gait_json(*solved);
      body["status"] = "pending";
      body["applies"] = "at the next step boundary";
      json message = body;
      message["type"] = "gait";
      c_.broadcast.send_event(message.dump());
      return json_response(200, body);
    });
  }

  void solve(Call& call) {
    const json body = json_body(call.request, false);
    const GaitParameters gait = body.is_null() ? GaitParameters{} : gait_from_json(body);
    validate(gait, c_.robot.model.sole);
    SolveOptions options;
    for (const auto& [key, value] : query_of(call.request.query, {"rate"})) options.rate = rate_of(value);
    const bool csv = lowercase(call.request.accept).find("text/csv") != std::string::npos;
    solve_on_worker(call, [this, gait, options, csv] {
      const Solution solution = timed_solve(gait, options);
      if (!csv) return json_response(200, solution_to_json(solution, c_.robot.model));
      std::ostringstream out;
      write_solution_csv(solution, c_.robot.model, out);
      ApiResponse response;
      response.content_type = "text/csv; charset=utf-8";
      response.body = out.str();
      return response;
    });
  }

  void start_sweep(Call& call) {
    const json body = json_body(call.request, true);
    only_fields(body, {"parameter", "from", "to", "step", "gait"});
    for (const char* field : {"parameter", "from", "to", "step"})
      if (!body.contains(field)) throw invalid(field, std::string(field) + " is required");
    const std::string parameter = body.at("parameter").is_string() ? body.at("parameter").get<std::string>() : "";
    if (parameter != "step_period" && parameter != "step_length")
      throw invalid("parameter", "parameter must be \"step_period\" or \"step_length\"");
    const Range range = parameter == "step_period" ? GaitParameters::kPeriod : GaitParameters::kLength;
    const char* unit = parameter == "step_period" ? "s" : "m";
    const double from = number_in(body.at("from"), "from", range, unit),
                 to = number_in(body.at("to"), "to", range, unit);
    const double step = number_in(body.at("step"), "step", {1e-6, range.max - range.min}, unit);
    const std::vector<double> values = range_values("step", from, to, step, c_.limits.sweep_points);
    const json gait = body.value("gait", json::object());
    if (!gait.is_object())
      throw invalid("gait", "gait must be an object of gait parameters (a partial one keeps the live gait's)");
    const GaitParameters base = gait_from_json(gait, latest_gait()->gait);
    validate(base, c_.robot.model.sole);
    const std::string id = c_.sweeps.start(parameter, sweep_grid(base, parameter, values));
    ApiResponse response =
        json_response(202, {{"id", id}, {"state", "running"}, {"total", values.size()}, {"href", "/api/sweeps/" + id}});
    response.headers.emplace_back("Location", "/api/sweeps/" + id);
    call.respond(std::move(response));
  }

  void list_sweeps(Call& call) { call.respond(json_response(200, c_.sweeps.list())); }

  void get_sweep(Call& call) {
    const std::string& id = call.params.at(0);
    const bool csv = lowercase(call.request.accept).find("text/csv") != std::string::npos;
    if (csv) {
      if (auto text = c_.sweeps.results_csv(id)) {
        ApiResponse response;
        response.content_type = "text/csv; charset=utf-8";
        response.body = std::move(*text);
        return call.respond(std::move(response));
      }
    }
    const auto body = c_.sweeps.describe(id);
    if (!body) throw ApiError(404, "not_found", "no sweep " + id);
    call.respond(json_response(200, *body));
  }

  void cancel_sweep(Call& call) {
    const std::string& id = call.params.at(0);
    if (!c_.sweeps.cancel(id)) throw ApiError(404, "not_found", "no sweep " + id);
    call.respond(json_response(202, {{"id", id}, {"cancel", true}}));
  }

  void get_sim(Call& call) { call.respond(json_response(200, sim_json(c_.live.status()))); }

  void put_sim(Call& call) {
    const json body = json_body(call.request, true);
    only_fields(body, {"paused", "speed"});
    if (body.empty()) throw invalid("", "give paused (true or false), speed (0.1 to 4) or both");
    if (body.contains("paused") && !body.at("paused").is_boolean())
      throw invalid("paused", std::string("paused must be true or false, got ") + body.at("paused").type_name());
    std::vector<Command> commands;
    if (body.contains("speed")) {
      Command speed;
      speed.kind = Command::speed;
      speed.speed_factor = number_in(body.at("speed"), "speed", kSpeed, "");
      commands.push_back(speed);
    }
    if (body.contains("paused")) {
      Command pause;
      pause.kind = body.at("paused").get<bool>() ? Command::pause : Command::resume;
      commands.push_back(pause);
    }
    for (const Command& command : commands) c_.live.post(command);
    call.respond(accepted(body));
  }

  void reset(Call& call) {
    const json body = json_body(call.request, false);
    if (!body.is_null()) only_fields(body, {});
    Command command;
    command.kind = Command::reset;
    c_.live.post(command);
    call.respond(accepted("reset"));
  }

  void push(Call& call) {
    const json body = json_body(call.request, true);
    only_fields(body, {"force", "duration"});
    for (const char* field : {"force", "duration"})
      if (!body.contains(field)) throw invalid(field, std::string(field) + " is required");
    const json& force = body.at("force");
    if (!force.is_array() || force.size() != 3 ||
        !std::all_of(force.begin(), force.end(), [](const json& v) { return v.is_number(); }))
      throw invalid("force", "force must be [x, y, z] in N (world frame)");
    Command command;
    command.kind = Command::push;
    for (std::size_t i = 0; i < 3; ++i) command.force[i] = finite_number(force[i], "force");
    command.duration = finite_number(body.at("duration"), "duration");
    c_.live.post(command);  // the Director checks the magnitudes: ParameterError naming the field
    call.respond(accepted(body));
  }

  void stats(Call& call) {
    const ProducerStats p = c_.live.stats();
    const DirectorRates& r = c_.live.rates();
    const StreamCounters& counters = c_.broadcast.counters();
    const double up = uptime();
    json director = {
        {"modules",
         {{"drawer", module_json(p.drawer)}, {"motion", module_json(p.motion)}, {"world", module_json(p.world)}}},
        {"rates", {{"display", r.display}, {"motion", r.motion}, {"world", r.world}}},
        {"ticks", p.ticks},
        {"ticks_per_second", up > 0 ? static_cast<double>(p.ticks) / up : 0.0},
        {"overruns", p.overruns},
        {"commands", p.commands},
        {"solves", p.solves},
        {"last_solve_time", p.last_solve_time},
        {"mean_solve_time", p.mean_solve_time}};
    const long solves = solves_.load();
    json server = {{"uptime", up},
                   {"cpu_seconds", process_cpu_seconds()},
                   {"requests", requests.load()},
                   {"connections", c_.connections.open()},
                   {"max_connections", c_.connections.max()},
                   {"clients", c_.broadcast.clients()},
                   {"frames_sent", counters.frames_sent.load()},
                   {"frames_dropped", counters.frames_dropped.load()},
                   {"messages_sent", counters.messages_sent.load()},
                   {"clients_evicted", counters.clients_evicted.load()},
                   {"sweeps_running", c_.sweeps.running()},
                   {"solves", solves},
                   {"solves_waiting", solves_waiting_.load()},
                   {"mean_solve_time", solves ? solve_seconds_.load() / static_cast<double>(solves) : 0.0}};
    call.respond(json_response(200, {{"director", director}, {"server", server}}));
  }

  void list_presets(Call& call) {
    json presets = json::array();
    for (const auto& [name, gait] : c_.presets.list())
      presets.push_back({{"name", name}, {"gait", gait_to_json(gait)}});
    call.respond(json_response(200, {{"presets", presets}}));
  }

  void get_preset(Call& call) {
    const std::string& name = call.params.at(0);
    const auto gait = c_.presets.get(name);
    if (!gait) throw ApiError(404, "not_found", "no preset " + name);
    call.respond(json_response(200, {{"name", name}, {"gait", gait_to_json(*gait)}}));
  }

  // A partial body keeps the paper's reference values: a preset is complete on disk. Writes
  // and deletes (fsyncs: milliseconds to tens of them) run on a worker: on the I/O threads they
  // stalled every WebSocket client (frames dropped at all of them, docs/reliability.md).
  void put_preset(Call& call) {
    const std::string name = call.params.at(0);
    PresetStore::check_name(name);
    const GaitParameters gait = gait_from_json(json_body(call.request, true));
    validate(gait, c_.robot.model.sole);
    on_worker(call, [this, name, gait] {
      const bool created = c_.presets.put(name, gait);
      ApiResponse response = json_response(created ? 201 : 200, {{"name", name}, {"gait", gait_to_json(gait)}});
      if (created) response.headers.emplace_back("Location", "/api/presets/" + name);
      return response;
    });
  }

  void delete_preset(Call& call) {
    const std::string name = call.params.at(0);
    PresetStore::check_name(name);
    on_worker(call, [this, name] {
      if (!c_.presets.remove(name)) throw ApiError(404, "not_found", "no preset " + name);
      ApiResponse response;
      response.status = 204;
      response.content_type.clear();
      return response;
    });
  }

  // figures.json of `bopbop figures`, made by the same function from the same study.
  void figures(Call& call) { figures_.respond(call.respond, call.request.if_none_match); }

  void openapi(Call& call) { call.respond(raw_json(openapi_body)); }

  std::string openapi_body;  // made once the routes are known

 private:
  static std::function<std::string()> paper_figures_body(const Robot& robot) {
    return [&robot] {
      const FigureStudy study = compute_figure_study(robot, paper_figure_settings());
      return figures_json(study, read_claims(study), robot.model).dump();
    };
  }

  static ApiResponse raw_json(std::string body) {
    ApiResponse response;
    response.body = std::move(body);
    return response;
  }

  // The gait the next change builds on: the one waiting for the step boundary, else the walked one.
  std::shared_ptr<const Solution> latest_gait() const {
    const SimStatus status = c_.live.status();
    return status.next ? status.next : status.gait;
  }

  double uptime() const { return std::chrono::duration<double>(Clock::now() - c_.started).count(); }

  static double rate_of(const std::string& text) {
    std::size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() || !SolveOptions::kRate.contains(v)) {
      std::ostringstream out;
      out << "rate must be a number between " << SolveOptions::kRate.min << " and " << SolveOptions::kRate.max
          << " Hz, got '" << text << "'";
      throw invalid("rate", out.str());
    }
    return v;
  }

  Solution timed_solve(const GaitParameters& gait, const SolveOptions& options) {
    const auto start = Clock::now();
    Solution solution = solve_gait(c_.robot.model, c_.robot.human, gait, options);
    ++solves_;
    double total = solve_seconds_.load();
    while (!solve_seconds_.compare_exchange_weak(total,
                                                 total + std::chrono::duration<double>(Clock::now() - start).count())) {
    }
    return solution;
  }

  // From the walked gait first (a small change converges in a few iterations), cold if that fails.
  Solution solve_warm(const GaitParameters& gait, const Solution& neighbour) {
    SolveOptions options;
    options.warm_start = &neighbour;
    try {
      return timed_solve(gait, options);
    } catch (const InfeasibleGait&) {
      options.warm_start = nullptr;
      return timed_solve(gait, options);
    }
  }

  void announce_error(const std::string& code, const std::string& message) {
    c_.broadcast.send_event(json{{"type", "error"}, {"code", code}, {"message", message}}.dump());
  }

  // `work` runs on a worker and returns the answer; what it throws becomes the error answer.
  template <class Work>
  void on_worker(Call& call, Work work) {
    c_.off_loop([respond = call.respond, work = std::move(work)]() mutable {
      ApiResponse response;
      try {
        response = work();
      } catch (...) {
        response = response_for_exception(std::current_exception());
      }
      respond(std::move(response));
    });
  }

  // A solve on a worker. Past limits.solves_waiting solves running or queued, a 429: the queue
  // cannot grow unbounded.
  template <class Work>
  void solve_on_worker(Call& call, Work work) {
    if (++solves_waiting_ > c_.limits.solves_waiting) {
      --solves_waiting_;
      throw ApiError::busy(429, "too_many_solves",
                           "at most " + std::to_string(c_.limits.solves_waiting) +
                               " solves run or wait at once; try again in a second",
                           1);
    }
    on_worker(call, [this, work = std::move(work)]() mutable {
      try {
        ApiResponse response = work();
        --solves_waiting_;
        return response;
      } catch (...) {
        --solves_waiting_;
        throw;
      }
    });
  }

  ServerContext& c_;
  const std::string model_body_;
  CachedBody figures_;  // GET /api/figures: two sweeps, made once on a worker
  std::atomic<long> solves_{0};
  std::atomic<int> solves_waiting_{0};
  std::atomic<double> solve_seconds_{0.0};
};

Router::Router(ServerContext& context) : context_(context), handlers_(std::make_unique<Handlers>(context)) {
  Handlers& h = *handlers_;
  const auto bind = [&h](void (Handlers::*f)(Call&)) { return [&h, f](Call& call) { (h.*f)(call); }; };
  // clang-format off: one route per entry; method, path, handler, then the OpenAPI summary,
  // request and response schemas, success status and documented errors.
  routes_ = {
      {"GET", "/api/health", bind(&Handlers::health),
       "Liveness, version and session id", "", "Health", 200, {}},
      {"GET", "/api/model", bind(&Handlers::model),
       "The robot: links, visuals, joints, sole, pen, masses", "", "Model", 200, {}},
      {"GET", "/api/gait", bind(&Handlers::get_gait),
       "The live gait with its summary, and the one waiting for the next step boundary", "", "LiveGait", 200, {}},
      {"PUT", "/api/gait", bind(&Handlers::put_gait),
       "Set the live gait (partial bodies keep the other fields); solved first, taken at the next step boundary",
       "GaitParameters", "SolvedGait", 200, {400, 413, 415, 422, 429}},
      {"POST", "/api/solve", bind(&Handlers::solve),
       "Solve a gait (stateless); Accept: text/csv for CSV; ?rate=HZ (10 to 5000, default 250)",
       "GaitParameters", "Solution", 200, {400, 413, 415, 422, 429}, false},
      {"POST", "/api/sweeps", bind(&Handlers::start_sweep),
       "Start a sweep job over step_period or step_length", "SweepRequest", "SweepStarted", 202, {400, 413, 415, 429}},
      {"GET", "/api/sweeps", bind(&Handlers::list_sweeps),
       "The sweep jobs remembered, with their progress", "", "SweepList", 200, {}},
      {"GET", "/api/sweeps/{id}", bind(&Handlers::get_sweep),
       "A sweep's progress, then its results (Accept: text/csv for CSV once finished)", "", "Sweep", 200, {404}},
      {"DELETE", "/api/sweeps/{id}", bind(&Handlers::cancel_sweep),
       "Cancel a sweep (it stops between points)", "", "Accepted", 202, {404}},
      {"GET", "/api/sim", bind(&Handlers::get_sim),
       "The live simulation: running or paused, speed, time, step, support foot", "", "Sim", 200, {}},
      {"PUT", "/api/sim", bind(&Handlers::put_sim),
       "Pause, resume or change the speed factor (0.1 to 4)", "SimChange", "Accepted", 202, {400, 413, 415}},
      {"POST", "/api/sim/reset", bind(&Handlers::reset),
       "Back to the start of the current gait", "", "Accepted", 202, {400, 415}},
      {"POST", "/api/sim/push", bind(&Handlers::push),
       "Push the trunk: force (N, world frame) for a duration (s)", "Push", "Accepted", 202, {400, 413, 415}},
      {"GET", "/api/stats", bind(&Handlers::stats),
       "The Producer's figures, and the server's: clients, frames sent and dropped", "", "Stats", 200, {}},
      {"GET", "/api/presets", bind(&Handlers::list_presets),
       "Saved gait parameters", "", "PresetList", 200, {}},
      {"GET", "/api/presets/{name}", bind(&Handlers::get_preset),
       "One preset", "", "Preset", 200, {400, 404}},
      {"PUT", "/api/presets/{name}", bind(&Handlers::put_preset),
       "Save gait parameters under a name (1 to 64 of A-Z a-z 0-9 _ -); 201 when new",
       "GaitParameters", "Preset", 200, {400, 413, 415, 429}},
      {"DELETE", "/api/presets/{name}", bind(&Handlers::delete_preset),
       "Delete a preset", "", "", 204, {400, 404}},
      {"GET", "/api/figures", bind(&Handlers::figures),
       "The paper's Figures 4 to 7 ready to draw: figures.json of bopbop figures; made once, then 304 on "
       "If-None-Match with its ETag", "", "Figures", 200, {}},
      {"GET", "/api/openapi.json", bind(&Handlers::openapi),
       "This document", "", "OpenApi", 200, {}},
  };
  // clang-format on
  for (Route& route : routes_) route.pattern = split_path(route.path);
  h.openapi_body = openapi_document(routes_).dump();
}

Router::~Router() = default;

// Access first (api.md "Access"): an allow-listed origin gets CORS headers on every answer and
// its preflight answered; a changing request without the token is 401 before anything is read.
void Router::handle(const ApiRequest& request, Responder respond) const {
  ++handlers_->requests;
  const bool is_api = request.path == "/api" || request.path.rfind("/api/", 0) == 0;
  if (!request.origin.empty() && cross_origin_allowed(context_.access, request.origin)) {
    respond = [respond = std::move(respond), origin = request.origin](ApiResponse response) {
      add_cors_headers(response, origin);
      respond(std::move(response));
    };
    if (is_api && request.method == "OPTIONS") return respond(preflight_response());
  }
  if (changes_state(request.method) && !authorized(context_.access, request.authorization))
    return respond(unauthorized_response(request.method));
  if (is_api) return dispatch_api(request, std::move(respond));
  if (request.path == "/ws") {
    ApiResponse response = error_response(
        ApiError(426, "upgrade_required", "/ws is a WebSocket: connect with an Upgrade: websocket request"));
    response.headers.emplace_back("Upgrade", "websocket");
    return respond(std::move(response));
  }
  respond(context_.web.serve(request.method, request.path));
}

void Router::dispatch_api(const ApiRequest& request, Responder respond) const {
  const std::vector<std::string> path = split_path(request.path);
  const std::string method = request.method == "HEAD" ? "GET" : request.method;  // HEAD: the GET without its body
  std::string allowed;
  for (const Route& route : routes_) {
    const auto params = match(route.pattern, path);
    if (!params) continue;
    if (route.method != method) {
      allowed += (allowed.empty() ? "" : ", ") + route.method;
      continue;
    }
    Call call{request, *params, respond};
    try {
      route.handler(call);
    } catch (...) {
      respond(response_for_exception(std::current_exception()));
    }
    return;
  }
  if (allowed.empty()) return respond(error_response(ApiError(404, "not_found", "no endpoint " + request.path)));
  ApiResponse response =
      error_response(ApiError(405, "method_not_allowed",
                              request.method + " is not allowed on " + request.path + " (allowed: " + allowed + ")"));
  response.headers.emplace_back("Allow", allowed);
  respond(std::move(response));
}

}  // namespace bopbop::server
