#pragma once
// JSON files that carry their own checksum (a shard's shard.json, a video's summary): the
// object's text with one more key, "crc32", the CRC-32 of that text without it, so an edit or
// damaged bytes are told apart from the file stinr wrote before any value in it is used.
#include <string>

#include "core/json.hpp"

namespace stinr {

inline constexpr const char* kSealKey = "crc32";

// `object` (a Json object) as indented text ending in "crc32": "XXXXXXXX" and a newline.
std::string sealed_dump(const Json& object);

// Parses text sealed_dump wrote. BadInput naming `what` when the seal is missing ("written by
// an older stinr or by hand") or does not match the text ("edited or damaged since it was
// written"), before anything else of it is read.
Json parse_sealed(const std::string& text, const std::string& what);

}  // namespace stinr
