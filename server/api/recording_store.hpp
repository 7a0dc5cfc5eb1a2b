#pragma once
// Recordings of the live walk in the data folder, beside the presets: recordings/{name}.mcap and
// recordings/{name}.csv, each written atomically (durable_files.hpp), the MCAP last: a recording
// is kept once its MCAP file is. Capped in number and in bytes.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace bopbop::api {

/// A recording's two files, in memory.
struct RecordingFiles {
  std::string mcap, csv;
};

/// A kept recording: its name and its files' sizes (bytes).
struct RecordingInfo {
  std::string name;
  std::uintmax_t mcap_bytes = 0, csv_bytes = 0;
};

class RecordingStore {
 public:
  /// The two files a recording is kept in.
  enum class Format { mcap, csv };

  /// Removes a killed server's temporary files from `folder` (made, durably, by the first
  /// recording kept); at most `max_recordings` recordings of `max_bytes` bytes in all (both
  /// files counted). @throws std::filesystem::filesystem_error when the folder cannot be read.
  RecordingStore(const std::filesystem::path& folder, std::size_t max_recordings, std::uintmax_t max_bytes);

  /// 1 to 64 of A-Z a-z 0-9 _ -. @throws ApiError 400 naming "name" otherwise.
  static void check_name(const std::string& name);
  /// Refuses a new recording under `name` before it is made: 400 for a bad name, 409 when one of
  /// that name is kept, 429 when max_recordings are kept.
  void check_new(const std::string& name) const;

  /// Every recording kept, sorted by name.
  std::vector<RecordingInfo> list() const;
  /// The recording's file in `format`, or nothing when none is kept.
  std::optional<std::string> read(const std::string& name, Format format) const;
  /// Keeps `files` under `name` durably. @throws as check_new(), ApiError 429 recordings_too_large
  /// when the bytes kept would pass max_bytes; std::system_error when the disk refuses.
  RecordingInfo put(const std::string& name, const RecordingFiles& files);
  /// Deletes the recording durably; false when there was none.
  bool remove(const std::string& name);

  std::size_t max_recordings() const { return max_count_; }
  std::uintmax_t max_bytes() const { return max_bytes_; }

 private:
  std::filesystem::path file_of(const std::string& name, Format format) const;
  void check_new_locked(const std::string& name, const std::vector<RecordingInfo>& kept) const;  // kept: list()

  std::filesystem::path folder_;
  std::size_t max_count_;
  std::uintmax_t max_bytes_;
  mutable std::mutex mutex_;  // one writer at a time, and the caps checked with what is kept
};

}  // namespace bopbop::api
