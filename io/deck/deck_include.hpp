// Decks made of several files: `include = "soils/sand.toml"` (or a list of names) at the
// top of a deck reads those files, relative to the including file's folder, into the
// deck before any key is read. One definition, many decks: a soil's materials and
// contacts written once, used by the biaxial, calibration and pull-out decks alike.
// Merging rules, so that a value has exactly one origin:
//   - a table present in both is merged key by key;
//   - an array of tables ([[materials]], [[contacts]]) present in both is joined, the
//     included file's entries first;
//   - any other key present in both is an error naming both places (a deck does not
//     override an included value: change it where it is defined, or do not include it).
// Included files may include others; a file that includes itself (directly or through
// others) is refused. Every node keeps its file and line, so messages about an included
// value name the included file. The `include` key is consumed: the resolved deck is
// the merged document, complete on its own.
#pragma once

#include <optional>
#include <string>

#include <toml++/toml.h>

namespace geospar::io {

// The whole text of a file; nothing when it cannot be opened or read, or is a folder.
std::optional<std::string> read_deck_file(const std::string& path);

// Parses TOML text; a TOML syntax error becomes DeckError "name:line: description".
toml::table parse_deck_text(const std::string& text, const std::string& name);

// Replaces `include` of `doc` (parsed from file `name`) by the contents of the files
// it names, recursively, following the rules above. Throws DeckError.
void merge_included_files(toml::table& doc, const std::string& name);

}  // namespace geospar::io
