// The design report of `coldgas report` as one self-contained HTML page (html_report.hpp).
#include "io/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

#include <fmt/format.h>

#include "models/tank.hpp"
#include "scenario/choices.hpp"
#include "app/simulate_run.hpp"
#include "scenario/scenario_schema.hpp"
#include "io/sizing_fields.hpp"
#include "io/sizing_report.hpp"
#include "io/svg_plot.hpp"

namespace coldgas {

namespace {

constexpr double kPascalPerBar = 1e5;  // Pa; the report's daN/cm^2
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr const char* kReplayColor = "#1f4e8c";
constexpr const char* kClosedFormColor = "#d9730d";
constexpr const char* kLimitColor = "#7a7a7a";
constexpr const char* kFirstColor = "#1f6fb4";
constexpr const char* kLastColor = "#c0392b";
constexpr const char* kGreyColor = "#b8bec6";
constexpr std::size_t kMaxPlotPoints = 2000;  // per curve: more than a 560 px plot can show
constexpr int kGreyCorrections = 24;          // the corrections drawn in grey on the tank-state diagram

std::string E(std::string_view text) { return EscapeXml(text); }

/// A number with fixed decimals; a dash where it is not finite.
std::string Fixed(double value, int decimals) {
  return std::isfinite(value) ? fmt::format("{:.{}f}", value, decimals) : std::string("&#8212;");
}

/// Escaped text with each `command` in a <code> element.
std::string WithCode(std::string_view text) {
  std::string html = E(text), out;
  bool open = false;
  for (const char c : html) {
    if (c == '`') {
      out += open ? "</code>" : "<code>";
      open = !open;
    } else {
      out += c;
    }
  }
  if (open) out += "</code>";
  return out;
}

/// A symbol of the report as HTML: what follows its first '_' as a subscript ("p_0b": p<sub>0b</sub>).
std::string Symbol(std::string_view symbol) {
  const std::size_t at = symbol.find('_');
  if (at == std::string_view::npos) return std::string(symbol);
  return fmt::format("{}<sub>{}</sub>", symbol.substr(0, at), symbol.substr(at + 1));
}

std::string Cell(const std::string& html, const char* cls = "") {
  return *cls ? fmt::format("<td class=\"{}\">{}</td>", cls, html) : fmt::format("<td>{}</td>", html);
}

std::string Verdict(bool pass) { return pass ? "<span class=\"pass\">pass</span>" : "<span class=\"fail\">FAIL</span>"; }

std::string Section(const char* id, const std::string& heading, const std::string& body) {
  return fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n{}</section>\n", id, heading, body);
}

/// The value of a sizing field by its JSON name (io/sizing_fields.hpp).
double FieldOf(const SizingResult& r, std::string_view name) {
  for (const SizingField& f : SizingFields()) {
    if (name == f.name) return f.value(r);
  }
  return std::nan("");
}

/// A scenario key's value in its file unit, if the scenario has one.
std::optional<double> KeyValue(const Scenario& s, const ScenarioKey& key) {
  if (!key.numeric() || key.get == nullptr) return std::nullopt;
  const std::optional<double> si = key.get(s);
  if (!si) return std::nullopt;
  return *si / key.si_per_file_unit;
}

std::string KeyValueText(const Scenario& s, std::string_view dotted) {
  const ScenarioKey* key = FindScenarioKey(dotted);
  if (key == nullptr) return "&#8212;";
  const std::optional<double> v = KeyValue(s, *key);
  if (!v) return key->default_text.empty() ? "&#8212;" : E(key->default_text);
  return E(fmt::format("{:.6g}", *v));
}

/// At most kMaxPlotPoints of a series, evenly spaced, the first and last kept.
template <typename Get>
PlotSeries Thinned(std::size_t count, Get get, PlotSeries series) {
  const std::size_t stride = std::max<std::size_t>(1, (count + kMaxPlotPoints - 1) / kMaxPlotPoints);
  for (std::size_t i = 0; i < count; i += stride) {
    const auto [x, y] = get(i);
    series.x.push_back(x);
    series.y.push_back(y);
  }
  if (count > 0 && (count - 1) % stride != 0) {
    const auto [x, y] = get(count - 1);
    series.x.push_back(x);
    series.y.push_back(y);
  }
  return series;
}

PlotSeries Line(std::string label, std::string color, bool dashed = false, double width = 1.6) {
  PlotSeries s;
  s.label = std::move(label);
  s.color = std::move(color);
  s.dashed = dashed;
  s.width_px = width;
  return s;
}

// ---- the sections ----

std::string Header(const ReportOutcome& in) {
  const Scenario& s = in.scenario;
  const SizingResult& r = in.design;
  const auto& result = in.replay.result;
  std::string failing;
  for (const Criterion& c : r.criteria) {
    if (!c.pass) failing += (failing.empty() ? "" : ", ") + c.name;
  }
  const bool replay_ok = result.corrections_supported >= s.mission.corrections;
  std::string html = fmt::format("<header>\n<h1>Cold-gas attitude-control system: design report</h1>\n"
                                 "<p class=\"title\">{}</p>\n",
                                 E(s.title));
  html += fmt::format(
      "<p class=\"meta\">scenario <code>{}</code> &middot; Table 4.2 case {} &middot; equations <code>{}</code> "
      "&middot; coldgas {} &middot; {}</p>\n",
      E(s.path), r.solve_case, ChoiceWord(s.model.equations),
      E(in.version), E(in.created_utc));
  html += "<div class=\"summary\">\n";
  html += fmt::format("<div class=\"verdict {}\"><b>Sizing:</b> {}</div>\n", r.passes_all() ? "ok" : "bad",
                      r.passes_all() ? fmt::format("passes all {} criteria", r.criteria.size())
                                     : "fails " + E(failing));
  html += fmt::format("<div class=\"verdict {}\"><b>Replay:</b> supports {} of the N<sub>c</sub> = {} corrections</div>\n",
                      replay_ok ? "ok" : "bad", result.corrections_supported, s.mission.corrections);
  html += fmt::format("<div class=\"verdict {}\"><b>Warnings:</b> {}</div>\n", in.warnings.empty() ? "ok" : "warn",
                      in.warnings.empty() ? std::string("none") : fmt::format("{}", in.warnings.size()));
  html += "</div>\n<nav>";
  const char* names[] = {"Given data", "Sizing", "Criteria", "Warnings", "Replay", "Pressure decay",
                         "One correction", "Tank state", "Assumptions", "Monte Carlo", "Optimum"};
  const auto& ids = ReportSectionIds();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    html += fmt::format("<a href=\"#{}\">{}. {}</a> ", ids[i], i + 1, names[i]);
  }
  html += "</nav>\n</header>\n";
  return html;
}

struct MainInput {
  const char* key;
  const char* symbol;
};

constexpr MainInput kMainInputs[] = {
    {"gas.heat_capacity_ratio", "k"},        {"gas.gas_constant_J_per_kgK", "R"},
    {"satellite.inertia_kgm2", "I_s"},       {"satellite.thruster_arm_m", "R_a"},
    {"satellite.temperature_K", "T_i"},      {"satellite.ambient_pressure_Pa", "p_a"},
    {"thrusters.count", "N_b"},              {"thrusters.half_angle_deg", "&theta;"},
    {"feed_line.diameter_m", "D_T"},         {"feed_line.length_m", "L_T"},
    {"feed_line.friction_factor", "f"},      {"tank.density_kg_per_m3", "&rho;_r"},
    {"tank.yield_strength_Pa", "&sigma;_e"}, {"tank.youngs_modulus_Pa", "E"},
    {"tank.safety_factor", "s"},             {"mission.corrections", "N_c"},
    {"mission.correction_angle_deg", "&Delta;&psi;"}, {"mission.duration_days", "T_m"},
    {"mission.cost", "C_m"},                 {"design.thrust_N", "F_e"},
    {"design.stagnation_pressure_Pa", "p_0b"}, {"design.throat_diameter_m", "D_g"},
    {"design.exit_diameter_m", "D_s"},       {"design.residual_fraction", "x_m"},
    {"design.initial_pressure_Pa", "p_i"},   {"design.firing_time_s", "t_1"},
};

std::string GivenSection(const Scenario& s) {
  std::string html = fmt::format("<p>Gas <b>{}</b>; the main inputs below, every numeric key and the scenario "
                                 "text (after <code>--set</code>) further down.</p>\n",
                                 E(s.gas.name));
  html += "<table class=\"inputs\"><tr><th>symbol</th><th>key</th><th>value</th><th>unit</th><th>meaning</th></tr>\n";
  for (const MainInput& in : kMainInputs) {
    const ScenarioKey* key = FindScenarioKey(in.key);
    if (key == nullptr) continue;
    const bool given = KeyValue(s, *key).has_value();
    if (!given && std::string_view(in.key).starts_with("design.")) continue;  // a nozzle variable the sizing computes
    html += fmt::format("<tr><td>{}</td><td><code>{}</code></td><td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>\n",
                        Symbol(in.symbol), E(in.key), KeyValueText(s, in.key), E(key->unit == "1" ? "" : key->unit),
                        E(key->meaning));
  }
  html += "</table>\n";
  html += "<details><summary>Every numeric key of the scenario</summary>\n<table class=\"keys\"><tr><th>key</th>"
          "<th>value</th><th>unit</th><th>meaning</th></tr>\n";
  for (const ScenarioKey& key : ScenarioKeys()) {
    if (key.section() == "blowdown") continue;
    const std::optional<double> v = KeyValue(s, key);
    if (!v) continue;
    // thrusters.axes at the report's one set is left out, as size --json leaves out its sets' mass.
    if (key.key == "thrusters.axes" && *v == 1.0) continue;
    // The conducting wall's cells only with that wall (the lumped wall's reports as they were).
    if (key.key == "tank.wall_cells_per_layer" && s.tank.wall_model != TankWallModel::kConduction) continue;
    html += fmt::format("<tr><td><code>{}</code></td><td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>\n",
                        E(key.key), E(fmt::format("{:.6g}", *v)), E(key.unit == "1" ? "" : key.unit), E(key.meaning));
  }
  html += "</table>\n</details>\n";
  html += fmt::format("<details><summary>The scenario text</summary>\n<pre>{}</pre>\n</details>\n", E(s.text));
  return Section("given", "1. Given data", html);
}

/// One row of the sizing table: a sizing field in a display unit.
struct SizingRow {
  const char* field;  // its name in the size JSON
  const char* symbol;
  const char* meaning;
  double scale;       // display value = SI x scale
  const char* unit;
  int decimals;
};

constexpr SizingRow kSizingRows[] = {
    {"thrust_N", "F_e", "thrust per nozzle", 1.0, "N", 4},
    {"stagnation_pressure_Pa", "p_0b", "regulated (nozzle stagnation) pressure", 1.0 / kPascalPerBar, "bar", 4},
    {"throat_diameter_m", "D_g", "throat diameter", 1e3, "mm", 4},
    {"exit_diameter_m", "D_s", "exit diameter", 1e3, "mm", 3},
    {"exit_mach", "M_s", "exit Mach number", 1.0, "", 4},
    {"divergent_length_m", "L", "divergent length", 1e3, "mm", 3},
    {"thrust_coefficient_factor", "&lambda;", "divergence factor of the conical nozzle", 1.0, "", 5},
    {"mass_flow_kg_per_s", "&#7745;", "mass flow per nozzle", 1e3, "g/s", 4},
    {"firing_time_s", "t_1", "firing time of each jet", 1.0, "s", 4},
    {"coast_time_s", "t_d", "coast between the jets", 1.0, "s", 4},
    {"correction_time_s", "t_f", "one correction, 2 t_1 + t_d (eq. 2.12)", 1.0, "s", 4},
    {"residual_fraction", "x_m", "residual gas fraction", 100.0, "%", 3},
    {"gas_per_correction_kg", "m_s", "gas per correction", 1e3, "g", 4},
    {"initial_gas_mass_kg", "m_i", "initial gas load", 1.0, "kg", 4},
    {"residual_gas_mass_kg", "m_f", "residual gas", 1.0, "kg", 4},
    {"initial_pressure_Pa", "p_i", "initial (storage) pressure", 1.0 / kPascalPerBar, "bar", 3},
    {"final_pressure_Pa", "p_f", "end-of-life pressure (regulator dropout)", 1.0 / kPascalPerBar, "bar", 4},
    {"final_temperature_K", "T_f", "gas temperature at the last jet", 1.0, "K", 2},
    {"tank_volume_m3", "V", "tank volume", 1e3, "L", 3},
    {"tank_diameter_m", "D_r", "tank diameter", 1e3, "mm", 2},
    {"tank_wall_thickness_m", "e_p", "tank wall", 1e3, "mm", 3},
    {"tank_mass_kg", "m_r", "tank shell mass", 1.0, "kg", 3},
    {"total_mass_kg", "m_T", "gas and tank", 1.0, "kg", 3},
    {"total_cost", "C_T", "total cost (eq. 4.56)", 1.0, "", 2},
};

std::string SizingNote(const SizingResult& r, std::string_view field) {
  const auto given = [&](const char* key) { return std::find(r.given.begin(), r.given.end(), key) != r.given.end(); };
  if (field == "thrust_N" || field == "stagnation_pressure_Pa" || field == "throat_diameter_m" ||
      field == "exit_diameter_m") {
    return given(std::string(field).c_str()) ? "given" : "computed";
  }
  if (field == "exit_mach" && r.exit_mach_optimised) return "optimal (eq. 4.1)";
  if (field == "firing_time_s" && r.firing_time_optimised) return "optimal (eq. 4.46)";
  if (field == "firing_time_s" && r.firing_time_least_cost) return "least C_T over t_1 (\"least_cost\")";
  if (field == "residual_fraction") {
    if (r.residual_fraction_optimised) return "optimal (eq. 4.17)";
    if (r.residual_fraction_from_initial_pressure) return "from the given p_i (eq. 4.18)";
    return "given";
  }
  return "";
}

struct StationColumn {
  const char* letter;
  const char* place;
  Station SizingResult::*member;
};
struct StationRow {
  const char* symbol;
  const char* unit;
  double Station::*member;
  double scale;
  int decimals;
};
// The station table of the text report (io/sizing_report.cpp), in the same units.
constexpr StationColumn kStationColumns[] = {
    {"R", "tank", &SizingResult::tank},         {"SR", "tank outlet", &SizingResult::tank_outlet},
    {"E", "nozzle inlet", &SizingResult::nozzle_inlet}, {"G", "throat", &SizingResult::throat},
    {"S", "exit", &SizingResult::exit},
};
constexpr StationRow kStationRows[] = {
    {"M", "", &Station::mach, 1.0, 4},
    {"v", "m/s", &Station::velocity_m_per_s, 1.0, 1},
    {"c", "m/s", &Station::sound_speed_m_per_s, 1.0, 1},
    {"D", "mm", &Station::diameter_m, 1e3, 2},
    {"p", "bar", &Station::pressure_Pa, 1.0 / kPascalPerBar, 4},
    {"T", "K", &Station::temperature_K, 1.0, 2},
    {"&rho;", "kg/m&sup3;", &Station::density_kg_per_m3, 1.0, 4},
    {"p_0", "bar", &Station::stagnation_pressure_Pa, 1.0 / kPascalPerBar, 4},
    {"T_0", "K", &Station::stagnation_temperature_K, 1.0, 1},
    {"&rho;_0", "kg/m&sup3;", &Station::stagnation_density_kg_per_m3, 1.0, 4},
};

/// The valve's and the leak's rows of the sizing table, where the scenario gives them (issue 22).
std::string ValveAndLeakRows(const Scenario& s, const SizingResult& r) {
  std::string html;
  const auto row = [&html](const char* symbol, const char* meaning, const char* field, const std::string& value,
                           const char* unit, const std::string& note) {
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"num\" data-field=\"{}\">{}</td><td>{}</td><td class=\"note\">{}</td></tr>\n",
        Symbol(symbol), meaning, field, value, unit, E(note));
  };
  if (ValveGiven(s)) {
    row("t_e", "effective open time of a jet of t_1", "effective_firing_time_s", Fixed(r.effective_firing_time_s, 4), "s",
        fmt::format("valve opens in {:.4g} ms, closes in {:.4g} ms", s.thrusters.valve_opening_time_s * 1e3,
                    s.thrusters.valve_closing_time_s * 1e3));
    row("I_min", "minimum impulse bit (one nozzle)", "minimum_impulse_bit_Ns", fmt::format("{:.4g}", r.minimum_impulse_bit_Ns),
        "N s", fmt::format("a command of {:.4g} ms", s.thrusters.min_on_time_s * 1e3));
  }
  if (s.tank.leak_rate_scc_per_s > 0.0) {
    row("m_leak", "gas the leak takes by the last jet", "leaked_gas_kg", Fixed(r.leaked_gas_kg, 4), "kg",
        fmt::format("{:.4g} scc/s, carried in m_i", s.tank.leak_rate_scc_per_s));
  }
  return html;
}

