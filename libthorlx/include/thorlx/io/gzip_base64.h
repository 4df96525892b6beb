#pragma once
/// @file gzip_base64.h
/// Text compressed for inlining into an HTML page: gzip (RFC 1952, zlib at
/// level 9), then base64 (RFC 4648, no line breaks). A browser reverses it with
/// atob() and DecompressionStream('gzip'); the HTML report inlines plotly.js
/// this way (3.8 MB minified -> 1.5 MB).

#include <string>

namespace thorlx::io {

/// @p text gzipped and base64-encoded. @throws thorlx::Error if zlib fails (its message named).
std::string gzipBase64(const std::string& text);

/// The inverse of gzipBase64 (for tests and tools that read a report back).
/// @throws thorlx::Error if @p encoded is not base64 of a gzip stream.
std::string gunzipBase64(const std::string& encoded);

}  // namespace thorlx::io
