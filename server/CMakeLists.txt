# The bopbop executable: subcommand dispatch over a library the tests and benchmarks link too.
# `bopbop serve` is Boost.Beast (header-only in Boost 1.74); Beast is included only by the
# listener and session files, and Asio and Beast themselves are compiled once, in asio_src.cpp.
find_package(Boost 1.74 REQUIRED)
# Requests and responses as plain strings, and the static files: no Beast, so that the fuzz
# targets (tests/fuzz) link them without it.
add_library(bopbop_http STATIC api_message.cpp static_files.cpp)
target_include_directories(bopbop_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bopbop_http PUBLIC bopbop_engine PRIVATE bopbop_warnings)

add_library(bopbop_app STATIC cli.cpp commands.cpp sweep_runner.cpp
  serve.cpp listener.cpp http_session.cpp websocket_session.cpp asio_src.cpp
  broadcast.cpp live_simulation.cpp frame_json.cpp routes.cpp cached_body.cpp openapi.cpp
  model_json.cpp presets.cpp sweep_jobs.cpp access_log.cpp access_control.cpp
  walk.cpp)
# `bopbop figures`: the paper's Figures 4 to 7.
target_sources(bopbop_app PRIVATE figures.cpp figure_files.cpp figures_command.cpp)
target_include_directories(bopbop_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bopbop_app PUBLIC bopbop_engine bopbop_http Threads::Threads PRIVATE Boost::headers bopbop_warnings)
target_compile_definitions(bopbop_app PRIVATE BOPBOP_VERSION="${PROJECT_VERSION}"
  BOOST_ASIO_SEPARATE_COMPILATION BOOST_BEAST_SEPARATE_COMPILATION BOOST_ASIO_NO_DEPRECATED)
# The source tree's folders, the flags' defaults, only where the flags are declared: the other
# files' compile lines stay the same in every checkout, so ccache shares them between clones.
set_source_files_properties(commands.cpp serve.cpp PROPERTIES COMPILE_DEFINITIONS
  "BOPBOP_DEFAULT_MODELS=\"${PROJECT_SOURCE_DIR}/models\";BOPBOP_DEFAULT_WEB=\"${PROJECT_SOURCE_DIR}/web\"")

add_executable(bopbop main.cpp)
target_link_libraries(bopbop PRIVATE bopbop_app bopbop_warnings)
