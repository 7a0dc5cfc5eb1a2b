// GET /api/health and /api/stats: liveness, and the Producer's and the server's figures.
#include "resources.hpp"

#include <nlohmann/json.hpp>

#include <sys/resource.h>

namespace bopbop::api {

namespace {

using nlohmann::json;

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

// A stream's clients and counters (the Foxglove stream's; /ws's are the server's own fields).
json stream_json(const http::StreamCounters& c) {
  return {{"clients", c.clients.load()},
          {"frames_sent", c.frames_sent.load()},
          {"frames_dropped", c.frames_dropped.load()},
          {"messages_sent", c.messages_sent.load()},
          {"clients_evicted", c.clients_evicted.load()}};
}

}  // namespace

ApiResponse raw_json(std::string body) {
  ApiResponse response;
  response.body = std::move(body);
  return response;
}

void get_health(ApiContext& context, Call& call) {
  call.respond(http::json_response(
      200,
      {{"status", "ok"}, {"version", BOPBOP_VERSION}, {"session", context.session_id}, {"uptime", context.uptime()}}));
}

void get_stats(ApiContext& context, Call& call) {
  const ProducerStats p = context.live.stats();
  const DirectorRates& r = context.live.rates();
  const http::StreamCounters& counters = context.broadcast.counters();
  const double up = context.uptime();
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
  json server = {{"uptime", up},
                 {"cpu_seconds", process_cpu_seconds()},
                 {"requests", context.requests()},
                 {"connections", context.connections.open()},
                 {"max_connections", context.connections.max()},
                 {"clients", context.broadcast.clients()},
                 {"frames_sent", counters.frames_sent.load()},
                 {"frames_dropped", counters.frames_dropped.load()},
                 {"messages_sent", counters.messages_sent.load()},
                 {"clients_evicted", counters.clients_evicted.load()},
                 {"foxglove", stream_json(context.foxglove)},
                 {"sweeps_running", context.sweeps.running()},
                 {"solves", context.workers.solves()},
                 {"solves_waiting", context.workers.waiting()},
                 {"mean_solve_time", context.workers.mean_solve_time()}};
  call.respond(http::json_response(200, {{"director", director}, {"server", server}}));
}

}  // namespace bopbop::api
