// A study deck (kind "study", drivers/study.cpp): one base deck of any kind run as many
// cases, each the base deck with `--set` values of its own. Every key is documented in
// io/deck/README.md ("Study deck").
//
//   [study]       base_deck (relative to the study deck's folder), combine ("product":
//                 every combination of the varied values, the first key varying
//                 slowest; "zip": the n-th value of every key together), set (overrides
//                 of every case), seeds and seed_key (each combination repeated once per
//                 packing seed, the seed innermost)
//   [study.vary]  "key.path" = [value, …]: the values of one deck key, any TOML type
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/deck/deck_reader.hpp"

namespace geospar::io {

// One varied key's value in a case: its deck key, its TOML text, and the number it
// reads as (NaN for a value that is not one number, e.g. a shape "L").
struct StudyValue {
  std::string key;
  std::string text;
  double number = 0.0;
};

struct StudyCase {
  int index = 0;  // from 0, in the study's order
  std::vector<StudyValue> values;
  std::optional<std::int64_t> seed;
  std::string name() const;  // "case-<index>"
  // The case's deck overrides (key=value, the seed's last), after the study's own.
  std::vector<std::string> sets(const std::vector<std::string>& study_sets, const std::string& seed_key) const;
};

struct StudySpec {
  std::string title;
  std::string base_deck;          // path, resolved against the study deck's folder
  std::string base_kind;          // the base deck's kind
  bool zip = false;               // combine = "zip"
  std::vector<std::string> keys;  // the varied keys, in the order of [study.vary]
  std::vector<std::string> sets;  // overrides of every case
  std::vector<std::int64_t> seeds;
  std::string seed_key;
  std::vector<StudyCase> cases;
  std::string resolved;  // the study deck resolved (TOML): the record its folder is of
};

// The seed key of a base deck kind when the study names none: a pull-out's soil, a
// biaxial test's (first) sample; "" for the others.
std::string default_seed_key(const std::string& kind);

// Reads the study deck `deck` (from `path`) and expands its cases. Throws DeckError.
StudySpec read_study_deck(Deck& deck, const std::string& path);

}  // namespace geospar::io
