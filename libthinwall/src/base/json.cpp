// Parsing (with the nesting limit checked first) and writing of base/json.hpp.
#include "base/json.hpp"

#include "base/error.hpp"

namespace tw::json {
namespace {

// Throws TW_ERR_PARSE when arrays and objects nest deeper than max_depth (strings skipped).
void check_depth(const std::string& text, const std::string& source, int max_depth) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        throw Error(Status::parse, source + ": JSON error at offset " + std::to_string(i) + ": nesting deeper than " +
                                      std::to_string(max_depth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

}  // namespace

Json parse(const std::string& text, const std::string& source, int max_depth) {
  check_depth(text, source, max_depth);
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(Status::parse, source + ": JSON error at offset " + std::to_string(e.byte) + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    // The parser's other refusals, e.g. out_of_range 406 for a number beyond double ("1e999").
    throw Error(Status::parse, source + ": JSON error: " + e.what());
  }
}

const Json* find(const Json& value, const char* key) {
  if (!value.is_object()) return nullptr;
  const auto it = value.find(key);
  return it == value.end() ? nullptr : &*it;
}

std::string dump(const Json& value) { return value.dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace tw::json
