// Bad input refused by `geospar <command> DECK --check`: one row per kind of bad value
// (non-finite, zero, negative, huge, a region outside the box or empty, a sheet outside
// the soil), each a --set on a shipped or test deck, refused with exit status 2, a
// message naming the key, and nothing written; and a preparation that cannot reach its
// target, which ends after its step limit.
#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/drivers/run_geospar.hpp"

namespace {

struct BadInput {
  const char* kind;     // the class of bad value
  const char* command;  // geospar's subcommand
  const char* deck;     // path from the source tree's deck folders
  const char* set;      // the --set assignment
  const char* key;      // the key the message must name
};

const std::string decks = GEOSPAR_DECKS;
const std::string test_decks = GEOSPAR_TEST_DECKS;

// Every row was found by (or belongs to a class of) tests/drivers/deck_bad_values.py.
const std::vector<BadInput> rows = {
    {"nan", "pullout", "/pullout-L-sand.toml", "pull.speed=nan", "pull.speed"},
    {"inf", "biaxial", "/biaxial-sand.toml", "biaxial.confining_stress_kPa=inf", "biaxial.confining_stress_kPa"},
    {"-inf in a vector", "run", "/disc-deposition.toml", "physics.gravity=[0.0, -inf]", "physics.gravity"},
    {"nan in a polygon", "run", "/sheet-pullout-check.toml",
     "sample[0].region=[[0.0, 0.0], [nan, 0.0], [0.4, 0.049], [0.0, 0.049]]", "sample[0].region[1]"},
    {"-inf in a list", "calibrate", "/calibrate-sand.toml", "calibration.confining_stresses_kPa=[25.0, -inf]",
     "calibration.confining_stresses_kPa[1]"},
    {"nan in an included file's key", "biaxial", "/biaxial-silt.toml", "soils.silt.porosity=nan",
     "soils.silt.porosity"},
    {"zero skin", "pullout", "/demo.toml", "physics.skin=0", "physics.skin"},
    {"zero stiffness", "biaxial", "/biaxial-sand.toml", "contacts[0].kn_kPa=0", "contacts[0].kn_kPa"},
    {"zero element length", "run", "/catenary.toml", "sheets[0].element_length=0", "sheets[0].element_length"},
    {"zero spacing", "run", "/disc-deposition.toml", "lattice[0].spacing=0", "lattice[0].spacing"},
    {"negative depth", "pullout", "/pullout-L-silt.toml", "trench.depth=-1", "trench.depth"},
    {"negative radius", "run", "/trench-backfill.toml", "sample[0].clusters.radius=-1", "sample[0].clusters.radius"},
    {"negative steps", "run", "/catenary.toml", "run.steps=-1", "run.steps"},
    {"negative time step", "run", "/sheet-pullout-check.toml", "run.dt=-1", "run.dt"},
    {"tiny time step: the pull's step count overflows", "pullout", "/demo.toml", "run.dt=1e-300", "run.dt"},
    {"tiny density: a vanishing critical time step", "run", "/disc-deposition.toml", "materials[0].density=1e-300",
     "materials[0].density"},
    {"huge pull speed", "pullout", "/demo.toml", "pull.speed=1e300", "pull.speed"},
    {"tiny pull speed: the pull's step count overflows", "pullout", "/demo.toml", "pull.speed=1e-300",
     "pull.max_displacement"},
    {"pulled beyond the sheet's length", "pullout", "/pullout-L-sand.toml", "pull.max_displacement=100",
     "pull.max_displacement"},
    {"huge box: the cluster count overflowed", "pullout", "/pullout-L-sand.toml", "box.back_length=1e300",
     "sample[0].region"},
    {"huge skin: every pair a neighbour, --check hung", "biaxial", "/biaxial-silt.toml", "physics.skin=1e300",
     "physics.skin"},
    {"huge stiffness", "run", "/trench-backfill.toml", "contacts[0].kn_kPa=1e300", "contacts[0].kn_kPa"},
    {"huge step count", "run", "/catenary.toml", "run.steps=9000000000000000000", "run.steps"},
    {"huge jitter: MPI_Abort on a cell grid too large", "run", "/disc-deposition.toml", "lattice[0].jitter=1e300",
     "lattice[0].jitter"},
    {"tiny element: the node count overflowed an int", "run", "/catenary.toml", "sheets[0].element_length=1e-9",
     "sheets[0].element_length"},
    {"tiny strain rate: the shear's step count overflows", "biaxial", "/biaxial-sand.toml",
     "biaxial.strain_rate=1e-300", "biaxial.strain_rate"},
    {"tiny layers: the layer count overflowed an int", "pullout", "/pullout-runout-sand.toml",
     "soil.layer_thickness=1e-9", "soil.layer_thickness"},
    {"huge radius: no cluster fits, the growth scale was NaN", "run", "/sheet-pullout-check.toml",
     "sample[1].clusters.radius=1e300", "sample[1].region"},
    {"huge cohesion: refused at activation only, after preparation", "pullout", "/pullout-L-silt.toml",
     "contacts[0].cohesion_normal_kPa=1e300", "physics.skin"},
    {"huge seed: cast to int64", "calibrate", "/calibrate-silt.toml", "calibration.seeds=[1e300]", "calibration.seeds"},
    {"huge gravity", "run", "/disc-deposition.toml", "physics.gravity=[0.0, -1e300]", "physics.gravity"},
    {"huge servo stress", "run", "/sheet-pullout-check.toml", "walls[3].servo.target_stress_kPa=1e300",
     "walls[3].servo.target_stress_kPa"},
    {"region outside the box", "run", "/sheet-pullout-check.toml",
     "sample[0].region=[[0.0, -0.01], [0.4, -0.01], [0.4, 0.049], [0.0, 0.049]]", "sample[0].region"},
    {"empty region", "run", "/sheet-pullout-check.toml", "sample[0].region=[[0.0, 0.0], [0.2, 0.0], [0.4, 0.0]]",
     "sample[0].region"},
    {"lattice outside the box", "run", "/disc-deposition.toml", "lattice[0].lower=[-0.1, 0.01]", "lattice[0].lower"},
    {"fill level below the region", "run", "/trench-backfill.toml", "sample[0].preparation.fill_height=-5",
     "sample[0].preparation.fill_height"},
    {"sheet outside the soil", "run", "/sheet-pullout-check.toml", "sheets[0].points=[[0.0, 5.0], [0.5, 5.0]]",
     "sheets[0].points"},
};

}  // namespace

