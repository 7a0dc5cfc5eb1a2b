#include "preview_clients.hpp"

#include <algorithm>

namespace bopbop::api {

unsigned long PreviewClients::ask() { return ++requests_; }

void PreviewClients::accept(const std::string& client, unsigned long request) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (newest_.size() >= kMaxClients && newest_.find(client) == newest_.end()) newest_.clear();
  unsigned long& newest = newest_[client];
  newest = std::max(newest, request);
}

bool PreviewClients::newest(const std::string& client, unsigned long request) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = newest_.find(client);
  return found == newest_.end() || found->second <= request;
}

}  // namespace bopbop::api
