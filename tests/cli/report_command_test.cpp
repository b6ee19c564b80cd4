// coldgas report end to end, as a user runs it (issue 14 sec. 6): the real binary writes the HTML
// design report of scenarios/default.toml; the page has every section, prints the sizing's
// numbers as `coldgas size --json` gives them (to the digits printed), escapes the scenario's
// text, and refers to nothing outside itself; Debian's chromium renders it headless into a PNG
// that is not blank; bad input exits 2 and leaves no file.

#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/html_report.hpp"

namespace report_command_test {

namespace fs = std::filesystem;

const std::string kSource = COLDGAS_SOURCE_DIR;
const std::string kColdgas = COLDGAS_BINARY;
const std::string kScenario = kSource + "/scenarios/default.toml";
const std::string kChromium = "/usr/bin/chromium";  // Debian 12's package (tools/setup.sh)
const std::string kPython = "/usr/bin/python3";     // Debian's, with python3-pil (a python3-matplotlib dependency)

struct Outcome {
  int status = -1;
  std::string output;
  std::string errors;
};

std::string ReadAll(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / fmt::format("coldgas_report_test_{}_{}", getpid(),
                                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string File(const std::string& name) const { return (dir_ / name).string(); }

  /// Runs a shell command in the test's folder, its stdout and stderr kept.
  Outcome Shell(const std::string& command) const {
    const std::string out = File("stdout.txt"), err = File("stderr.txt");
    const int raw = std::system(fmt::format("cd '{}' && {} >'{}' 2>'{}'", dir_.string(), command, out, err).c_str());
    Outcome o{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ReadAll(out), ReadAll(err)};
    fs::remove(out);
    fs::remove(err);
    return o;
  }

  /// The files the test's folder holds (what a command left there).
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    return names;
  }

  fs::path dir_;
};

/// The report of the default scenario, written once for the tests that read it (with the
/// assessment and the optimum; the default scenario has no [[dispersion]], so no Monte Carlo runs).
const std::string& DefaultReport() {
  static const std::string html = [] {
    const fs::path dir = fs::temp_directory_path() / fmt::format("coldgas_report_default_{}", getpid());
    fs::create_directories(dir);
    const std::string path = (dir / "default.html").string();
    const int raw = std::system(fmt::format("'{}' report '{}' -q -o '{}'", kColdgas, kScenario, path).c_str());
    std::string text = WIFEXITED(raw) && WEXITSTATUS(raw) == 0 ? ReadAll(path) : std::string();
    fs::remove_all(dir);
    return text;
  }();
  return html;
}

/// The text of the element with data-field="FIELD" (the sizing table's cells).
std::string FieldCell(const std::string& html, const std::string& field) {
  const std::string tag = "data-field=\"" + field + "\">";
  const std::size_t at = html.find(tag);
  if (at == std::string::npos) return "";
  const std::size_t start = at + tag.size();
  return html.substr(start, html.find('<', start) - start);
}

/// Every value of `attribute` (as "src=", "url(") in `html`, ignoring case: the text after it, an
/// opening quote skipped, up to a quote, a space, '>' or ')'.
std::vector<std::string> ValuesAfter(const std::string& html, const std::string& attribute) {
  std::string lower = html;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::vector<std::string> values;
  for (std::size_t at = lower.find(attribute); at != std::string::npos; at = lower.find(attribute, at + 1)) {
    std::size_t start = at + attribute.size();
    while (start < html.size() && (html[start] == ' ' || html[start] == '"' || html[start] == '\'')) ++start;
    const std::size_t end = html.find_first_of("\"' >)", start);
    values.push_back(html.substr(start, end - start));
  }
  return values;
}

TEST_F(ReportTest, HasEverySection) {
  const std::string& html = DefaultReport();
  ASSERT_FALSE(html.empty()) << "coldgas report failed on the default scenario";
  for (const std::string& id : coldgas::ReportSectionIds()) {
    EXPECT_NE(html.find(fmt::format("<section id=\"{}\">", id)), std::string::npos) << id;
  }
  ASSERT_EQ(coldgas::ReportSectionIds().size(), 11u);
  // The three plots are inline SVG: the pressure decay (2: the pressure, replay minus closed
  // form), one correction (3: thrust, angle, rate), the tank state (2: T-s, p-v).
  std::size_t svgs = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, 7u);
  // The criteria and their margins, the replay's verdict, the assessment's rows, the optimum.
  for (const char* part : {"max_initial_pressure", "max_diameter_to_thickness", "margin", "The design supports",
                           "corrections</b> (designed for N<sub>c</sub> = 1000)", "all together", "reference gas",
                           "design.thrust_N", "Not run: the scenario has no [[dispersion]]", "R_a", "p_0b"}) {
    EXPECT_NE(html.find(part), std::string::npos) << part;
  }
}

