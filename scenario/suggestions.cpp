// "Did you mean": Levenshtein distance and the rules of suggestions.hpp.
#include "scenario/suggestions.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

namespace coldgas {

namespace {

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

}  // namespace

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

}  // namespace coldgas
