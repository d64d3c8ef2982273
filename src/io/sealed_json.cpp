#include "io/sealed_json.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "io/durable_file.hpp"

namespace stinr {
namespace {

const std::string kSealLead = std::string(",\n  \"") + kSealKey + "\": \"";

}  // namespace

std::string sealed_dump(const Json& object) {
  if (object.type() != Json::Type::Object || object.fields().empty())
    throw std::logic_error("sealed_dump: needs a JSON object with fields");
  const std::string body = object.dump(2);  // "{\n  ...\n}"
  return body.substr(0, body.size() - 2) + kSealLead + crc32_hex(crc32_of(body)) + "\"\n}\n";
}

Json parse_sealed(const std::string& text, const std::string& what) {
  const size_t at = text.rfind(kSealLead);
  const std::string tail = "\"\n}\n";
  if (at == std::string::npos || text.size() != at + kSealLead.size() + 8 + tail.size() ||
      text.compare(text.size() - tail.size(), tail.size(), tail) != 0)
    bad_input(what + ": has no checksum (\"" + kSealKey +
              "\" as its last key): not written by this stinr, or reformatted; make it again");
  const std::string body = text.substr(0, at) + "\n}";
  const std::string stated = text.substr(at + kSealLead.size(), 8);
  if (stated != crc32_hex(crc32_of(body)))
    bad_input(what + ": its contents do not match their checksum (crc32 " + stated +
              "): edited or damaged since stinr wrote it; make it again");
  return Json::parse(text, what);
}

}  // namespace stinr
