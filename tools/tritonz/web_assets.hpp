#pragma once
// The web page's files, built into the binary from tools/tritonz/web/ (cmake/EmbedFiles.cmake):
// nothing is read from disk or fetched from the internet at run time.

#include <string_view>
#include <vector>

namespace tritonz::cli {

struct WebAsset {
    std::string_view path;  // "/app.js"
    std::string_view mime;
    std::string_view body;
};
const std::vector<WebAsset>& web_assets();

}  // namespace tritonz::cli
