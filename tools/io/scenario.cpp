/// Scenario loading (../shared/docs/scenario-format.md; every key is listed in scenarios/README.md).
///
/// One Reader walks the parsed TOML table. Each accessor names a key, its type and its range, so
/// the accessors in ReadScenario() are the schema: whatever the file holds that no accessor asked
/// for is an unknown key, and a --set override is coerced to the type its accessor asks for, then
/// written into the table, so it passes the same checks and shows in Scenario::text.
///
/// Errors are collected in the order a user would want to fix them: a syntax error first; then a
/// wrong type or a value out of range (thrown as soon as the key is read); then unknown keys and
/// sections (a misspelt key explains a "missing" one, so these come before); then unknown --set
/// keys; then missing keys; last the rules that join several keys ([design], [limits]).

#include "tools/io/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace coldgas {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
constexpr double kSecondsPerDay = 86400.0;

// ---------------------------------------------------------------------------------------------
// Allowed ranges of numbers.

/// An interval a number must lie in; an open end excludes its bound. Every number must also be
/// finite (TOML allows inf and nan).
struct Bounds {
  double low = -kInfinity;
  double high = kInfinity;
  bool low_open = false;
  bool high_open = false;

  bool Contains(double x) const {
    if (!std::isfinite(x)) return false;
    const bool above_low = low_open ? x > low : x >= low;
    const bool below_high = high_open ? x < high : x <= high;
    return above_low && below_high;
  }

  /// "> 1", ">= 0", "in (0, 90)", "in [1e-15, 0.001]", or "" when any finite number will do.
  std::string Describe() const {
    const bool has_low = std::isfinite(low);
    const bool has_high = std::isfinite(high);
    if (has_low && has_high) {
      return fmt::format("in {}{}, {}{}", low_open ? '(' : '[', low, high, high_open ? ')' : ']');
    }
    if (has_low) return fmt::format("{} {}", low_open ? ">" : ">=", low);
    if (has_high) return fmt::format("{} {}", high_open ? "<" : "<=", high);
    return "";
  }
};

Bounds Above(double low) { return {low, kInfinity, true, false}; }
Bounds AtLeast(double low) { return {low, kInfinity, false, false}; }
Bounds OpenInterval(double low, double high) { return {low, high, true, true}; }
Bounds ClosedInterval(double low, double high) { return {low, high, false, false}; }
Bounds HalfOpenInterval(double low, double high) { return {low, high, true, false}; }  // (low, high]
Bounds AnyFinite() { return {}; }

/// "a number > 1", "an integer >= 1", "a finite number".
std::string NumberExpectation(const Bounds& bounds, bool integer) {
  const std::string range = bounds.Describe();
  if (integer) return range.empty() ? "an integer" : "an integer " + range;
  return range.empty() ? "a finite number" : "a number " + range;
}

// ---------------------------------------------------------------------------------------------
// "Did you mean": the closest known key.

