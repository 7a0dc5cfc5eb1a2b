# The server side, one library per role, each depending only on those below it (the rule that
# tests/layout/check_includes.py checks, docs/architecture.md):
#   cli -> api -> (http, study, record) -> engine (record: on nothing)
find_package(Boost 1.74 REQUIRED)

# The transport: sockets, HTTP and WebSocket sessions, the broadcast, static files, the access
# policy. Knows nothing of gaits. Asio and Beast are compiled once, in asio_src.cpp, and included
# only by the listener and the session files.
add_library(bopbop_http STATIC
  http/message.cpp http/static_files.cpp http/access_control.cpp http/access_log.cpp http/cached_body.cpp
  http/site.cpp http/broadcast.cpp http/channel_hub.cpp http/stream_loop.cpp http/listener.cpp http/http_session.cpp
  http/websocket_session.cpp
  http/asio_src.cpp)
target_include_directories(bopbop_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bopbop_http PUBLIC nlohmann_json::nlohmann_json Boost::headers Threads::Threads
  PRIVATE bopbop_warnings)
target_compile_definitions(bopbop_http PUBLIC BOOST_ASIO_SEPARATE_COMPILATION BOOST_BEAST_SEPARATE_COMPILATION
  BOOST_ASIO_NO_DEPRECATED)

# The paper's studies: grids of gaits and sweeps on several threads, the search for the cheapest
# gait, their JSON and CSV forms, and Figures 4 to 7.
add_library(bopbop_study STATIC study/gait_grid.cpp study/sweep_runner.cpp study/gait_optimizer.cpp study/study_io.cpp
  study/figures.cpp study/figure_files.cpp)
target_include_directories(bopbop_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bopbop_study PUBLIC bopbop_engine Threads::Threads PRIVATE bopbop_warnings)

# File formats of recordings (the MCAP writer): bytes and records only, nothing of gaits or of
# the network, so that it depends on nothing of the project.
add_library(bopbop_record STATIC record/mcap_writer.cpp)
target_include_directories(bopbop_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bopbop_record PRIVATE bopbop_warnings)

# The REST contract and the live walk it hosts: the route table, one file per resource, the
# frames and messages of the stream, presets, recordings and sweep jobs.
add_library(bopbop_api STATIC
  api/router.cpp api/request_fields.cpp api/error_answers.cpp api/workers.cpp api/openapi.cpp
  api/gait_resource.cpp api/sim_resource.cpp api/solve_resource.cpp api/sweeps_resource.cpp
  api/presets_resource.cpp api/figures_resource.cpp api/stats_resource.cpp api/model_resource.cpp
  api/optimizations_resource.cpp api/frame_json.cpp api/json_appender.cpp api/live_simulation.cpp api/preset_store.cpp
  api/preview_clients.cpp api/job_table.cpp api/sweep_jobs.cpp api/optimization_jobs.cpp api/foxglove_channels.cpp
  api/foxglove_messages.cpp api/foxglove_parameters.cpp api/foxglove_server.cpp api/controller_endpoint.cpp api/durable_files.cpp
  api/walk_recorder.cpp api/recording_files.cpp api/recording_store.cpp api/recordings_resource.cpp api/current_body.cpp api/body_resource.cpp)
target_include_directories(bopbop_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bopbop_api PUBLIC bopbop_engine bopbop_http bopbop_study bopbop_record PRIVATE bopbop_warnings)
target_compile_definitions(bopbop_api PRIVATE BOPBOP_VERSION="${PROJECT_VERSION}")

# The command line: `bopbop` and its subcommands.
add_library(bopbop_cli STATIC
  cli/arguments.cpp cli/subcommands.cpp cli/solve_command.cpp cli/sweep_command.cpp cli/optimize_command.cpp
  cli/walk_command.cpp cli/figures_command.cpp cli/serve_command.cpp cli/body_command.cpp)
target_include_directories(bopbop_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bopbop_cli PUBLIC bopbop_api PRIVATE bopbop_warnings)
# The source tree's folders, the flags' defaults, only where the flags are declared: the other
# files' compile lines stay the same in every checkout, so ccache shares them between clones.
# The front end by default is the built page (BOPBOP_WEB, the top CMakeLists.txt) when it is
# built, else the source folder web/ as it is.
set_source_files_properties(cli/subcommands.cpp cli/serve_command.cpp PROPERTIES COMPILE_DEFINITIONS
  "BOPBOP_DEFAULT_MODELS=\"${PROJECT_SOURCE_DIR}/models\";BOPBOP_DEFAULT_WEB=\"${BOPBOP_WEB_DEFAULT}\"")

add_executable(bopbop cli/main.cpp)
target_link_libraries(bopbop PRIVATE bopbop_cli bopbop_warnings)
