// Tests of the validated deck reader: every error kind with its exact text and line,
// unit keys, defaults in the resolved deck, overrides, nested tables and [[arrays]].
#include "io/deck/deck_reader.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>
#include <catch2/catch.hpp>

#include "tests/io/deck/deck_error_message.hpp"

using Catch::Matchers::Contains;
using geospar::io::Deck;
using geospar::io::DeckTable;
using geospar::io::Range;
using geospar::test::message_of;

namespace {

// Line 1 is the [time] header.
const std::string time_deck = R"([time]
dt = 0.001
steps = 100
)";

}  // namespace

TEST_CASE("getters read values and accept integers where reals are expected", "[deck]") {
  Deck deck = Deck::from_string(R"(name = "demo"
g = 10
ratio = 0.25
n = 7
on = true
origin = [1, 2.5]
xs = [1, 2.0, 3.5]
tags = ["a", "b"]
shape = "segment"
)",
                                "demo.toml");
  DeckTable root = deck.root();
  CHECK(root.string("name", "the run name") == "demo");
  CHECK(root.real("g", Range::positive(), "gravity in m/s^2") == 10.0);
  CHECK(root.real("ratio", Range::closed(0, 1), "a ratio") == 0.25);
  CHECK(root.integer("n", 1, 10, "a count") == 7);
  CHECK(root.boolean_or("on", false, "a switch") == true);
  CHECK(root.vec2("origin", "the origin in m") == Eigen::Vector2d(1.0, 2.5));
  CHECK(root.reals("xs", "positions in m") == std::vector<double>{1.0, 2.0, 3.5});
  CHECK(root.strings("tags", "labels") == std::vector<std::string>{"a", "b"});
  CHECK(root.choice("shape", {"line", "segment"}, "line", "the wall shape") == "segment");
  CHECK_FALSE(root.real_opt("absent", Range{}, "nothing").has_value());
  CHECK(root.has("name"));
  CHECK_FALSE(root.has("absent"));
  CHECK(deck.path() == "demo.toml");
  CHECK_NOTHROW(deck.check_all_keys_used());
}

TEST_CASE("wrong types name the expected and the given TOML type", "[deck]") {
  Deck deck = Deck::from_string(R"([time]
dt = "fast"
steps = 2.5
on = 1
origin = [1, 2, 3]
pair = [1, "a"]
xs = [1, "b"]
sub = 3
)",
                                "demo.toml");
  DeckTable time = deck.root().table("time", "time stepping");
  CHECK(message_of([&] { time.real("dt", Range::positive(), "the time step in seconds"); }) ==
        "demo.toml:2: key 'time.dt': expected a number (the time step in seconds), got string \"fast\"");
  CHECK(message_of([&] { time.integer("steps", 1, 1000000, "the number of steps"); }) ==
        "demo.toml:3: key 'time.steps': expected an integer (the number of steps), got floating-point 2.5");
  CHECK(message_of([&] { time.boolean_or("on", false, "a switch"); }) ==
        "demo.toml:4: key 'time.on': expected a boolean (a switch), got integer 1");
  CHECK(message_of([&] { time.vec2("origin", "the origin in m"); }) ==
        "demo.toml:5: key 'time.origin': expected an array of two numbers [x, y] (the origin in m), "
        "got array [ 1, 2, 3 ]");
  CHECK_THAT(message_of([&] { time.vec2("pair", "the origin in m"); }),
             Contains("demo.toml:6: key 'time.pair': expected an array of two numbers [x, y]"));
  CHECK(message_of([&] { time.reals("xs", "positions in m"); }) ==
        "demo.toml:7: key 'time.xs[1]': expected a number (positions in m), got string \"b\"");
  CHECK(message_of([&] { time.table("sub", "a sub-table"); }) ==
        "demo.toml:8: key 'time.sub': expected a table (a sub-table), got integer 3");
  CHECK(time.string("dt", "a name") == "fast");
  CHECK(message_of([&] { time.reals("dt", "positions in m"); }) ==
        "demo.toml:2: key 'time.dt': expected an array of numbers (positions in m), got string \"fast\"");
  CHECK(message_of([&] { time.strings("pair", "labels"); }) ==
        "demo.toml:6: key 'time.pair[0]': expected a string (labels), got integer 1");
  CHECK(message_of([&] { deck.root().real("time", Range{}, "a number"); }) ==
        "demo.toml:1: key 'time': expected a number (a number), got table");
  CHECK(message_of([&] { time.table_opt("on"); }) ==
        "demo.toml:4: key 'time.on': expected a table [time.on], got integer 1");
  CHECK(message_of([&] { time.string("steps", "a name"); }) ==
        "demo.toml:3: key 'time.steps': expected a string (a name), got floating-point 2.5");
}

