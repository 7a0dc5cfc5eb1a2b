#include "recording_store.hpp"

#include "durable_files.hpp"
#include "http/message.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

namespace bopbop::api {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMcap = ".mcap";
constexpr const char* kCsv = ".csv";

std::uintmax_t size_or_zero(const fs::path& file) {
  std::error_code error;
  const std::uintmax_t size = fs::file_size(file, error);
  return error ? 0 : size;
}

}  // namespace

RecordingStore::RecordingStore(const fs::path& folder, std::size_t max_recordings, std::uintmax_t max_bytes)
    : folder_(fs::absolute(folder).lexically_normal()), max_count_(max_recordings), max_bytes_(max_bytes) {
  if (fs::exists(folder_)) remove_temporaries(folder_);  // made by the first recording kept
}

void RecordingStore::check_name(const std::string& name) { check_file_name(name, "recording"); }

fs::path RecordingStore::file_of(const std::string& name, Format format) const {
  return folder_ / (name + (format == Format::mcap ? kMcap : kCsv));
}

std::vector<RecordingInfo> RecordingStore::list() const {
  std::vector<RecordingInfo> kept;
  if (!fs::exists(folder_)) return kept;
  for (const auto& entry : fs::directory_iterator(folder_)) {
    if (!is_kept_file(entry, kMcap)) continue;
    const std::string name = entry.path().stem().string();
    kept.push_back({name, size_or_zero(entry.path()), size_or_zero(file_of(name, Format::csv))});
  }
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return kept;
}

void RecordingStore::check_new_locked(const std::string& name, const std::vector<RecordingInfo>& kept) const {
  check_name(name);
  if (fs::exists(file_of(name, Format::mcap)))
    throw http::ApiError(409, "recording_exists",
                         "a recording '" + name + "' is kept; delete it or choose another name", "name");
  if (kept.size() >= max_count_)
    throw http::ApiError(429, "too_many_recordings",
                         "at most " + std::to_string(max_count_) + " recordings are kept; delete one first");
}

void RecordingStore::check_new(const std::string& name) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  check_new_locked(name, list());
}

std::optional<std::string> RecordingStore::read(const std::string& name, Format format) const {
  check_name(name);
  if (!fs::exists(file_of(name, Format::mcap))) return std::nullopt;  // a CSV alone is half a recording
  std::ifstream in(file_of(name, format), std::ios::binary);
  if (!in) return std::nullopt;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

RecordingInfo RecordingStore::put(const std::string& name, const RecordingFiles& files) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::vector<RecordingInfo> listed = list();
  check_new_locked(name, listed);
  std::uintmax_t kept = 0;
  for (const RecordingInfo& info : listed) kept += info.mcap_bytes + info.csv_bytes;
  const std::uintmax_t size = files.mcap.size() + files.csv.size();
  if (kept + size > max_bytes_) {
    std::ostringstream out;
    out << "at most " << max_bytes_ << " bytes of recordings are kept (" << kept << " now, this one " << size
        << "); delete one first";
    throw http::ApiError(429, "recordings_too_large", out.str());
  }
  create_durably(folder_);
  write_atomically(file_of(name, Format::csv), files.csv);
  write_atomically(file_of(name, Format::mcap), files.mcap);  // last: the recording is kept from here on
  return {name, files.mcap.size(), files.csv.size()};
}

bool RecordingStore::remove(const std::string& name) {
  check_name(name);
  const std::lock_guard<std::mutex> lock(mutex_);
  const bool removed = remove_durably(file_of(name, Format::mcap));  // first: no longer kept from here on
  remove_durably(file_of(name, Format::csv));
  return removed;
}

}  // namespace bopbop::api
