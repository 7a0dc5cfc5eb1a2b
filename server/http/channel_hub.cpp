#include "channel_hub.hpp"

#include <algorithm>

namespace bopbop::http {

namespace {

constexpr std::uint8_t kMessageData = 1, kTime = 2;  // the server's binary opcodes

// `value` little-endian into `out`, `bytes` bytes.
template <class Out>
void put_le(Out* out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out[i] = static_cast<Out>((value >> (8 * i)) & 0xff);
}

}  // namespace

ChannelHub::ChannelHub(StreamLoop& loop, std::uint32_t channels)
    : loop_(loop), latched_(channels), subscribers_(std::make_unique<std::atomic<int>[]>(channels)) {}

void ChannelHub::join(StreamClient& client) { clients_map_[&client]; }

void ChannelHub::leave(StreamClient& client) {
  const auto found = clients_map_.find(&client);
  if (found == clients_map_.end()) return;
  for (const Subscription& s : found->second) --subscribers_[s.channel - 1];
  clients_map_.erase(found);
}

ChannelHub::Subscribed ChannelHub::subscribe(StreamClient& client, std::uint32_t subscription, std::uint32_t channel) {
  if (!known(channel)) return Subscribed::unknown_channel;
  std::vector<Subscription>& subscriptions = clients_map_[&client];
  for (const Subscription& s : subscriptions) {
    if (s.id == subscription) return Subscribed::id_in_use;
    if (s.channel == channel) return Subscribed::channel_taken;
  }
  subscriptions.push_back({subscription, channel});
  ++subscribers_[channel - 1];
  const Latched& last = latched_[channel - 1];
  if (last.payload) client.send(message_data(subscription, last.time_ns, last.payload, false));
  return Subscribed::ok;
}

bool ChannelHub::unsubscribe(StreamClient& client, std::uint32_t subscription) {
  std::vector<Subscription>& subscriptions = clients_map_[&client];
  const auto found = std::find_if(subscriptions.begin(), subscriptions.end(),
                                  [subscription](const Subscription& s) { return s.id == subscription; });
  if (found == subscriptions.end()) return false;
  --subscribers_[found->channel - 1];
  subscriptions.erase(found);
  return true;
}

void ChannelHub::publish(std::uint32_t channel, std::uint64_t time_ns, std::shared_ptr<const std::string> payload,
                         Delivery delivery) {
  if (!known(channel)) return;
  loop_.post([this, channel, time_ns, payload = std::move(payload), delivery] {
    if (delivery == latched) latched_[channel - 1] = {time_ns, payload};
    deliver(channel, time_ns, payload, delivery == droppable);
  });
}

void ChannelHub::deliver(std::uint32_t channel, std::uint64_t time_ns,
                         const std::shared_ptr<const std::string>& payload, bool droppable) {
  for (auto& [client, subscriptions] : clients_map_)
    for (const Subscription& s : subscriptions)
      if (s.channel == channel) client->send(message_data(s.id, time_ns, payload, droppable));
}

void ChannelHub::send_all(OutgoingMessage message) {
  loop_.post([this, message = std::move(message)] {
    for (auto& entry : clients_map_) entry.first->send(message);
  });
}

void ChannelHub::close_all() {
  loop_.post([this] {
    for (auto& entry : clients_map_) entry.first->close();  // close() defers its leave()
  });
}

bool ChannelHub::has_subscribers(std::uint32_t channel) const {
  return known(channel) && subscribers_[channel - 1].load(std::memory_order_relaxed) > 0;
}

OutgoingMessage ChannelHub::message_data(std::uint32_t subscription, std::uint64_t time_ns,
                                         const std::shared_ptr<const std::string>& payload, bool droppable) {
  OutgoingMessage message{payload, droppable, true, 13, {}};
  message.prefix[0] = kMessageData;
  put_le(&message.prefix[1], subscription, 4);
  put_le(&message.prefix[5], time_ns, 8);
  return message;
}

std::string ChannelHub::time_message(std::uint64_t time_ns) {
  std::string out(9, '\0');
  out[0] = static_cast<char>(kTime);
  put_le(&out[1], time_ns, 8);
  return out;
}

}  // namespace bopbop::http
