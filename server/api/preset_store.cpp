#include "preset_store.hpp"

#include "engine/solution_io.hpp"
#include "http/message.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <fstream>
#include <iostream>
#include <sstream>
#include <system_error>

namespace bopbop::api {

namespace fs = std::filesystem;

namespace {

constexpr const char* kExtension = ".json";
constexpr const char* kTemporary = ".tmp";  // .{name}.json.tmp{pid}.{serial}, hidden from the listing
constexpr int kDirectory = O_RDONLY | O_DIRECTORY | O_CLOEXEC;

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

void write_all(int fd, const std::string& text, const std::string& path) {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw_errno("write " + path);
    written += static_cast<std::size_t>(n);
  }
}

void fsync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) throw_errno("open " + path.string());
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw_errno("fsync " + path.string());
}

// Temporary file in the same folder (rename is atomic only within one file system), fsync, rename
// over the target, then fsync the folder so that the rename itself survives a power cut.
void write_atomically(const fs::path& target, const std::string& text) {
  static std::atomic<unsigned> serial{0};
  const fs::path temporary = target.parent_path() / ("." + target.filename().string() + kTemporary +
                                                     std::to_string(::getpid()) + "." + std::to_string(serial++));
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw_errno("create " + temporary.string());
  try {
    write_all(fd, text, temporary.string());
    if (::fsync(fd) != 0) throw_errno("fsync " + temporary.string());
  } catch (...) {
    ::close(fd);
    ::unlink(temporary.c_str());
    throw;
  }
  ::close(fd);
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    ::unlink(temporary.c_str());
    throw_errno("rename to " + target.string());
  }
  fsync_path(target.parent_path(), kDirectory);
}

// The folder and any missing parent, each created then synced into its parent: without that, a
// power cut after the first acknowledged PUT could lose the new folder and every preset in it.
void create_durably(const fs::path& folder) {
  if (fs::exists(folder)) return;
  create_durably(folder.parent_path());
  fs::create_directory(folder);
  fsync_path(folder.parent_path(), kDirectory);
}

// A server killed between creating its temporary file and renaming it leaves the file behind.
// It is never a preset (hidden), but it would pile up, and a later server with the same process
// id (the container's PID 1) at the same serial could not create its own (O_EXCL): 500 on PUT.
void remove_temporaries(const fs::path& folder) {
  const std::string marker = std::string(kExtension) + kTemporary;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.front() == '.' && name.find(marker) != std::string::npos && entry.is_regular_file())
      fs::remove(entry.path());
  }
}

bool is_preset_file(const fs::directory_entry& entry) {
  const std::string name = entry.path().filename().string();
  return entry.is_regular_file() && name.front() != '.' && entry.path().extension() == kExtension;
}

}  // namespace

PresetStore::PresetStore(const fs::path& folder, std::size_t max_presets)
    : folder_(fs::absolute(folder).lexically_normal()), max_(max_presets) {
  create_durably(folder_);
  remove_temporaries(folder_);
}

void PresetStore::check_name(const std::string& name) {
  const bool ok = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!ok)
    throw http::ApiError(400, "invalid_parameter",
                         "a preset name must be 1 to 64 of A-Z a-z 0-9 _ -, got '" + name + "'", "name");
}

fs::path PresetStore::file_of(const std::string& name) const { return folder_ / (name + kExtension); }

std::optional<GaitParameters> PresetStore::read(const fs::path& file) const {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return gait_from_json(nlohmann::json::parse(in));
  } catch (const std::exception& e) {
    // A file edited by hand into something else: listed as absent, reported once per read.
    std::cerr << "bopbop serve: ignoring preset " << file << ": " << e.what() << "\n";
    return std::nullopt;
  }
}

std::size_t PresetStore::count() const {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(folder_)) n += is_preset_file(entry) ? 1 : 0;
  return n;
}

std::vector<std::pair<std::string, GaitParameters>> PresetStore::list() const {
  std::vector<std::pair<std::string, GaitParameters>> presets;
  for (const auto& entry : fs::directory_iterator(folder_)) {
    if (!is_preset_file(entry)) continue;
    if (auto gait = read(entry.path())) presets.emplace_back(entry.path().stem().string(), *gait);
  }
  std::sort(presets.begin(), presets.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return presets;
}

std::optional<GaitParameters> PresetStore::get(const std::string& name) const {
  check_name(name);
  return read(file_of(name));
}

bool PresetStore::put(const std::string& name, const GaitParameters& gait) {
  check_name(name);
  std::lock_guard<std::mutex> lock(mutex_);
  const bool created = !fs::exists(file_of(name));
  if (created && count() >= max_) {
    std::ostringstream out;
    out << "at most " << max_ << " presets are kept; delete one first";
    throw http::ApiError(429, "too_many_presets", out.str());
  }
  write_atomically(file_of(name), gait_to_json(gait).dump(2) + "\n");
  return created;
}

bool PresetStore::remove(const std::string& name) {
  check_name(name);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fs::remove(file_of(name))) return false;
  fsync_path(folder_, kDirectory);
  return true;
}

}  // namespace bopbop::api