std::string SizingSection(const Scenario& s, const SizingResult& r) {
  std::string html = "<div class=\"columns\">\n<table class=\"sizing\"><tr><th>symbol</th><th>quantity</th>"
                     "<th>value</th><th>unit</th><th></th></tr>\n";
  for (const SizingRow& row : kSizingRows) {
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"num\" data-field=\"{}\">{}</td><td>{}</td><td class=\"note\">{}</td></tr>\n",
        Symbol(row.symbol), row.meaning, row.field, Fixed(FieldOf(r, row.field) * row.scale, row.decimals), row.unit,
        E(SizingNote(r, row.field)));
  }
  html += ValveAndLeakRows(s, r);
  html += "</table>\n<div>\n<h3>Stations at end of life</h3>\n<p class=\"small\">R tank, SR tank outlet, E nozzle "
          "inlet, G throat, S exit: one nozzle's flow through its own line of D_T (the report's model).</p>\n";
  html += "<table class=\"stations\"><tr><th></th>";
  for (const StationColumn& c : kStationColumns) html += fmt::format("<th title=\"{}\">{}</th>", c.place, c.letter);
  html += "</tr>\n";
  for (const StationRow& q : kStationRows) {
    html += fmt::format("<tr><th>{}{}</th>", Symbol(q.symbol), *q.unit ? fmt::format(" [{}]", q.unit) : "");
    for (const StationColumn& c : kStationColumns) {
      html += Cell(Fixed((r.*c.member).*q.member * q.scale, q.decimals), "num");
    }
    html += "</tr>\n";
  }
  html += "</table>\n</div>\n</div>\n";
  return Section("sizing", "2. Sizing", html);
}