TEST_CASE("out-of-range numbers print the range with open and closed ends", "[deck]") {
  Deck deck = Deck::from_string(R"(dt = -0.001
zero = 0
phi = 95
edge = 90
e = 1.5
n = 0
m = 11
)",
                                "demo.toml");
  DeckTable root = deck.root();
  CHECK(message_of([&] { root.real("dt", Range::positive(), "the time step in seconds"); }) ==
        "demo.toml:1: key 'dt': expected a number > 0 (the time step in seconds), got -0.001");
  CHECK(message_of([&] { root.real("zero", Range::positive(), "the time step in seconds"); }) ==
        "demo.toml:2: key 'zero': expected a number > 0 (the time step in seconds), got 0");
  CHECK(root.real("zero", Range::non_negative(), "a gap in m") == 0.0);
  CHECK(message_of([&] { root.real("dt", Range::non_negative(), "a gap in m"); }) ==
        "demo.toml:1: key 'dt': expected a number >= 0 (a gap in m), got -0.001");
  CHECK(message_of([&] { root.real("phi", Range::half_open(0, 90), "the friction angle in degrees"); }) ==
        "demo.toml:3: key 'phi': expected a number in [0, 90) (the friction angle in degrees), got 95");
  CHECK(message_of([&] { root.real("edge", Range::half_open(0, 90), "the friction angle in degrees"); }) ==
        "demo.toml:4: key 'edge': expected a number in [0, 90) (the friction angle in degrees), got 90");
  CHECK(root.real("zero", Range::half_open(0, 90), "the friction angle in degrees") == 0.0);
  CHECK(root.real("edge", Range::closed(0, 90), "an angle in degrees") == 90.0);
  CHECK(message_of([&] { root.real("e", Range::closed(0, 1), "the restitution coefficient"); }) ==
        "demo.toml:5: key 'e': expected a number in [0, 1] (the restitution coefficient), got 1.5");
  CHECK(message_of([&] {
          root.real("e", Range{0.0, 1.0, true, true}, "a fraction");
        }) == "demo.toml:5: key 'e': expected a number in (0, 1) (a fraction), got 1.5");
  CHECK(message_of([&] { root.integer("n", 1, 10, "the number of ranks"); }) ==
        "demo.toml:6: key 'n': expected an integer in [1, 10] (the number of ranks), got 0");
  CHECK(message_of([&] { root.integer_or("m", 1, 1, 10, "the number of ranks"); }) ==
        "demo.toml:7: key 'm': expected an integer in [1, 10] (the number of ranks), got 11");
}

