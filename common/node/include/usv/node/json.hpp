#pragma once
// Result files: the JSON writer and an atomic file write.

#include <string>

#include "usv/json/writer.hpp"

namespace usv::node {

/// The one JSON writer (usv/json/writer.hpp), pretty by default.
using JsonWriter = json::Writer;

/// Writes the text to path atomically (temporary file, then rename). Throws on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace usv::node
