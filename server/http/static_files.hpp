#pragma once
// The front end, served from web/ and nothing outside it: the target is percent-decoded once,
// any ".." or hidden (".x") segment is refused before the file system is asked, and the file
// found must still lie inside web/ once symbolic links are resolved. No directory listings.
#include "message.hpp"

#include <filesystem>
#include <string>

namespace bopbop::http {

class StaticFiles {
 public:
  explicit StaticFiles(const std::filesystem::path& root);  // the root must exist

  /// GET or HEAD of `path` (still percent-encoded): the file, or a JSON error (400, 404, 405).
  ApiResponse serve(const std::string& method, const std::string& path) const;

 private:
  std::filesystem::path resolve(const std::string& decoded) const;  // throws ApiError

  std::filesystem::path root_;  // canonical
};

/// "text/html; charset=utf-8" and so on, by extension; application/octet-stream otherwise.
const char* mime_type(const std::filesystem::path& file);

}  // namespace bopbop::http