// Issue 26: the assessment has the wall heat exchange's row and no leftover sentence saying it is
// "not on this branch"; the optimum names the box it used, optimize's default box here.
TEST_F(ReportTest, TheAssessmentHasTheWallRowAndTheOptimumNamesItsBox) {
  const std::string& html = DefaultReport();
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(html.find("not on this branch"), std::string::npos);
  EXPECT_NE(html.find(">wall heat exchange</td>"), std::string::npos);
  EXPECT_NE(html.find("<code>coldgas optimize</code>'s default box"), std::string::npos);
  EXPECT_EQ(html.find("lies outside this box"), std::string::npos);  // 0.8 N at 3 bar is inside it
}

// `coldgas report --free` as optimize's: the optimum over that box, which the page names; a design
// outside the default box (3 N) is said to be outside it. Before, report had no --free (exit 2).
TEST_F(ReportTest, FreeGivesTheOptimumsBoxAndADesignOutsideTheDefaultBoxIsNamed) {
  const Outcome outside = Shell(fmt::format("'{}' report '{}' -q --runs 0 --set design.thrust_N=3 -o out.html",
                                            kColdgas, kScenario));
  ASSERT_EQ(outside.status, 0) << outside.errors;
  const std::string out = ReadAll(File("out.html"));
  EXPECT_NE(out.find("The scenario's own design lies outside this box (design.thrust_N = 3)"), std::string::npos);
  const Outcome free = Shell(fmt::format("'{}' report '{}' -q --runs 0 --set design.thrust_N=3 "
                                         "--free design.thrust_N=0.4:4 --free design.stagnation_pressure_Pa=2e5:8e5 "
                                         "-o free.html", kColdgas, kScenario));
  ASSERT_EQ(free.status, 0) << free.errors;
  const std::string html = ReadAll(File("free.html"));
  EXPECT_NE(html.find("over the box of <code>--free</code> design.thrust_N in [0.4, 4], "
                      "design.stagnation_pressure_Pa in [200000, 800000]"), std::string::npos);
  EXPECT_EQ(html.find("lies outside this box"), std::string::npos);
  // The optimum equals optimize's over the same box (the same study, the same doubles).
  const Outcome optimize = Shell(fmt::format("'{}' optimize '{}' -q --json --set design.thrust_N=3 "
                                             "--free design.thrust_N=0.4:4 --free design.stagnation_pressure_Pa=2e5:8e5",
                                             kColdgas, kScenario));
  ASSERT_EQ(optimize.status, 0) << optimize.errors;
  const nlohmann::json optimum = nlohmann::json::parse(optimize.output);
  EXPECT_NE(html.find(fmt::format(">{:.6g}<", optimum["objective"].get<double>())), std::string::npos);
  EXPECT_EQ(Shell(fmt::format("'{}' report '{}' -q --free design.thrust_N=2:1 -o bad.html", kColdgas, kScenario)).status, 2);
  EXPECT_FALSE(fs::exists(File("bad.html")));
}

TEST_F(ReportTest, PrintsTheSizingsNumbersToTheirDigits) {
  const std::string& html = DefaultReport();
  ASSERT_FALSE(html.empty());
  const Outcome size = Shell(fmt::format("'{}' size '{}' --json -q", kColdgas, kScenario));
  ASSERT_EQ(size.status, 0) << size.errors;
  const nlohmann::json json = nlohmann::json::parse(size.output);
  // field, where the size JSON has it, the report's unit per SI unit.
  struct Field {
    const char* name;
    bool in_design;
    double scale;
  };
  const Field fields[] = {{"tank_volume_m3", false, 1e3},    {"tank_diameter_m", false, 1e3},
                          {"initial_pressure_Pa", false, 1e-5}, {"initial_gas_mass_kg", false, 1.0},
                          {"total_cost", false, 1.0},         {"firing_time_s", false, 1.0},
                          {"exit_mach", true, 1.0},           {"throat_diameter_m", true, 1e3}};
  for (const Field& f : fields) {
    const std::string text = FieldCell(html, f.name);
    ASSERT_FALSE(text.empty()) << f.name;
    const std::size_t point = text.find('.');
    const int decimals = point == std::string::npos ? 0 : static_cast<int>(text.size() - point - 1);
    const double printed = std::stod(text);
    const double exact = (f.in_design ? json["design"][f.name] : json[f.name]).get<double>() * f.scale;
    // Equal to the printed digits: within half a unit of the last one (and a rounding slack of
    // 1e-12 relative for the scaling).
    EXPECT_LE(std::abs(printed - exact), 0.5 * std::pow(10.0, -decimals) + 1e-12 * std::abs(exact))
        << f.name << ": printed " << text << ", sized " << exact;
    EXPECT_GE(decimals, 2) << f.name;
  }
}