std::string CriteriaSection(const Scenario& s, const SizingResult& r) {
  const bool failing = !r.passes_all();
  std::string html = fmt::format("<table class=\"criteria\"><tr><th>criterion</th><th>value</th><th>limit</th>"
                                 "<th>verdict</th><th>margin</th>{}</tr>\n",
                                 failing ? "<th>what drives it</th>" : "");
  for (const Criterion& c : r.criteria) {
    // In the units the report states its limits in, as the text report does.
    const CriterionDisplay display = DisplayOf(c);
    const double scale = display.scale;
    const char* unit = display.unit;
    const std::string limit =
        c.upper_limit != 0.0 ? fmt::format("[{:.4g}, {:.4g}] {}", c.lower_limit * scale, c.upper_limit * scale, unit)
                             : fmt::format("{} {:.4g} {}", display.bound[0] == '>' ? "&ge;" : "&le;", c.limit * scale, unit);
    const std::string driver = c.pass ? "" : CriterionDriver(s, r, c);
    html += fmt::format("<tr class=\"{}\"><td><code>{}</code></td><td class=\"num\">{} {}</td><td class=\"num\">{}</td>"
                        "<td>{}</td><td class=\"num\">{:+.1f} %</td>{}</tr>\n",
                        c.pass ? "ok" : "bad", E(c.name), Fixed(c.value * scale, 4), unit, limit, Verdict(c.pass),
                        c.margin * 100.0,
                        failing ? fmt::format("<td class=\"driver\">{}</td>", E(driver)) : std::string());
  }
  html += "</table>\n";
  html += fmt::format("<p>{}</p>\n", r.passes_all() ? fmt::format("All {} criteria pass.", r.criteria.size())
                                                    : std::string("The design fails at least one criterion: the last "
                                                                  "column says which inputs drive it and what would "
                                                                  "move it."));
  return Section("criteria", "3. Design criteria", html);
}