TEST_CASE("NaN and infinity are refused by every real getter, whatever the range", "[deck]") {
  const std::string value = GENERATE(as<std::string>{}, "nan", "inf", "-inf", "+inf", "-nan");
  Deck deck = Deck::from_string("x = " + value + "\nk_kPa = " + value + "\np = [0.5, " + value + "]\nxs = [1, " +
                                    value + "]\nps = [[0, 0], [1, " + value + "]]\nbig_kPa = 1e306\n",
                                "demo.toml");
  DeckTable root = deck.root();
  INFO(value);
  for (const Range range : {Range{}, Range::positive(), Range::non_negative(), Range::closed(-1.0, 1.0)})
    CHECK_THAT(message_of([&] { root.real("x", range, "a length in m"); }),
               Contains("demo.toml:1: key 'x': expected a finite number") && Contains("(a length in m), got "));
  CHECK_THAT(message_of([&] { root.real_or("x", 1.0, Range{}, "a length"); }), Contains("key 'x': expected a finite"));
  CHECK_THAT(message_of([&] { root.real_opt("x", Range{}, "a length"); }), Contains("key 'x': expected a finite"));
  CHECK_THAT(message_of([&] { root.real_unit("k", "kPa", 1e3, Range::positive(), "a stiffness in Pa"); }),
             Contains("demo.toml:2: key 'k_kPa': expected a finite number > 0 (a stiffness in Pa, in kPa)"));
  CHECK_THAT(message_of([&] { root.vec2("p", "a point"); }),
             Contains("demo.toml:3: key 'p': expected an array of two finite numbers [x, y] (a point)"));
  CHECK_THAT(message_of([&] { root.reals("xs", "lengths"); }),
             Contains("demo.toml:4: key 'xs[1]': expected a finite number (lengths)"));
  CHECK_THAT(message_of([&] { root.points("ps", "a polygon"); }),
             Contains("demo.toml:5: key 'ps[1]': expected an array of two finite numbers"));
  // A finite value in the user's unit that overflows in SI.
  CHECK(message_of([&] { root.real_unit("big", "kPa", 1e3, Range::positive(), "a stiffness in Pa"); }) ==
        "demo.toml:6: key 'big_kPa': expected a finite number > 0 (a stiffness in Pa, in kPa), got 1e+306");
}

TEST_CASE("a missing required key is reported at its table's header", "[deck]") {
  Deck deck = Deck::from_string(R"(title = "x"

[time]
steps = 3
)",
                                "demo.toml");
  DeckTable root = deck.root();
  DeckTable time = root.table("time", "time stepping");
  CHECK(message_of([&] { time.real("dt", Range::positive(), "the time step in seconds"); }) ==
        "demo.toml:3: key 'time.dt': missing required key (the time step in seconds)");
  CHECK(message_of([&] { root.table("walls", "the walls"); }) ==
        "demo.toml:1: key 'walls': missing required key (the walls)");
  CHECK(message_of([&] { root.string("run", "the run name"); }) ==
        "demo.toml:1: key 'run': missing required key (the run name)");
  CHECK(message_of([&] { root.vec2("g", "gravity in m/s^2"); }) ==
        "demo.toml:1: key 'g': missing required key (gravity in m/s^2)");
  CHECK(message_of([&] { time.integer("n", 0, 5, "a count"); }) ==
        "demo.toml:3: key 'time.n': missing required key (a count)");
}

TEST_CASE("choice lists the accepted words", "[deck]") {
  Deck deck = Deck::from_string(R"(shape = "circle"
kind = "segmnt"
other = 3
)",
                                "demo.toml");
  DeckTable root = deck.root();
  const std::vector<std::string> shapes{"line", "segment"};
  CHECK(message_of([&] { root.choice("shape", shapes, "line", "the wall shape"); }) ==
        "demo.toml:1: key 'shape': expected one of \"line\", \"segment\" (the wall shape), got \"circle\"");
  CHECK(message_of([&] { root.choice("kind", shapes, "line", "the wall shape"); }) ==
        "demo.toml:2: key 'kind': expected one of \"line\", \"segment\" (the wall shape), got \"segmnt\"; "
        "did you mean \"segment\"?");
  CHECK(message_of([&] { root.choice("other", shapes, "line", "the wall shape"); }) ==
        "demo.toml:3: key 'other': expected one of \"line\", \"segment\" (the wall shape), got integer 3");
  CHECK(root.choice("absent", shapes, "segment", "the wall shape") == "segment");
  CHECK(message_of([&] { root.choice("required", shapes, "", "the wall shape"); }) ==
        "demo.toml:1: key 'required': missing required key (the wall shape; one of \"line\", \"segment\")");
}

