#pragma once
// Files in the data folder written so that a crash or a SIGKILL loses nothing already kept:
// a temporary file, fsync, rename over the target, fsync of the folder. The presets and the
// recordings are kept this way (docs/reliability.md).
#include <filesystem>
#include <string>
#include <string_view>

namespace bopbop::api {

/// Writes `text` to `target` atomically: a reader sees the old file or the new one, never half.
/// @throws std::system_error when the disk refuses (nothing is left behind).
void write_atomically(const std::filesystem::path& target, std::string_view text);
/// Removes `file` and syncs its folder; false when there was none.
bool remove_durably(const std::filesystem::path& file);
/// Creates `folder` and any missing parent, each synced into its parent.
void create_durably(const std::filesystem::path& folder);
/// Removes what write_atomically() left in `folder` when its process was killed mid-write.
void remove_temporaries(const std::filesystem::path& folder);
/// Whether `entry` is a kept file ending in `extension` (not a hidden temporary one).
bool is_kept_file(const std::filesystem::directory_entry& entry, std::string_view extension);

/// A name of a kept file is 1 to 64 of A-Z a-z 0-9 _ - (a safe file name).
/// @throws ApiError 400 invalid_parameter naming "name", saying "a `what` name must be ...", otherwise.
void check_file_name(const std::string& name, const std::string& what);

}  // namespace bopbop::api