std::string WarningsSection(const std::vector<std::string>& warnings) {
  std::string html;
  if (warnings.empty()) {
    html = "<p>None: no likely unit slip, and no physics warning on the numbers.</p>\n";
  } else {
    html = "<ul class=\"warnings\">\n";
    for (const std::string& w : warnings) html += fmt::format("<li>{}</li>\n", E(w));
    html += "</ul>\n";
  }
  return Section("warnings", "4. Warnings", html);
}

std::string Day(std::optional<double> time_s) {
  return time_s ? fmt::format("t = {:.6g} s (day {:.3f})", *time_s, *time_s / 86400.0) : std::string("none");
}

std::string ReplaySection(const Scenario& s, const SizingResult& r, const ReportReplay& replay) {
  const sim::MissionResult& m = replay.result;
  const int designed = s.mission.corrections;
  const bool ok = m.corrections_supported >= designed;
  const bool counted = s.simulation.continue_until_depleted || m.corrections_supported < m.corrections_simulated;
  std::string html = fmt::format(
      "<div class=\"verdict {}\"><b>The design supports {}{} corrections</b> (designed for N<sub>c</sub> = {}): {}.</div>\n",
      ok ? "ok" : "bad", counted ? "" : "at least ", m.corrections_supported, designed, E(m.termination_message));
  const TankClosedForm closed = TankAfterCorrections(m.end_of_life_correction, r.initial_gas_mass_kg,
                                                     r.gas_per_correction_kg, r.initial_pressure_Pa,
                                                     s.satellite.temperature_K, s.gas.heat_capacity_ratio);
  html += "<table class=\"replay\">\n";
  const auto row = [&html](const std::string& name, const std::string& value) {
    html += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", name, value);
  };
  row("corrections replayed", fmt::format("{}", m.corrections_simulated));
  row("corrections supported", fmt::format("{} (regulator holding p_0b through both jets)", m.corrections_supported));
  row("regulator dropout", Day(m.regulator_dropout_time_s));
  row("tank exhausted", m.tank_exhausted_time_s ? Day(m.tank_exhausted_time_s) : std::string("never"));
  row("correction error", fmt::format("max {:.3e} deg (supported corrections: {:.3e} deg)", m.max_correction_error_deg,
                                      m.max_supported_correction_error_deg));
  if (s.tank.leak_rate_scc_per_s > 0.0) {
    row("leak", fmt::format("{:.6g} kg by the end of life (the sizing budgets {:.6g} kg)", m.leaked_gas_kg, r.leaked_gas_kg));
  }
  row("physics", fmt::format("mass flow <code>{}</code>, gas model <code>{}</code>, regulator <code>{}</code>, one "
                             "correction every {:.1f} s",
                             ChoiceWord(s.simulation.mass_flow),
                             ChoiceWord(s.gas.model),
                             ChoiceWord(s.feed_line.regulator),
                             m.correction_interval_s));
  row("integrator", fmt::format("{} steps, {} events, {:.3f} s wall time", m.counters.steps, m.events, replay.wall_time_s));
  html += "</table>\n";
  html += fmt::format("<h3>End of life (end of the last jet of correction {}): closed form (eq. 2.37-2.39) against the "
                      "replay</h3>\n",
                      m.end_of_life_correction);
  html += "<table class=\"replay\"><tr><th></th><th>closed form</th><th>replay</th><th>relative difference</th></tr>\n";
  const auto compare = [&html](const char* name, double closed_value, double replayed, double scale, int decimals) {
    html += fmt::format("<tr><th>{}</th>{}{}{}</tr>\n", name, Cell(Fixed(closed_value * scale, decimals), "num"),
                        Cell(Fixed(replayed * scale, decimals), "num"),
                        Cell(E(fmt::format("{:+.3e}", (replayed - closed_value) / closed_value)), "num"));
  };
  compare("tank pressure [bar]", closed.end_pressure_Pa, m.end_of_life.pressure_Pa, 1.0 / kPascalPerBar, 4);
  compare("tank temperature [K]", closed.end_temperature_K, m.end_of_life.temperature_K, 1.0, 3);
  compare("gas left [kg]", closed.end_gas_mass_kg, m.end_of_life.gas_mass_kg, 1.0, 5);
  html += "</table>\n";
  return Section("replay", "5. Replay of the mission", html);
}

