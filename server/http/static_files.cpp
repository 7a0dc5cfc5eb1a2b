#include "static_files.hpp"

#include "access_control.hpp"

#include <algorithm>
#include <cctype>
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

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string trimmed(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// The q-value of one Accept-Encoding element's parameters ("q=0.5"); 1 without one, 0 when malformed.
double q_value(const std::string& parameters) {
  std::istringstream in(parameters);
  for (std::string parameter; std::getline(in, parameter, ';');) {
    parameter = lower(trimmed(parameter));
    if (parameter.rfind("q=", 0) != 0) continue;
    try {
      std::size_t used = 0;
      const double q = std::stod(parameter.substr(2), &used);
      return used == parameter.size() - 2 && q >= 0 && q <= 1 ? q : 0;
    } catch (const std::exception&) {
      return 0;
    }
  }
  return 1;
}

bool is_alnum(const std::string& text) {
  return std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isalnum(c) != 0; });
}

}  // namespace

bool accepts_gzip(const std::string& accept_encoding) {
  double gzip = -1, any = -1;  // -1: not named
  std::istringstream in(accept_encoding);
  for (std::string element; std::getline(in, element, ',');) {
    const std::size_t semicolon = element.find(';');
    const std::string coding = lower(trimmed(element.substr(0, semicolon)));
    const double q = semicolon == std::string::npos ? 1 : q_value(element.substr(semicolon + 1));
    if (coding == "gzip" || coding == "x-gzip") gzip = std::max(gzip, q);
    if (coding == "*") any = std::max(any, q);
  }
  return gzip >= 0 ? gzip > 0 : any > 0;
}

bool is_hashed_name(const std::string& relative) {
  const std::vector<std::string> parts = segments(relative);
  if (parts.size() != 2 || parts[0] != "assets") return false;
  const std::string& name = parts[1];
  const std::size_t first = name.find('.'), last = name.rfind('.');
  if (first == std::string::npos || first == 0 || first == last || last + 1 == name.size()) return false;
  const std::string hash = name.substr(first + 1, last - first - 1);
  return hash.size() >= 8 && is_alnum(hash) && is_alnum(name.substr(last + 1));
}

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

ApiResponse StaticFiles::serve(const ApiRequest& request) const {
  if (request.method != "GET" && request.method != "HEAD") {
    ApiResponse refused =
        error_response(ApiError(405, "method_not_allowed", request.method + " is not allowed on " + request.path));
    refused.headers.emplace_back("Allow", "GET, HEAD");
    return refused;
  }
  try {
    const fs::path file = resolve(percent_decode(request.path));
    ApiResponse response;
    response.content_type = mime_type(file);
    // The precompressed form lies beside the file (resolve() has checked the file's own path;
    // the .gz must be a regular file inside the root too).
    std::error_code ec;
    const fs::path gz_name = fs::path(file.string() + ".gz");
    const fs::path gz = fs::canonical(gz_name, ec);
    const bool has_gz = !ec && fs::is_regular_file(gz, ec) && inside(gz, root_);
    const bool send_gz = has_gz && accepts_gzip(request.accept_encoding);
    std::string body = read_file(send_gz ? gz : file);
    if (response.content_type.rfind("text/html", 0) == 0) {
      // The policy the session sends comes from the page's <meta>, which it cannot read in
      // compressed bytes, nor in a 304 (whose headers replace the cached page's): it is taken
      // from the uncompressed page here, for every answer of a page.
      ApiResponse page;
      page.content_type = response.content_type;
      page.body = send_gz ? read_file(file) : body;
      response.headers.emplace_back("Content-Security-Policy", content_security_policy(page));
    }
    const std::string etag = strong_etag(body);
    const std::string relative = file.lexically_relative(root_).generic_string();
    response.headers.emplace_back("ETag", etag);
    response.headers.emplace_back("Cache-Control",
                                  is_hashed_name(relative) ? "public, max-age=31536000, immutable" : "no-cache");
    if (has_gz) response.headers.emplace_back("Vary", "Accept-Encoding");
    if (if_none_match_names(request.if_none_match, etag)) {
      response.status = 304;
      response.content_type.clear();  // a 304 carries no body
      return response;
    }
    if (send_gz) response.headers.emplace_back("Content-Encoding", "gzip");
    response.body = std::move(body);
    return response;
  } catch (const ApiError& e) {
    return error_response(e);
  }
}

}  // namespace bopbop::http
