// The layers' arrows (docs/architecture.md, issue 25): every #include of every C++ file of the
// product's layers names a header of a layer that layer may include, and only sim/ode_integrator.*
// includes SUNDIALS; models/, sim/ and studies/ include no I/O, logging or front-end library.
// The files are read as text from COLDGAS_SOURCE_DIR (nothing is compiled or linked: this suite
// links no layer). tests/, bench/ and fuzz/ consume every layer and are free.
//
// The arrows that run against the layers today are listed one by one in kKnownDeviations, each
// with the reason and the step of issue 25 that removes it; a new one fails naming file:line and
// the arrow, and an entry the code no longer needs fails as stale, so the list only shrinks.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace fs = std::filesystem;

/// The layers, from the bottom, with what each may include: layer names, or one header's path.
/// "*": a consumer, free to include any layer.
struct Layer {
  std::string_view name;
  std::vector<std::string_view> may_include;
};
const std::vector<Layer>& Layers() {
  static const std::vector<Layer> layers = {
      {"models", {"models"}},
      {"sim", {"sim", "models"}},
      // sim/simulation_params.hpp: how to replay, a plain struct the Scenario holds (issue 25's
      // target allows the scenario sim's parameter headers, nothing else of sim/).
      {"scenario", {"scenario", "models", "sim/simulation_params.hpp"}},
      {"studies", {"studies", "scenario", "sim", "models"}},
      // app: the jobs, with typed outcomes; what they write goes through recorders and callbacks
      // they are handed. io sits above it: the JSON objects, reports and files of those outcomes.
      {"app", {"app", "studies", "scenario", "sim", "models"}},
      {"io", {"io", "app", "scenario", "studies", "sim", "models"}},
      // The front ends (issue 25: thin, so that one cannot drift from the other): the jobs (app),
      // the writers (io), the scenario, the models' plain structs and errors, and of sim/ only the
      // recorder interface and the records' types and field tables (a recorder of their own, the
      // arrays of Python). No computation of studies/ or sim/: the studies types a front end needs
      // as data (studies::RunOutcome, SweepPoint, the summaries) and sim's results
      // (sim::MissionResult, sim::BlowdownResult) come through the app header of their job.
      {"cli", {"cli", "app", "io", "scenario", "models", "sim/recorder.hpp", "sim/records.hpp"}},
      {"python", {"python", "app", "io", "scenario", "models", "sim/recorder.hpp", "sim/records.hpp"}},
      {"tests", {"*"}},
      {"bench", {"*"}},
      {"fuzz", {"*"}},
  };
  return layers;
}

/// The layer of a file by its path from the source root, or "" when it is in none.
std::string_view LayerOf(std::string_view path) {
  const auto under = [&](std::string_view folder) { return path.starts_with(folder); };
  if (under("models/")) return "models";
  if (under("sim/")) return "sim";
  if (under("scenario/")) return "scenario";
  if (under("studies/")) return "studies";
  if (under("io/")) return "io";
  if (under("app/")) return "app";
  if (under("cli/")) return "cli";
  if (under("python/")) return "python";
  if (under("tests/")) return "tests";
  if (under("bench/")) return "bench";
  if (under("fuzz/")) return "fuzz";
  return "";
}

/// Arrows issue 25 forbids for good: no row of Layers() may allow them and no known deviation may
/// excuse them. The front ends call app/ and io/, never each other nor the studies, so they
/// cannot drift. (The front ends' arrow to sim/ is not here: two of its headers are theirs.)
struct Arrow {
  std::string_view from;
  std::string_view to;
};
constexpr Arrow kForbiddenArrows[] = {
    {"python", "cli"},
    {"python", "studies"},
    {"cli", "studies"},
    {"app", "cli"},
    {"app", "io"},
    {"io", "cli"},
    {"scenario", "io"},
    {"studies", "io"},
    {"studies", "cli"},
    {"sim", "scenario"},
    {"sim", "studies"},
    {"models", "sim"},
};

/// An arrow against the layers that the code has today, kept until issue 25's move removes it.
struct KnownDeviation {
  std::string_view file;
  std::string_view header;
};
// None today: the studies -> scenario arrows of the tree before the move (when the scenario was
// under the I/O folder) are the rule "studies -> scenario" since scenario/ is a layer of its own.
const std::vector<KnownDeviation> kKnownDeviations = {};

