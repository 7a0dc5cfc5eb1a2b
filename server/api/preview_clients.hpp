#pragma once
// Previews while a person drags (POST /api/solve?client=ID, docs/api.md): each client's newest
// request is the only one worth solving. A solve that a newer request of the same client has made
// stale is not started, and one that became stale while it ran is not answered with its result
// (409 superseded), so a flood of drags costs one solve at a time per client, within the solve
// endpoint's own limits.
#include <atomic>
#include <cstddef>
#include <mutex>
#include <string>
#include <unordered_map>

namespace bopbop::api {

class PreviewClients {
 public:
  /// Clients remembered at most; past it the memory is cleared (a forgotten client's requests are
  /// all taken as newest, which costs a solve, never a wrong answer).
  static constexpr std::size_t kMaxClients = 1024;

  /// A number for a new request, larger than every one before. Any thread.
  unsigned long ask();
  /// `request` is queued (the solve endpoint's limits took it): from now on older requests of
  /// `client` are stale. A refused request is never accepted, so it makes nothing stale. Any thread.
  void accept(const std::string& client, unsigned long request);
  /// Whether no newer request of `client` has been accepted (true for a client forgotten since).
  /// Any thread.
  bool newest(const std::string& client, unsigned long request) const;

 private:
  mutable std::mutex mutex_;
  std::unordered_map<std::string, unsigned long> newest_;
  std::atomic<unsigned long> requests_{0};
};

}  // namespace bopbop::api
