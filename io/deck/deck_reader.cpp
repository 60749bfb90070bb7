// Validated TOML deck reading on toml++ v3: typed getters, per-table records of the
// keys asked for, defaults written back into the document, overrides, error texts.
#include "io/deck/deck_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>
#include <utility>

#include <toml++/toml.h>

#include "io/deck/deck_include.hpp"

namespace geospar::io {

namespace {

toml::table& as_table(void* node) { return *static_cast<toml::table*>(node); }

// Shortest text that reads back as the same double: fixed notation for moderate
// magnitudes ("-0.001", "95", "1000000"), scientific beyond ("1e+20", "1e-07").
std::string format_real(double v) {
  char buf[400];
  const double a = std::abs(v);
  const bool fixed = a == 0.0 || (a >= 1e-4 && a < 1e15);
  const auto [end, ec] = fixed ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                               : std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, end) : std::string("?");
}

bool is_bare_key(const std::string& key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

// "time" + "dt" -> "time.dt"; keys that are not bare TOML keys are quoted.
std::string join_key(const std::string& dotted, const std::string& key) {
  const std::string part = is_bare_key(key) ? key : "\"" + key + "\"";
  return dotted.empty() ? part : dotted + "." + part;
}

std::string indexed(const std::string& dotted, std::size_t i) { return dotted + "[" + std::to_string(i) + "]"; }

// A place in a deck's files: "file:line".
struct SourcePlace {
  std::string file;
  std::size_t line = 1;
  std::string text() const { return file + ":" + std::to_string(line); }
};

// ---- TOML output ----
// toml++ prints doubles with 17 significant digits (0.1 -> 0.10000000000000001), so
// the resolved deck is written here: shortest round-trip floats, everything else
// through toml++'s own value printer.

std::string toml_key(const std::string& key) {
  if (is_bare_key(key)) return key;
  std::string s = "\"";
  for (char c : key) {
    if (c == '"' || c == '\\') s += '\\';
    s += c;
  }
  return s + "\"";
}

std::string toml_float(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = format_real(v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

void emit_inline(std::ostream& os, const toml::node& n);

// Tables that print under their own [header] rather than inline.
bool is_header_table(const toml::node& n) { return n.is_table() && !n.as_table()->is_inline(); }

// Arrays that print as [[key]] blocks: non-empty, every element a non-inline table.
bool is_array_of_header_tables(const toml::node& n) {
  const auto* arr = n.as_array();
  return arr && !arr->empty() &&
         std::all_of(arr->begin(), arr->end(), [](const toml::node& e) { return is_header_table(e); });
}

void emit_inline(std::ostream& os, const toml::node& n) {
  if (const auto* f = n.as_floating_point()) {
    os << toml_float(f->get());
  } else if (const auto* arr = n.as_array()) {
    if (arr->empty()) {
      os << "[]";
      return;
    }
    os << "[ ";
    for (std::size_t i = 0; i < arr->size(); ++i) {
      if (i) os << ", ";
      emit_inline(os, (*arr)[i]);
    }
    os << " ]";
  } else if (const auto* tbl = n.as_table()) {
    if (tbl->empty()) {
      os << "{}";
      return;
    }
    os << "{ ";
    bool first = true;
    for (const auto& [k, v] : *tbl) {
      os << (first ? "" : ", ") << toml_key(std::string(k.str())) << " = ";
      emit_inline(os, v);
      first = false;
    }
    os << " }";
  } else {
    n.visit([&os](const auto& value) { os << value; });
  }
}

// The key/values of `tbl`, then its sub-tables under [header] and [[header]] lines;
// `header` is the dotted header path of `tbl` ("" for the root).
void emit_table(std::ostream& os, const toml::table& tbl, const std::string& header) {
  for (const auto& [k, v] : tbl) {
    if (is_header_table(v) || is_array_of_header_tables(v)) continue;
    os << toml_key(std::string(k.str())) << " = ";
    emit_inline(os, v);
    os << "\n";
  }
  for (const auto& [k, v] : tbl) {
    const std::string sub = (header.empty() ? "" : header + ".") + toml_key(std::string(k.str()));
    if (is_header_table(v)) {
      os << "\n[" << sub << "]\n";
      emit_table(os, *v.as_table(), sub);
    } else if (is_array_of_header_tables(v)) {
      for (const toml::node& e : *v.as_array()) {
        os << "\n[[" << sub << "]]\n";
        emit_table(os, *e.as_table(), sub);
      }
    }
  }
}

// Inline TOML text of a node for messages, cut short when long.
std::string toml_text(const toml::node& n) {
  std::ostringstream os;
  emit_inline(os, n);
  std::string s = os.str();
  std::replace(s.begin(), s.end(), '\n', ' ');
  constexpr std::size_t max_len = 60;
  if (s.size() > max_len) s = s.substr(0, max_len - 3) + "...";
  return s;
}

// What the user wrote, with its TOML type name: `string "fast"`, `integer 3`, `table`.
std::string describe(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "string \"" + n.as_string()->get() + "\"";
    case toml::node_type::integer:
      return "integer " + std::to_string(n.as_integer()->get());
    case toml::node_type::floating_point:
      return "floating-point " + format_real(n.as_floating_point()->get());
    case toml::node_type::boolean:
      return std::string("boolean ") + (n.as_boolean()->get() ? "true" : "false");
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array " + toml_text(n);
    default: {
      std::ostringstream os;
      os << n.type() << " " << toml_text(n);
      return os.str();
    }
  }
}

double number_value(const toml::node& n) {
  return n.is_integer() ? static_cast<double>(n.as_integer()->get()) : n.as_floating_point()->get();
}

// What an [x, y] node should have been ("an array of two numbers [x, y]"), or "" when it
// is two finite numbers.
std::string vec2_problem(const toml::node& n) {
  const auto* arr = n.as_array();
  if (!arr || arr->size() != 2 || !(*arr)[0].is_number() || !(*arr)[1].is_number())
    return "an array of two numbers [x, y]";
  if (!std::isfinite(number_value((*arr)[0])) || !std::isfinite(number_value((*arr)[1])))
    return "an array of two finite numbers [x, y]";
  return {};
}

Eigen::Vector2d vec2_value(const toml::node& n) {
  const toml::array& arr = *n.as_array();
  return {number_value(arr[0]), number_value(arr[1])};
}

// A number as the user wrote it (integer or float), for range messages.
std::string number_text(const toml::node& n) {
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  return format_real(n.as_floating_point()->get());
}

bool has_min(const Range& r) { return r.min > -1e308; }
bool has_max(const Range& r) { return r.max < 1e308; }

// Every range holds finite numbers only: NaN and ±inf are outside any range.
bool in_range(double v, const Range& r) {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = !has_min(r) || (r.min_open ? v > r.min : v >= r.min);
  const bool hi_ok = !has_max(r) || (r.max_open ? v < r.max : v <= r.max);
  return lo_ok && hi_ok;
}

// "a number in [0, 90)", "a number > 0", "a finite number"; bounds divided by `scale`
// so that they read in the unit the user wrote. `finite`: "a finite number > 0", for a
// refused NaN or infinity.
std::string range_text(const Range& r, double scale, bool finite) {
  const std::string lo = format_real(r.min / scale);
  const std::string hi = format_real(r.max / scale);
  const std::string number = finite ? "a finite number" : "a number";
  if (has_min(r) && has_max(r))
    return number + " in " + std::string(r.min_open ? "(" : "[") + lo + ", " + hi + (r.max_open ? ")" : "]");
  if (has_min(r)) return number + (r.min_open ? " > " : " >= ") + lo;
  if (has_max(r)) return number + (r.max_open ? " < " : " <= ") + hi;
  return "a finite number";
}

std::string integer_range_text(std::int64_t min, std::int64_t max) {
  const bool lo = min != std::numeric_limits<std::int64_t>::min();
  const bool hi = max != std::numeric_limits<std::int64_t>::max();
  if (lo && hi) return "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (lo) return "an integer >= " + std::to_string(min);
  if (hi) return "an integer <= " + std::to_string(max);
  return "an integer";
}

// Optimal string alignment distance: insertions, deletions, substitutions and
// transpositions of neighbours each cost 1.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

// The candidate nearest to `word` if it is within 2 edits (and not a rewrite of a
// short word); empty otherwise. Ties go to the first candidate in order.
template <typename Range_>
std::string nearest(const std::string& word, const Range_& candidates) {
  std::string best;
  std::size_t best_d = 3;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d && d < std::min(word.size(), c.size())) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

std::string quoted_list(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i) s += (i ? ", \"" : "\"") + words[i] + "\"";
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

// The document and the bookkeeping of what was read. Tables are identified by their
// dotted path ("", "time", "walls[2]"), which stays valid when set() replaces nodes.
struct Deck::Impl {
  toml::table doc;
  std::string name;                                    // file name used in messages
  std::map<std::string, std::set<std::string>> asked;  // table path -> keys any getter asked for
  std::map<std::string, std::string> overrides;  // key path -> where it came from: "set 'a=b'", or a driver's table

  void mark(const std::string& table_path, const std::string& key) { asked[table_path].insert(key); }

  // Where a node was written: its file (the deck's or an included one) and line.
  SourcePlace place_of_node(const toml::node& n) const {
    const auto& path = n.source().path;
    return {path ? *path : name, n.source().begin.line};
  }

  // The header of a table; line 1 of the deck for the root and for tables that set() created.
  SourcePlace table_place(const toml::table& tbl) const {
    if (&tbl == &doc || tbl.source().begin.line == 0) return {name, 1};
    return place_of_node(tbl);
  }

  // Where a node was written, or its table's header when the node is absent or has no source.
  SourcePlace place_of(const toml::node* n, const toml::table& tbl) const {
    if (n && n->source().begin.line > 0) return place_of_node(*n);
    return table_place(tbl);
  }

  // The assignment that set `full_path` or one of its enclosing tables, if any.
  const std::string* override_for(const std::string& full_path) const {
    for (std::size_t len = full_path.size(); len > 0; --len) {
      if (len < full_path.size() && full_path[len] != '.' && full_path[len] != '[') continue;
      const auto it = overrides.find(full_path.substr(0, len));
      if (it != overrides.end()) return &it->second;
    }
    return nullptr;
  }

  // "demo.toml:12" or, for a value that came from set(), "set 'time.dt=-1'".
  std::string where(const std::string& full_path, const SourcePlace& place) const {
    if (const std::string* a = override_for(full_path)) return *a;
    return place.text();
  }

  DeckError fail_at(const std::string& full_path, const SourcePlace& place, const std::string& message) const {
    return DeckError(where(full_path, place) + ": key '" + full_path + "': " + message);
  }

  // An error about tbl[key], at the key's line if present, else at the table's header.
  DeckError fail(const std::string& table_path, const toml::table& tbl, const std::string& key,
                 const std::string& message) const {
    return fail_at(join_key(table_path, key), place_of(tbl.get(key), tbl), message);
  }

  DeckError missing(const std::string& table_path, const toml::table& tbl, const std::string& key,
                    const std::string& what) const {
    return fail(table_path, tbl, key, "missing required key (" + what + ")");
  }

  DeckError wrong_type(const std::string& table_path, const toml::table& tbl, const std::string& key,
                       const std::string& expected, const std::string& what, const toml::node& got) const {
    return fail(table_path, tbl, key, "expected " + expected + " (" + what + "), got " + describe(got));
  }

  // The value of tbl[key] = n as a number times `to_si`, checked against `range` (SI).
  // `unit` names the user's unit in messages; empty for SI.
  double number(const std::string& table_path, const toml::table& tbl, const std::string& key, const toml::node& n,
                const Range& range, const std::string& what, double to_si, const std::string& unit) const {
    double user = 0.0;
    if (const auto* i = n.as_integer()) {
      user = static_cast<double>(i->get());
    } else if (const auto* f = n.as_floating_point()) {
      user = f->get();
    } else {
      throw wrong_type(table_path, tbl, key, "a number", what, n);
    }
    const double si = user * to_si;
    if (!in_range(si, range)) {
      const std::string what_unit = unit.empty() ? what : what + ", in " + unit;
      throw fail(
          table_path, tbl, key,
          "expected " + range_text(range, to_si, !std::isfinite(si)) + " (" + what_unit + "), got " + number_text(n));
    }
    return si;
  }

  std::int64_t integer(const std::string& table_path, const toml::table& tbl, const std::string& key,
                       const toml::node& n, std::int64_t min, std::int64_t max, const std::string& what) const {
    const auto* i = n.as_integer();
    if (!i) throw wrong_type(table_path, tbl, key, "an integer", what, n);
    const std::int64_t v = i->get();
    if (v < min || v > max)
      throw fail(table_path, tbl, key,
                 "expected " + integer_range_text(min, max) + " (" + what + "), got " + std::to_string(v));
    return v;
  }

  // [x, y] from tbl[key] = n.
  Eigen::Vector2d vec2(const std::string& table_path, const toml::table& tbl, const std::string& key,
                       const toml::node& n, const std::string& what) const {
    if (const std::string expected = vec2_problem(n); !expected.empty())
      throw wrong_type(table_path, tbl, key, expected, what, n);
    return vec2_value(n);
  }

  // Keys present in the document that no getter asked for, below `tbl` at `path`.
  struct Unknown {
    std::string table_path;
    std::string key;
    SourcePlace place;
    bool from_override;
  };
  void collect_unknown(const toml::table& tbl, const std::string& path, std::vector<Unknown>& out) const {
    const auto it = asked.find(path);
    for (const auto& [k, node] : tbl) {
      const std::string key(k.str());
      const std::string full = join_key(path, key);
      if (it == asked.end() || !it->second.contains(key)) {
        const SourcePlace place = k.source().begin.line > 0 && k.source().path
                                      ? SourcePlace{*k.source().path, k.source().begin.line}
                                      : place_of(&node, tbl);
        out.push_back({path, key, place, override_for(full) != nullptr});
        continue;
      }
      if (const auto* sub = node.as_table()) {
        collect_unknown(*sub, full, out);
      } else if (const auto* arr = node.as_array()) {
        for (std::size_t i = 0; i < arr->size(); ++i)
          if (const auto* elem = (*arr)[i].as_table()) collect_unknown(*elem, indexed(full, i), out);
      }
    }
  }
};

// ---- Deck ----

Deck::Deck() : impl_(new Impl) {}
Deck::~Deck() { delete impl_; }
Deck::Deck(Deck&& other) noexcept : impl_(std::exchange(other.impl_, nullptr)), path_(std::move(other.path_)) {}
Deck& Deck::operator=(Deck&& other) noexcept {
  if (this != &other) {
    delete impl_;
    impl_ = std::exchange(other.impl_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

Deck Deck::from_string(const std::string& text, const std::string& name) {
  Deck deck;
  deck.path_ = name;
  deck.impl_->name = name;
  deck.impl_->doc = parse_deck_text(text, name);
  merge_included_files(deck.impl_->doc, name);
  return deck;
}

Deck Deck::from_file(const std::string& path) {
  const std::optional<std::string> text = read_deck_file(path);
  if (!text) throw DeckError(path + ": cannot open deck file");
  return from_string(*text, path);
}

DeckTable Deck::root() { return DeckTable(impl_, &impl_->doc, ""); }

void Deck::set(const std::string& assignment) {
  const auto bad = [&assignment](const std::string& why) { return DeckError("set '" + assignment + "': " + why); };
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw bad("expected key.path=value");
  const std::string lhs = trim(assignment.substr(0, eq));
  const std::string rhs = trim(assignment.substr(eq + 1));
  if (rhs.empty()) throw bad("no value after '='");

  // Key path: name{.name}, where an intermediate name may carry [index] into an array of tables.
  struct Part {
    std::string name;
    std::optional<std::size_t> index;
  };
  std::vector<Part> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = lhs.find('.', start);
    std::string seg = trim(lhs.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    Part part;
    if (const auto open = seg.find('['); open != std::string::npos) {
      const std::string digits = seg.substr(open + 1, seg.size() - open - 2);
      if (seg.back() != ']' || digits.empty() ||
          !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        throw bad("bad index in '" + seg + "'");
      part.index = std::stoull(digits);
      seg = trim(seg.substr(0, open));
    }
    if (!is_bare_key(seg)) throw bad("bad key '" + seg + "' (expected letters, digits, '_' or '-')");
    part.name = seg;
    parts.push_back(std::move(part));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (parts.back().index) throw bad("the last part of the key must be a name, not an array element");

  toml::table parsed;
  try {
    parsed = toml::parse("x = " + rhs, "set '" + assignment + "'");
  } catch (const toml::parse_error& e) {
    throw bad(std::string(e.description()));
  }
  if (parsed.size() != 1 || !parsed.contains("x")) throw bad("the value must be one TOML value");

  toml::table* cur = &impl_->doc;
  std::string full;
  for (std::size_t p = 0; p + 1 < parts.size(); ++p) {
    const Part& part = parts[p];
    full = join_key(full, part.name);
    toml::node* n = cur->get(part.name);
    if (!n) {
      if (part.index) throw bad("there is no array of tables '" + full + "'");
      n = cur->insert(part.name, toml::table{}).first->second.as_table();
    }
    if (part.index) {
      auto* arr = n->as_array();
      if (!arr || *part.index >= arr->size() || !(*arr)[*part.index].as_table())
        throw bad("'" + indexed(full, *part.index) + "' is not a table of the deck");
      full = indexed(full, *part.index);
      cur = (*arr)[*part.index].as_table();
    } else {
      cur = n->as_table();
      if (!cur) throw bad("'" + full + "' is " + describe(*n) + ", not a table");
    }
  }
  full = join_key(full, parts.back().name);
  cur->insert_or_assign(parts.back().name, std::move(*parsed.get("x")));

  // Records under the replaced key no longer describe the document.
  for (auto it = impl_->overrides.begin(); it != impl_->overrides.end();) {
    const std::string& k = it->first;
    const bool below = k.size() > full.size() && k.compare(0, full.size(), full) == 0 &&
                       (k[full.size()] == '.' || k[full.size()] == '[');
    it = below ? impl_->overrides.erase(it) : std::next(it);
  }
  impl_->overrides[full] = "set '" + assignment + "'";
}

void Deck::check_all_keys_used() const {
  std::vector<Impl::Unknown> unknown;
  impl_->collect_unknown(impl_->doc, "", unknown);
  if (unknown.empty()) return;
  // First in file order (the deck's own keys before those of its included files); keys
  // from set() last.
  const std::string& deck_name = impl_->name;
  const auto first = std::min_element(unknown.begin(), unknown.end(), [&](const auto& a, const auto& b) {
    return std::tuple(a.from_override, a.place.file != deck_name, a.place.file, a.place.line) <
           std::tuple(b.from_override, b.place.file != deck_name, b.place.file, b.place.line);
  });
  const auto it = impl_->asked.find(first->table_path);
  const std::set<std::string> accepted = it == impl_->asked.end() ? std::set<std::string>{} : it->second;
  std::string hint;
  if (const std::string near = nearest(first->key, accepted); !near.empty()) hint = "did you mean '" + near + "'? ";
  if (accepted.empty()) {
    hint += "this table accepts no keys";
  } else {
    hint += "this table accepts: ";
    std::size_t i = 0;
    for (const std::string& k : accepted) hint += (i++ ? ", " : "") + k;
  }
  throw impl_->fail_at(join_key(first->table_path, first->key), first->place, "unknown key; " + hint);
}

std::string Deck::resolved_toml() const {
  std::ostringstream os;
  emit_table(os, impl_->doc, "");
  return os.str();
}

std::string Deck::resolved_toml_without(const std::vector<std::string>& dotted_keys) const {
  toml::table doc = impl_->doc;
  for (const std::string& dotted : dotted_keys) {
    toml::table* table = &doc;
    std::string_view rest = dotted;
    for (std::size_t dot = rest.find('.'); table && dot != std::string_view::npos; dot = rest.find('.')) {
      toml::node* next = table->get(rest.substr(0, dot));
      table = next ? next->as_table() : nullptr;
      rest.remove_prefix(dot + 1);
    }
    if (table) table->erase(rest);
  }
  std::ostringstream os;
  emit_table(os, doc, "");
  return os.str();
}

// ---- DeckTable ----

DeckTable::DeckTable(Deck::Impl* deck, void* node, std::string dotted)
    : deck_(deck), node_(node), dotted_(std::move(dotted)) {}

std::optional<double> DeckTable::real_opt(const std::string& key, Range range, const std::string& what) const {
  const toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) return std::nullopt;
  return deck_->number(dotted_, t, key, *n, range, what, 1.0, "");
}

double DeckTable::real(const std::string& key, Range range, const std::string& what) const {
  if (const auto v = real_opt(key, range, what)) return *v;
  throw deck_->missing(dotted_, as_table(node_), key, what);
}

double DeckTable::real_or(const std::string& key, double fallback, Range range, const std::string& what) const {
  if (const auto v = real_opt(key, range, what)) return *v;
  as_table(node_).insert_or_assign(key, fallback);
  return fallback;
}

std::optional<double> DeckTable::real_unit_opt(const std::string& key, const std::string& unit, double to_si,
                                               Range range, const std::string& what) const {
  const toml::table& t = as_table(node_);
  const std::string unit_key = key + "_" + unit;
  deck_->mark(dotted_, key);
  deck_->mark(dotted_, unit_key);
  const toml::node* si = t.get(key);
  const toml::node* user = t.get(unit_key);
  if (si && user) {
    const bool unit_later = deck_->place_of(user, t).line >= deck_->place_of(si, t).line;
    throw deck_->fail(
        dotted_, t, unit_later ? unit_key : key,
        "give either '" + key + "' (SI) or '" + unit_key + "' (in " + unit + "), not both (" + what + ")");
  }
  if (si) return deck_->number(dotted_, t, key, *si, range, what, 1.0, "");
  if (user) return deck_->number(dotted_, t, unit_key, *user, range, what, to_si, unit);
  return std::nullopt;
}

double DeckTable::real_unit(const std::string& key, const std::string& unit, double to_si, Range range,
                            const std::string& what) const {
  if (const auto v = real_unit_opt(key, unit, to_si, range, what)) return *v;
  throw deck_->missing(dotted_, as_table(node_), key, what + "; or give '" + key + "_" + unit + "' in " + unit);
}

std::int64_t DeckTable::integer(const std::string& key, std::int64_t min, std::int64_t max,
                                const std::string& what) const {
  const toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) throw deck_->missing(dotted_, t, key, what);
  return deck_->integer(dotted_, t, key, *n, min, max, what);
}

std::optional<std::int64_t> DeckTable::integer_opt(const std::string& key, std::int64_t min, std::int64_t max,
                                                   const std::string& what) const {
  toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) return std::nullopt;
  return deck_->integer(dotted_, t, key, *n, min, max, what);
}

std::int64_t DeckTable::integer_or(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max,
                                   const std::string& what) const {
  toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) {
    t.insert_or_assign(key, fallback);
    return fallback;
  }
  return deck_->integer(dotted_, t, key, *n, min, max, what);
}

bool DeckTable::boolean_or(const std::string& key, bool fallback, const std::string& what) const {
  toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) {
    t.insert_or_assign(key, fallback);
    return fallback;
  }
  const auto* b = n->as_boolean();
  if (!b) throw deck_->wrong_type(dotted_, t, key, "a boolean", what, *n);
  return b->get();
}

std::string DeckTable::string(const std::string& key, const std::string& what) const {
  const toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) throw deck_->missing(dotted_, t, key, what);
  const auto* s = n->as_string();
  if (!s) throw deck_->wrong_type(dotted_, t, key, "a string", what, *n);
  return s->get();
}

std::string DeckTable::string_or(const std::string& key, const std::string& fallback, const std::string& what) const {
  toml::table& t = as_table(node_);
  if (!t.contains(key)) {
    deck_->mark(dotted_, key);
    t.insert_or_assign(key, fallback);
    return fallback;
  }
  return string(key, what);
}

std::string DeckTable::choice(const std::string& key, const std::vector<std::string>& allowed,
                              const std::string& fallback, const std::string& what) const {
  toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  const std::string expected = "one of " + quoted_list(allowed);
  if (!n) {
    if (fallback.empty()) throw deck_->missing(dotted_, t, key, what + "; " + expected);
    t.insert_or_assign(key, fallback);
    return fallback;
  }
  const auto* s = n->as_string();
  if (!s) throw deck_->wrong_type(dotted_, t, key, expected, what, *n);
  const std::string& word = s->get();
  if (std::find(allowed.begin(), allowed.end(), word) != allowed.end()) return word;
  std::string message = "expected " + expected + " (" + what + "), got \"" + word + "\"";
  if (const std::string near = nearest(word, allowed); !near.empty()) message += "; did you mean \"" + near + "\"?";
  throw deck_->fail(dotted_, t, key, message);
}

Eigen::Vector2d DeckTable::vec2(const std::string& key, const std::string& what) const {
  const toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) throw deck_->missing(dotted_, t, key, what);
  return deck_->vec2(dotted_, t, key, *n, what);
}

Eigen::Vector2d DeckTable::vec2_or(const std::string& key, const Eigen::Vector2d& fallback,
                                   const std::string& what) const {
  toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) {
    t.insert_or_assign(key, toml::array{fallback.x(), fallback.y()});
    return fallback;
  }
  return deck_->vec2(dotted_, t, key, *n, what);
}

