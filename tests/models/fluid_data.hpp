#pragma once
// The fluids' data files (models/fluids/data/), read as JSON by the suites that check the
// equations against them (helmholtz_test.cpp, transport_test.cpp).
#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace coldgas::test_fluids {

inline nlohmann::json ReadData(const std::string& file) {
  const std::string path = std::string(COLDGAS_SOURCE_DIR) + "/models/fluids/data/" + file;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

}  // namespace coldgas::test_fluids
