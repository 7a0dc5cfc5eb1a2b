#include "preset_store.hpp"

#include "durable_files.hpp"
#include "engine/solution_io.hpp"
#include "http/message.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>

namespace bopbop::api {

namespace fs = std::filesystem;

namespace {

constexpr const char* kExtension = ".json";

}  // namespace

PresetStore::PresetStore(const fs::path& folder, std::size_t max_presets)
    : folder_(fs::absolute(folder).lexically_normal()), max_(max_presets) {
  create_durably(folder_);
  remove_temporaries(folder_);
}

void PresetStore::check_name(const std::string& name) { check_file_name(name, "preset"); }

fs::path PresetStore::file_of(const std::string& name) const { return folder_ / (name + kExtension); }

std::optional<Preset> PresetStore::read(const fs::path& file) const {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    nlohmann::json saved = nlohmann::json::parse(in);
    Preset preset;
    if (saved.is_object() && saved.contains("body")) {
      preset.body = saved["body"];
      saved.erase("body");
    }
    preset.gait = gait_from_json(saved);
    return preset;
  } catch (const std::exception& e) {
    // A file edited by hand into something else: listed as absent, reported once per read.
    std::cerr << "bopbop serve: ignoring preset " << file << ": " << e.what() << "\n";
    return std::nullopt;
  }
}

std::size_t PresetStore::count() const {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(folder_)) n += is_kept_file(entry, kExtension) ? 1 : 0;
  return n;
}

std::vector<std::pair<std::string, Preset>> PresetStore::list() const {
  std::vector<std::pair<std::string, Preset>> presets;
  for (const auto& entry : fs::directory_iterator(folder_)) {
    if (!is_kept_file(entry, kExtension)) continue;
    if (auto preset = read(entry.path())) presets.emplace_back(entry.path().stem().string(), std::move(*preset));
  }
  std::sort(presets.begin(), presets.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return presets;
}

std::optional<Preset> PresetStore::get(const std::string& name) const {
  check_name(name);
  return read(file_of(name));
}

bool PresetStore::put(const std::string& name, const Preset& preset) {
  check_name(name);
  std::lock_guard<std::mutex> lock(mutex_);
  const bool created = !fs::exists(file_of(name));
  if (created && count() >= max_) {
    std::ostringstream out;
    out << "at most " << max_ << " presets are kept; delete one first";
    throw http::ApiError(429, "too_many_presets", out.str());
  }
  nlohmann::json saved = gait_to_json(preset.gait);
  if (!preset.body.is_null()) saved["body"] = preset.body;
  write_atomically(file_of(name), saved.dump(2) + "\n");
  return created;
}

bool PresetStore::remove(const std::string& name) {
  check_name(name);
  std::lock_guard<std::mutex> lock(mutex_);
  return remove_durably(file_of(name));
}

}  // namespace bopbop::api
