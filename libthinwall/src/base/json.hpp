// The one JSON library of libthinwall (nlohmann/json): parsing with a nesting limit and errors
// that name the source, and writing (objects keep their insertion order).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace tw::json {

// A JSON value; objects keep the order in which members were added.
using Json = nlohmann::ordered_json;

// Deepest nesting of arrays and objects parse() accepts.
constexpr int kMaxDepth = 64;

// Parses text; throws TW_ERR_PARSE naming source and the byte offset of the problem, also for
// nesting deeper than max_depth (refused before any recursion, so 100000 '[' are an error, not
// a stack overflow).
Json parse(const std::string& text, const std::string& source, int max_depth = kMaxDepth);

// The member called key of an object, or nullptr (also when value is not an object).
const Json* find(const Json& value, const char* key);

// Compact text of a value; non-finite numbers are written as null (JSON has no NaN).
std::string dump(const Json& value);

}  // namespace tw::json
