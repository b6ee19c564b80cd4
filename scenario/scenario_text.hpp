#pragma once
/// Scenario::text after --set: the file's own text with the new values written in, so that a
/// result file records the scenario as it was run, comments and all.

#include <string>
#include <vector>

#include <toml++/toml.h>

namespace coldgas {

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
std::string WriteOverrides(const std::string& text, const std::vector<TextEdit>& edits);

/// The text Scenario::text holds: the TOML as read, after the overrides. The file's own text with
/// the values written in where that reads back as `root`; else `root` written out afresh (which
/// loses the comments).
std::string ScenarioText(const std::string& text, const std::vector<std::string>& overrides,
                         const std::vector<TextEdit>& edits, const toml::table& root);

}  // namespace coldgas