TEST_F(ReportTest, RefersToNothingOutsideItself) {
  const std::string& html = DefaultReport();
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("file:"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  // src= and href= only to data: URIs or the page's own anchors; url( only of data:.
  int anchors = 0;
  for (const char* attribute : {"src=", "href=", "src =", "href ="}) {
    for (const std::string& target : ValuesAfter(html, attribute)) {
      EXPECT_TRUE(target.starts_with("#") || target.starts_with("data:")) << attribute << target;
      ++anchors;
    }
  }
  EXPECT_GE(anchors, 11);  // the table of contents: one link per section
  for (const std::string& target : ValuesAfter(html, "url(")) {
    EXPECT_TRUE(target.starts_with("data:")) << "url(" << target;
  }
}

TEST_F(ReportTest, EscapesTheScenariosText) {
  // The default scenario with a title full of markup.
  std::string text = ReadAll(kScenario);
  const std::size_t title = text.starts_with("title") ? 0 : text.find("\ntitle") + 1;
  ASSERT_NE(title, std::string::npos + 1) << "no title line in " << kScenario;
  const std::string hostile = R"(title = "<script>alert('x')</script> & <b>bold</b>")";
  text.replace(title, text.find('\n', title) - title, hostile);
  ASSERT_NE(text.find("<script>"), std::string::npos);
  std::ofstream(File("hostile.toml")) << text;
  const Outcome o =
      Shell(fmt::format("'{}' report hostile.toml -q --no-studies --set simulation.corrections=5 -o h.html", kColdgas));
  ASSERT_EQ(o.status, 0) << o.errors;
  const std::string html = ReadAll(File("h.html"));
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<b>bold"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &lt;b&gt;bold&lt;/b&gt;"), std::string::npos);
  // --no-studies leaves the studies out and names the command that gives each.
  EXPECT_NE(html.find("coldgas assess hostile.toml"), std::string::npos);
  EXPECT_NE(html.find("coldgas optimize hostile.toml"), std::string::npos);
}

/// The text of the section `id` of a report.
std::string SectionOf(const std::string& html, const std::string& id) {
  const std::size_t start = html.find(fmt::format("<section id=\"{}\">", id));
  if (start == std::string::npos) return "";
  return html.substr(start, html.find("</section>", start) - start);
}

TEST_F(ReportTest, MonteCarloWhenTheScenarioDispersesKeys) {
  // scenarios/montecarlo.toml has [as_built] and five [[dispersion]] entries; 20 runs of a
  // 100-correction mission keep it quick.
  const Outcome o = Shell(fmt::format("'{}' report '{}/scenarios/montecarlo.toml' -q --runs 20 --seed 3 "
                                      "--set mission.corrections=100 -o mc.html",
                                      kColdgas, kSource));
  ASSERT_EQ(o.status, 0) << o.errors;
  const std::string mc = SectionOf(ReadAll(File("mc.html")), "montecarlo");
  EXPECT_NE(mc.find("Probability that the as-built system supports 100 corrections"), std::string::npos) << mc;
  EXPECT_NE(mc.find("of 20 runs"), std::string::npos) << mc;
  EXPECT_NE(mc.find("as_built.regulated_pressure_scale"), std::string::npos) << mc;
  EXPECT_NE(mc.find("20 runs, seed 3"), std::string::npos) << mc;
}