std::string PressureSection(const Scenario& s, const SizingResult& r, const ReportReplay& replay) {
  const auto& rows = replay.corrections;
  const ClosedFormStart closed_form = ClosedFormStartOf(s, r);
  LinePlot plot;
  plot.title = "Tank pressure at the end of each correction";
  plot.x_label = "correction";
  plot.y_label = "tank pressure [bar]";
  plot.width_px = 620;
  plot.height_px = 380;
  plot.y_from_zero = true;
  plot.series.push_back(Thinned(
      rows.size(), [&](std::size_t i) { return std::pair{double(rows[i].index), rows[i].end.pressure_Pa / kPascalPerBar}; },
      Line("replay", kReplayColor, false, 2.2)));
  plot.series.push_back(Thinned(
      rows.size(),
      [&](std::size_t i) {
        const sim::ClosedFormRecord c = closed_form.Row(rows[i].index);
        return std::pair{double(rows[i].index), c.defined ? c.tank.end_pressure_Pa / kPascalPerBar : std::nan("")};
      },
      Line("closed form (eq. 2.37)", kClosedFormColor, true, 1.8)));
  if (!rows.empty()) {
    PlotSeries p_f = Line("p_f, the regulator's dropout pressure", kLimitColor, true, 1.0);
    p_f.x = {double(rows.front().index), double(rows.back().index)};
    p_f.y = {r.final_pressure_Pa / kPascalPerBar, r.final_pressure_Pa / kPascalPerBar};
    plot.series.push_back(p_f);
    if (rows.back().index != s.mission.corrections) {
      PlotSeries n_c = Line("N_c", "#2e7d32", true, 1.0);
      n_c.x = {double(s.mission.corrections), double(s.mission.corrections)};
      n_c.y = {0.0, r.initial_pressure_Pa / kPascalPerBar};
      plot.series.push_back(n_c);
    }
  }
  // The replay minus the closed form, in bar: what the eye cannot see on the first plot.
  LinePlot difference;
  difference.title = "Replay minus closed form";
  difference.x_label = "correction";
  difference.y_label = "difference [bar]";
  difference.width_px = 370;
  difference.height_px = 380;
  difference.series.push_back(Thinned(
      rows.size(),
      [&](std::size_t i) {
        const sim::ClosedFormRecord c = closed_form.Row(rows[i].index);
        return std::pair{double(rows[i].index),
                         c.defined ? (rows[i].end.pressure_Pa - c.tank.end_pressure_Pa) / kPascalPerBar : std::nan("")};
      },
      Line("", kReplayColor, false, 1.6)));
  std::string html = "<div class=\"plots\">\n" + SvgLinePlot(plot) + SvgLinePlot(difference) + "</div>\n";
  html += fmt::format("<p class=\"caption\">The replay's tank pressure after the second jet of each correction against "
                      "the closed form the sizing assumes (eq. 2.37), and their difference; {} corrections replayed, "
                      "one every {:.3f} days.</p>\n",
                      rows.size(), replay.result.correction_interval_s / 86400.0);
  return Section("pressure-decay", "6. Pressure decay over the mission", html);
}

std::string CorrectionSection(const Scenario& s, const ReportReplay& replay) {
  const std::vector<sim::Sample>& all = replay.last_correction;
  // The jets and the coast, and the first sample of the rest (the thrust back at 0).
  std::vector<const sim::Sample*> samples;
  bool fired = false;
  for (const sim::Sample& sample : all) {
    if (sample.phase != sim::Phase::kRest) fired = true;
    if (fired) samples.push_back(&sample);
    if (fired && sample.phase == sim::Phase::kRest) break;
  }
  const int n = all.empty() ? 0 : all.front().correction;
  bool supported = true;
  double start_s = samples.empty() ? 0.0 : samples.front()->time_s;
  for (const sim::CorrectionRecord& row : replay.corrections) {
    if (row.index == n) {
      supported = row.supported;
      start_s = row.start_time_s;
    }
  }
  const auto series = [&](const char* label, const char* color, double (*value)(const sim::Sample&)) {
    PlotSeries p = Line(label, color, false, 2.0);
    for (const sim::Sample* sample : samples) {
      p.x.push_back(sample->time_s - start_s);
      p.y.push_back(value(*sample));
    }
    return p;
  };
  const std::string which = fmt::format("correction {}{}", n, supported ? "" : " (FAILED: the regulator did not hold)");
  LinePlot thrust{.title = "Thrust per nozzle", .x_label = "time from the start of the correction [s]",
                  .y_label = "thrust [N]", .series = {}, .notes = {}, .width_px = 330, .height_px = 300, .y_from_zero = true};
  {
    // The valves switch: a step at each phase change (a sample's thrust holds until the next).
    const PlotSeries points = series("", kReplayColor, [](const sim::Sample& x) { return x.thrust_N; });
    PlotSeries steps = Line("", kReplayColor, false, 2.0);
    if (!points.x.empty()) {  // the first jet's start: the valves open
      steps.x.push_back(points.x.front());
      steps.y.push_back(0.0);
    }
    for (std::size_t i = 0; i < points.x.size(); ++i) {
      if (i > 0 && points.y[i] != points.y[i - 1]) {
        steps.x.push_back(points.x[i]);
        steps.y.push_back(points.y[i - 1]);
      }
      steps.x.push_back(points.x[i]);
      steps.y.push_back(points.y[i]);
    }
    if (!steps.y.empty() && steps.y.back() != 0.0) {  // the second jet's end: the valves shut
      steps.x.push_back(steps.x.back());
      steps.y.push_back(0.0);
    }
    thrust.series.push_back(steps);
  }
  LinePlot angle{.title = "Angle", .x_label = "time [s]", .y_label = "angle [deg]", .series = {}, .notes = {},
                 .width_px = 330, .height_px = 300, .y_from_zero = true};
  angle.series.push_back(series("replay", kReplayColor, [](const sim::Sample& x) { return x.attitude_angle_rad * kDegPerRad; }));
  if (!samples.empty()) {
    PlotSeries target = Line("target", kClosedFormColor, true, 1.2);
    target.x = {samples.front()->time_s - start_s, samples.back()->time_s - start_s};
    target.y = {s.mission.correction_angle_rad * kDegPerRad, s.mission.correction_angle_rad * kDegPerRad};
    angle.series.push_back(target);
  }
  LinePlot rate{.title = "Rate", .x_label = "time [s]", .y_label = "rate [deg/s]", .series = {}, .notes = {},
                .width_px = 330, .height_px = 300, .y_from_zero = true};
  rate.series.push_back(series("", kReplayColor, [](const sim::Sample& x) { return x.attitude_rate_rad_per_s * kDegPerRad; }));
  std::string html = fmt::format("<h3>Correction {}{}</h3>\n", n,
                                 supported ? "" : ": <span class=\"fail\">FAILED</span>, the regulator did not hold "
                                                  "p_0b through both jets");
  html += "<div class=\"plots\">\n" + SvgLinePlot(thrust) + SvgLinePlot(angle) + SvgLinePlot(rate) + "</div>\n";
  html += fmt::format("<p class=\"caption\">The last correction replayed ({}): the first jet, the coast, the opposite "
                      "jet; every integrator step.</p>\n",
                      E(which));
  return Section("correction", "7. One correction", html);
}

