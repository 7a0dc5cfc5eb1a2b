#pragma once
// The front end, served from web/ and nothing outside it: the target is percent-decoded once,
// any ".." or hidden (".x") segment is refused before the file system is asked, and the file
// found must still lie inside web/ once symbolic links are resolved. No directory listings.
// Encoding and caching (api.md, "Everything else: the front end"): a file with a `<file>.gz`
// beside it is sent as that, with Content-Encoding: gzip, when the request's Accept-Encoding
// allows gzip, and both forms say Vary: Accept-Encoding. Every answer has an ETag (of the bytes
// sent) and a matching If-None-Match gets 304. Files under assets/ named `<name>.<hash>.<ext>`
// (the build's content-hashed names) are cached for a year as immutable; the rest no-cache.
#include "message.hpp"

#include <filesystem>
#include <string>

namespace bopbop::http {

class StaticFiles {
 public:
  explicit StaticFiles(const std::filesystem::path& root);  // the root must exist

  /// GET or HEAD of the request's path (still percent-encoded): the file (200 or 304), or a JSON
  /// error (400, 404, 405). Reads the method, path, Accept-Encoding and If-None-Match.
  ApiResponse serve(const ApiRequest& request) const;

 private:
  std::filesystem::path resolve(const std::string& decoded) const;  // throws ApiError

  std::filesystem::path root_;  // canonical
};

/// Whether an Accept-Encoding header (RFC 9110 12.5.3) accepts gzip: "gzip" (or "x-gzip"), or
/// else "*", with a q-value above 0. Coding names are compared without case.
bool accepts_gzip(const std::string& accept_encoding);

/// Whether `relative` (a path under the web root, '/'-separated) is a content-hashed name the
/// build writes: assets/<name>.<hash>.<ext>, the hash 8 or more letters and digits.
bool is_hashed_name(const std::string& relative);

/// "text/html; charset=utf-8" and so on, by extension; application/octet-stream otherwise.
const char* mime_type(const std::filesystem::path& file);

}  // namespace bopbop::http