/// Levenshtein distance (insertions, deletions, substitutions), ignoring letter case.
std::size_t EditDistance(std::string_view a, std::string_view b) {
  auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string_view LastPart(std::string_view dotted) {
  const std::size_t dot = dotted.rfind('.');
  return dot == std::string_view::npos ? dotted : dotted.substr(dot + 1);
}

/// The known name the user most likely meant by `wrong`, if one is close: a small edit distance
/// (typos), or a known name that extends it (a unit suffix left out: "length" -> "length_m"), or
/// the same key in another section ("thrusters.thrust_N" -> "design.thrust_N").
std::optional<std::string> Suggest(std::string_view wrong, const std::vector<std::string>& known) {
  const std::size_t allowed = std::max<std::size_t>(2, wrong.size() / 5);
  std::optional<std::string> best;
  std::size_t best_distance = allowed + 1;
  for (const std::string& name : known) {
    const std::size_t distance = EditDistance(wrong, name);
    if (distance < best_distance) {
      best = name;
      best_distance = distance;
    }
  }
  if (best) return best;
  if (LastPart(wrong).size() >= 3) {
    for (const std::string& name : known) {
      if (name.starts_with(wrong)) return name;
    }
  }
  for (const std::string& name : known) {
    if (LastPart(name) == LastPart(wrong)) return name;
  }
  return std::nullopt;
}

std::string DidYouMean(std::string_view wrong, const std::vector<std::string>& known,
                       bool as_section) {
  const std::optional<std::string> suggestion = Suggest(wrong, known);
  if (!suggestion) return "";
  return as_section ? fmt::format(": did you mean [{}]?", *suggestion)
                    : fmt::format(": did you mean '{}'?", *suggestion);
}

// ---------------------------------------------------------------------------------------------
// Reading --set values as the key's type.

std::string_view Trim(std::string_view text) {
  const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::optional<double> ParseNumber(std::string_view text) {
  if (text.starts_with('+')) text.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

std::optional<std::int64_t> ParseInteger(std::string_view text) {
  if (text.starts_with('+')) text.remove_prefix(1);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

/// A string given bare (`output=full`) or quoted as in TOML (`title="case 8"`, with escapes).
std::optional<std::string> ParseString(std::string_view text) {
  if (text.empty() || (text.front() != '"' && text.front() != '\'')) return std::string(text);
  try {
    const toml::table parsed = toml::parse(fmt::format("value = {}", text));
    if (const auto* value = parsed["value"].as_string()) return value->get();
  } catch (const toml::parse_error&) {
  }
  return std::nullopt;
}

/// What an accessor accepts, which decides how a --set VALUE is read.
enum class Kind { kNumber, kInteger, kBoolean, kString, kNumberOrString };

using OverrideValue = std::variant<double, std::int64_t, bool, std::string>;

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
  };
  return std::visit(Writer{}, value);
}

/// The --set VALUE read as `kind`, or empty when it cannot be read as one.
std::optional<OverrideValue> CoerceOverride(std::string_view text, Kind kind) {
  switch (kind) {
    case Kind::kNumber:
      if (const auto number = ParseNumber(text)) return *number;
      return std::nullopt;
    case Kind::kInteger:
      if (const auto integer = ParseInteger(text)) return *integer;
      return std::nullopt;
    case Kind::kBoolean:
      if (text == "true") return true;
      if (text == "false") return false;
      return std::nullopt;
    case Kind::kNumberOrString:
      if (const auto number = ParseNumber(text)) return *number;
      [[fallthrough]];
    case Kind::kString:
      if (auto string = ParseString(text)) return *string;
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
  if (node.is_array()) return "an array";
  std::ostringstream out;  // a date or a time
  node.visit([&out](const auto& value) { out << value; });
  return out.str();
}

std::string Dotted(std::string_view section, std::string_view key) {
  return section.empty() ? std::string(key) : fmt::format("{}.{}", section, key);
}

// ---------------------------------------------------------------------------------------------
// Scenario::text after --set: the file's own text with the new values written in.

/// One --set value to write into the file's text.
struct TextEdit {
  std::string section;                 // "" for the top level
  std::string key;
  std::string value;                   // as TOML
  toml::source_region old_value;       // where the file gives the key (line 0: it does not)
  toml::source_region section_header;  // where the file opens the section (line 0: it does not)
  bool remove = false;                 // the key is taken out: its line becomes a comment
};

/// `text` with the edits made: each value replaces the old one where it stands, so the comments
/// and the layout stay; a key the file leaves out goes in under its section's header, a section
/// the file leaves out at the end. Columns are counted in bytes, which holds for the ASCII keys
/// and values of a scenario; the caller checks the result reads back as intended.
std::string WriteOverrides(const std::string& text, const std::vector<TextEdit>& edits) {
  std::vector<std::size_t> line_starts{0};
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') line_starts.push_back(i + 1);
  }
  auto offset = [&](const toml::source_position& position) {
    const std::size_t line = std::min<std::size_t>(position.line, line_starts.size()) - 1;
    return std::min(text.size(), line_starts[line] + position.column - 1);
  };
  auto after_line = [&](const toml::source_position& position) {
    const std::size_t newline = text.find('\n', offset(position));
    return newline == std::string::npos ? text.size() : newline + 1;
  };

  struct Splice {
    std::size_t begin, end;
    std::string text;
  };
  std::vector<Splice> splices;
  std::map<std::string, std::string> new_sections;  // section -> its lines
  for (const TextEdit& edit : edits) {
    const std::string line = fmt::format("{} = {}\n", edit.key, edit.value);
    if (edit.remove) {
      const std::size_t at = offset({edit.old_value.begin.line, 1});
      splices.push_back({at, at, "# "});
    } else if (edit.old_value.begin.line > 0) {
      splices.push_back({offset(edit.old_value.begin), offset(edit.old_value.end), edit.value});
    } else if (edit.section.empty()) {
      splices.push_back({0, 0, line});  // top-level keys come before every section
    } else if (edit.section_header.begin.line > 0) {
      const std::size_t at = after_line(edit.section_header.end);
      splices.push_back({at, at, line});
    } else {
      new_sections[edit.section] += line;
    }
  }

  // From the end backwards, so the offsets of the splices still to make stay right.
  std::stable_sort(splices.begin(), splices.end(),
                   [](const Splice& a, const Splice& b) { return a.begin > b.begin; });
  std::string result = text;
  for (const Splice& splice : splices) {
    if (splice.begin == result.size() && !result.empty() && result.back() != '\n') result += '\n';
    result.replace(splice.begin, splice.end - splice.begin, splice.text);
  }
  for (const auto& [section, lines] : new_sections) {
    if (!result.empty() && result.back() != '\n') result += '\n';
    result += fmt::format("\n[{}]\n{}", section, lines);
  }
  return result;
}

/// The text Scenario::text holds: the TOML as read, after the overrides. The file's own text with
/// the values written in where that reads back as `root`; else `root` written out afresh (which
/// loses the comments).
std::string ScenarioText(const std::string& text, const std::vector<std::string>& overrides,
                         const std::vector<TextEdit>& edits, const toml::table& root) {
  if (overrides.empty()) return text;
  std::string header = "# coldgas: read with";
  for (const std::string& override : overrides) header += " --set " + override;
  header += "\n";
  const std::string edited = WriteOverrides(text, edits);
  try {
    if (toml::parse(edited) == root) return header + edited;
  } catch (const toml::parse_error&) {
  }
  std::ostringstream written;
  written << header << toml::toml_formatter(root) << '\n';
  return written.str();
}

// ---------------------------------------------------------------------------------------------
// The reader.

/// "optimal", a number, or left out: the keys [design] residual_fraction and firing_time_s.
struct OptimalOrNumber {
  bool given = false;            // the key is in the file (or --set)
  std::optional<double> number;  // empty when "optimal" or left out
};

class Reader {
 public:
  Reader(toml::table& root, std::string path, const std::vector<std::string>& overrides)
      : root_(root), path_(path.empty() ? "<scenario>" : std::move(path)) {
    for (const std::string& text : overrides) AddOverride(text);
  }

  /// A section of the file; `name` "" is the top level. Throws when the file has it but not as a
  /// table. Every key read through it becomes a known key.
  class Section {
   public:
    Section(Reader& reader, std::string_view name) : reader_(reader), name_(name) {
      reader_.known_[name_];
      if (name_.empty()) return;
      const toml::node* node = reader_.root_.get(name_);
      if (node != nullptr && !node->is_table()) {
        reader_.Fail(Dotted("", name_), node, fmt::format("expected a table [{}]", name_));
      }
    }

    /// A required number in `bounds`.
    double Number(std::string_view key, const Bounds& bounds) const {
      return NumberOr(key, bounds, true).value_or(std::nan(""));
    }
    /// An optional number in `bounds`, `fallback` when left out.
    double Number(std::string_view key, const Bounds& bounds, double fallback) const {
      return NumberOr(key, bounds, false).value_or(fallback);
    }
    std::optional<double> OptionalNumber(std::string_view key, const Bounds& bounds) const {
      return NumberOr(key, bounds, false);
    }

    /// A required integer in `bounds` (and in the range of int).
    int Integer(std::string_view key, const Bounds& bounds) const {
      return IntegerOr(key, bounds, true).value_or(0);
    }
    std::optional<int> OptionalInteger(std::string_view key, const Bounds& bounds) const {
      return IntegerOr(key, bounds, false);
    }

    std::optional<bool> OptionalBoolean(std::string_view key) const {
      const toml::node* node = reader_.Find(name_, key, Kind::kBoolean, "true or false", false);
      return node != nullptr ? std::optional<bool>(node->as_boolean()->get()) : std::nullopt;
    }

    std::optional<std::string> OptionalString(std::string_view key) const {
      const toml::node* node = reader_.Find(name_, key, Kind::kString, "a string", false);
      return node != nullptr ? std::optional<std::string>(node->as_string()->get()) : std::nullopt;
    }

    /// One of the named strings, `fallback` when left out.
    template <typename Enum>
    Enum Choice(std::string_view key, std::initializer_list<std::pair<std::string_view, Enum>> choices,
                Enum fallback) const {
      std::string expected = "one of ";
      for (const auto& [text, value] : choices) {
        expected += fmt::format("{}\"{}\"", expected.ends_with(' ') ? "" : ", ", text);
      }
      const toml::node* node = reader_.Find(name_, key, Kind::kString, expected, false);
      if (node == nullptr) return fallback;
      for (const auto& [text, value] : choices) {
        if (node->as_string()->get() == text) return value;
      }
      reader_.Fail(Dotted(name_, key), node, "expected " + expected);
    }

    /// "optimal" or a number in `bounds`.
    OptimalOrNumber OptimalOr(std::string_view key, const Bounds& bounds) const {
      const std::string expected = fmt::format("\"optimal\" or {}", NumberExpectation(bounds, false));
      const toml::node* node = reader_.Find(name_, key, Kind::kNumberOrString, expected, false);
      if (node == nullptr) return {};
      if (const auto* text = node->as_string()) {
        if (text->get() != "optimal") reader_.Fail(Dotted(name_, key), node, "expected " + expected);
        return {true, std::nullopt};
      }
      const double number = *node->value<double>();
      if (!bounds.Contains(number)) reader_.Fail(Dotted(name_, key), node, "expected " + expected);
      return {true, number};
    }

    /// The line the key is on (or the section header's when `key` is left out or not given).
    const toml::node* Node(std::string_view key) const { return reader_.NodeOf(name_, key); }

   private:
    std::optional<double> NumberOr(std::string_view key, const Bounds& bounds, bool required) const {
      const std::string expected = NumberExpectation(bounds, false);
      const toml::node* node = reader_.Find(name_, key, Kind::kNumber, expected, required);
      if (node == nullptr) return std::nullopt;
      const double number = *node->value<double>();
      if (!bounds.Contains(number)) reader_.Fail(Dotted(name_, key), node, "expected " + expected);
      return number;
    }

    std::optional<int> IntegerOr(std::string_view key, const Bounds& bounds, bool required) const {
      const std::string expected = NumberExpectation(bounds, true);
      const toml::node* node = reader_.Find(name_, key, Kind::kInteger, expected, required);
      if (node == nullptr) return std::nullopt;
      const std::int64_t integer = node->as_integer()->get();
      if (!bounds.Contains(static_cast<double>(integer))) {
        reader_.Fail(Dotted(name_, key), node, "expected " + expected);
      }
      if (integer > std::numeric_limits<int>::max() || integer < std::numeric_limits<int>::min()) {
        reader_.Fail(Dotted(name_, key), node,
                     fmt::format("expected {}, at most {}", expected, std::numeric_limits<int>::max()));
      }
      return static_cast<int>(integer);
    }

    Reader& reader_;
    std::string name_;
  };

  /// Throws the message for a bad value of `dotted` (`node` null: the key is not there).
  [[noreturn]] void Fail(const std::string& dotted, const toml::node* node,
                         std::string_view expected) const {
    if (node == nullptr) {
      throw ScenarioError(fmt::format("{}: key '{}': {}", Where(dotted, nullptr), dotted, expected));
    }
    throw ScenarioError(
        fmt::format("{}: key '{}' = {}: {}", Where(dotted, node), dotted, Show(*node), expected));
  }

  /// A message about `dotted` that is not about one bad value (the rules joining several keys).
  [[noreturn]] void FailAt(const std::string& dotted, const toml::node* node,
                           std::string_view message) const {
    throw ScenarioError(fmt::format("{}: {}", Where(dotted, node), message));
  }

  /// "file:line" of the node, "file: --set KEY=VALUE" when the value came from --set, or "file".
  std::string Where(const std::string& dotted, const toml::node* node) const {
    if (FromOverride(dotted)) return fmt::format("{}: --set {}", path_, overrides_.at(dotted).text);
    if (node != nullptr && node->source().begin.line > 0) {
      return fmt::format("{}:{}", path_, node->source().begin.line);
    }
    return path_;
  }

  const toml::node* NodeOf(std::string_view section, std::string_view key) const {
    const toml::table* table = TableOf(section);
    if (table == nullptr) return nullptr;
    const toml::node* node = table->get(key);
    return node != nullptr ? node : table;
  }

  const std::vector<TextEdit>& edits() const { return edits_; }

  /// Whether the value of `dotted` came from --set.
  bool FromOverride(const std::string& dotted) const {
    const auto found = overrides_.find(dotted);
    return found != overrides_.end() && found->second.used;
  }

  /// Takes a key the file gives out of the table (and comments it out in Scenario::text).
  void Remove(std::string_view section, std::string_view key) {
    toml::table* table = section.empty() ? &root_ : root_.get_as<toml::table>(section);
    const toml::node* node = table != nullptr ? table->get(key) : nullptr;
    if (node == nullptr) return;
    edits_.push_back({std::string(section), std::string(key), "", node->source(), table->source(), true});
    table->erase(key);
  }

  /// Throws the first of: an unknown key or section in the file, an unknown --set key, a missing
  /// required key. Call once every key has been read.
  void Finish() const {
    RejectUnknownKeys();
    RejectUnknownOverrides();
    RejectMissingKeys();
  }

 private:
  struct Override {
    std::string text;   // as given: "design.thrust_N=1.2"
    std::string value;  // "1.2"
    bool used = false;  // an accessor asked for the key
  };

  struct MissingKey {
    std::string section;
    std::string key;
    std::string expected;
  };

  void AddOverride(const std::string& text) {
    const std::size_t equals = text.find('=');
    const std::string dotted(Trim(std::string_view(text).substr(0, equals)));
    if (equals == std::string::npos || dotted.empty()) {
      throw ScenarioError(fmt::format(
          "{}: --set {}: expected KEY=VALUE, e.g. --set design.thrust_N=1.2", path_, text));
    }
    // The same key set twice: the later one wins, as options on a command line do.
    overrides_[dotted] = Override{text, std::string(Trim(std::string_view(text).substr(equals + 1))), false};
  }

  const toml::table* TableOf(std::string_view section) const {
    if (section.empty()) return &root_;
    return root_.get_as<toml::table>(section);
  }

  /// The node of a key after its --set override (if any) is applied, type-checked against `kind`;
  /// null when the key is left out (recorded as missing when `required`).
  const toml::node* Find(std::string_view section, std::string_view key, Kind kind,
                         std::string_view expected, bool required) {
    known_[std::string(section)].insert(std::string(key));
    const std::string dotted = Dotted(section, key);
    ApplyOverride(section, key, dotted, kind, expected);

    const toml::table* table = TableOf(section);
    const toml::node* node = table != nullptr ? table->get(key) : nullptr;
    if (node == nullptr) {
      if (required) missing_.push_back({std::string(section), std::string(key), std::string(expected)});
      return nullptr;
    }
    const bool type_ok = [&] {
      switch (kind) {
        case Kind::kNumber: return node->is_number();
        case Kind::kInteger: return node->is_integer();
        case Kind::kBoolean: return node->is_boolean();
        case Kind::kString: return node->is_string();
        case Kind::kNumberOrString: return node->is_number() || node->is_string();
      }
      return false;
    }();
    if (!type_ok) Fail(dotted, node, fmt::format("expected {}", expected));
    return node;
  }

  void ApplyOverride(std::string_view section, std::string_view key, const std::string& dotted,
                     Kind kind, std::string_view expected) {
    const auto found = overrides_.find(dotted);
    if (found == overrides_.end()) return;
    Override& override = found->second;
    override.used = true;
    const std::optional<OverrideValue> value = CoerceOverride(override.value, kind);
    if (!value) {
      throw ScenarioError(fmt::format("{}: key '{}' = {}: expected {}", Where(dotted, nullptr),
                                      dotted, override.value, expected));
    }
    toml::table* table = &root_;
    if (!section.empty()) {
      table = root_.get_as<toml::table>(section);
      if (table == nullptr) table = root_.insert_or_assign(section, toml::table{}).first->second.as_table();
    }
    const toml::node* old_value = table->get(key);
    edits_.push_back({std::string(section), std::string(key), TomlText(*value),
                      old_value != nullptr ? old_value->source() : toml::source_region{},
                      section.empty() ? toml::source_region{} : table->source()});
    std::visit([&](const auto& typed) { table->insert_or_assign(key, typed); }, *value);
  }

  std::vector<std::string> KnownKeys() const {
    std::vector<std::string> keys;
    for (const auto& [section, names] : known_) {
      for (const std::string& name : names) keys.push_back(Dotted(section, name));
    }
    return keys;
  }

  std::vector<std::string> KnownSections() const {
    std::vector<std::string> sections;
    for (const auto& [section, names] : known_) {
      if (!section.empty()) sections.push_back(section);
    }
    return sections;
  }

  void RejectUnknownKeys() const {
    // Reported in the order of the file, so the first one a reader meets comes first.
    std::vector<std::pair<std::size_t, std::string>> unknown;  // (line, message)
    const std::vector<std::string> keys = KnownKeys();
    auto add = [&](const std::string& dotted, const toml::node& node, std::string message) {
      const std::size_t line = node.source().begin.line;
      unknown.emplace_back(line > 0 ? line : std::numeric_limits<std::size_t>::max(),
                           fmt::format("{}: {}", Where(dotted, &node), message));
    };
    for (const auto& [name, node] : root_) {
      const std::string section(name.str());
      const auto known_section = known_.find(section);
      if (known_section != known_.end() && node.is_table()) {
        for (const auto& [key_name, value] : *node.as_table()) {
          const std::string key(key_name.str());
          if (known_section->second.contains(key)) continue;
          const std::string dotted = Dotted(section, key);
          add(dotted, value, fmt::format("unknown key '{}'{}", dotted, DidYouMean(dotted, keys, false)));
        }
      } else if (node.is_table()) {
        add(section, node,
            fmt::format("unknown section [{}]{}", section, DidYouMean(section, KnownSections(), true)));
      } else if (!known_.at("").contains(section)) {
        add(section, node, fmt::format("unknown key '{}'{}", section, DidYouMean(section, keys, false)));
      }
    }
    if (!unknown.empty()) throw ScenarioError(std::min_element(unknown.begin(), unknown.end())->second);
  }

  void RejectUnknownOverrides() const {
    for (const auto& [dotted, override] : overrides_) {
      if (override.used) continue;
      throw ScenarioError(fmt::format("{}: --set {}: unknown key '{}'{}", path_, override.text, dotted,
                                      DidYouMean(dotted, KnownKeys(), false)));
    }
  }

  void RejectMissingKeys() const {
    if (missing_.empty()) return;
    const MissingKey& first = missing_.front();
    const toml::table* table = TableOf(first.section);
    if (table == nullptr) {
      std::string needed;
      for (const MissingKey& missing : missing_) {
        if (missing.section != first.section) continue;
        needed += fmt::format("{}'{}'", needed.empty() ? "" : ", ", Dotted(missing.section, missing.key));
      }
      throw ScenarioError(
          fmt::format("{}: missing required section [{}] with {}", path_, first.section, needed));
    }
    throw ScenarioError(fmt::format("{}: missing required key '{}': expected {}",
                                    Where(first.section, table), Dotted(first.section, first.key),
                                    first.expected));
  }

  toml::table& root_;
  std::string path_;
  std::vector<TextEdit> edits_;                                // the overrides applied, in order
  std::map<std::string, Override> overrides_;                  // by dotted key
  std::map<std::string, std::set<std::string>> known_;         // section ("" top level) -> keys read
  std::vector<MissingKey> missing_;                            // in the order they were read
};

using Section = Reader::Section;

// ---------------------------------------------------------------------------------------------
// The sections. Each reads every one of its keys, whatever the values of the others, so that
// every key is known to the unknown-key check.

GasParams ReadGas(const Section& gas) {
  GasParams params;
  params.name = gas.OptionalString("name").value_or(params.name);
  params.heat_capacity_ratio = gas.Number("heat_capacity_ratio", Above(1.0));
  params.gas_constant_J_per_kgK = gas.Number("gas_constant_J_per_kgK", Above(0.0));
  // A perfect gas: c_p = k R / (k - 1) unless given (1038.66 J/(kg K) for the report's nitrogen).
  const double perfect_gas_cp =
      params.heat_capacity_ratio * params.gas_constant_J_per_kgK / (params.heat_capacity_ratio - 1.0);
  params.cp_J_per_kgK = gas.Number("cp_J_per_kgK", Above(0.0), perfect_gas_cp);
  return params;
}

SatelliteParams ReadSatellite(const Section& satellite) {
  SatelliteParams params;
  params.inertia_kgm2 = satellite.Number("inertia_kgm2", Above(0.0));
  params.thruster_arm_m = satellite.Number("thruster_arm_m", Above(0.0));
  params.temperature_K = satellite.Number("temperature_K", Above(0.0));
  params.ambient_pressure_Pa = satellite.Number("ambient_pressure_Pa", AtLeast(0.0));
  return params;
}

ThrusterParams ReadThrusters(Reader& reader, const Section& thrusters) {
  ThrusterParams params;
  params.count = thrusters.Integer("count", AtLeast(2.0));
  // Half of them fire each way, as couples (report fig. 2.1), so the count is even.
  if (params.count % 2 != 0) {
    reader.Fail("thrusters.count", thrusters.Node("count"),
                "expected an even integer >= 2 (half of the thrusters fire each way, as couples)");
  }
  params.half_angle_rad = thrusters.Number("half_angle_deg", OpenInterval(0.0, 90.0)) * kRadiansPerDegree;
  params.wall_thickness_m = thrusters.Number("wall_thickness_m", Above(0.0));
  // m_b0 = 0 is allowed: with e_b = 0.998 mm it reproduces the report as well (digest sec. 8).
  params.base_mass_kg = thrusters.Number("base_mass_kg", AtLeast(0.0));
  params.density_kg_per_m3 = thrusters.Number("density_kg_per_m3", Above(0.0));
  return params;
}

FeedLineParams ReadFeedLine(const Section& feed_line) {
  FeedLineParams params;
  params.diameter_m = feed_line.Number("diameter_m", Above(0.0));
  params.length_m = feed_line.Number("length_m", Above(0.0));
  params.friction_factor = feed_line.Number("friction_factor", AtLeast(0.0));
  return params;
}

TankParams ReadTank(const Section& tank) {
  TankParams params;
  params.density_kg_per_m3 = tank.Number("density_kg_per_m3", Above(0.0));
  params.yield_strength_Pa = tank.Number("yield_strength_Pa", Above(0.0));
  params.youngs_modulus_Pa = tank.Number("youngs_modulus_Pa", Above(0.0));
  params.safety_factor = tank.Number("safety_factor", AtLeast(1.0));
  return params;
}

MissionParams ReadMission(const Section& mission) {
  MissionParams params;
  params.corrections = mission.Integer("corrections", AtLeast(1.0));
  params.correction_angle_rad =
      mission.Number("correction_angle_deg", HalfOpenInterval(0.0, 180.0)) * kRadiansPerDegree;
  params.duration_s = mission.Number("duration_days", Above(0.0)) * kSecondsPerDay;
  params.cost = mission.Number("cost", Above(0.0));
  return params;
}

CostParams ReadCosts(const Section& costs) {
  CostParams params;
  params.gas_per_kg = costs.Number("gas_per_kg", AtLeast(0.0));
  params.tank_fixed = costs.Number("tank_fixed", AtLeast(0.0));
  params.tank_per_kg = costs.Number("tank_per_kg", AtLeast(0.0));
  return params;
}

/// [design] keys one by one; the rules joining them are in CheckDesign(), after Finish().
DesignVariables ReadDesign(const Section& design, OptimalOrNumber& firing_time,
                           std::optional<double>& coast_time) {
  DesignVariables params;
  params.thrust_N = design.OptionalNumber("thrust_N", Above(0.0));
  params.stagnation_pressure_Pa = design.OptionalNumber("stagnation_pressure_Pa", Above(0.0));
  params.throat_diameter_m = design.OptionalNumber("throat_diameter_m", Above(0.0));
  params.exit_diameter_m = design.OptionalNumber("exit_diameter_m", Above(0.0));
  params.residual_fraction = design.OptimalOr("residual_fraction", OpenInterval(0.0, 1.0)).number;
  firing_time = design.OptimalOr("firing_time_s", Above(0.0));
  coast_time = design.OptionalNumber("coast_time_s", AtLeast(0.0));
  return params;
}

/// Two or three of the four nozzle variables, and at most one of firing and coast time.
void CheckDesign(Reader& reader, const Section& design, DesignVariables& params,
                 OptimalOrNumber firing_time, std::optional<double> coast_time) {
  const std::pair<std::string_view, bool> nozzle_variables[] = {
      {"thrust_N", params.thrust_N.has_value()},
      {"stagnation_pressure_Pa", params.stagnation_pressure_Pa.has_value()},
      {"throat_diameter_m", params.throat_diameter_m.has_value()},
      {"exit_diameter_m", params.exit_diameter_m.has_value()},
  };
  std::string given;
  int count = 0;
  for (const auto& [name, is_given] : nozzle_variables) {
    if (!is_given) continue;
    given += fmt::format("{}'design.{}'", count == 0 ? "" : ", ", name);
    ++count;
  }
  if (count != 2 && count != 3) {
    reader.FailAt("design", design.Node(""),
                  fmt::format("[design] gives {} of the nozzle variables 'design.thrust_N', "
                              "'design.stagnation_pressure_Pa', 'design.throat_diameter_m', "
                              "'design.exit_diameter_m'{}: give 2 (the exit Mach number is then "
                              "optimised, eq. 4.1) or 3 (it is not)",
                              count, count == 0 ? "" : " (" + given + ")"));
  }

  // The firing time and the coast time are one choice: a --set of one replaces the other in the file.
  if (firing_time.given && coast_time) {
    const bool set_firing = reader.FromOverride("design.firing_time_s");
    const bool set_coast = reader.FromOverride("design.coast_time_s");
    if (set_coast && !set_firing) {
      reader.Remove("design", "firing_time_s");
      firing_time = {};
    } else if (set_firing && !set_coast) {
      reader.Remove("design", "coast_time_s");
      coast_time.reset();
    }
  }
  if (firing_time.given && coast_time) {
    reader.FailAt("design.coast_time_s", design.Node("coast_time_s"),
                  "keys 'design.firing_time_s' and 'design.coast_time_s' are both given: give "
                  "firing_time_s (\"optimal\" or t_1 in s) or coast_time_s (t_d in s), not both");
  }
  if (coast_time) {
    params.firing_time = FiringTimeChoice::kGivenCoastTime;
    params.coast_time_s = *coast_time;
  } else if (firing_time.number) {
    params.firing_time = FiringTimeChoice::kGivenFiringTime;
    params.firing_time_s = *firing_time.number;
  } else {
    params.firing_time = FiringTimeChoice::kOptimal;
  }
}

ModelOptions ReadModel(const Section& model) {
  const EquationSet equations =
      model.Choice("equations",
                   {{"report-text", EquationSet::kReportText},
                    {"report-program", EquationSet::kReportProgram}},
                   EquationSet::kReportText);
  // The equation set gives every switch its value; a switch given on its own overrides it.
  ModelOptions options = ModelOptionsFor(equations);
  const std::pair<std::string_view, bool ModelOptions::*> switches[] = {
      {"fanno_log_coefficient_half", &ModelOptions::fanno_log_coefficient_half},
      {"firing_time_without_one", &ModelOptions::firing_time_without_one},
      {"time_cost_doubled", &ModelOptions::time_cost_doubled},
      {"tank_mass_first_order", &ModelOptions::tank_mass_first_order},
      {"fanno_stagnation_exponent_printed", &ModelOptions::fanno_stagnation_exponent_printed},
  };
  for (const auto& [key, field] : switches) {
    if (const std::optional<bool> value = model.OptionalBoolean(key)) options.*field = *value;
  }
  return options;
}

LimitParams ReadLimits(const Section& limits) {
  LimitParams params;
  params.max_initial_pressure_Pa =
      limits.Number("max_initial_pressure_Pa", Above(0.0), params.max_initial_pressure_Pa);
  params.min_firing_time_s = limits.Number("min_firing_time_s", Above(0.0), params.min_firing_time_s);
  params.max_tank_diameter_m =
      limits.Number("max_tank_diameter_m", Above(0.0), params.max_tank_diameter_m);
  params.max_diameter_to_thickness = limits.OptionalNumber("max_diameter_to_thickness", Above(0.0));
  params.min_throat_diameter_m =
      limits.Number("min_throat_diameter_m", Above(0.0), params.min_throat_diameter_m);
  params.max_throat_diameter_m =
      limits.Number("max_throat_diameter_m", Above(0.0), params.max_throat_diameter_m);
  return params;
}

void CheckLimits(const Reader& reader, const Section& limits, const LimitParams& params) {
  if (params.min_throat_diameter_m < params.max_throat_diameter_m) return;
  reader.Fail("limits.min_throat_diameter_m", limits.Node("min_throat_diameter_m"),
              fmt::format("expected less than 'limits.max_throat_diameter_m' = {}",
                          params.max_throat_diameter_m));
}

SimulationParams ReadSimulation(const Section& simulation) {
  SimulationParams params;
  params.mass_flow = simulation.Choice(
      "mass_flow", {{"design", MassFlowModel::kDesign}, {"stagnation", MassFlowModel::kStagnation}},
      params.mass_flow);
  params.rewarming = simulation.Choice(
      "rewarming",
      {{"equilibrium", RewarmingModel::kEquilibrium}, {"relaxation", RewarmingModel::kRelaxation}},
      params.rewarming);
  params.rewarming_time_constant_s =
      simulation.Number("rewarming_time_constant_s", Above(0.0), params.rewarming_time_constant_s);
  params.correction_interval_s = simulation.OptionalNumber("correction_interval_s", Above(0.0));
  params.corrections = simulation.OptionalInteger("corrections", AtLeast(1.0));
  params.continue_until_depleted =
      simulation.OptionalBoolean("continue_until_depleted").value_or(params.continue_until_depleted);
  params.disturbance_torque_Nm =
      simulation.Number("disturbance_torque_Nm", AnyFinite(), params.disturbance_torque_Nm);
  params.output = simulation.Choice(
      "output", {{"corrections", OutputLevel::kCorrections}, {"full", OutputLevel::kFull}},
      params.output);
  params.inertia = simulation.Choice(
      "inertia",
      {{"satellite", InertiaModel::kSatellite}, {"with_nozzles", InertiaModel::kWithNozzles}},
      params.inertia);
  params.relative_tolerance = simulation.Number(
      "relative_tolerance", ClosedInterval(1e-15, 1e-3), params.relative_tolerance);
  params.absolute_tolerance_scale = simulation.Number(
      "absolute_tolerance_scale", HalfOpenInterval(0.0, 1e-3), params.absolute_tolerance_scale);
  params.integrator = simulation.Choice("integrator",
                                        {{"cvode-adams", IntegratorMethod::kCvodeAdams},
                                         {"cvode-bdf", IntegratorMethod::kCvodeBdf},
                                         {"arkode-erk", IntegratorMethod::kArkodeErk}},
                                        params.integrator);
  return params;
}

/// The scenario of `text`, parsed as `root` (which receives the --set overrides).
Scenario ReadScenario(const std::string& text, toml::table& root, const std::string& path,
                      const std::vector<std::string>& overrides) {
  Reader reader(root, path, overrides);
  Scenario scenario;
  scenario.path = path;

  const Section top(reader, "");
  const std::string stem = std::filesystem::path(path).stem().string();
  scenario.title = top.OptionalString("title").value_or(stem.empty() ? "untitled" : stem);

  scenario.gas = ReadGas(Section(reader, "gas"));
  scenario.satellite = ReadSatellite(Section(reader, "satellite"));
  scenario.thrusters = ReadThrusters(reader, Section(reader, "thrusters"));
  scenario.feed_line = ReadFeedLine(Section(reader, "feed_line"));
  scenario.tank = ReadTank(Section(reader, "tank"));
  scenario.mission = ReadMission(Section(reader, "mission"));
  scenario.costs = ReadCosts(Section(reader, "costs"));
  const Section design(reader, "design");
  OptimalOrNumber firing_time;
  std::optional<double> coast_time;
  scenario.design = ReadDesign(design, firing_time, coast_time);
  scenario.model = ReadModel(Section(reader, "model"));
  const Section limits(reader, "limits");
  scenario.limits = ReadLimits(limits);
  scenario.simulation = ReadSimulation(Section(reader, "simulation"));

  reader.Finish();
  CheckDesign(reader, design, scenario.design, firing_time, coast_time);
  CheckLimits(reader, limits, scenario.limits);
  scenario.text = ScenarioText(text, overrides, reader.edits(), root);
  return scenario;
}

}  // namespace

Scenario ParseScenario(const std::string& toml_text, const std::string& path,
                       const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, path);
  } catch (const toml::parse_error& error) {
    const toml::source_region& where = error.source();
    throw ScenarioError(fmt::format("{}:{}:{}: TOML syntax error: {}", path.empty() ? "<scenario>" : path,
                                    where.begin.line, where.begin.column, error.description()));
  }
  return ReadScenario(toml_text, root, path, overrides);
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw ScenarioError(fmt::format("{}: is a directory, not a scenario file", path));
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw ScenarioError(fmt::format(
        "{}: cannot read the scenario file ({})", path,
        std::filesystem::exists(path, error) ? "permission denied" : "no such file"));
  }
  std::ostringstream text;
  text << file.rdbuf();
  return ParseScenario(text.str(), path, overrides);
}

}  // namespace coldgas
