// Scenario::text after --set (scenario_text.hpp).
#include "scenario/scenario_text.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "scenario/toml_values.hpp"

namespace coldgas {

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
  // The --set texts as given, in a TOML comment: a control character (a newline would end the
  // comment) is written as \xNN, since TOML allows none but TAB there (found by the fuzzer).
  // The loader has refused every --set that is not UTF-8 before.
  std::string header = "# coldgas: read with";
  for (const std::string& override : overrides) {
    header += " --set ";
    header += ShowBytes(override);
  }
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
}  // namespace coldgas
