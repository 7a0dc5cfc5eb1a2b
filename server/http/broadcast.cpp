#include "broadcast.hpp"

namespace bopbop::http {

void Broadcast::open(StreamClient& client) {
  // The hello is queued before the client joins, so it is the first message the client gets.
  if (hello_) client.send({hello_, false});
  clients_set_.insert(&client);
  counters_.clients = static_cast<long>(clients_set_.size());
}

void Broadcast::leave(StreamClient& client) {
  clients_set_.erase(&client);
  counters_.clients = static_cast<long>(clients_set_.size());
}

void Broadcast::send(OutgoingMessage message) {
  loop_.post([this, message = std::move(message)] {
    for (StreamClient* client : clients_set_) client->send(message);
  });
}

void Broadcast::close_all() {
  loop_.post([this] {
    // close() defers its leave(), so the set does not change under the loop.
    for (StreamClient* client : clients_set_) client->close();
  });
}

}  // namespace bopbop::http