std::vector<double> DeckTable::reals(const std::string& key, const std::string& what) const {
  const toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) throw deck_->missing(dotted_, t, key, what);
  const auto* arr = n->as_array();
  if (!arr) throw deck_->wrong_type(dotted_, t, key, "an array of numbers", what, *n);
  std::vector<double> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = (*arr)[i];
    if (const auto* v = e.as_integer()) {
      out.push_back(static_cast<double>(v->get()));
    } else if (const auto* f = e.as_floating_point(); f && std::isfinite(f->get())) {
      out.push_back(f->get());
    } else {
      throw deck_->fail_at(
          indexed(join_key(dotted_, key), i), deck_->place_of(&e, t),
          std::string(f ? "expected a finite number (" : "expected a number (") + what + "), got " + describe(e));
    }
  }
  return out;
}

std::vector<Eigen::Vector2d> DeckTable::points(const std::string& key, const std::string& what) const {
  const toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) throw deck_->missing(dotted_, t, key, what);
  const auto* arr = n->as_array();
  if (!arr) throw deck_->wrong_type(dotted_, t, key, "an array of points [[x, y], …]", what, *n);
  std::vector<Eigen::Vector2d> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = (*arr)[i];
    if (const std::string expected = vec2_problem(e); !expected.empty())
      throw deck_->fail_at(indexed(join_key(dotted_, key), i), deck_->place_of(&e, t),
                           "expected " + expected + " (" + what + "), got " + describe(e));
    out.push_back(vec2_value(e));
  }
  return out;
}