TEST_F(ReportTest, AFailedCorrectionAndFailingCriteriaAreMarked) {
  // The new user's first design (scenarios/examples/microsat60.toml) fails three criteria;
  // replayed until depleted, its last correction is the one the regulator could not hold.
  const Outcome o = Shell(fmt::format("'{}' report '{}/scenarios/examples/microsat60.toml' -q --no-studies "
                                      "--set simulation.continue_until_depleted=true -o ms.html",
                                      kColdgas, kSource));
  ASSERT_EQ(o.status, 0) << o.errors;
  const std::string html = ReadAll(File("ms.html"));
  EXPECT_NE(SectionOf(html, "correction").find("FAILED"), std::string::npos);
  const std::string criteria = SectionOf(html, "criteria");
  EXPECT_NE(criteria.find("FAIL"), std::string::npos);
  // The driver of D_r/e_p names the minimum storage pressure it amounts to (sizing_report.cpp).
  EXPECT_NE(criteria.find("minimum storage pressure"), std::string::npos);
  EXPECT_NE(html.find("Sizing:</b> fails max_initial_pressure"), std::string::npos);
}

TEST_F(ReportTest, DefaultNameBesideTheCurrentDirectory) {
  fs::copy_file(kScenario, File("mine.toml"));
  const Outcome o = Shell(fmt::format("'{}' report mine.toml -q --no-studies --set simulation.corrections=5", kColdgas));
  ASSERT_EQ(o.status, 0) << o.errors;
  EXPECT_EQ(o.output, "mine_report.html\n");
  EXPECT_TRUE(fs::is_regular_file(File("mine_report.html")));
}

TEST_F(ReportTest, BadInputExitsTwoAndLeavesNoFile) {
  fs::copy_file(kScenario, File("good.toml"));
  std::ofstream(File("bad.toml")) << ReadAll(kScenario) << "\n[nonsense]\nkey = 1\n";
  const std::string cases[] = {
      "report missing.toml -o r.html",                                   // no such file
      "report bad.toml -o r.html",                                       // an unknown section
      "report good.toml -o r.html --set design.thrust_N=-1",             // a value out of range
      "report good.toml -o r.html --set tank.no_such_key=1",             // an unknown key
      "report good.toml -o r.html --runs -3",                            // a bad option
      "report good.toml -o no_such_dir/r.html",                          // an -o that cannot be written
      "report bad.toml",                                                 // the default name, bad input
  };
  for (const std::string& args : cases) {
    const Outcome o = Shell(fmt::format("'{}' {}", kColdgas, args));
    EXPECT_EQ(o.status, 2) << args << "\n" << o.errors;
    EXPECT_NE(o.errors.find("coldgas: error:"), std::string::npos) << args << "\n" << o.errors;
    for (const std::string& name : Files()) {
      EXPECT_TRUE(name == "good.toml" || name == "bad.toml") << args << " left " << name;
    }
  }
  // The loader's own message names the file, key and value, as for the other commands.
  const Outcome o = Shell(fmt::format("'{}' report good.toml --set design.thrust_N=-1", kColdgas));
  EXPECT_NE(o.errors.find("design.thrust_N"), std::string::npos) << o.errors;
}

TEST_F(ReportTest, AWriteThatFailsLeavesNoFile) {
  // A file-size limit of 20 KB (the report is over 100 KB), SIGXFSZ ignored so that write() fails
  // with EFBIG instead of killing the process: exit 1, no report and no temporary left, an
  // older report untouched.
  std::ofstream(File("r.html")) << "the old report";
  const Outcome o = Shell(fmt::format("trap '' XFSZ; ulimit -f 20; '{}' report '{}' -q --no-studies -o r.html", kColdgas,
                                      kScenario));
  EXPECT_EQ(o.status, 1) << o.errors;
  EXPECT_NE(o.errors.find("cannot write"), std::string::npos) << o.errors;
  EXPECT_EQ(ReadAll(File("r.html")), "the old report");
  EXPECT_EQ(Files(), std::vector<std::string>{"r.html"});
}