/// Outside libraries the lower layers must not include (models: pure functions, no I/O, no logs;
/// sim: the engine; studies: nothing reads a file or prints). A name ending in '/' is a prefix.
constexpr std::array<std::string_view, 14> kInputOutputHeaders = {
    "iostream", "fstream", "cstdio", "stdio.h", "filesystem", "spdlog/", "hdf5.h",
    "toml++/",  "nlohmann/", "CLI/",  "mpi.h",  "pybind11/",  "Python.h", "H5Cpp.h"};
/// SUNDIALS's headers, by their folders: only sim/ode_integrator.* includes them.
constexpr std::array<std::string_view, 12> kSundialsFolders = {
    "sundials/", "cvode/", "cvodes/", "arkode/", "ida/", "idas/",
    "kinsol/", "nvector/", "sunlinsol/", "sunmatrix/", "sunnonlinsol/", "sunmemory/"};
constexpr std::array<std::string_view, 2> kSundialsFiles = {"sim/ode_integrator.hpp", "sim/ode_integrator.cpp"};

struct Include {
  std::string file;    // from the source root: "studies/sweep.cpp"
  int line = 0;
  std::string header;  // as written: "scenario/scenario.hpp", "fmt/format.h"
  bool quoted = false;
};

/// Every #include of the C++ files under the layers' folders and the consumers'.
std::vector<Include> ReadIncludes(const fs::path& root, int& files) {
  std::vector<Include> includes;
  files = 0;
  const std::set<std::string> extensions = {".cpp", ".hpp", ".h", ".cc", ".hh", ".ipp", ".inc"};
  std::vector<std::string> paths;
  for (const char* folder : {"models", "sim", "scenario", "studies", "io", "app", "cli", "python", "tests", "bench", "fuzz"}) {
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(root / folder)) {
      if (entry.is_regular_file() && extensions.contains(entry.path().extension().string())) {
        paths.push_back(entry.path().lexically_relative(root).generic_string());
      }
    }
  }
  std::sort(paths.begin(), paths.end());
  for (const std::string& path : paths) {
    ++files;
    std::ifstream in(root / path);
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
      std::string_view s(text);
      const auto skip_blanks = [&] {
        while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
      };
      skip_blanks();
      if (!s.starts_with('#')) continue;
      s.remove_prefix(1);
      skip_blanks();
      if (!s.starts_with("include")) continue;
      s.remove_prefix(std::string_view("include").size());
      skip_blanks();
      if (s.empty() || (s.front() != '"' && s.front() != '<')) continue;
      const char close = s.front() == '"' ? '"' : '>';
      const std::size_t end = s.find(close, 1);
      if (end == std::string_view::npos) continue;
      includes.push_back({path, line, std::string(s.substr(1, end - 1)), close == '"'});
    }
  }
  return includes;
}

const Layer* FindLayer(std::string_view name) {
  for (const Layer& layer : Layers()) {
    if (layer.name == name) return &layer;
  }
  return nullptr;
}

std::string Joined(const std::vector<std::string_view>& names) {
  std::string text;
  for (std::string_view name : names) text += (text.empty() ? "" : ", ") + std::string(name);
  return text;
}

bool IsKnownDeviation(std::string_view file, std::string_view header) {
  return std::any_of(std::begin(kKnownDeviations), std::end(kKnownDeviations),
                     [&](const KnownDeviation& d) { return d.file == file && d.header == header; });
}

class Layering : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::path(COLDGAS_SOURCE_DIR);
    includes_ = ReadIncludes(root_, files_);
  }
  static inline fs::path root_;
  static inline std::vector<Include> includes_;
  static inline int files_ = 0;
};

// The scan sees the tree: a wrong COLDGAS_SOURCE_DIR or a parser that finds nothing would pass
// every rule below. 230 C++ files and ~1,800 includes when this was written; every layer has some.
TEST_F(Layering, TheScanReadsEveryLayersIncludes) {
  EXPECT_GT(files_, 150);
  EXPECT_GT(includes_.size(), 1000u);
  std::map<std::string_view, int> per_layer;
  for (const Include& include : includes_) ++per_layer[LayerOf(include.file)];
  for (const Layer& layer : Layers()) EXPECT_GT(per_layer[layer.name], 0) << layer.name << ": no include read";
}

