#pragma once
// The streams' thread: one thread runs every WebSocket session and the services above them
// (stream_service.hpp), so a message fans out to its clients with no lock and no allocation per
// client (a post into a strand allocates; a loop of its own needs no strand). No Beast here: the
// sessions reach the io_context through stream_loop_context(), declared in websocket_session.hpp.
#include <functional>
#include <memory>
#include <thread>

namespace boost::asio {
class io_context;
}

namespace bopbop::http {

class StreamLoop {
 public:
  StreamLoop();
  ~StreamLoop();  ///< stop()
  StreamLoop(const StreamLoop&) = delete;
  StreamLoop& operator=(const StreamLoop&) = delete;

  /// Starts the thread.
  void start();
  /// Stops the thread and joins it, then destroys what it still held (sessions call their
  /// services' leave() then, so stop before the services go). Idempotent.
  void stop();
  /// Runs `work` on the streams' thread, later; any thread. Nothing after stop().
  void post(std::function<void()> work);

  /// The loop's io_context (for the sessions), null after stop().
  boost::asio::io_context* context() { return context_.get(); }

 private:
  std::unique_ptr<boost::asio::io_context> context_;
  std::thread thread_;
};

}  // namespace bopbop::http
