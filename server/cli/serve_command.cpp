// `bopbop serve`: the web front end, the REST API and the WebSocket stream on one port. Builds the
// server from its parts (the live walk, the API's router, the transport's site and listener) and
// runs the I/O threads until SIGINT or SIGTERM.
#include "subcommands.hpp"

#include "api/controller_endpoint.hpp"
#include "api/foxglove_server.hpp"
#include "api/frame_json.hpp"
#include "api/model_resource.hpp"
#include "api/resources.hpp"
#include "api/router.hpp"
#include "engine/solution_io.hpp"
#include "http/listener.hpp"

#include <nlohmann/json.hpp>

#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>

#ifndef BOPBOP_DEFAULT_MODELS
#define BOPBOP_DEFAULT_MODELS "models"
#endif
#ifndef BOPBOP_DEFAULT_WEB
#define BOPBOP_DEFAULT_WEB "web"
#endif

namespace bopbop::cli {

namespace {

using namespace bopbop::api;
using namespace bopbop::http;
using nlohmann::json;

// How long open connections get to finish after SIGINT or SIGTERM before they are cut.
constexpr auto kStopGrace = std::chrono::milliseconds(500);

// The flags of `bopbop serve`, all checked before anything starts.
struct ServeOptions {
  tcp::endpoint endpoint;
  std::string web, data, models;
  int max_connections = 0;
  int threads = 1;  // I/O threads
  std::chrono::seconds idle{30};
  std::chrono::seconds auto_reset = LiveSimulation::kAutoReset;  // a fallen walk nobody watches starts again
  AccessPolicy access;
  std::uintmax_t recording_bytes = ApiLimits{}.recording_bytes;  // of the recordings kept on disk
};

std::string data_folder(const Arguments& args) {
  if (args.has("data")) return args.text("data");
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return std::string(xdg) + "/bopbop";
  const char* home = std::getenv("HOME");
  return std::string(home ? home : ".") + "/.local/share/bopbop";
}

std::string random_session_id() {
  std::random_device device;
  std::ostringstream out;
  out << std::hex << device() << device();
  return out.str();
}

// The paper's reference gait, walked until a client sets another.
std::shared_ptr<const Solution> initial_gait(const Robot& robot) {
  return std::make_shared<const Solution>(solve_gait(robot.model, robot.human, GaitParameters{}));
}

// The body given by the flags, as PUT /api/body would ask for it again (presets keep that).
ServedBody body_of_flags(const Arguments& args) {
  Robot robot = load_robot_flag(args);
  json request = args.has("urdf") ? json{{"urdf", robot.urdf}} : json{{"parameters", body_to_json(body_flag(args))}};
  return served_body(std::move(robot), request);
}

std::string url_of(const tcp::endpoint& endpoint) {
  const auto address = endpoint.address();
  const std::string host = address.is_unspecified() ? "localhost" : address.to_string();
  return "http://" + (address.is_v6() && !address.is_unspecified() ? "[" + host + "]" : host) + ":" +
         std::to_string(endpoint.port()) + "/";
}

// Everything the server holds, in the order it is built; members are destroyed in reverse, so
// the io_context (and every session it still owns) goes before what the sessions refer to.
struct Server {
  Server(const ServeOptions& options, ServedBody served)
      : transport_limits(transport_limits_of(options)),
        access(options.access),
        body(std::move(served)),
        broadcast(streams),
        live(body.get()->robot, initial_gait(*body.get()->robot), broadcast, options.auto_reset),
        sweeps(api_limits, [this](std::string message) { broadcast.send_event(std::move(message)); }),
        optimizations(api_limits),
        presets(options.data, api_limits.presets),
        recordings(std::filesystem::path(options.data) / "recordings", api_limits.recordings, options.recording_bytes),
        web(options.web),
        connections(options.max_connections),
        workers(api_limits.solves_waiting, [this](std::function<void()> job) { net::post(solvers, std::move(job)); }),
        figures([reference = body.get()->robot] { return paper_figures_body(*reference); },
                [this](std::function<void()> job) { net::post(solvers, std::move(job)); }),
        context{body,
                live,
                broadcast,
                sweeps,
                optimizations,
                presets,
                recordings,
                api_limits,
                workers,
                figures,
                connections,
                foxglove_counters,
                [this] { return site.requests(); },
                random_session_id(),
                options.models,
                [this](ServedBody next, std::shared_ptr<const Solution> gait) {
                  change_body(std::move(next), std::move(gait));
                },
                ""},
        router(context),
        foxglove(context, access, streams, foxglove_counters),
        controller(context, access, streams, controller_counters),
        site(access, web,
             [this](const ApiRequest& request, const Responder& respond) { router.handle(request, respond); },
             {"/ws", "/foxglove", "/controller"}),
        shared{site,
               {{"/ws", {}, broadcast},
                {"/foxglove", FoxgloveServer::subprotocols(), foxglove},
                {"/controller", {}, controller}},
               transport_limits,
               access,
               streams},
        ioc(options.threads) {
    greet(*body.get());
    live.set_frame_listener([this](const Frame& frame) { foxglove.on_frame(frame); });
  }