std::string TankStateSection(const Scenario& s, const ReportReplay& replay) {
  const double R = s.gas.gas_constant_J_per_kgK, k = s.gas.heat_capacity_ratio;
  const double c_p = k * R / (k - 1.0), c_v = R / (k - 1.0);
  const double p_i = replay.result.initial.pressure_Pa, T_i = replay.result.initial.temperature_K;
  // s - s_i of the perfect gas of k and R, as tools/plot_tank_state.py draws it.
  const auto entropy = [&](double p, double T) { return c_p * std::log(T / T_i) - R * std::log(p / p_i); };
  LinePlot ts{.title = "Tank gas on T-s axes", .x_label = "s - s_i [J/(kg K)]", .y_label = "tank temperature [K]",
              .series = {}, .notes = {}, .width_px = 500, .height_px = 420, .y_from_zero = false};
  LinePlot pv{.title = "Tank gas on p-v axes", .x_label = "specific volume v [m\u00b3/kg]",
              .y_label = "tank pressure [bar]", .series = {}, .notes = {}, .width_px = 500, .height_px = 420,
              .y_from_zero = true};
  // Every few corrections in grey: jets 1 -> 4 (isentropic), the isochoric re-warming 4 -> 1'.
  const auto& rows = replay.corrections;
  const std::size_t stride = std::max<std::size_t>(1, rows.size() / kGreyCorrections);
  PlotSeries grey_ts = Line("every " + (stride == 1 ? std::string("correction") : fmt::format("{}th correction", stride)),
                            kGreyColor, false, 1.0);
  PlotSeries grey_pv = grey_ts;
  for (std::size_t i = 0; i < rows.size(); i += stride) {
    const sim::CorrectionRecord& row = rows[i];
    const double T4 = row.end.temperature_K;
    grey_ts.x.insert(grey_ts.x.end(), {entropy(row.start.pressure_Pa, row.start.temperature_K), entropy(row.end.pressure_Pa, T4)});
    grey_ts.y.insert(grey_ts.y.end(), {row.start.temperature_K, T4});
    if (i + 1 < rows.size()) {
      const double T1 = rows[i + 1].start.temperature_K;
      for (int j = 1; j <= 8; ++j) {
        const double T = T4 + (T1 - T4) * j / 8.0;
        grey_ts.x.push_back(entropy(row.end.pressure_Pa, T4) + c_v * std::log(T / T4));
        grey_ts.y.push_back(T);
      }
    }
    grey_ts.x.push_back(std::nan(""));
    grey_ts.y.push_back(std::nan(""));
  }
  // On p-v the whole path, correction after correction (jet 1 -> 4, re-warming to 1').
  const std::size_t pv_stride = std::max<std::size_t>(1, rows.size() / (kMaxPlotPoints / 2));
  for (std::size_t i = 0; i < rows.size(); i += pv_stride) {
    const sim::CorrectionRecord& row = rows[i];
    grey_pv.x.insert(grey_pv.x.end(), {R * row.start.temperature_K / row.start.pressure_Pa,
                                       R * row.end.temperature_K / row.end.pressure_Pa});
    grey_pv.y.insert(grey_pv.y.end(), {row.start.pressure_Pa / kPascalPerBar, row.end.pressure_Pa / kPascalPerBar});
  }
  grey_pv.label = "every correction, start and end";
  grey_pv.width_px = 1.4;
  ts.series.push_back(grey_ts);
  pv.series.push_back(grey_pv);
  const auto highlight = [&](const std::vector<sim::Sample>& samples, const char* color, const char* label,
                             bool numbered) {
    if (samples.empty()) return;
    PlotSeries a = Line(fmt::format("{} (correction {})", label, samples.front().correction), color, false, 2.4);
    PlotSeries b = a;
    for (const sim::Sample& x : samples) {
      a.x.push_back(entropy(x.tank.pressure_Pa, x.tank.temperature_K));
      a.y.push_back(x.tank.temperature_K);
      b.x.push_back(R * x.tank.temperature_K / x.tank.pressure_Pa);
      b.y.push_back(x.tank.pressure_Pa / kPascalPerBar);
    }
    ts.series.push_back(a);
    pv.series.push_back(b);
    // The states of fig. 2.5: 1 start of the first jet, 2 its end, 3 the end of the coast, 4 the end of the second jet.
    const sim::Sample* state[4] = {nullptr, nullptr, nullptr, nullptr};
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const sim::Phase phase = samples[i].phase;
      if (phase == sim::Phase::kFirstJet && state[0] == nullptr) state[0] = &samples[i];
      if (phase == sim::Phase::kFirstJet) state[1] = &samples[i];
      if (phase == sim::Phase::kSecondJet && state[2] == nullptr) state[2] = &samples[i];
      if (phase == sim::Phase::kSecondJet) state[3] = &samples[i];
    }
    for (int j = 0; numbered && j < 4; ++j) {
      if (state[j] == nullptr || j == 2) continue;  // 3 = 2: the coast is frozen
      const sim::Sample& x = *state[j];
      const std::string text = j == 1 ? "2, 3" : std::to_string(j + 1);
      ts.notes.push_back({entropy(x.tank.pressure_Pa, x.tank.temperature_K), x.tank.temperature_K, text, color});
    }
  };
  const bool distinct_last = !replay.last_correction.empty() &&
                             (replay.first_correction.empty() ||
                              replay.last_correction.front().correction != replay.first_correction.front().correction);
  highlight(replay.first_correction, kFirstColor, "first", !distinct_last);
  if (distinct_last) highlight(replay.last_correction, kLastColor, "last", true);
  std::string html = "<div class=\"plots\">\n" + SvgLinePlot(ts) + SvgLinePlot(pv) + "</div>\n";
  html += "<p class=\"caption\">The report's fig. 2.5: the jets expand the gas left in the tank isentropically (s "
          "constant: 1 &rarr; 2 and 3 &rarr; 4), the coast freezes it (2 = 3), and between corrections it re-warms at "
          "constant volume towards the satellite's temperature (4 &rarr; 1'), so each correction moves the path to "
          "higher entropy. s and v are the perfect gas's of k and R, s relative to the tank at t = 0";
  html += s.gas.model == GasModel::kReference ? " (the replay's p and T are the real gas's)." : ".";
  html += "</p>\n";
  return Section("tank-state", "8. Tank state", html);
}