TEST_F(ReportTest, HelpNamesTheDefaultFileAndGivesExamples) {
  const Outcome o = Shell(fmt::format("'{}' report --help", kColdgas));
  EXPECT_EQ(o.status, 0);
  EXPECT_NE(o.output.find("NAME_report.html"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("Examples:\n  coldgas report"), std::string::npos) << o.output;
}

/// Renders the page in Debian's chromium, headless, into a PNG; returns what the decoder says:
/// "WIDTH HEIGHT NONBACKGROUND_FRACTION DISTINCT_COLOURS PLOT_BLUE_PIXELS", or "" on failure.
std::string RenderAndMeasure(const ReportTest& test, const std::string& page, const std::string& png, double& seconds) {
  (void)test;
  const auto start = std::chrono::steady_clock::now();
  // Its own profile, home and cache in the test's folder (nothing of the user's is read); timeout
  // so that a hung browser fails the test instead of hanging the suite; as root (CI) chromium
  // needs --no-sandbox.
  const std::string dir = fs::path(png).parent_path().string();
  const std::string command = fmt::format(
      "HOME='{0}' XDG_CONFIG_HOME='{0}' XDG_CACHE_HOME='{0}' timeout -k 5 60 '{1}' --headless --no-sandbox "
      "--disable-gpu --no-first-run --disable-extensions --disable-background-networking --user-data-dir='{0}/profile' "
      "--window-size=1200,5000 --hide-scrollbars --screenshot='{2}' 'file://{3}' >'{0}/chromium.log' 2>&1",
      dir, kChromium, png, page);
  const int raw = std::system(command.c_str());
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!WIFEXITED(raw) || WEXITSTATUS(raw) != 0 || !fs::is_regular_file(png)) return "";
  // The most common colour is the background; count the pixels that differ from it, the
  // distinct colours, and the pixels of the plots' replay blue (#1f4e8c, within 24 per channel).
  const std::string script = fmt::format(
      "import sys\n"
      "from PIL import Image\n"
      "im = Image.open('{}').convert('RGB')\n"
      "w, h = im.size\n"
      "colours = im.getcolors(w * h)\n"
      "background = max(colours)[0]\n"
      "blue = sum(n for n, (r, g, b) in colours if abs(r - 0x1f) <= 24 and abs(g - 0x4e) <= 24 and abs(b - 0x8c) <= 24)\n"
      "print(w, h, 1.0 - background / (w * h), len(colours), blue)\n",
      png);
  std::ofstream(dir + "/measure.py") << script;
  const std::string out = dir + "/measure.txt";
  if (std::system(fmt::format("'{}' '{}/measure.py' >'{}' 2>&1", kPython, dir, out).c_str()) != 0) return "";
  return ReadAll(out);
}

TEST_F(ReportTest, ChromiumRendersItNotBlank) {
  ASSERT_TRUE(fs::exists(kChromium)) << kChromium << " is missing: tools/setup.sh installs Debian's chromium";
  const Outcome o = Shell(fmt::format("'{}' report '{}' -q --no-studies --set simulation.corrections=50 -o r.html",
                                      kColdgas, kScenario));
  ASSERT_EQ(o.status, 0) << o.errors;
  double seconds = 0.0;
  const std::string measured = RenderAndMeasure(*this, File("r.html"), File("shot.png"), seconds);
  ASSERT_FALSE(measured.empty()) << "chromium or the PNG decoder failed: " << ReadAll(File("chromium.log"));
  std::istringstream in(measured);
  int width = 0, height = 0;
  double non_background = 0.0;
  long colours = 0, blue = 0;
  in >> width >> height >> non_background >> colours >> blue;
  std::cout << fmt::format("chromium: {:.2f} s; {}x{} px, {:.1f} % non-background, {} colours, {} plot-blue pixels\n",
                           seconds, width, height, non_background * 100.0, colours, blue);
  EXPECT_EQ(width, 1200);
  EXPECT_EQ(height, 5000);
  // Thresholds, from shots of this window (measured 2026-12-15, chromium 156): the report gives
  // 19.6 % non-background pixels (text, table rules, the plots, the grey margins beside the
  // page), 3604 distinct colours and 3480 pixels of the plots' replay blue #1f4e8c; a page with
  // the one letter "x" gives 0.001 %, 42 colours and no blue; a page with only an <h1> title
  // 0.04 %, 210 colours (antialiased text) and no blue. So: more than 5 % non-background (a
  // quarter of the report's, far above a page of a few lines), more than 500 colours (over twice
  // a title's), and more than 300 blue pixels (a tenth of the report's: the SVG curves rendered;
  // nothing else on the page is drawn in that blue).
  EXPECT_GT(non_background, 0.05);
  EXPECT_GT(colours, 500);
  EXPECT_GT(blue, 300);
}

}  // namespace