TEST_CASE("unit keys convert to SI and refuse both spellings", "[deck]") {
  Deck deck = Deck::from_string(R"([a]
kn_kPa = 5

[b]
kn = 7000.0

[c]
kn = 1
kn_kPa = 2

[d]
kn_kPa = -5

[e]
)",
                                "demo.toml");
  DeckTable root = deck.root();
  const char* what = "the normal stiffness";
  CHECK(root.table("a", "a").real_unit("kn", "kPa", 1e3, Range::positive(), what) == 5000.0);
  CHECK(root.table("b", "b").real_unit("kn", "kPa", 1e3, Range::positive(), what) == 7000.0);
  CHECK(message_of([&] { root.table("c", "c").real_unit("kn", "kPa", 1e3, Range::positive(), what); }) ==
        "demo.toml:9: key 'c.kn_kPa': give either 'kn' (SI) or 'kn_kPa' (in kPa), not both "
        "(the normal stiffness)");
  CHECK(message_of([&] { root.table("d", "d").real_unit("kn", "kPa", 1e3, Range::closed(0, 1e9), what); }) ==
        "demo.toml:12: key 'd.kn_kPa': expected a number in [0, 1000000] (the normal stiffness, in kPa), got -5");
  CHECK(message_of([&] { root.table("e", "e").real_unit("kn", "kPa", 1e3, Range::positive(), what); }) ==
        "demo.toml:14: key 'e.kn': missing required key (the normal stiffness; or give 'kn_kPa' in kPa)");
  CHECK_FALSE(root.table("e", "e").real_unit_opt("kn", "kPa", 1e3, Range::positive(), what).has_value());
  // The resolved deck keeps what the user wrote.
  CHECK_THAT(deck.resolved_toml(), Contains("kn_kPa = 5"));
  // Both spellings are accepted keys of the table.
  CHECK_NOTHROW(deck.check_all_keys_used());
}

TEST_CASE("unknown keys list what the table accepts", "[deck]") {
  SECTION("a misspelt key gets a suggestion") {
    Deck deck = Deck::from_string(R"([time]
dt = 0.001
stpes = 10
)",
                                  "demo.toml");
    DeckTable time = deck.root().table("time", "time stepping");
    time.real("dt", Range::positive(), "the time step in seconds");
    time.integer_or("steps", 100, 1, 1000000, "the number of steps");
    time.real_or("safety", 0.2, Range::positive(), "the safety factor");
    CHECK(message_of([&] { deck.check_all_keys_used(); }) ==
          "demo.toml:3: key 'time.stpes': unknown key; did you mean 'steps'? this table accepts: dt, safety, steps");
  }
  SECTION("a foreign key gets only the list") {
    Deck deck = Deck::from_string(time_deck + "colour = \"red\"\n", "demo.toml");
    DeckTable time = deck.root().table("time", "time stepping");
    time.real("dt", Range::positive(), "the time step in seconds");
    time.integer("steps", 1, 1000, "the number of steps");
    CHECK(message_of([&] { deck.check_all_keys_used(); }) ==
          "demo.toml:4: key 'time.colour': unknown key; this table accepts: dt, steps");
  }
  SECTION("a misspelt table at the root") {
    Deck deck = Deck::from_string("[tiem]\ndt = 1\n", "demo.toml");
    CHECK_FALSE(deck.root().table_opt("time").has_value());
    CHECK(message_of([&] { deck.check_all_keys_used(); }) ==
          "demo.toml:1: key 'tiem': unknown key; did you mean 'time'? this table accepts: time");
  }
  SECTION("has() does not mark a key as used") {
    Deck deck = Deck::from_string(time_deck, "demo.toml");
    DeckTable root = deck.root();
    CHECK(root.has("time"));
    CHECK(message_of([&] { deck.check_all_keys_used(); }) ==
          "demo.toml:1: key 'time': unknown key; this table accepts no keys");
  }
  SECTION("a sub-table obtained counts as used, and its keys are checked") {
    Deck deck = Deck::from_string(time_deck, "demo.toml");
    DeckTable time = deck.root().table("time", "time stepping");
    time.real("dt", Range::positive(), "the time step in seconds");
    CHECK(message_of([&] { deck.check_all_keys_used(); }) ==
          "demo.toml:3: key 'time.steps': unknown key; this table accepts: dt");
    time.integer("steps", 1, 1000, "the number of steps");
    CHECK_NOTHROW(deck.check_all_keys_used());
  }
  SECTION("an unknown key given through set() names the assignment") {
    Deck deck = Deck::from_string(time_deck, "demo.toml");
    deck.set("time.dtt=1");
    DeckTable time = deck.root().table("time", "time stepping");
    time.real("dt", Range::positive(), "the time step in seconds");
    time.integer("steps", 1, 1000, "the number of steps");
    CHECK(message_of([&] { deck.check_all_keys_used(); }) ==
          "set 'time.dtt=1': key 'time.dtt': unknown key; did you mean 'dt'? this table accepts: dt, steps");
  }
  SECTION("the first unknown key in file order is reported") {
    Deck deck = Deck::from_string("zeta = 1\nalpha = 2\n", "demo.toml");
    deck.root().real_opt("beta", Range{}, "a number");
    CHECK_THAT(message_of([&] { deck.check_all_keys_used(); }), Contains("demo.toml:1: key 'zeta': unknown key"));
  }
}

