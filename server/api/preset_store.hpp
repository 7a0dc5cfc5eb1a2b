#pragma once
// Saved gait parameters, one JSON file per preset in the data folder. Every write is atomic
// (temporary file, fsync, rename, fsync of the folder): a crash or a stop leaves the old
// preset or the new one, never half of one.
#include "engine/gait.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bopbop::api {

/// A preset: the gait, and the body it was saved on (PUT /api/body's request; null for a preset
/// saved before bodies could change, which is the reference body's).
struct Preset {
  GaitParameters gait;
  nlohmann::json body;
};

/// The presets of `bopbop serve --data DIR`: one {name}.json per preset (the gait's fields and
/// "body"), written atomically.
class PresetStore {
 public:
  /// Creates the folder (made absolute) if missing, and removes the temporary files of a server
  /// killed mid-write. @throws std::filesystem::filesystem_error when the folder cannot be made.
  PresetStore(const std::filesystem::path& folder, std::size_t max_presets);

  /// A name is 1 to 64 of A-Z a-z 0-9 _ - (so that it is a safe file name).
  /// @throws ApiError 400 naming "name" otherwise.
  static void check_name(const std::string& name);

  /// Every preset that parses, sorted by name (a file edited into something else is left out).
  std::vector<std::pair<std::string, Preset>> list() const;
  /// The preset, or nullopt when there is none. @throws ApiError 400 for a bad name.
  std::optional<Preset> get(const std::string& name) const;
  /// Writes the preset durably; true when it is new. @throws ApiError 400 for a bad name, 429
  /// past max_presets; std::system_error when the disk refuses.
  bool put(const std::string& name, const Preset& preset);
  /// Deletes the preset durably; false when there was none. @throws ApiError 400 for a bad name.
  bool remove(const std::string& name);

 private:
  std::filesystem::path file_of(const std::string& name) const;
  std::optional<Preset> read(const std::filesystem::path& file) const;
  std::size_t count() const;

  std::filesystem::path folder_;
  std::size_t max_;
  mutable std::mutex mutex_;  // one writer at a time; readers never see a partial file anyway
};

}  // namespace bopbop::api