// Each project header is included by its path from the source root (as the installed package
// includes it, README "Using coldgas from C++"), so that its layer is known from the path.
TEST_F(Layering, EveryFileIsInALayerAndIncludesHeadersByTheirPathFromTheRoot) {
  for (const Include& include : includes_) {
    if (LayerOf(include.file).empty()) {
      ADD_FAILURE() << include.file << ": in no layer: give its folder a row in Layers() (tests/layering_test.cpp) "
                    << "and docs/architecture.md";
    }
    if (include.quoted && !fs::is_regular_file(root_ / include.header)) {
      ADD_FAILURE() << include.file << ":" << include.line << ": #include \"" << include.header
                    << "\" is not a file at that path from the source root: include the tree's headers by "
                       "their path from it (\"models/gas.hpp\")";
    }
  }
}

TEST_F(Layering, EveryIncludeFollowsAnArrowOfTheLayers) {
  for (const Include& include : includes_) {
    const std::string_view from = LayerOf(include.file);
    const Layer* layer = FindLayer(from);
    if (layer == nullptr || layer->may_include.front() == "*") continue;
    // A header of the tree: quoted, or in angle brackets under one of its folders.
    const std::string_view to = LayerOf(include.header);
    if (to.empty() || (!include.quoted && !fs::is_regular_file(root_ / include.header))) continue;
    const auto& allowed = layer->may_include;
    const bool rule = std::find(allowed.begin(), allowed.end(), to) != allowed.end() ||
                      std::find(allowed.begin(), allowed.end(), include.header) != allowed.end();
    if (rule || IsKnownDeviation(include.file, include.header)) continue;
    ADD_FAILURE() << include.file << ":" << include.line << ": #include \"" << include.header << "\": " << from
                  << " -> " << to << " is not an arrow of the layers (" << from << " may include " << Joined(allowed)
                  << "; docs/architecture.md)";
  }
}

// The arrows issue 25 forbids stay forbidden: Layers() does not allow them, no known deviation
// excuses one, and no file has one (python -> cli: the module links coldgas::app, not
// coldgas::cli).
TEST_F(Layering, NoForbiddenArrowIsAllowedOrExcused) {
  for (const Arrow& arrow : kForbiddenArrows) {
    const Layer* layer = FindLayer(arrow.from);
    ASSERT_NE(layer, nullptr) << arrow.from << ": not a layer of Layers()";
    ASSERT_NE(FindLayer(arrow.to), nullptr) << arrow.to << ": not a layer of Layers()";
    const auto& allowed = layer->may_include;
    EXPECT_EQ(std::find(allowed.begin(), allowed.end(), arrow.to), allowed.end())
        << arrow.from << " -> " << arrow.to << " is forbidden (issue 25): remove it from Layers()";
    for (const KnownDeviation& deviation : kKnownDeviations) {
      EXPECT_FALSE(LayerOf(deviation.file) == arrow.from && LayerOf(deviation.header) == arrow.to)
          << deviation.file << " -> " << deviation.header << ": " << arrow.from << " -> " << arrow.to
          << " is forbidden (issue 25), never a known deviation";
    }
  }
  for (const Include& include : includes_) {
    for (const Arrow& arrow : kForbiddenArrows) {
      if (LayerOf(include.file) == arrow.from && include.quoted && LayerOf(include.header) == arrow.to) {
        ADD_FAILURE() << include.file << ":" << include.line << ": #include \"" << include.header << "\": "
                      << arrow.from << " -> " << arrow.to << " is forbidden (issue 25)";
      }
    }
  }
}

// The allow-list only shrinks: an entry whose include is gone must be removed.
TEST_F(Layering, EveryKnownDeviationIsStillInTheCode) {
  for (const KnownDeviation& deviation : kKnownDeviations) {
    const bool present = std::any_of(includes_.begin(), includes_.end(), [&](const Include& include) {
      return include.file == deviation.file && include.header == deviation.header;
    });
    EXPECT_TRUE(present) << deviation.file << " no longer includes " << deviation.header
                         << ": remove it from kKnownDeviations (tests/layering_test.cpp) and docs/architecture.md";
  }
}