TEST_CASE("nested tables and arrays of tables carry index paths", "[deck]") {
  Deck deck = Deck::from_string(R"([solver.contact]
kn = 1e6

[[walls]]
normal = [0, 1]

[[walls]]
normal = [1, 0]
point = [0, 0]

[[walls]]
normal = [1, 0, 0]
nromal = 1
)",
                                "demo.toml");
  DeckTable root = deck.root();
  DeckTable contact = root.table("solver", "solver settings").table("contact", "contact law");
  CHECK(contact.path() == "solver.contact");
  CHECK(contact.real("kn", Range::positive(), "the normal stiffness in N/m") == 1e6);
  CHECK(message_of([&] { contact.real("kt", Range::positive(), "the tangential stiffness in N/m"); }) ==
        "demo.toml:1: key 'solver.contact.kt': missing required key (the tangential stiffness in N/m)");

  std::vector<DeckTable> walls = root.array_of_tables("walls");
  REQUIRE(walls.size() == 3);
  CHECK(walls[2].path() == "walls[2]");
  CHECK(walls[0].vec2("normal", "the wall normal") == Eigen::Vector2d(0, 1));
  CHECK(walls[1].vec2("normal", "the wall normal") == Eigen::Vector2d(1, 0));
  CHECK(walls[1].vec2_or("point", Eigen::Vector2d(5, 5), "a point on the wall in m") == Eigen::Vector2d(0, 0));
  CHECK(walls[0].vec2_or("point", Eigen::Vector2d(5, 5), "a point on the wall in m") == Eigen::Vector2d(5, 5));
  CHECK(message_of([&] { walls[2].vec2("normal", "the wall normal"); }) ==
        "demo.toml:12: key 'walls[2].normal': expected an array of two numbers [x, y] (the wall normal), "
        "got array [ 1, 0, 0 ]");
  CHECK(message_of([&] { walls[1].real("kn", Range::positive(), "the wall stiffness"); }) ==
        "demo.toml:7: key 'walls[1].kn': missing required key (the wall stiffness)");
  CHECK(message_of([&] { throw walls[2].error("nromal", "custom complaint"); }) ==
        "demo.toml:13: key 'walls[2].nromal': custom complaint");
  walls[2].vec2_or("point", Eigen::Vector2d(0, 0), "a point on the wall in m");
  CHECK(message_of([&] { deck.check_all_keys_used(); }) ==
        "demo.toml:13: key 'walls[2].nromal': unknown key; did you mean 'normal'? this table accepts: normal, point");
  CHECK(root.array_of_tables("none").empty());
  CHECK(message_of([&] { contact.array_of_tables("kn"); }) ==
        "demo.toml:2: key 'solver.contact.kn': expected an array of tables [[solver.contact.kn]], got "
        "floating-point 1000000");
}