  // The /ws hello for `served`, sent to every client on a change of body (the page then draws it).
  void greet(const ServedBody& served) {
    auto hello = std::make_shared<const std::string>(
        hello_message(served.robot->model, live.rates(), context.session_id, served.revision));
    broadcast.set_hello(hello);
    if (served.revision > 0) broadcast.send_event(*hello);
  }

  // PUT /api/body's last stage, one change at a time: the controller in charge is let go (a
  // lock-step one would hold the loop's stop), the walk starts on the new body, the Foxglove
  // channels follow it while no frame is made, and the /ws clients are greeted with it.
  void change_body(ServedBody next, std::shared_ptr<const Solution> gait) {
    std::lock_guard<std::mutex> lock(body_change);
    std::shared_ptr<const Robot> robot = next.robot;
    controller.release_all("the body changed");
    live.change_body(robot, std::move(gait), [&] { foxglove.change_body(robot); });
    greet(*body.set(std::move(next)));
  }

  // Whatever still produces messages or answers stops before the loops it posts to go; the
  // streams' loop goes before the services its sessions leave.
  ~Server() {
    controller.release_all("the server is stopping");
    live.stop();
    sweeps.stop_all();
    optimizations.stop_all();
    solvers.join();
    streams.stop();
  }

  static TransportLimits transport_limits_of(const ServeOptions& options) {
    TransportLimits limits;
    limits.idle = limits.websocket_idle = options.idle;
    return limits;
  }