std::string AssessmentSection(const ReportOutcome& in) {
  std::string html;
  const auto& study = in.assessment;
  if (!study.result) {
    html = fmt::format("<p class=\"absent\">{}</p>\n", WithCode(study.note));
    return Section("assessment", "9. What each of the report's assumptions costs", html);
  }
  const studies::Assessment& a = *study.result;
  html += fmt::format("<p>The sized design (N<sub>c</sub> = {}, m<sub>i</sub> = {:.5f} kg, p<sub>i</sub> = {:.4f} bar, "
                      "p<sub>f</sub> = {:.4f} bar) replayed under each departure from the report's physics, alone and "
                      "together (as <code>coldgas assess</code>; {:.2f} s).</p>\n",
                      a.corrections_designed, a.sized_initial_gas_mass_kg, a.sized_initial_pressure_Pa / kPascalPerBar,
                      a.final_pressure_Pa / kPascalPerBar, in.assessment_wall_time_s);
  html += "<table class=\"assess\"><tr><th>physics</th><th>corrections supported</th><th>gas left at N<sub>c</sub> "
          "[kg]</th><th>p there [bar]</th><th>m<sub>i</sub> for exactly N<sub>c</sub> [kg]</th><th>/ sized</th></tr>\n";
  for (const studies::AssessRow& row : a.rows) {
    if (!row.applies) {
      html += fmt::format("<tr><td title=\"{}\">{}</td><td colspan=\"5\">not applicable: {}</td></tr>\n", E(row.keys),
                          E(row.physics), E(row.not_applicable));
      continue;
    }
    html += fmt::format("<tr><td title=\"{}\">{}</td>{}{}{}{}{}</tr>\n", E(row.keys), E(row.physics),
                        Cell(fmt::format("{}{}", row.supported_at_cap ? "&ge;" : "", row.corrections_supported), "num"),
                        Cell(Fixed(row.gas_left_kg, 6), "num"), Cell(Fixed(row.tank_pressure_Pa / kPascalPerBar, 4), "num"),
                        Cell(Fixed(row.required_initial_gas_mass_kg, 6), "num"), Cell(Fixed(row.required_over_sized, 6), "num"));
  }
  html += "</table>\n";
  if (!study.note.empty()) html += fmt::format("<p class=\"small\">{}</p>\n", WithCode(study.note));
  return Section("assessment", "9. What each of the report's assumptions costs", html);
}

std::string MonteCarloSection(const Scenario& s, const ReportStudy<ReportMonteCarlo>& study) {
  std::string html;
  if (!study.result) {
    html = fmt::format("<p class=\"absent\">{}</p>\n", WithCode(study.note));
    return Section("montecarlo", "10. Monte Carlo of the as-built system", html);
  }
  const ReportMonteCarlo& mc = *study.result;
  const studies::MonteCarloSummary& summary = mc.summary;
  const studies::Proportion& p = summary.probability_supported;
  html += fmt::format("<div class=\"verdict {}\"><b>Probability that the as-built system supports {} corrections: "
                      "{:.4f}</b> ({} of {} runs; 95 % Wilson interval [{:.4f}, {:.4f}]).</div>\n",
                      p.low >= 0.95 ? "ok" : "warn", summary.required_corrections, p.estimate, summary.supported_runs,
                      mc.runs, p.low, p.high);
  html += "<table class=\"mc\"><tr><th>dispersed key</th><th>distribution</th></tr>\n";
  for (const DispersionSpec& spec : s.dispersions) {
    const std::string how =
        spec.distribution == Distribution::kNormal
            ? fmt::format("normal, mean {:.6g}, &sigma; {:.6g}", studies::DispersionMean(s, spec), spec.sigma)
        : spec.distribution == Distribution::kUniform
            ? fmt::format("uniform {:.6g} to {:.6g}", spec.low, spec.high)
            : fmt::format("log-normal, median {:.6g}, &sigma;<sub>ln</sub> {:.6g}", spec.median, spec.sigma_ln);
    html += fmt::format("<tr><td><code>{}</code></td><td>{}</td></tr>\n", E(spec.key), how);
  }
  html += "</table>\n<table class=\"mc\"><tr><th>outcome</th><th>nominal</th><th>mean</th><th>std</th><th>p01</th>"
          "<th>p05</th><th>p50</th><th>p95</th></tr>\n";
  const std::vector<double> nominal = studies::OutcomeValues(mc.nominal);
  for (std::size_t i = 0; i < summary.outputs.size(); ++i) {
    const studies::OutputSummary& o = summary.outputs[i];
    const auto g = [](double x) { return std::isfinite(x) ? fmt::format("{:.6g}", x) : std::string("&#8212;"); };
    html += fmt::format("<tr><td><code>{}</code></td>{}{}{}{}{}{}{}</tr>\n", E(o.name),
                        Cell(g(i < nominal.size() ? nominal[i] : std::nan("")), "num"), Cell(g(o.mean), "num"), Cell(g(o.std), "num"),
                        Cell(g(o.p01), "num"), Cell(g(o.p05), "num"), Cell(g(o.p50), "num"), Cell(g(o.p95), "num"));
  }
  html += "</table>\n";
  html += s.simulation.continue_until_depleted
              ? fmt::format("<p class=\"small\"><code>corrections_supported</code>: each run replayed until it fails "
                            "(<code>simulation.continue_until_depleted = true</code>), so the corrections beyond N_c = {} "
                            "are its margin.", summary.required_corrections)
              : fmt::format("<p class=\"small\"><code>corrections_supported</code> is capped at the {} corrections "
                            "scheduled: a run that would support more counts {}, so its spread says nothing of the "
                            "margin beyond N_c (<code>--set simulation.continue_until_depleted=true</code> replays each "
                            "run until it fails).", sim::ScheduledCorrections(s, s.simulation),
                            sim::ScheduledCorrections(s, s.simulation));
  html += " <code>max_correction_error_deg</code> is over every correction replayed, the failing ones included "
          "(the Monte Carlo file's <code>/runs/</code> also has <code>max_supported_correction_error_deg</code>, over "
          "the supported ones).</p>\n";
  html += fmt::format("<p class=\"small\">{} runs, seed {}, {:.2f} s. {}</p>\n", mc.runs, mc.seed, mc.wall_time_s,
                      WithCode(study.note));
  return Section("montecarlo", "10. Monte Carlo of the as-built system", html);
}

