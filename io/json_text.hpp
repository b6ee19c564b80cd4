#pragma once
/// JSON as text for standard output and the files' attributes. JSON is UTF-8; a string that is not
/// (a file name's bytes: the command line and Python take any name) is written with U+FFFD for
/// each invalid byte instead of failing the whole command after its work (nlohmann's default).

#include <string>

#include <nlohmann/json.hpp>

namespace coldgas {

/// json.dump(indent), invalid UTF-8 replaced (-1: one line).
inline std::string JsonText(const nlohmann::json& json, int indent = -1) {
  return json.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace coldgas
