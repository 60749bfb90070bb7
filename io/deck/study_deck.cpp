// The study deck: its [study] table read and expanded into cases.
#include "io/deck/study_deck.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

namespace geospar::io {

namespace {

constexpr std::size_t max_cases = 100000;

// The number a TOML value text reads as, whole, or NaN.
double number_of(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  return end != begin && *end == '\0' && std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::string StudyCase::name() const { return "case-" + std::to_string(index); }

std::vector<std::string> StudyCase::sets(const std::vector<std::string>& study_sets,
                                         const std::string& seed_key) const {
  std::vector<std::string> out = study_sets;
  for (const StudyValue& v : values) out.push_back(v.key + "=" + v.text);
  if (seed) out.push_back(seed_key + "=" + std::to_string(*seed));
  return out;
}

std::string default_seed_key(const std::string& kind) {
  if (kind == "pullout") return "soil.clusters.seed";
  if (kind == "biaxial" || kind == "simulation") return "sample[0].clusters.seed";
  return "";
}

StudySpec read_study_deck(Deck& deck, const std::string& path) {
  const DeckTable root = deck.root();
  root.choice("kind", {"study"}, "", "the kind of run (\"study\" for this command)");
  StudySpec spec;
  spec.title = root.string_or("title", "", "a one-line description of the study");
  const DeckTable study = root.table("study", "the base deck and what its cases vary");
  const std::string base = study.string("base_deck", "the base deck, relative to this deck's folder");
  spec.base_deck = (std::filesystem::path(path).parent_path() / base).string();
  if (!std::filesystem::is_regular_file(spec.base_deck))
    throw study.error("base_deck", "no file '" + spec.base_deck + "'");
  spec.base_kind = Deck::from_file(spec.base_deck).root().string("kind", "the base deck's kind");
  if (spec.base_kind == "study" || spec.base_kind == "calibration")
    throw study.error("base_deck", "a study runs cases of one run (a pull-out, a biaxial test, a simulation), not a " +
                                       spec.base_kind);
  spec.zip = study.choice("combine", {"product", "zip"}, "product",
                          "how the varied values combine: every combination, or the n-th of each together") == "zip";
  if (study.has("set")) spec.sets = study.strings("set", "deck overrides of every case, \"key=value\"");
  if (study.has("seeds")) {
    for (const double s : study.reals("seeds", "the packing seeds each combination is run with")) {
      if (!(s >= 0.0 && s <= 0x1p53) || s != std::floor(s))
        throw study.error("seeds", "seeds are integers in [0, 2^53]");
      spec.seeds.push_back(static_cast<std::int64_t>(s));
    }
    if (spec.seeds.empty()) throw study.error("seeds", "give at least one seed, or no `seeds`");
  }
  spec.seed_key = study.string_or("seed_key", default_seed_key(spec.base_kind),
                                  "the base deck's key the seeds set (default by its kind)");
  if (!spec.seeds.empty() && spec.seed_key.empty())
    throw study.error("seed_key", "a " + spec.base_kind + " deck has no default seed key: name one");

  const DeckTable vary = study.table("vary", "the varied keys, \"key.path\" = [values]");
  std::vector<std::vector<std::string>> values;
  for (const std::string& key : vary.keys()) {
    spec.keys.push_back(key);
    values.push_back(vary.value_texts(key, "the values of " + key));
  }
  if (spec.keys.empty()) throw study.error("vary", "vary at least one key");
  // The combinations: an odometer over the keys (the last fastest), or the lists side by side.
  std::size_t combinations = 1;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (spec.zip && values[k].size() != values.front().size())
      throw vary.error(spec.keys[k],
                       "combine = \"zip\" takes lists of one length: " + std::to_string(values[k].size()) +
                           " values, not " + std::to_string(values.front().size()));
    combinations = spec.zip ? values.front().size() : combinations * values[k].size();
    if (combinations * std::max<std::size_t>(spec.seeds.size(), 1) > max_cases)
      throw vary.error(spec.keys[k], "more than " + std::to_string(max_cases) + " cases");
  }
  std::vector<std::size_t> digit(values.size(), 0);
  for (std::size_t c = 0; c < combinations; ++c) {
    std::vector<StudyValue> chosen;
    for (std::size_t k = 0; k < values.size(); ++k) {
      const std::string& text = values[k][spec.zip ? c : digit[k]];
      chosen.push_back({spec.keys[k], text, number_of(text)});
    }
    const std::vector<std::optional<std::int64_t>> seeds =
        spec.seeds.empty() ? std::vector<std::optional<std::int64_t>>{std::nullopt}
                           : std::vector<std::optional<std::int64_t>>(spec.seeds.begin(), spec.seeds.end());
    for (const std::optional<std::int64_t>& seed : seeds)
      spec.cases.push_back({static_cast<int>(spec.cases.size()), chosen, seed});
    for (std::size_t k = values.size(); !spec.zip && k-- > 0;) {
      if (++digit[k] < values[k].size()) break;
      digit[k] = 0;
    }
  }
  deck.check_all_keys_used();
  spec.resolved = deck.resolved_toml();
  return spec;
}

}  // namespace geospar::io
