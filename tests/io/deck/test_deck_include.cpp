// Decks made of several files (io/deck/deck_include.hpp): what an included file adds,
// how tables and arrays of tables merge, and every refusal with the place it names.
#include "io/deck/deck_include.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>
#include <catch2/catch.hpp>

#include "tests/io/deck/deck_error_message.hpp"

#include "io/deck/deck_reader.hpp"

using geospar::io::Deck;
using geospar::io::Range;
using geospar::test::message_of;

namespace {

// A folder of deck files for one test, removed at the end.
class DeckFolder {
 public:
  DeckFolder() : root_(std::filesystem::temp_directory_path() / ("geospar_include_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_ / "soils");
  }
  ~DeckFolder() { std::filesystem::remove_all(root_); }
  DeckFolder(const DeckFolder&) = delete;
  DeckFolder& operator=(const DeckFolder&) = delete;

  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = root_ / name;
    std::ofstream(file) << text;
    return file.string();
  }
  std::string path(const std::string& name) const { return (root_ / name).string(); }

 private:
  std::filesystem::path root_;
};

const std::string soil = R"([[materials]]
name = "sand"
density = 2650.0

[[contacts]]
pair = ["sand", "sand"]
friction_deg = 38.7

[physics]
gravity = [0.0, -9.81]
)";

}  // namespace

TEST_CASE("an included file's tables and arrays of tables join the deck's", "[io][deck]") {
  const DeckFolder folder;
  folder.write("soils/sand.toml", soil);
  const std::string deck_file = folder.write("deck.toml", R"(include = "soils/sand.toml"
kind = "pullout"

[[materials]]
name = "steel"
density = 7800.0

[physics]
local_damping = 0.05
)");
  Deck deck = Deck::from_file(deck_file);
  auto root = deck.root();
  CHECK(root.string("kind", "") == "pullout");
  const auto materials = root.array_of_tables("materials");
  REQUIRE(materials.size() == 2);  // the included file's first
  CHECK(materials[0].string("name", "") == "sand");
  CHECK(materials[1].string("name", "") == "steel");
  for (const auto& m : materials) m.real("density", Range::positive(), "");
  const auto contacts = root.array_of_tables("contacts");
  REQUIRE(contacts.size() == 1);
  CHECK(contacts[0].strings("pair", "") == std::vector<std::string>{"sand", "sand"});
  CHECK(contacts[0].real("friction_deg", Range::positive(), "") == 38.7);
  const auto physics = root.table("physics", "");
  CHECK(physics.vec2("gravity", "") == Eigen::Vector2d(0.0, -9.81));
  CHECK(physics.real("local_damping", Range::non_negative(), "") == 0.05);
  deck.check_all_keys_used();  // `include` is consumed, not an unknown key
  const std::string resolved = deck.resolved_toml();
  CHECK(resolved.find("include") == std::string::npos);
  CHECK(resolved.find("sand") != std::string::npos);
}

TEST_CASE("messages about an included value name the included file and line", "[io][deck]") {
  const DeckFolder folder;
  folder.write("soils/sand.toml", soil);
  const std::string deck_file = folder.write("deck.toml", "include = [\"soils/sand.toml\"]\n");
  {
    Deck deck = Deck::from_file(deck_file);
    const auto contacts = deck.root().array_of_tables("contacts");
    const std::string message =
        message_of([&] { contacts[0].real("friction_deg", Range::closed(0.0, 30.0), "the friction angle"); });
    CHECK(message.rfind(folder.path("soils/sand.toml") + ":7: key 'contacts[0].friction_deg': expected", 0) == 0);
  }
  {
    Deck deck = Deck::from_file(deck_file);
    deck.root().array_of_tables("contacts");  // materials and physics never read: unknown
    const std::string message = message_of([&] { deck.check_all_keys_used(); });
    CHECK(message.rfind(folder.path("soils/sand.toml") + ":", 0) == 0);
    CHECK_THAT(message, Catch::Matchers::Contains("unknown key"));
  }
}

TEST_CASE("a value given in a deck and in its included file is refused, naming both", "[io][deck]") {
  const DeckFolder folder;
  folder.write("soils/sand.toml", soil);
  const std::string deck_file = folder.write("deck.toml", R"(include = "soils/sand.toml"

[physics]
gravity = [0.0, -10.0]
)");
  CHECK(message_of([&] { Deck::from_file(deck_file); }) ==
        deck_file + ":4: key 'physics.gravity': also given in the included file at " + folder.path("soils/sand.toml") +
            ":10; a value is defined in one file only");
}

TEST_CASE("includes nest; a missing, malformed or self-including file is refused", "[io][deck]") {
  const DeckFolder folder;
  folder.write("soils/sand.toml", soil);
  folder.write("soils/sand-with-steel.toml", "include = \"sand.toml\"\n[[materials]]\nname = \"steel\"\n");
  {
    Deck deck = Deck::from_file(folder.write("nested.toml", "include = \"soils/sand-with-steel.toml\"\n"));
    const auto materials = deck.root().array_of_tables("materials");
    REQUIRE(materials.size() == 2);
    CHECK(materials[0].string("name", "") == "sand");  // the innermost file's first
    CHECK(materials[1].string("name", "") == "steel");
  }
  const std::string missing = folder.write("missing.toml", "kind = \"pullout\"\ninclude = \"soils/clay.toml\"\n");
  CHECK(message_of([&] { Deck::from_file(missing); }) ==
        missing + ":2: key 'include': cannot open included file " + folder.path("soils/clay.toml"));
  const std::string wrong = folder.write("wrong.toml", "include = [\"soils/sand.toml\", 3]\n");
  CHECK(message_of([&] { Deck::from_file(wrong); }) ==
        wrong + ":1: key 'include': expected a file name or a list of file names, relative to this deck's folder");
  const std::string broken = folder.write("soils/broken.toml", "[[materials]\n");
  CHECK(message_of([&] {
          Deck::from_file(folder.write("uses-broken.toml", "include = \"soils/broken.toml\"\n"));
        }).rfind(broken + ":1: ", 0) == 0);
  folder.write("soils/a.toml", "include = \"b.toml\"\n");
  const std::string b = folder.write("soils/b.toml", "include = \"a.toml\"\n");
  CHECK(message_of([&] { Deck::from_file(folder.write("loop.toml", "include = \"soils/a.toml\"\n")); }) ==
        b + ":1: key 'include': " + folder.path("soils/a.toml") +
            " includes itself (through the files that include it)");
}