TEST_CASE("defaults appear in the resolved deck", "[deck]") {
  Deck deck = Deck::from_string(time_deck, "demo.toml");
  DeckTable root = deck.root();
  DeckTable time = root.table("time", "time stepping");
  CHECK(time.real("dt", Range::positive(), "the time step in seconds") == 0.001);
  CHECK(time.real_or("safety", 0.25, Range::positive(), "the safety factor") == 0.25);
  CHECK(time.integer_or("steps", 5, 1, 1000, "the number of steps") == 100);
  CHECK(time.integer_or("every", 10, 1, 1000, "steps between rebins") == 10);
  CHECK(time.boolean_or("verbose", true, "log every step") == true);
  CHECK(time.string_or("label", "run-1", "the run label") == "run-1");
  CHECK(time.choice("scheme", {"verlet", "euler"}, "verlet", "the integrator") == "verlet");
  CHECK(root.vec2_or("gravity", Eigen::Vector2d(0, -9.81), "gravity in m/s^2") == Eigen::Vector2d(0, -9.81));
  CHECK_NOTHROW(deck.check_all_keys_used());

  const std::string resolved = deck.resolved_toml();
  CHECK_THAT(resolved, Contains("gravity = [ 0.0, -9.81 ]"));
  CHECK_THAT(resolved, Contains("[time]\ndt = 0.001\nevery = 10\nlabel = 'run-1'\nsafety = 0.25\n"
                                "scheme = 'verlet'\nsteps = 100\nverbose = true\n"));
  Deck again = Deck::from_string(resolved, "resolved.toml");
  DeckTable t2 = again.root().table("time", "time stepping");
  CHECK(t2.real("dt", Range::positive(), "dt") == 0.001);
  CHECK(t2.integer("steps", 1, 1000, "steps") == 100);
  CHECK(t2.real("safety", Range::positive(), "safety") == 0.25);
  CHECK(t2.integer("every", 1, 1000, "every") == 10);
  CHECK(t2.string("label", "label") == "run-1");
  CHECK(t2.string("scheme", "scheme") == "verlet");
  CHECK_FALSE(t2.boolean_or("verbose", false, "verbose") == false);
  CHECK(again.root().vec2("gravity", "gravity") == Eigen::Vector2d(0, -9.81));
}

TEST_CASE("the resolved deck is valid TOML with [tables] and [[arrays]]", "[deck]") {
  Deck deck = Deck::from_string(R"(title = "it's"
n = 3
x = 2.0
[solver.contact]
kn = 1e6
[[walls]]
normal = [0, 1]
pos = { x = 0.5, y = -1.5 }
[[walls]]
normal = [1, 0]
[walls.extra]
k = 1
)",
                                "demo.toml");
  deck.root().real_or("tiny", 1e-7, Range{}, "a small number");
  const std::string expected = R"(n = 3
tiny = 1e-07
title = "it's"
x = 2.0

[solver]

[solver.contact]
kn = 1000000.0

[[walls]]
normal = [ 0, 1 ]
pos = { x = 0.5, y = -1.5 }

[[walls]]
normal = [ 1, 0 ]

[walls.extra]
k = 1
)";
  CHECK(deck.resolved_toml() == expected);
  Deck again = Deck::from_string(deck.resolved_toml(), "resolved.toml");
  CHECK(again.resolved_toml() == expected);
  CHECK(again.root().array_of_tables("walls")[1].table("extra", "extra").integer("k", 0, 9, "k") == 1);
}

TEST_CASE("resolved_toml_without() leaves out keys and tables by their dotted paths", "[deck]") {
  const Deck deck = Deck::from_string(R"(title = "t"
[pull]
speed = 0.02
max_displacement = 0.1
[pull.equilibrium]
max_steps = 10
[run]
steps = 5
)",
                                      "without.toml");
  const std::string text = deck.resolved_toml_without(
      {"pull.max_displacement", "pull.equilibrium", "run.steps", "run.missing", "absent.key", "title.not_a_table"});
  CHECK(text == "title = 't'\n\n[pull]\nspeed = 0.02\n\n[run]\n");
  CHECK_THAT(deck.resolved_toml(), Contains("max_displacement = 0.1"));  // the deck itself unchanged
}

