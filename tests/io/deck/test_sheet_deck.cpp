// [[sheets]] decks: a sheet laid along its polyline with the deck's J, areal mass,
// thickness and mass scale; fixed nodes and the pulled head (held until the pulls
// are armed, then driven after its delay); mistakes named by key.
#include <catch2/catch.hpp>

#include "core/sheets/element_forces.hpp"
#include "io/deck/sheet_deck.hpp"

using namespace geospar;

namespace {

const char* materials = R"(
[[materials]]
name = "sand"
density = 2650.0

[[materials]]
name = "geotextile"
wall = true
)";

void read(const std::string& sheets, core::SystemState& s) {
  io::Deck deck = io::Deck::from_string(std::string(materials) + sheets, "sheets.toml");
  const io::DeckTable root = deck.root();
  for (const io::DeckTable& m : root.array_of_tables("materials"))
    s.table.add_material(m.string("name", ""), m.boolean_or("wall", false, "") ? 0.0 : m.real("density", {}, ""));
  io::add_sheets(io::read_sheets(root, s.table), s.sheets);
  deck.check_all_keys_used();
}

}  // namespace

TEST_CASE("a [[sheets]] table lays a chain with its fixed and pulled nodes", "[deck][sheets]") {
  core::SystemState s;
  read(R"(
[[sheets]]
name = "anchor"
material = "geotextile"
points = [[0.0, 0.3], [1.0, 0.3], [1.0, 0.0]]
element_length = 0.1
stiffness_kN_m = 500.0
areal_mass = 0.4
thickness = 0.002
mass_scale = 10.0
local_damping = 0.0
fixed_nodes = [-1]
[sheets.pull]
node = 0
velocity = [-0.001, 0.0]
start_after = 0.5
)",
       s);
  const core::SheetStore& sh = s.sheets;
  REQUIRE(sh.chains.size() == 1);
  CHECK(sh.chains[0].name == "anchor");
  CHECK(sh.nodes() == 14);  // 10 + 3 elements
  CHECK(sh.chains[0].stiffness == Approx(5.0e5));
  CHECK(sh.chains[0].half_thickness == Approx(0.001));
  CHECK(sh.mass[1] == Approx(10.0 * 0.4 * 0.1));
  CHECK(sh.chains[0].local_damping == 0.0);  // its own α, whatever the run's
  CHECK(sh.motion.back() == core::NodeMotion::fixed);
  CHECK(sh.motion.front() == core::NodeMotion::fixed);  // held until the pulls are armed
  CHECK(sh.drive_velocity.front() == core::Vec2(-0.001, 0.0));
  core::SheetStore armed = sh;
  CHECK(core::start_pulls(armed, 2.0) == 1);
  CHECK(armed.motion.front() == core::NodeMotion::driven);
  CHECK(armed.drive_start.front() == Approx(2.5));
  CHECK(armed.motion.back() == core::NodeMotion::fixed);  // a fixed node without a drive stays fixed
}

TEST_CASE("a sheet held while preparing keeps its shape until the pulls start, then is free", "[deck][sheets]") {
  core::SystemState s;
  read(R"(
[[sheets]]
material = "geotextile"
points = [[0.0, 0.3], [0.4, 0.3]]
element_length = 0.1
stiffness = 1.0e5
areal_mass = 0.4
fixed_nodes = [-1]
held_while_preparing = true
[sheets.pull]
node = 0
velocity = [-0.001, 0.0]
)",
       s);
  core::SheetStore& sh = s.sheets;
  REQUIRE(sh.nodes() == 5);
  CHECK(sh.motion[2] == core::NodeMotion::held);
  CHECK_FALSE(sh.chains[0].local_damping);  // the run's α
  const core::Vec2 laid = sh.x[2];
  core::update_element_tensions(sh);
  core::sum_node_forces(sh, core::Vec2(0.0, -9.81));
  core::integrate_nodes(sh, 0.0, 1e-3, 0.0);
  CHECK(sh.x[2] == laid);                                  // held: it does not sag
  CHECK(sh.reaction[2].y() == Approx(sh.mass[2] * 9.81));  // the force that holds it up
  CHECK(core::start_pulls(sh, 1.0) == 1);
  CHECK(sh.motion[2] == core::NodeMotion::free);
  CHECK(sh.motion[0] == core::NodeMotion::driven);
  CHECK(sh.motion[4] == core::NodeMotion::fixed);
  core::sum_node_forces(sh, core::Vec2(0.0, -9.81));
  core::integrate_nodes(sh, 0.0, 1e-3, 1.0);
  CHECK(sh.x[2].y() < laid.y());  // free: it falls
}

TEST_CASE("sheet deck mistakes are named by key", "[deck][sheets]") {
  struct Case {
    const char* table;
    const char* message;
  };
  const Case cases[] = {
      {R"(material = "sand")", "a material without density"},
      {R"(material = "clay")", "unknown material 'clay'"},
      {R"(material = "geotextile"
fixed_nodes = [3])",
       "key 'sheets[0].fixed_nodes'"},
      {R"(material = "geotextile"
[sheets.pull]
node = 0
velocity = [0.0, 0.0])",
       "must not be zero"},
      {R"(material = "geotextile"
local_damping = 1.0)",
       "key 'sheets[0].local_damping'"},
  };
  for (const Case& c : cases) {
    core::SystemState s;
    const std::string deck = std::string(
                                 "[[sheets]]\npoints = [[0.0, 0.0], [0.2, 0.0]]\nelement_length = 0.1\n"
                                 "stiffness_kN_m = 100.0\nareal_mass = 0.5\n") +
                             c.table + "\n";
    INFO(deck);
    CHECK_THROWS_WITH(read(deck, s), Catch::Matchers::Contains(c.message));
  }
}
