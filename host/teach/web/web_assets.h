#pragma once
// The teaching page's files (host/web/*), compiled into the binary by host/web/embed.cmake,
// so `beckon teach` serves everything itself: no CDN, no network, no files beside the binary.

#include <cstddef>

namespace beckon::host::web {

struct Asset {
  const char* path;          ///< URL path, e.g. "/teach.js"
  const char* content_type;  ///< e.g. "text/javascript; charset=utf-8"
  const unsigned char* data;
  std::size_t size;
};

/// Every embedded file; "/index.html" among them.
extern const Asset kAssets[];
extern const std::size_t kAssetCount;

}  // namespace beckon::host::web