TEST_CASE("set() overrides values before reading", "[deck]") {
  Deck deck = Deck::from_string(time_deck + "\n[[walls]]\nkn = 1.0\n", "demo.toml");
  deck.set("time.dt=0.5");
  deck.set(" time.steps = 7 ");
  deck.set("output.hdf5.every=20");  // creates intermediate tables
  deck.set("walls[0].kn = 2.5");     // into an array of tables
  deck.set("time.dt=-1");            // replaces the earlier override
  DeckTable root = deck.root();
  DeckTable time = root.table("time", "time stepping");
  CHECK(time.integer("steps", 1, 1000, "the number of steps") == 7);
  CHECK(root.table("output", "output").table("hdf5", "hdf5").integer("every", 1, 100, "every") == 20);
  CHECK(root.array_of_tables("walls")[0].real("kn", Range::positive(), "the wall stiffness") == 2.5);
  // An error in an overridden value names the assignment instead of a file line.
  CHECK(message_of([&] { time.real("dt", Range::positive(), "the time step in seconds"); }) ==
        "set 'time.dt=-1': key 'time.dt': expected a number > 0 (the time step in seconds), got -1");
  deck.set("time.dt = 2");
  CHECK(time.real("dt", Range::positive(), "the time step in seconds") == 2.0);
  CHECK_THAT(deck.resolved_toml(), Contains("dt = 2"));

  CHECK(message_of([&] { deck.set("time.dt=1x"); }) == message_of([&] { deck.set("time.dt=1x"); }));
  CHECK_THAT(message_of([&] { deck.set("time.dt=1x"); }), Contains("set 'time.dt=1x': "));
  CHECK_THAT(message_of([&] { deck.set("time.dt"); }), Contains("set 'time.dt': expected key.path=value"));
  CHECK_THAT(message_of([&] { deck.set("time.dt="); }), Contains("set 'time.dt=': no value after '='"));
  CHECK_THAT(message_of([&] { deck.set("time..dt=1"); }), Contains("set 'time..dt=1': bad key ''"));
  CHECK(message_of([&] { deck.set("time.dt.x=1"); }) == "set 'time.dt.x=1': 'time.dt' is integer 2, not a table");
  CHECK(message_of([&] { deck.set("walls[4].kn=1"); }) == "set 'walls[4].kn=1': 'walls[4]' is not a table of the deck");
  CHECK_THAT(message_of([&] { deck.set("time.dt=1\ny=2"); }), Contains("the value must be one TOML value"));
  // A failed set() leaves the value as it was.
  CHECK(time.real("dt", Range::positive(), "the time step in seconds") == 2.0);
}

TEST_CASE("TOML syntax errors give the file and line", "[deck]") {
  const std::string msg = message_of([] { Deck::from_string("[time]\ndt = 0.1\nsteps = = 3\n", "demo.toml"); });
  CHECK_THAT(msg, Contains("demo.toml:3: "));
  CHECK(msg.size() > std::string("demo.toml:3: ").size());
  CHECK_THAT(message_of([] { Deck::from_string("a = 1\na = 2\n", "dup.toml"); }), Contains("dup.toml:2: "));
}

TEST_CASE("decks are read from files", "[deck]") {
  CHECK(message_of([] { Deck::from_file("/nonexistent/geospar/deck.toml"); }) ==
        "/nonexistent/geospar/deck.toml: cannot open deck file");
  CHECK(message_of([] { Deck::from_file(std::filesystem::temp_directory_path().string()); }) ==
        std::filesystem::temp_directory_path().string() + ": cannot open deck file");

  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("geospar_test_deck_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(file);
    out << "[time]\ndt = -2\n";
  }
  Deck deck = Deck::from_file(file.string());
  CHECK(deck.path() == file.string());
  CHECK(message_of([&] { deck.root().table("time", "t").real("dt", Range::positive(), "the time step in seconds"); }) ==
        file.string() + ":2: key 'time.dt': expected a number > 0 (the time step in seconds), got -2");
  Deck moved = std::move(deck);
  CHECK(moved.root().table("time", "t").real("dt", Range{}, "the time step") == -2.0);
  std::filesystem::remove(file);
}
