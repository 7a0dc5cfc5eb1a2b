#include "static_files.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <vector>

namespace bopbop::http {

namespace fs = std::filesystem;

namespace {

ApiError bad_path(const std::string& why) { return ApiError(400, "bad_path", why); }
ApiError not_found(const std::string& path) { return ApiError(404, "not_found", "no file " + path); }

std::vector<std::string> segments(const std::string& decoded) {
  std::vector<std::string> parts;
  std::istringstream in(decoded);
  for (std::string part; std::getline(in, part, '/');)
    if (!part.empty()) parts.push_back(part);
  return parts;
}

bool inside(const fs::path& file, const fs::path& root) {
  const auto mismatch = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  return mismatch.first == root.end();
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw not_found(file.filename().string());
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

const char* mime_type(const fs::path& file) {
  static const std::map<std::string, const char*> types = {
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".txt", "text/plain; charset=utf-8"},
      {".md", "text/markdown; charset=utf-8"},
      {".csv", "text/csv; charset=utf-8"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".webp", "image/webp"},
      {".ico", "image/vnd.microsoft.icon"},
      {".wasm", "application/wasm"},
      {".woff", "font/woff"},
      {".woff2", "font/woff2"},
      {".glb", "model/gltf-binary"},
      {".gltf", "model/gltf+json"},
      {".urdf", "application/xml"},
      {".xml", "application/xml"},
  };
  const auto it = types.find(file.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

StaticFiles::StaticFiles(const fs::path& root) : root_(fs::canonical(root)) {}

fs::path StaticFiles::resolve(const std::string& decoded) const {
  fs::path file = root_;
  for (const std::string& part : segments(decoded)) {
    if (part == "..") throw bad_path("'..' is not allowed in a path");
    if (part.front() == '.') throw not_found(decoded);  // hidden files are not part of the site
    file /= part;
  }
  std::error_code ec;
  if (fs::is_directory(file, ec)) file /= "index.html";  // a folder's index, never a listing
  fs::path real = fs::canonical(file, ec);
  if (ec || !fs::is_regular_file(real) || !inside(real, root_)) throw not_found(decoded);
  return real;
}

ApiResponse StaticFiles::serve(const std::string& method, const std::string& path) const {
  if (method != "GET" && method != "HEAD") {
    ApiResponse refused = error_response(ApiError(405, "method_not_allowed", method + " is not allowed on " + path));
    refused.headers.emplace_back("Allow", "GET, HEAD");
    return refused;
  }
  try {
    const fs::path file = resolve(percent_decode(path));
    ApiResponse response;
    response.content_type = mime_type(file);
    response.body = read_file(file);
    response.headers.emplace_back("Cache-Control", "no-cache");
    return response;
  } catch (const ApiError& e) {
    return error_response(e);
  }
}

}  // namespace bopbop::http
