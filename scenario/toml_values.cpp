// Values between the command line, TOML and messages (toml_values.hpp).
#include "scenario/toml_values.hpp"

#include <charconv>
#include <cctype>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

namespace coldgas {

namespace {

/// TOML's own reading of `text` as a value, for the forms C++ does not read (1_000).
std::optional<toml::table> ParseTomlValue(std::string_view text) {
  try {
    return toml::parse(fmt::format("value = {}", text));
  } catch (const toml::parse_error&) {
    return std::nullopt;
  }
}

/// A string given bare (`output=full`) or quoted as in TOML (`title="case 8"`, with escapes).
std::optional<std::string> ParseString(std::string_view text) {
  if (!IsUtf8(text)) return std::nullopt;
  if (text.empty() || (text.front() != '"' && text.front() != '\'')) return std::string(text);
  const auto parsed = ParseTomlValue(text);
  if (!parsed) return std::nullopt;
  if (const auto* value = (*parsed)["value"].as_string()) return value->get();
  return std::nullopt;
}

/// A --set array as TOML reads `value = TEXT` (`[0, 0, 1]`, `[[1, 0, 0], [0, 2, 0], [0, 0, 3]]`).
std::optional<toml::array> ParseArray(std::string_view text) {
  if (!IsUtf8(text) || !text.starts_with('[')) return std::nullopt;
  const auto parsed = ParseTomlValue(text);
  if (!parsed) return std::nullopt;
  if (const auto* value = (*parsed)["value"].as_array()) return *value;
  return std::nullopt;
}

}  // namespace

bool IsUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    char32_t code = 0;
    if (lead < 0x80) {
      ++i;
      continue;
    }
    if ((lead & 0xE0) == 0xC0) length = 2, code = lead & 0x1F;
    else if ((lead & 0xF0) == 0xE0) length = 3, code = lead & 0x0F;
    else if ((lead & 0xF8) == 0xF0) length = 4, code = lead & 0x07;
    else return false;
    if (i + length > text.size()) return false;
    for (std::size_t k = 1; k < length; ++k) {
      if ((byte(i + k) & 0xC0) != 0x80) return false;
      code = (code << 6) | (byte(i + k) & 0x3F);
    }
    static constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kSmallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    i += length;
  }
  return true;
}

std::string ShowBytes(std::string_view text) {
  const bool utf8 = IsUtf8(text);
  std::string shown;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    const bool escape = (byte < 0x20 && byte != '\t') || byte == 0x7f || (!utf8 && byte >= 0x80);
    shown += escape ? fmt::format("\\x{:02X}", byte) : std::string(1, c);
  }
  return shown;
}

std::string_view Trim(std::string_view text) {
  const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::optional<double> ParseNumber(std::string_view text) {
  std::string_view digits = text.starts_with('+') ? text.substr(1) : text;
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc{} && end == digits.data() + digits.size() && !digits.empty()) return value;
  if (text.find('_') == std::string_view::npos) return std::nullopt;
  const auto parsed = ParseTomlValue(text);  // TOML numbers: underscores between digits
  if (!parsed) return std::nullopt;
  if (const auto* number = (*parsed)["value"].as_floating_point()) return number->get();
  if (const auto* integer = (*parsed)["value"].as_integer()) return static_cast<double>(integer->get());
  return std::nullopt;
}

std::optional<std::int64_t> ParseInteger(std::string_view text) {
  std::string_view digits = text.starts_with('+') ? text.substr(1) : text;
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc{} && end == digits.data() + digits.size() && !digits.empty()) return value;
  if (text.find('_') == std::string_view::npos) return std::nullopt;
  const auto parsed = ParseTomlValue(text);
  if (!parsed) return std::nullopt;
  if (const auto* integer = (*parsed)["value"].as_integer()) return integer->get();
  return std::nullopt;
}

/// A number as the shortest text that reads back the same, kept recognisable as a float
/// (0.0, not 0), as a user would write it.
std::string ShowNumber(double number) {
  std::string text = fmt::format("{}", number);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // 'n': inf, nan
  return text;
}

/// A TOML basic string: in double quotes, with quotes, backslashes and control characters escaped.
std::string TomlString(std::string_view text) {
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      quoted += fmt::format("\\u{:04X}", static_cast<unsigned char>(c));
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

/// The TOML text of a --set value.
std::string TomlText(const OverrideValue& value) {
  struct Writer {
    std::string operator()(double number) const { return ShowNumber(number); }
    std::string operator()(std::int64_t integer) const { return std::to_string(integer); }
    std::string operator()(bool boolean) const { return boolean ? "true" : "false"; }
    std::string operator()(const std::string& text) const { return TomlString(text); }
    std::string operator()(const toml::array& array) const { return Show(array); }
  };
  return std::visit(Writer{}, value);
}

/// The --set VALUE read as `kind`, or empty when it cannot be read as one.
std::optional<OverrideValue> CoerceOverride(std::string_view text, ValueKind kind) {
  switch (kind) {
    case ValueKind::kNumber:
      if (const auto number = ParseNumber(text)) return *number;
      return std::nullopt;
    case ValueKind::kInteger:
      if (const auto integer = ParseInteger(text)) return *integer;
      return std::nullopt;
    case ValueKind::kBoolean:
      if (text == "true") return true;
      if (text == "false") return false;
      return std::nullopt;
    case ValueKind::kNumberOrString:
      if (const auto number = ParseNumber(text)) return *number;
      [[fallthrough]];
    case ValueKind::kString:
      if (auto string = ParseString(text)) return *string;
      return std::nullopt;
    case ValueKind::kNumberOrArray:
      if (const auto number = ParseNumber(text)) return *number;
      [[fallthrough]];
    case ValueKind::kArray:
      if (auto array = ParseArray(text)) return *array;
      return std::nullopt;
  }
  return std::nullopt;
}

/// The value as it would be written in TOML, for messages.
std::string Show(const toml::node& node) {
  if (const auto* text = node.as_string()) return TomlString(text->get());
  if (const auto* number = node.as_floating_point()) return ShowNumber(number->get());
  if (const auto* integer = node.as_integer()) return std::to_string(integer->get());
  if (const auto* boolean = node.as_boolean()) return boolean->get() ? "true" : "false";
  if (node.is_table()) return "a table";
  if (const auto* array = node.as_array()) {
    std::string shown = "[";
    for (std::size_t i = 0; i < array->size(); ++i) shown += (i == 0 ? "" : ", ") + Show(*array->get(i));
    return shown + "]";
  }
  std::ostringstream out;  // a date or a time
  node.visit([&out](const auto& value) { out << value; });
  return out.str();
}

std::string Dotted(std::string_view section, std::string_view key) {
  return section.empty() ? std::string(key) : fmt::format("{}.{}", section, key);
}

}  // namespace coldgas