std::vector<std::string> DeckTable::strings(const std::string& key, const std::string& what) const {
  const toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) throw deck_->missing(dotted_, t, key, what);
  const auto* arr = n->as_array();
  if (!arr) throw deck_->wrong_type(dotted_, t, key, "an array of strings", what, *n);
  std::vector<std::string> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = (*arr)[i];
    const auto* s = e.as_string();
    if (!s)
      throw deck_->fail_at(indexed(join_key(dotted_, key), i), deck_->place_of(&e, t),
                           "expected a string (" + what + "), got " + describe(e));
    out.push_back(s->get());
  }
  return out;
}

std::vector<std::string> DeckTable::value_texts(const std::string& key, const std::string& what) const {
  const toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  const toml::node* n = t.get(key);
  if (!n) throw deck_->missing(dotted_, t, key, what);
  const auto* arr = n->as_array();
  if (!arr || arr->empty()) throw deck_->wrong_type(dotted_, t, key, "a non-empty array", what, *n);
  std::vector<std::string> out;
  for (const toml::node& e : *arr) {
    std::ostringstream text;
    emit_inline(text, e);
    out.push_back(text.str());
  }
  return out;
}

std::vector<std::string> DeckTable::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : as_table(node_)) out.emplace_back(k.str());
  return out;
}

