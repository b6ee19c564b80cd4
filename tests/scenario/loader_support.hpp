#pragma once
// What the loader's suites share (tests only): the shipped default scenario's text, which they
// edit and parse, and the loader's refusal of a text as one string.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace coldgas::test_scenario {

/// The path the texts are parsed as (the messages start with it).
inline const std::string kPath = "scenarios/x.toml";

inline std::string DefaultText() {
  std::ifstream file(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// The loader's message for `text` parsed as kPath with the overrides; a failure if it accepts it.
inline std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ParseScenario(text, kPath, overrides);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no ScenarioError";
  return "";
}

}  // namespace coldgas::test_scenario