// The front ends call app/ and io/ only (issue 25): a function of studies:: or sim:: called by its
// qualified name in cli/ or python/ (`sim::ScheduledCorrections(`) must be one of the records'
// field tables (declared in sim/records.hpp or sim/recorder.hpp, the two sim headers a front end
// includes) or one of the few tables of a type's columns and names below; any other is a job's
// computation and belongs in app/. The scan reads the text (comments cut off at `//`): it sees
// qualified calls only, not an unqualified call of a models function (coldgas::SizeDesign), which
// stays for review to catch (docs/architecture.md).
const std::set<std::string_view> kFrontEndTableFunctions = {
    "studies::TimelineOutputNames",    // RunOutcome's timeline columns (studies/montecarlo.hpp, via app/montecarlo_run.hpp)
    "studies::TimelineOutcomeValues",  // their values, in that order
    "sim::BlowdownEndName",            // BlowdownEnd's name (sim/blowdown.hpp, via app/blowdown_run.hpp)
};

TEST_F(Layering, TheFrontEndsCallNoStudiesOrSimFunctionButTheRecordsTables) {
  std::string tables;  // the text of the sim headers the front ends may include
  for (const char* header : {"sim/records.hpp", "sim/recorder.hpp"}) {
    std::ifstream in(root_ / header);
    ASSERT_TRUE(in) << header;
    tables.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  int calls = 0;
  for (const char* folder : {"cli", "python"}) {
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(root_ / folder)) {
      const std::string extension = entry.path().extension().string();
      if (!entry.is_regular_file() || (extension != ".cpp" && extension != ".hpp")) continue;
      const std::string file = entry.path().lexically_relative(root_).generic_string();
      std::ifstream in(entry.path());
      std::string text;
      for (int line = 1; std::getline(in, text); ++line) {
        const std::string code = text.substr(0, text.find("//"));
        for (const std::string_view prefix : {"studies::", "sim::"}) {
          for (std::size_t at = code.find(prefix); at != std::string::npos; at = code.find(prefix, at + 1)) {
            if (at > 0 && (std::isalnum(static_cast<unsigned char>(code[at - 1])) || code[at - 1] == '_' ||
                           code[at - 1] == ':')) {
              continue;  // part of a longer name
            }
            std::size_t end = at + prefix.size();
            while (end < code.size() && (std::isalnum(static_cast<unsigned char>(code[end])) || code[end] == '_')) ++end;
            std::size_t open = end;
            while (open < code.size() && code[open] == ' ') ++open;
            if (open >= code.size() || code[open] != '(' || end == at + prefix.size()) continue;  // not a call
            const std::string qualified = code.substr(at, end - at);
            const std::string name = qualified.substr(prefix.size());
            ++calls;
            const bool record_table = prefix == "sim::" && (tables.find(" " + name + "(") != std::string::npos);
            if (record_table || kFrontEndTableFunctions.contains(qualified)) continue;
            ADD_FAILURE() << file << ":" << line << ": " << qualified << "(...): the front ends call app/ and io/, "
                          << "not a function of studies/ or sim/ (give the job's app header the function it needs; "
                             "docs/architecture.md)";
          }
        }
      }
    }
  }
  // The scan sees the calls it lets through (the records' field tables Python's arrays read).
  EXPECT_GT(calls, 5);
}

TEST_F(Layering, OnlyTheIntegratorIncludesSundialsAndTheLowerLayersNoInputOutput) {
  for (const Include& include : includes_) {
    if (include.quoted) continue;
    const std::string_view from = LayerOf(include.file);
    const std::string_view header = include.header;
    const auto matches = [&](std::string_view name) {
      return name.ends_with('/') ? header.starts_with(name) : header == name;
    };
    const bool product = from != "tests" && from != "bench" && from != "fuzz";
    const bool integrator = std::find(kSundialsFiles.begin(), kSundialsFiles.end(), include.file) != kSundialsFiles.end();
    if (product && !integrator && std::any_of(kSundialsFolders.begin(), kSundialsFolders.end(), matches)) {
      ADD_FAILURE() << include.file << ":" << include.line << ": #include <" << header
                    << ">: SUNDIALS is included by sim/ode_integrator.* alone";
    }
    const bool lower = from == "models" || from == "sim" || from == "studies";
    if (lower && std::any_of(kInputOutputHeaders.begin(), kInputOutputHeaders.end(), matches)) {
      ADD_FAILURE() << include.file << ":" << include.line << ": #include <" << header << ">: " << from
                    << " does no I/O, logging or front-end work (docs/architecture.md)";
    }
  }
}

}  // namespace