  const TransportLimits transport_limits;
  const ApiLimits api_limits;
  const AccessPolicy access;
  CurrentBody body;
  std::mutex body_change;  // one change of body at a time
  StreamLoop streams;      // the WebSocket sessions' thread
  Broadcast broadcast;
  StreamCounters foxglove_counters, controller_counters;
  LiveSimulation live;
  SweepJobs sweeps;
  OptimizationJobs optimizations;
  PresetStore presets;
  RecordingStore recordings;
  StaticFiles web;
  ConnectionLimit connections;
  net::thread_pool solvers{std::max(1u, std::thread::hardware_concurrency())};
  Workers workers;
  CachedBody figures;
  ApiContext context;
  Router router;
  FoxgloveServer foxglove;
  ControllerEndpoint controller;
  Site site;
  SessionShared shared;
  net::io_context ioc;
};

// SIGINT or SIGTERM: no new connections, the walk stopped, WebSocket clients told "going away",
// sweeps cancelled, then a short grace for answers being written before the I/O stops.
void stop_on_signal(Server& server, net::signal_set& signals, net::steady_timer& grace,
                    const std::shared_ptr<Listener>& listener) {
  signals.async_wait([&server, &grace, listener](const beast::error_code& ec, int signal) {
    if (ec) return;
    std::cerr << "bopbop serve: " << (signal == SIGINT ? "SIGINT" : "SIGTERM") << ", stopping\n";
    listener->stop();
    server.controller.release_all("the server is stopping");
    server.live.stop();
    server.sweeps.stop_all();
    server.optimizations.stop_all();
    server.broadcast.close_all();
    server.foxglove.close_all();
    grace.expires_after(kStopGrace);
    grace.async_wait([&server](const beast::error_code&) { server.ioc.stop(); });
  });
}

// One I/O thread: a handler that throws is reported and the thread goes back to work, so that
// one bad request cannot take the server down.
void run_io(net::io_context& ioc) {
  for (;;) {
    try {
      ioc.run();
      return;
    } catch (const std::exception& e) {
      std::cerr << "bopbop serve: unexpected error in a handler: " << e.what() << "\n";
    }
  }
}

// Listens, starts the walk and runs the I/O threads until a signal stops them. The listener, the
// signal set and the timer are this function's: they go before the Server's io_context does.
void serve_until_stopped(Server& server, const ServeOptions& options, const Arguments& args) {
  std::shared_ptr<Listener> listener;
  try {
    listener = std::make_shared<Listener>(server.ioc, options.endpoint, server.shared, server.connections);
  } catch (const boost::system::system_error& e) {
    throw UsageError("cannot listen on " + args.text("host") + ":" + args.text("port") + ": " + e.code().message());
  }
  net::signal_set signals(server.ioc, SIGINT, SIGTERM);
  net::steady_timer grace(server.ioc);
  stop_on_signal(server, signals, grace, listener);
  server.streams.start();
  listener->run();
  server.live.start();
  std::cout << "BopBop is serving " << url_of(listener->local_endpoint()) << " (open it in a browser; Ctrl-C stops)"
            << std::endl;
  std::vector<std::thread> io_threads;
  for (int i = 1; i < options.threads; ++i) io_threads.emplace_back([&server] { run_io(server.ioc); });
  run_io(server.ioc);
  for (std::thread& t : io_threads) t.join();
}

std::string env_token() {
  const char* token = std::getenv("BOPBOP_TOKEN");
  return token ? token : "";
}

ServeOptions options_of(const Arguments& args) {
  ServeOptions options;
  beast::error_code ec;
  const auto address = net::ip::make_address(args.text("host"), ec);
  if (ec) throw UsageError("--host must be an IP address (127.0.0.1, 0.0.0.0, ::1), got '" + args.text("host") + "'");
  options.endpoint = {address, static_cast<unsigned short>(args.integer("port", 0, 65535))};
  options.max_connections = args.integer("max-connections", 1, 100000);
  options.recording_bytes = static_cast<std::uintmax_t>(args.integer("max-recordings-mib", 1, 65536)) << 20;
  options.threads = args.has("threads") ? args.integer("threads", 1, 64)
                                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.idle = std::chrono::seconds(args.integer("idle-timeout", 1, 3600));
  options.auto_reset = std::chrono::seconds(args.integer("auto-reset", 1, 86400));
  options.access.token = args.has("token") ? args.text("token") : env_token();
  if (!options.access.token.empty() && !token_well_formed(options.access.token))
    throw UsageError("--token (or BOPBOP_TOKEN) must be 8 to 256 visible ASCII characters without spaces");
  try {
    options.access.origins = parse_origins(args.text("allow-origins"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--allow-origins: ") + e.what());
  }
  options.web = args.text("web");
  options.models = args.text("models");
  options.data = data_folder(args);
  return options;
}

int run_serve(const Arguments& args) {
  const ServeOptions options = options_of(args);
  ServedBody body = body_of_flags(args);
  std::unique_ptr<Server> server;
  try {
    server = std::make_unique<Server>(options, std::move(body));
  } catch (const std::filesystem::filesystem_error& e) {
    throw UsageError(e.what());  // --web or --data unusable
  }
  serve_until_stopped(*server, options, args);
  server.reset();
  std::cerr << "bopbop serve: stopped\n";
  return kExitOk;
}

}  // namespace

SubcommandEntry serve_subcommand() {
  return {{"serve",
           "Serve the web front end, the REST API (/api) and the WebSocket streams (/ws, and /foxglove for "
           "Foxglove) on one port.",
           {{"host", "ADDRESS", "IP address to bind; 0.0.0.0 for every interface (the container)", "127.0.0.1"},
            {"port", "PORT", "TCP port (0 to 65535; 0 picks a free one, printed at start)", "8080"},
            {"web", "DIR", "folder of the front end: the built page, or `web` (the source) for its unbundled modules",
             BOPBOP_DEFAULT_WEB},
            kModelsFlag,
            kBodyFlag,
            kUrdfFlag,
            {"data", "DIR", "folder of the presets and of the recordings (DIR/recordings), created if missing",
             "$XDG_DATA_HOME/bopbop, else ~/.local/share/bopbop"},
            {"max-connections", "N", "open connections at most (HTTP and WebSocket); 503 beyond", "512"},
            {"max-recordings-mib", "MIB",
             "bytes of recordings kept on disk at most, in MiB (1 to 65536); keeping one more is 429", "1024"},
            {"threads", "N", "threads serving connections (1 to 64)", "one per core"},
            {"auto-reset", "S (seconds)",
             "a fallen walk that no client watches for this long starts again by itself (1 to 86400)", "10"},
            {"idle-timeout", "S (seconds)",
             "an HTTP client silent, or slow to send a request or read an answer, for this long is closed; a "
             "WebSocket client answering no ping too (1 to 3600)",
             "30"},
            {"token", "TOKEN",
             "access token (8 to 256 characters): PUT, POST and DELETE then need Authorization: Bearer TOKEN; "
             "reading and watching stay open. The BOPBOP_TOKEN environment variable, which ps does not show, is "
             "read when this is not given",
             ""},
            {"allow-origins", "LIST",
             "comma-separated origins (https://host:port) besides the page's own that may open the WebSockets and "
             "get CORS headers",
             ""}}},
          run_serve};
}

}  // namespace bopbop::cli
