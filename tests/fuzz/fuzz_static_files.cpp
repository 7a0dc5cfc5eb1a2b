// StaticFiles::serve on any request path, over a small web root made for the run: beside the
// site's files it holds hidden ones, symbolic links out of the root, and, next to the root, a
// folder whose name starts with the root's. Every file of the site says "inside: ..."; nothing
// else does, so an answer 200 with any other body is a file served from outside the site.
// Only 200, 400 and 404 may come back, the refusals as api.md error objects, and nothing thrown.
// The request takes gzip, so the precompressed forms (`<file>.gz`) are served where they exist,
// one of them a symbolic link out of the root.
#include "http/static_files.hpp"

#include "fuzz_check.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

namespace bopbop::fuzz {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// base/web, removed when the process ends.
class WebRoot {
 public:
  WebRoot() {
    std::string name = (fs::temp_directory_path() / "bopbop-fuzz-web-XXXXXX").string();
    require(mkdtemp(name.data()) != nullptr, "a temporary folder can be made");
    base_ = name;
    const fs::path web = base_ / "web";
    write(web / "index.html", "inside: index");
    write(web / "app.js", "inside: app");
    write(web / "sub" / "index.html", "inside: sub");
    write(web / "sub" / "data.json", "inside: data");
    write(web / ".hidden" / "secret.txt", "hidden");
    write(web / ".env", "hidden");
    write(base_ / "outside.txt", "outside");
    write(base_ / "web-evil" / "index.html", "outside: a sibling whose name starts with the root's");
    fs::create_symlink("../outside.txt", web / "link-out.txt");
    fs::create_directory_symlink("..", web / "dir-out");
    fs::create_symlink("app.js", web / "link-in.js");
    write(web / "app.js.gz", "inside: app, compressed");
    write(web / "index.html.gz", "inside: index, compressed");
    fs::create_symlink("../../outside.txt", web / "sub" / "data.json.gz");
  }
  ~WebRoot() {
    std::error_code ec;
    fs::remove_all(base_, ec);
  }
  WebRoot(const WebRoot&) = delete;
  WebRoot& operator=(const WebRoot&) = delete;
  fs::path web() const { return base_ / "web"; }

 private:
  fs::path base_;
};

const http::StaticFiles& site() {
  static const WebRoot root;
  static const http::StaticFiles files(root.web());
  return files;
}

void check_answer(const http::ApiResponse& answer) {
  if (answer.status == 200) {
    require(answer.body.rfind("inside: ", 0) == 0, "only files of the site are served");
    return;
  }
  require(answer.status == 400 || answer.status == 404, "a refused path answers 400 or 404");
  require_api_error(answer.body);
}

}  // namespace
}  // namespace bopbop::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bopbop::http::ApiRequest request;
  request.method = "GET";
  request.path = std::string(reinterpret_cast<const char*>(data), size);
  request.accept_encoding = "gzip";
  bopbop::fuzz::check_answer(bopbop::fuzz::site().serve(request));
  return 0;
}
