#pragma once
/// Values between the command line, TOML and messages: a --set VALUE read as its key's type, a
/// value written as TOML text, a TOML node shown as the user wrote it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include <toml++/toml.h>

namespace coldgas {

std::string_view Trim(std::string_view text);

/// Whether `text` is well-formed UTF-8 (no overlong forms, surrogates or code points above
/// U+10FFFF), as every TOML document must be: a --set text that is not would make
/// Scenario::text a file no TOML reader accepts (found twice by fuzz/set_fuzzer.cpp).
bool IsUtf8(std::string_view text);
/// `text` safe to print and to put in a TOML comment: control characters (but TAB) as \xNN, and,
/// when `text` is not UTF-8, every byte from 0x80 as \xNN too.
std::string ShowBytes(std::string_view text);

/// A number as C++ reads it, or TOML's form of one (with '_' between digits: 1_000); empty when
/// it is neither.
std::optional<double> ParseNumber(std::string_view text);
std::optional<std::int64_t> ParseInteger(std::string_view text);

/// What a key accepts, which decides how a --set VALUE is read.
enum class ValueKind {
  kNumber, kInteger, kBoolean, kString, kNumberOrString,
  kArray,          // a TOML array (vectors and matrices: `[0, 0, 1]`, `[[1, 0, 0], ...]`)
  kNumberOrArray,  // a number or an array (simulation.disturbance_torque_Nm)
};

using OverrideValue = std::variant<double, std::int64_t, bool, std::string, toml::array>;

/// The --set VALUE read as `kind`, or empty when it cannot be read as one.
std::optional<OverrideValue> CoerceOverride(std::string_view text, ValueKind kind);

/// A number as the shortest text that reads back the same, kept recognisable as a float (0.0).
std::string ShowNumber(double number);
/// A TOML basic string: in double quotes, with quotes, backslashes and control characters escaped.
std::string TomlString(std::string_view text);
/// The TOML text of a --set value.
std::string TomlText(const OverrideValue& value);
/// The value as it would be written in TOML, for messages (an array of numbers as `[1.0, 2.0]`).
std::string Show(const toml::node& node);
/// "section.key" ("key" at the top level).
std::string Dotted(std::string_view section, std::string_view key);

}  // namespace coldgas