std::string OptimumSection(const ReportStudy<ReportOptimum>& study) {
  std::string html;
  if (!study.result) {
    html = fmt::format("<p class=\"absent\">{}</p>\n", WithCode(study.note));
    return Section("optimum", "11. The optimum of the design box", html);
  }
  const ReportOptimum& o = *study.result;
  html += fmt::format("<p>The design of least <code>{}</code> that passes every criterion, over {} ",
                      E(o.objective_name),
                      o.default_box ? "<code>coldgas optimize</code>'s default box (the nozzle variables the scenario "
                                      "gives, over their default ranges; <code>coldgas report --free KEY=LO:HI</code> "
                                      "gives another)"
                                    : "the box of <code>--free</code>");
  for (std::size_t i = 0; i < o.box.size(); ++i) html += (i ? ", " : "") + E(o.box[i]);
  html += fmt::format(" (as <code>coldgas optimize</code>; {:.2f} s):</p>\n", o.wall_time_s);
  if (!o.outside_box.empty()) {
    std::string outside;
    for (const std::string& value : o.outside_box) outside += (outside.empty() ? "" : ", ") + E(value);
    html += fmt::format("<div class=\"verdict warn\">The scenario's own design lies outside this box ({}): the optimum is that "
                        "of the box, not of a region around this design; <code>--free</code> gives one.</div>\n",
                        outside);
  }
  html += "<table class=\"optimum\"><tr><th>key</th><th>at the optimum</th></tr>\n";
  for (const auto& [key, value] : o.free_values) {
    html += fmt::format("<tr><td><code>{}</code></td>{}</tr>\n", E(key), Cell(E(fmt::format("{:.6g}", value)), "num"));
  }
  html += fmt::format("<tr><th>{}</th>{}</tr>\n", E(o.objective_name), Cell(E(fmt::format("{:.6g}", o.objective)), "num"));
  if (o.scenario_objective) {
    html += fmt::format("<tr><th>the scenario's design</th>{}</tr>\n",
                        Cell(E(fmt::format("{:.6g} ({:+.2f} %)", *o.scenario_objective,
                                           (o.objective / *o.scenario_objective - 1.0) * 100.0)),
                             "num"));
  }
  html += "</table>\n";
  if (o.active.empty()) {
    html += "<p>No criterion holds the optimum: it lies on the box's bounds.</p>\n";
  } else {
    html += "<table class=\"optimum\"><tr><th>criterion holding it</th><th>limit</th><th>d objective / d limit</th></tr>\n";
    for (const ReportShadowPrice& p : o.prices) {
      html += fmt::format("<tr><td><code>{}</code></td><td><code>{}</code></td>{}</tr>\n", E(p.criterion),
                          E(p.limit_key), Cell(E(fmt::format("{:+.4g} per {}", p.d_objective_d_limit, p.limit_unit)), "num"));
    }
    html += "</table>\n";
  }
  if (!study.note.empty()) html += fmt::format("<p class=\"small\">{}</p>\n", WithCode(study.note));
  return Section("optimum", "11. The optimum of the design box", html);
}

constexpr const char* kStyle = R"(
body { margin: 0; background: #eceef1; color: #1d232b; font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; font-size: 13.5px; line-height: 1.45; }
main { max-width: 1080px; margin: 0 auto; background: #ffffff; padding: 22px 40px 30px 40px; box-shadow: 0 0 6px #c5c9cf; }
h1 { font-size: 22px; margin: 4px 0 2px 0; color: #13315c; }
h2 { font-size: 17px; color: #13315c; border-bottom: 2px solid #13315c; padding-bottom: 3px; margin: 30px 0 10px 0; }
h3 { font-size: 14px; margin: 14px 0 6px 0; color: #2b3a4d; }
header { border-bottom: 3px double #13315c; padding-bottom: 8px; }
p.title { font-size: 15px; margin: 2px 0; }
p.meta, p.small, p.caption { color: #56606c; font-size: 12px; }
p.caption { margin-top: 4px; }
p.absent { color: #56606c; font-style: italic; }
nav { font-size: 12px; margin-top: 8px; }
nav a { color: #2a5db0; text-decoration: none; margin-right: 10px; white-space: nowrap; }
.summary { display: flex; gap: 10px; margin: 10px 0 4px 0; flex-wrap: wrap; }
.verdict { padding: 7px 12px; background: #f5f7fa; border-left: 5px solid #8a939e; margin: 6px 0; }
.verdict.ok { border-left-color: #2e7d32; }
.verdict.bad { border-left-color: #c62828; background: #fcf3f3; }
.verdict.warn { border-left-color: #d9a300; background: #fdf9ec; }
table { border-collapse: collapse; margin: 6px 0 10px 0; font-size: 12.5px; }
th, td { border: 1px solid #cfd5dc; padding: 3px 8px; vertical-align: top; }
th { background: #edf1f6; text-align: left; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.note { color: #56606c; font-size: 11px; max-width: 150px; }
td.driver { font-size: 11.5px; max-width: 430px; }
tr.bad td { background: #fdf1f1; }
.pass { color: #1b6b2c; font-weight: bold; }
.fail { color: #b3261e; font-weight: bold; }
code { font-family: "DejaVu Sans Mono", monospace; font-size: 11.5px; }
pre { background: #f5f7fa; border: 1px solid #d8dde3; padding: 8px; font-size: 11px; max-height: 420px; overflow: auto; }
details { margin: 6px 0; }
summary { cursor: pointer; color: #2a5db0; }
.columns { display: flex; gap: 18px; align-items: flex-start; flex-wrap: wrap; }
.plots { display: flex; gap: 8px; flex-wrap: wrap; }
svg.plot { border: 1px solid #dde1e6; }
ul.warnings li { margin-bottom: 4px; }
footer { margin-top: 30px; border-top: 1px solid #cfd5dc; padding-top: 6px; color: #56606c; font-size: 11.5px; }
)";

}  // namespace

const std::vector<std::string>& ReportSectionIds() {
  static const std::vector<std::string> ids = {"given",      "sizing",     "criteria",   "warnings",
                                               "replay",     "pressure-decay", "correction", "tank-state",
                                               "assessment", "montecarlo", "optimum"};
  return ids;
}

std::string HtmlReport(const ReportOutcome& in) {
  const Scenario& s = in.scenario;
  const SizingResult& r = in.design;
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += fmt::format("<title>coldgas design report: {}</title>\n", E(s.title));
  html += fmt::format("<style>{}</style>\n</head>\n<body>\n<main>\n", kStyle);
  html += Header(in);
  html += GivenSection(s);
  html += SizingSection(s, r);
  html += CriteriaSection(s, r);
  html += WarningsSection(in.warnings);
  html += ReplaySection(s, r, in.replay);
  html += PressureSection(s, r, in.replay);
  html += CorrectionSection(s, in.replay);
  html += TankStateSection(s, in.replay);
  html += AssessmentSection(in);
  html += MonteCarloSection(s, in.montecarlo);
  html += OptimumSection(in.optimum);
  html += fmt::format("<footer>Written by coldgas {} (<code>coldgas report</code>). The model and the design criteria "
                      "are those of report INPE-3638-RPI/138 (de Oliveira J&uacute;nior, INPE, 1985). This page is "
                      "self-contained: its styles and figures (SVG) are inline, nothing is loaded from elsewhere."
                      "</footer>\n",
                      E(in.version));
  html += "</main>\n</body>\n</html>\n";
  return html;
}

}  // namespace coldgas
