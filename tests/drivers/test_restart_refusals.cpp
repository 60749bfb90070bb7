// A restart that cannot go on is refused with a message and status 2, never a crash
// (issue R1): a checkpoint of another deck or kind of run, a damaged file (cut short,
// a byte changed, random bytes, not a checkpoint, another layout, the layout of shear
// vectors), its output gone. The identities of restarts that can go on are
// tests/drivers/restart_identity.sh.
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "tests/drivers/run_geospar.hpp"

using namespace geospar;

namespace {

const std::string deck = std::string(GEOSPAR_TEST_DECKS) + "/deposition-servo.toml";

// The bytes of `from`, changed by `edit`, written to `to`.
template <class Edit>
void copy_edited(const std::filesystem::path& from, const std::filesystem::path& to, Edit edit) {
  std::ifstream in(from, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  edit(bytes);
  std::ofstream(to, std::ios::binary) << bytes;
}

void require_refused(const std::string& args, const std::string& says) {
  const test::CommandResult r = test::run_geospar(args);
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(r.output.find(says) != std::string::npos);
  CHECK(r.output.find("terminate") == std::string::npos);
}

}  // namespace

TEST_CASE("a restart that cannot go on is refused with a message and status 2", "[drivers][restart]") {
  const std::filesystem::path dir = test::fresh_dir("restart-refusals");
  const std::string out = (dir / "run.h5").string();
  test::run_geospar_ok("run " + deck + " -q -o " + out + " --checkpoint-every 1000");
  const std::filesystem::path checkpoint = dir / "run.ckpt-1000.h5";
  REQUIRE(std::filesystem::exists(checkpoint));
  const std::string restart = " -q --restart ";

  SECTION("a checkpoint of another deck, or of another kind of run") {
    require_refused("run " + deck + " --set run.steps=3000" + restart + checkpoint.string(), "of another deck");
    require_refused(
        "biaxial " + std::string(GEOSPAR_TEST_DECKS) + "/biaxial-small.toml" + restart + checkpoint.string(),
        "is of a simulation run, not a biaxial");
  }
  SECTION("a damaged checkpoint") {
    const std::filesystem::path damaged = dir / "damaged.h5";
    copy_edited(checkpoint, damaged, [](std::string& b) { b.resize(b.size() / 2); });
    require_refused("run " + deck + restart + damaged.string(), "cannot be used");
    // A byte of the stored deck changed: the HDF5 file is whole, the deck's checksum is not.
    copy_edited(checkpoint, damaged, [](std::string& b) {
      const std::size_t at = b.find("deposition under a servo wall");
      REQUIRE(at != std::string::npos);
      b[at] = 'D';
    });
    require_refused("run " + deck + restart + damaged.string(), "does not match its checksum");
    copy_edited(checkpoint, damaged, [](std::string& b) {
      std::mt19937 random(7);
      for (char& c : b) c = static_cast<char>(random());
    });
    require_refused("run " + deck + restart + damaged.string(), "cannot be used");
    require_refused("run " + deck + restart + out, "not a geospar checkpoint");
    // Another layout: the file is whole, its layout attribute another number.
    std::filesystem::copy_file(checkpoint, damaged, std::filesystem::copy_options::overwrite_existing);
    const hid_t file = H5Fopen(damaged.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const hid_t layout = H5Aopen(file, "layout", H5P_DEFAULT);
    const int other = 999;
    CHECK(H5Awrite(layout, H5T_NATIVE_INT, &other) >= 0);
    H5Aclose(layout);
    H5Fclose(file);
    require_refused("run " + deck + restart + damaged.string(), "of layout 999");
  }
  SECTION("a checkpoint of layout 2, whose histories are shear vectors, is refused by name") {
    const std::filesystem::path older = dir / "layout-2.h5";
    std::filesystem::copy_file(checkpoint, older);
    const hid_t file = H5Fopen(older.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const hid_t layout = H5Aopen(file, "layout", H5P_DEFAULT);
    const int second = 2;
    CHECK(H5Awrite(layout, H5T_NATIVE_INT, &second) >= 0);
    H5Aclose(layout);
    H5Fclose(file);
    require_refused("run " + deck + restart + older.string(), "of layout 2, whose contact histories are shear vectors");
  }
  SECTION("the run's output gone") {
    std::filesystem::remove(out);
    require_refused("run " + deck + restart + checkpoint.string(), "cannot open the run's output");
  }
}
