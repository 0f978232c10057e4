#pragma once
// The page's files (web/), compiled into the binary by embed_web.cmake so that the viewer
// serves them from wherever it is installed.

#include <cstddef>
#include <string>
#include <vector>

namespace usv::viewer {

struct WebAsset {
  std::string path;          ///< URL path, e.g. "/viewer.js"
  std::string content_type;  ///< e.g. "text/javascript; charset=utf-8"
  const unsigned char* data;
  std::size_t size;
};

/// Every file of web/; "/index.html" is also served as "/".
const std::vector<WebAsset>& webAssets();

}  // namespace usv::viewer
