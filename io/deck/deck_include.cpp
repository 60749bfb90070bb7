// Reading the files a deck includes and merging them into it (rules: deck_include.hpp).
#include "io/deck/deck_include.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>
#include <vector>

#include "io/deck/deck_reader.hpp"

namespace geospar::io {

namespace {

// "file:line" of a node read from a file; `fallback` names the file of a node without a source.
std::string place(const toml::node& n, const std::string& fallback) {
  const auto& path = n.source().path;
  return (path ? *path : fallback) + ":" + std::to_string(std::max<std::size_t>(n.source().begin.line, 1));
}

bool is_array_of_tables(const toml::node& n) {
  const toml::array* a = n.as_array();
  return a && !a->empty() && std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_table(); });
}

// Moves `from`'s entries into `into` (`path`: the dotted path of both, for messages).
void merge_table(toml::table& into, toml::table& from, const std::string& path, const std::string& into_name,
                 const std::string& from_name) {
  for (auto&& [key, node] : from) {
    const std::string full = path.empty() ? std::string(key.str()) : path + "." + std::string(key.str());
    toml::node* mine = into.get(key.str());
    if (!mine) {
      node.visit([&, &k = key](auto& concrete) { into.insert(k, std::move(concrete)); });
      continue;
    }
    toml::table* my_table = mine->as_table();
    toml::table* their_table = node.as_table();
    if (my_table && their_table && !my_table->is_inline() && !their_table->is_inline()) {
      merge_table(*my_table, *their_table, full, into_name, from_name);
      continue;
    }
    if (is_array_of_tables(*mine) && is_array_of_tables(node)) {
      toml::array joined;
      for (toml::node& e : *node.as_array()) joined.push_back(std::move(*e.as_table()));
      for (toml::node& e : *mine->as_array()) joined.push_back(std::move(*e.as_table()));
      *mine->as_array() = std::move(joined);
      continue;
    }
    throw DeckError(place(*mine, into_name) + ": key '" + full + "': also given in the included file at " +
                    place(node, from_name) + "; a value is defined in one file only");
  }
}

toml::table read_included(const std::string& path, const std::string& named_at) {
  const std::optional<std::string> text = read_deck_file(path);
  if (!text) throw DeckError(named_at + ": cannot open included file " + path);
  return parse_deck_text(*text, path);
}

void merge_includes(toml::table& doc, const std::string& name, std::vector<std::string>& chain) {
  toml::node* include = doc.get("include");
  if (!include) return;
  const std::string at = place(*include, name) + ": key 'include'";
  std::vector<std::pair<std::string, std::string>> files;  // path, where it was named
  auto add = [&](const toml::node& n) {
    const auto* file = n.as_string();
    if (!file || file->get().empty())
      throw DeckError(at + ": expected a file name or a list of file names, relative to this deck's folder");
    const std::filesystem::path base = std::filesystem::path(name).parent_path();
    files.emplace_back((base / file->get()).lexically_normal().string(), place(n, name) + ": key 'include'");
  };
  if (const toml::array* list = include->as_array()) {
    for (const toml::node& n : *list) add(n);
  } else {
    add(*include);
  }
  doc.erase("include");
  chain.push_back(std::filesystem::weakly_canonical(name).string());
  for (const auto& [path, named_at] : files) {
    const std::string canonical = std::filesystem::weakly_canonical(path).string();
    if (std::find(chain.begin(), chain.end(), canonical) != chain.end())
      throw DeckError(named_at + ": " + path + " includes itself (through the files that include it)");
    toml::table included = read_included(path, named_at);
    merge_includes(included, path, chain);
    merge_table(doc, included, "", name, path);
  }
  chain.pop_back();
}

}  // namespace

std::optional<std::string> read_deck_file(const std::string& path) {
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path, ec)) return std::nullopt;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  return text;
}

toml::table parse_deck_text(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw DeckError(name + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
}

void merge_included_files(toml::table& doc, const std::string& name) {
  std::vector<std::string> chain;
  merge_includes(doc, name, chain);
}

}  // namespace geospar::io
