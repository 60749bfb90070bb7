// The study deck's expansion (io/deck/study_deck.hpp): the cartesian product of the
// varied keys (the first slowest, the seeds innermost), zipped lists, the values' TOML
// texts and numbers, the seed key by the base deck's kind, and the decks refused.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "io/deck/study_deck.hpp"

using namespace geospar;

namespace {

// A folder with a base deck of `kind`, and the study deck `text` beside it.
io::StudySpec read_study(const std::string& text, const std::string& kind = "pullout") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "geospar-test-study-deck";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "base.toml") << "kind = \"" << kind << "\"\n";
  const std::string path = (dir / "study.toml").string();
  std::ofstream(path) << text;
  io::Deck deck = io::Deck::from_file(path);
  return io::read_study_deck(deck, path);
}

std::string sets_of(const io::StudySpec& spec, std::size_t k) {
  std::string joined;
  for (const std::string& s : spec.cases[k].sets(spec.sets, spec.seed_key)) joined += s + ";";
  return joined;
}

}  // namespace

TEST_CASE("a study's product varies its first key slowest and its seeds innermost", "[deck][study]") {
  const io::StudySpec spec = read_study(R"(
kind = "study"
[study]
base_deck = "base.toml"
seeds = [1, 2]
set = ["pull.speed=0.02"]
[study.vary]
"trench.depth" = [0.2, 0.4]
"anchorage.shape" = ["L", "V"]
)");
  REQUIRE(spec.cases.size() == 8);
  CHECK(spec.base_kind == "pullout");
  CHECK(spec.seed_key == "soil.clusters.seed");
  // TOML tables keep their keys sorted: anchorage.shape before trench.depth.
  REQUIRE(spec.keys == std::vector<std::string>{"anchorage.shape", "trench.depth"});
  CHECK(sets_of(spec, 0) == "pull.speed=0.02;anchorage.shape='L';trench.depth=0.2;soil.clusters.seed=1;");
  CHECK(sets_of(spec, 1) == "pull.speed=0.02;anchorage.shape='L';trench.depth=0.2;soil.clusters.seed=2;");
  CHECK(sets_of(spec, 2) == "pull.speed=0.02;anchorage.shape='L';trench.depth=0.4;soil.clusters.seed=1;");
  CHECK(sets_of(spec, 7) == "pull.speed=0.02;anchorage.shape='V';trench.depth=0.4;soil.clusters.seed=2;");
  CHECK(spec.cases[7].name() == "case-7");
  CHECK(std::isnan(spec.cases[7].values[0].number));
  CHECK(spec.cases[7].values[1].number == 0.4);
}

TEST_CASE("a zipped study takes the n-th value of every key together", "[deck][study]") {
  const io::StudySpec spec = read_study(R"(
kind = "study"
[study]
base_deck = "base.toml"
combine = "zip"
seed_key = "sample[0].clusters.seed"
seeds = [7]
[study.vary]
"trench.depth" = [0.2, 0.4, 0.6]
"trench.width" = [0.1, 0.2, 0.3]
)",
                                        "biaxial");
  REQUIRE(spec.cases.size() == 3);
  CHECK(sets_of(spec, 2) == "trench.depth=0.6;trench.width=0.3;sample[0].clusters.seed=7;");
  CHECK(spec.cases[0].seed == 7);
}

TEST_CASE("a study deck that cannot be expanded is refused with the key", "[deck][study]") {
  const auto refused = [](const std::string& text, const std::string& says, const std::string& kind = "pullout") {
    try {
      read_study(text, kind);
      FAIL("accepted");
    } catch (const io::DeckError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(says) != std::string::npos);
    }
  };
  refused("kind = \"study\"\n[study]\nbase_deck = \"base.toml\"\n[study.vary]\n", "vary at least one key");
  refused(
      "kind = \"study\"\n[study]\nbase_deck = \"base.toml\"\ncombine = \"zip\"\n[study.vary]\na = [1, 2]\nb = [1]\n",
      "lists of one length");
  refused("kind = \"study\"\n[study]\nbase_deck = \"none.toml\"\n[study.vary]\na = [1]\n", "no file");
  refused("kind = \"study\"\n[study]\nbase_deck = \"base.toml\"\n[study.vary]\na = []\n", "non-empty array");
  refused("kind = \"study\"\n[study]\nbase_deck = \"base.toml\"\nseeds = [1.5]\n[study.vary]\na = [1]\n", "integers");
  refused("kind = \"study\"\n[study]\nbase_deck = \"base.toml\"\n[study.vary]\na = [1]\n", "not a calibration",
          "calibration");
  refused("kind = \"study\"\n[study]\nbase_deck = \"base.toml\"\nseeds = [1]\n[study.vary]\na = [1]\n",
          "no default seed key", "catenary");
  refused("kind = \"study\"\n[study]\nbase_deck = \"base.toml\"\ntypo = 1\n[study.vary]\na = [1]\n", "typo");
}
