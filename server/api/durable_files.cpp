#include "durable_files.hpp"

#include "http/message.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <system_error>

namespace bopbop::api {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kTemporary = ".tmp";  // .{name}{ext}.tmp{pid}.{serial}, hidden from listings
constexpr int kDirectory = O_RDONLY | O_DIRECTORY | O_CLOEXEC;

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

void write_all(int fd, std::string_view text, const std::string& path) {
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

}  // namespace

// Temporary file in the same folder (rename is atomic only within one file system), fsync, rename
// over the target, then fsync the folder so that the rename itself survives a power cut.
void write_atomically(const fs::path& target, std::string_view text) {
  static std::atomic<unsigned> serial{0};
  const fs::path temporary = target.parent_path() / ("." + target.filename().string() + std::string(kTemporary) +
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

bool remove_durably(const fs::path& file) {
  if (!fs::remove(file)) return false;
  fsync_path(file.parent_path(), kDirectory);
  return true;
}

// Without the parents' syncs, a power cut after the first acknowledged write could lose the new
// folder and every file in it.
void create_durably(const fs::path& folder) {
  if (fs::exists(folder)) return;
  create_durably(folder.parent_path());
  fs::create_directory(folder);
  fsync_path(folder.parent_path(), kDirectory);
}

// A server killed between creating its temporary file and renaming it leaves the file behind.
// It is never kept (hidden), but it would pile up, and a later server with the same process id
// (the container's PID 1) at the same serial could not create its own (O_EXCL): 500 on a write.
void remove_temporaries(const fs::path& folder) {
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.front() == '.' && name.find(kTemporary) != std::string::npos && entry.is_regular_file())
      fs::remove(entry.path());
  }
}

bool is_kept_file(const fs::directory_entry& entry, std::string_view extension) {
  const std::string name = entry.path().filename().string();
  return entry.is_regular_file() && name.front() != '.' && entry.path().extension() == extension;
}

void check_file_name(const std::string& name, const std::string& what) {
  const bool ok = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!ok)
    throw http::ApiError(400, "invalid_parameter",
                         "a " + what + " name must be 1 to 64 of A-Z a-z 0-9 _ -, got '" + name + "'", "name");
}

}  // namespace bopbop::api
