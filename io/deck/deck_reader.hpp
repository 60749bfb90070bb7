// Validated reading of TOML decks: typed getters that record which keys were read,
// so unknown keys, wrong types, out-of-range values and missing required keys all
// raise a DeckError naming the file, line and key with what was expected.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace geospar::io {

// "file:line: key 'time.dt': expected a positive number of seconds, got -1".
class DeckError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DeckTable;  // one [table] of a deck

// Owns the parsed document. Parse errors of TOML itself become DeckError
// ("file:line: <toml++ description>"). DeckTables are views into a Deck and must not
// outlive it; moving a Deck keeps them valid, a moved-from Deck may only be destroyed
// or assigned to.
class Deck {
 public:
  static Deck from_file(const std::string& path);
  static Deck from_string(const std::string& text, const std::string& name = "<string>");
  ~Deck();
  Deck(Deck&&) noexcept;
  Deck& operator=(Deck&&) noexcept;

  DeckTable root();
  const std::string& path() const { return path_; }

  // Applies "a.b.c=value" overrides (value parsed as TOML) before reading. Missing
  // tables on the path are created; an intermediate part may index an array of tables
  // ("walls[1].kn=2"). Errors about a value set this way are located at
  // "set 'a.b.c=value'" instead of a file line.
  void set(const std::string& assignment);

  // Throws DeckError naming the first key that no getter read (unknown key),
  // with its file and line. Call after everything was read.
  void check_all_keys_used() const;

  // The deck re-serialised as TOML, with every default that a getter filled in.
  std::string resolved_toml() const;
  // The same without the keys named by dotted paths through tables ("pull.speed", or a
  // whole table: "pull.equilibrium"); a path the deck does not have is skipped.
  std::string resolved_toml_without(const std::vector<std::string>& dotted_keys) const;

 private:
  Deck();
  struct Impl;
  Impl* impl_;
  std::string path_;
  friend class DeckTable;
};

// Range checks for numbers: [min, max] or open ends (±1e308: no bound). NaN and ±inf
// are outside every range: no real getter returns a non-finite value.
struct Range {
  double min = -1e308;
  double max = 1e308;
  bool min_open = false;  // true: value must be > min
  bool max_open = false;  // true: value must be < max
  static Range positive() { return {0.0, 1e308, true, false}; }
  static Range non_negative() { return {0.0, 1e308, false, false}; }
  static Range positive_at_most(double hi) { return {0.0, hi, true, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range half_open(double lo, double hi) { return {lo, hi, false, true}; }
};

// A view of one table. Every getter marks the key as used. `what` is the sentence
// that ends the error message ("the time step in seconds"). Getters with a fallback
// write it into the document when the key is absent (see Deck::resolved_toml); the
// fallback itself is not range-checked.
class DeckTable {
 public:
  // Numbers: integers are accepted where reals are expected.
  double real(const std::string& key, Range range, const std::string& what) const;
  double real_or(const std::string& key, double fallback, Range range, const std::string& what) const;
  std::optional<double> real_opt(const std::string& key, Range range, const std::string& what) const;
  // A value given either as `key` (SI) or `key_<unit>` with the factor to SI
  // (e.g. real_unit("kn", "kPa", 1e3, ...)); giving both is an error.
  double real_unit(const std::string& key, const std::string& unit, double to_si, Range range,
                   const std::string& what) const;
  std::optional<double> real_unit_opt(const std::string& key, const std::string& unit, double to_si, Range range,
                                      const std::string& what) const;
  std::int64_t integer(const std::string& key, std::int64_t min, std::int64_t max, const std::string& what) const;
  std::optional<std::int64_t> integer_opt(const std::string& key, std::int64_t min, std::int64_t max,
                                          const std::string& what) const;  // no fallback written
  std::int64_t integer_or(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max,
                          const std::string& what) const;
  bool boolean_or(const std::string& key, bool fallback, const std::string& what) const;
  std::string string(const std::string& key, const std::string& what) const;
  std::string string_or(const std::string& key, const std::string& fallback, const std::string& what) const;
  // One of a fixed set of words; the message lists them. `fallback` should be one of
  // `allowed`; an empty fallback makes the key required.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed, const std::string& fallback,
                     const std::string& what) const;
  // [x, y] arrays of two finite numbers.
  Eigen::Vector2d vec2(const std::string& key, const std::string& what) const;
  Eigen::Vector2d vec2_or(const std::string& key, const Eigen::Vector2d& fallback, const std::string& what) const;
  std::vector<double> reals(const std::string& key, const std::string& what) const;  // finite numbers
  // [[x0, y0], [x1, y1], …]: a list of points (polygon vertices), finite.
  std::vector<Eigen::Vector2d> points(const std::string& key, const std::string& what) const;
  std::vector<std::string> strings(const std::string& key, const std::string& what) const;
  // An array of values of any type, each as its inline TOML text (`0.3`, `'L'`, `[1.0, 2.0]`):
  // what `Deck::set("k=" + text)` takes back. Non-empty.
  std::vector<std::string> value_texts(const std::string& key, const std::string& what) const;
  // The table's keys, in the order TOML tables keep (sorted); marks none as used.
  std::vector<std::string> keys() const;

  bool has(const std::string& key) const;                                  // does not mark the key as used
  DeckTable table(const std::string& key, const std::string& what) const;  // required sub-table
  std::optional<DeckTable> table_opt(const std::string& key) const;
  std::vector<DeckTable> array_of_tables(const std::string& key) const;  // [[key]]; empty if absent
  // An optional sub-table, created empty when absent (its getters' defaults then land in it).
  DeckTable table_or_empty(const std::string& key) const;

  // A DeckError for this table's `key` (file, line of the key or table, dotted path),
  // returned for the caller to throw; does not mark the key as used.
  DeckError error(const std::string& key, const std::string& message) const;
  // "file:line: key 'sample[0].region'": where error(key, …) would point, for a message
  // raised later (by a builder) about this key.
  std::string where(const std::string& key) const;
  const std::string& path() const { return dotted_; }  // "walls[2]" style path

 private:
  friend class Deck;
  DeckTable(Deck::Impl* deck, void* node, std::string dotted);
  Deck::Impl* deck_;
  void* node_;  // toml::table*
  std::string dotted_;
};

}  // namespace geospar::io