TEST_CASE("every kind of bad value is refused by --check, naming its key, with status 2 and nothing written",
          "[drivers][deck]") {
  const std::filesystem::path scratch = geospar::test::fresh_dir("bad-input");
  std::vector<std::string> args;
  for (std::size_t k = 0; k < rows.size(); ++k)
    args.push_back(std::string(rows[k].command) + " " + decks + rows[k].deck + " --check -o '" +
                   (scratch / ("out" + std::to_string(k) + ".h5")).string() + "' --set '" + rows[k].set + "'");
  const std::vector<geospar::test::CommandResult> results = geospar::test::run_geospar_side_by_side(args, scratch);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    INFO(rows[k].kind << ": geospar " << args[k] << "\n" << results[k].output);
    CHECK(results[k].status == 2);
    CHECK_THAT(results[k].output, Catch::Matchers::Contains("geospar: error: ") &&
                                      Catch::Matchers::Contains("key '" + std::string(rows[k].key) + "'"));
    CHECK_FALSE(std::filesystem::exists(scratch / ("out" + std::to_string(k) + ".h5")));
  }
}

TEST_CASE("a preparation that cannot reach its target ends after its step limit, saying so", "[drivers][deck]") {
  const std::filesystem::path scratch = geospar::test::fresh_dir("bad-input-unreachable");
  const std::string output = geospar::test::run_geospar_ok(
      "run " + test_decks + "/compaction-box.toml --steps 0 -o '" + (scratch / "run.h5").string() +
      "' --set sample[0].preparation.settle.max_steps=30 --set sample[0].preparation.settle.unbalanced_force=1e-12");
  const std::string prepared = geospar::test::line_starting(output, "geospar prepare: sample=box");
  INFO(output);
  CHECK_THAT(prepared, Catch::Matchers::Contains("steps=30 ") && Catch::Matchers::Contains("settled=no"));
}