bool DeckTable::has(const std::string& key) const { return as_table(node_).contains(key); }

DeckTable DeckTable::table(const std::string& key, const std::string& what) const {
  toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  toml::node* n = t.get(key);
  if (!n) throw deck_->missing(dotted_, t, key, what);
  auto* sub = n->as_table();
  if (!sub) throw deck_->wrong_type(dotted_, t, key, "a table", what, *n);
  return DeckTable(deck_, sub, join_key(dotted_, key));
}

std::optional<DeckTable> DeckTable::table_opt(const std::string& key) const {
  toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  toml::node* n = t.get(key);
  if (!n) return std::nullopt;
  auto* sub = n->as_table();
  if (!sub)
    throw deck_->fail(dotted_, t, key, "expected a table [" + join_key(dotted_, key) + "], got " + describe(*n));
  return DeckTable(deck_, sub, join_key(dotted_, key));
}

std::vector<DeckTable> DeckTable::array_of_tables(const std::string& key) const {
  toml::table& t = as_table(node_);
  deck_->mark(dotted_, key);
  toml::node* n = t.get(key);
  if (!n) return {};
  const std::string full = join_key(dotted_, key);
  auto* arr = n->as_array();
  if (!arr) throw deck_->fail(dotted_, t, key, "expected an array of tables [[" + full + "]], got " + describe(*n));
  std::vector<DeckTable> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    toml::node& e = (*arr)[i];
    auto* sub = e.as_table();
    if (!sub)
      throw deck_->fail_at(indexed(full, i), deck_->place_of(&e, t),
                           "expected a table (an element of [[" + full + "]]), got " + describe(e));
    out.push_back(DeckTable(deck_, sub, indexed(full, i)));
  }
  return out;
}

DeckTable DeckTable::table_or_empty(const std::string& key) const {
  toml::table& t = as_table(node_);
  if (!t.contains(key)) t.insert(key, toml::table{});
  return *table_opt(key);
}

std::string DeckTable::where(const std::string& key) const {
  const std::string text = error(key, "").what();
  return text.substr(0, text.size() - 2);  // without the ": " before the (empty) message
}

DeckError DeckTable::error(const std::string& key, const std::string& message) const {
  return deck_->fail(dotted_, as_table(node_), key, message);
}

}  // namespace geospar::io
