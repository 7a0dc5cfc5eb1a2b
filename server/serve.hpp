#pragma once
// `bopbop serve`: the web front end, the REST API and the WebSocket stream on one port.
#include "commands.hpp"

namespace bopbop {

CommandEntry serve_command();

}  // namespace bopbop
