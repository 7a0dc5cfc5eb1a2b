#include "stream_loop.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>

#include <exception>
#include <iostream>

namespace bopbop::http {

namespace net = boost::asio;

StreamLoop::StreamLoop() : context_(std::make_unique<net::io_context>(1)) {}

StreamLoop::~StreamLoop() { stop(); }

void StreamLoop::start() {
  thread_ = std::thread([context = context_.get()] {
    const auto work = net::make_work_guard(*context);  // runs until stop(), sessions or not
    for (;;) {
      try {
        context->run();
        return;
      } catch (const std::exception& e) {
        std::cerr << "bopbop serve: unexpected error on the streams' thread: " << e.what() << "\n";
      }
    }
  });
}

void StreamLoop::stop() {
  if (!context_) return;
  context_->stop();
  if (thread_.joinable()) thread_.join();
  context_.reset();
}

void StreamLoop::post(std::function<void()> work) {
  if (context_) net::post(*context_, std::move(work));
}

}  // namespace bopbop::http
