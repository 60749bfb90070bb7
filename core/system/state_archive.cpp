// The fields of a SystemState, one by one, in a fixed order (state_archive.hpp).
#include "core/system/state_archive.hpp"

#include <string>

#include "core/contact/bond_models.hpp"

namespace geospar::core {

namespace {

void put_params(ByteWriter& out, const ContactParams& p) {
  out.put(p.kn);
  out.put(p.ks);
  out.put(p.tan_friction);
  out.put(p.gamma_n);
  out.put(p.gamma_t);
  out.put(p.cohesion_n);
  out.put(p.cohesion_s);
  out.put(std::string(bond_model_name(p.bond_holds)));
  out.put(p.damping_ratio_n);
}

ContactParams get_params(ByteReader& in) {
  ContactParams p;
  in.get(p.kn);
  in.get(p.ks);
  in.get(p.tan_friction);
  in.get(p.gamma_n);
  in.get(p.gamma_t);
  in.get(p.cohesion_n);
  in.get(p.cohesion_s);
  std::string model;
  in.get(model);
  p.bond_holds = find_bond_model(model);
  if (p.bond_holds == nullptr) in.fail("unknown bond model '" + model + "'");
  in.get(p.damping_ratio_n);
  return p;
}

void put_table(ByteWriter& out, const ContactTable& table) {
  out.put(static_cast<std::int32_t>(table.count()));
  for (int m = 0; m < table.count(); ++m) {
    out.put(table.name(m));
    out.put(table.density(m));
  }
  for (int a = 0; a < table.count(); ++a)
    for (int b = a; b < table.count(); ++b) {
      out.put(static_cast<std::uint8_t>(table.has_pair(a, b)));
      if (table.has_pair(a, b)) put_params(out, table(a, b));
    }
}

ContactTable get_table(ByteReader& in) {
  ContactTable table;
  const auto count = in.get<std::int32_t>();
  for (int m = 0; m < count; ++m) {
    std::string name;
    in.get(name);
    table.add_material(name, in.get<double>());
  }
  for (int a = 0; a < count; ++a)
    for (int b = a; b < count; ++b)
      if (in.get<std::uint8_t>() != 0) table.set_pair(a, b, get_params(in));
  return table;
}

void put_walls(ByteWriter& out, const WallStore& walls) {
  out.put(static_cast<std::uint64_t>(walls.size()));
  for (const Wall& w : walls) {
    out.put(w.gid);
    out.put(w.name);
    out.put(w.shape);
    out.put(w.a);
    out.put(w.b);
    out.put(w.normal);
    out.put(w.length);
    out.put(w.material);
    out.put(w.motion);
    out.put(w.velocity);
    out.put(w.servo.target_stress);
    out.put(w.servo.gain);
    out.put(w.servo.integral_gain);
    out.put(w.servo.max_speed);
    out.put(w.servo.error_sum);
    out.put(static_cast<std::uint8_t>(w.formwork));
    out.put(w.removed_after);
    out.put(w.placed_after);
    out.put(w.length_from);
    out.put(w.length_to);
    out.put(w.force);
    out.put(w.stiffness);
    out.put(w.contacts);
  }
}

WallStore get_walls(ByteReader& in) {
  WallStore walls;
  const auto n = in.get<std::uint64_t>();
  if (n > in.left()) in.fail("more walls than bytes");
  walls.resize(static_cast<std::size_t>(n));
  for (Wall& w : walls) {
    in.get(w.gid);
    in.get(w.name);
    in.get(w.shape);
    in.get(w.a);
    in.get(w.b);
    in.get(w.normal);
    in.get(w.length);
    in.get(w.material);
    in.get(w.motion);
    in.get(w.velocity);
    in.get(w.servo.target_stress);
    in.get(w.servo.gain);
    in.get(w.servo.integral_gain);
    in.get(w.servo.max_speed);
    in.get(w.servo.error_sum);
    w.formwork = in.get<std::uint8_t>() != 0;
    in.get(w.removed_after);
    in.get(w.placed_after);
    in.get(w.length_from);
    in.get(w.length_to);
    in.get(w.force);
    in.get(w.stiffness);
    in.get(w.contacts);
  }
  return walls;
}

void put_chain(ByteWriter& out, const SheetChain& c) {
  out.put(c.gid);
  out.put(c.name);
  out.put(c.first_node_gid);
  out.put(c.node_count);
  out.put(c.material);
  out.put(c.stiffness);
  out.put(c.half_thickness);
  out.put(c.mass_scale);
  out.put(c.local_damping);
  out.put(static_cast<std::uint8_t>(c.pull_free_across));
  out.put(static_cast<std::uint8_t>(c.laid));
  out.put(c.laid_after);
}

SheetChain get_chain(ByteReader& in) {
  SheetChain c;
  in.get(c.gid);
  in.get(c.name);
  in.get(c.first_node_gid);
  in.get(c.node_count);
  in.get(c.material);
  in.get(c.stiffness);
  in.get(c.half_thickness);
  in.get(c.mass_scale);
  in.get(c.local_damping);
  c.pull_free_across = in.get<std::uint8_t>() != 0;
  c.laid = in.get<std::uint8_t>() != 0;
  in.get(c.laid_after);
  return c;
}

// A range [begin, end) of each field of a store, or the whole field read back.
template <class T>
std::vector<T> slice(const std::vector<T>& v, std::size_t begin, std::size_t end) {
  return std::vector<T>(v.begin() + static_cast<std::ptrdiff_t>(begin), v.begin() + static_cast<std::ptrdiff_t>(end));
}

template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

template <class T>
std::vector<T> get_vector(ByteReader& in, std::size_t expected) {
  std::vector<T> v;
  in.get(v);
  if (v.size() != expected)
    in.fail("a field of " + std::to_string(v.size()) + " entries, not " + std::to_string(expected));
  return v;
}

// The owned chain c's nodes and elements (its element_node relative to its first node).
void put_owned_chain(ByteWriter& out, const SheetStore& sheets, std::size_t c) {
  const SheetChain& chain = sheets.chains[c];
  const auto n0 = static_cast<std::size_t>(chain.node_begin), n1 = static_cast<std::size_t>(chain.node_end);
  const auto e0 = static_cast<std::size_t>(chain.element_begin), e1 = static_cast<std::size_t>(chain.element_end);
  out.put(static_cast<std::uint64_t>(c));
  out.put(slice(sheets.node_gid, n0, n1));
  out.put(slice(sheets.x, n0, n1));
  out.put(slice(sheets.v, n0, n1));
  out.put(slice(sheets.mass, n0, n1));
  out.put(slice(sheets.motion, n0, n1));
  out.put(slice(sheets.drive_velocity, n0, n1));
  out.put(slice(sheets.drive_start, n0, n1));
  out.put(slice(sheets.contact_force, n0, n1));
  out.put(slice(sheets.force, n0, n1));
  out.put(slice(sheets.reaction, n0, n1));
  out.put(slice(sheets.contact_stiffness, n0, n1));
  std::vector<std::int32_t> element_node = slice(sheets.element_node, e0, e1);
  for (std::int32_t& node : element_node) node -= chain.node_begin;
  out.put(slice(sheets.element_gid, e0, e1));
  out.put(element_node);
  out.put(slice(sheets.rest_length, e0, e1));
  out.put(slice(sheets.strain, e0, e1));
  out.put(slice(sheets.tension, e0, e1));
}

struct ChainPiece {
  std::vector<std::int64_t> node_gid;
  std::vector<Vec2> x, v;
  std::vector<double> mass;
  std::vector<NodeMotion> motion;
  std::vector<Vec2> drive_velocity;
  std::vector<double> drive_start;
  std::vector<Vec2> contact_force, force, reaction;
  std::vector<double> contact_stiffness;
  std::vector<std::int64_t> element_gid;
  std::vector<std::int32_t> element_node;
  std::vector<double> rest_length, strain, tension;
};

ChainPiece get_owned_chain(ByteReader& in, const SheetChain& chain) {
  const auto nodes = static_cast<std::size_t>(chain.node_count);
  const std::size_t elements = nodes - 1;
  ChainPiece p;
  p.node_gid = get_vector<std::int64_t>(in, nodes);
  p.x = get_vector<Vec2>(in, nodes);
  p.v = get_vector<Vec2>(in, nodes);
  p.mass = get_vector<double>(in, nodes);
  p.motion = get_vector<NodeMotion>(in, nodes);
  p.drive_velocity = get_vector<Vec2>(in, nodes);
  p.drive_start = get_vector<double>(in, nodes);
  p.contact_force = get_vector<Vec2>(in, nodes);
  p.force = get_vector<Vec2>(in, nodes);
  p.reaction = get_vector<Vec2>(in, nodes);
  p.contact_stiffness = get_vector<double>(in, nodes);
  p.element_gid = get_vector<std::int64_t>(in, elements);
  p.element_node = get_vector<std::int32_t>(in, elements);
  p.rest_length = get_vector<double>(in, elements);
  p.strain = get_vector<double>(in, elements);
  p.tension = get_vector<double>(in, elements);
  for (const std::int32_t node : p.element_node)
    if (node < 0 || static_cast<std::size_t>(node) + 1 >= nodes) in.fail("an element joins nodes the chain lacks");
  return p;
}

// Appends chain c's piece to a set-up SheetStore, the chains in their order.
void append_chain(SheetStore& sheets, std::size_t c, const ChainPiece& p) {
  SheetChain& chain = sheets.chains[c];
  chain.owned = true;
  chain.node_begin = static_cast<std::int32_t>(sheets.nodes());
  chain.node_end = chain.node_begin + chain.node_count;
  chain.element_begin = static_cast<std::int32_t>(sheets.elements());
  chain.element_end = chain.element_begin + chain.node_count - 1;
  append(sheets.node_gid, p.node_gid);
  sheets.node_chain.insert(sheets.node_chain.end(), p.node_gid.size(), static_cast<std::int32_t>(c));
  append(sheets.x, p.x);
  append(sheets.v, p.v);
  append(sheets.mass, p.mass);
  append(sheets.motion, p.motion);
  append(sheets.drive_velocity, p.drive_velocity);
  append(sheets.drive_start, p.drive_start);
  append(sheets.contact_force, p.contact_force);
  append(sheets.force, p.force);
  append(sheets.reaction, p.reaction);
  append(sheets.contact_stiffness, p.contact_stiffness);
  append(sheets.element_gid, p.element_gid);
  for (const std::int32_t node : p.element_node) sheets.element_node.push_back(chain.node_begin + node);
  sheets.element_chain.insert(sheets.element_chain.end(), p.element_gid.size(), static_cast<std::int32_t>(c));
  append(sheets.rest_length, p.rest_length);
  append(sheets.strain, p.strain);
  append(sheets.tension, p.tension);
}

}  // namespace

void write_shared_state(ByteWriter& out, const SystemState& s) {
  out.put(s.step_index());
  out.put(s.time());
  out.put(s.bonds_created);
  out.put(s.params.gravity);
  out.put(s.params.local_damping);
  out.put(s.params.skin);
  out.put(s.params.dt);
  put_table(out, s.table);
  put_walls(out, s.walls);
  put_walls(out, s.waiting_walls);
  out.put(static_cast<std::uint64_t>(s.sheets.chains.size()));
  for (const SheetChain& c : s.sheets.chains) put_chain(out, c);
}

void write_owned_state(ByteWriter& out, const SystemState& s) {
  const BodyStore& b = s.bodies;
  const std::size_t nb = s.owned_bodies, nd = s.owned_discs();
  out.put(slice(b.gid, 0, nb));
  out.put(slice(b.x, 0, nb));
  out.put(slice(b.theta, 0, nb));
  out.put(slice(b.v, 0, nb));
  out.put(slice(b.omega, 0, nb));
  out.put(slice(b.mass, 0, nb));
  out.put(slice(b.inertia, 0, nb));
  out.put(slice(b.force, 0, nb));
  out.put(slice(b.torque, 0, nb));
  out.put(slice(b.disc_count, 0, nb));
  const DiscStore& d = s.discs;
  out.put(slice(d.gid, 0, nd));
  out.put(slice(d.offset, 0, nd));
  out.put(slice(d.radius, 0, nd));
  out.put(slice(d.material, 0, nd));
  out.put(slice(d.x, 0, nd));
  // The histories as the next list build would remember them.
  ContactPairBuilder discs;
  discs.remember_touching(s.discs, s.walls, s.disc_rows(), s.wall_pairs());
  out.put(discs.remembered());
  SheetPairBuilder sheets;
  sheets.remember(s.discs, s.sheets, s.sheet_pairs());
  out.put(sheets.remembered());
  std::uint64_t owned_chains = 0;
  for (const SheetChain& c : s.sheets.chains) owned_chains += c.owned ? 1 : 0;
  out.put(owned_chains);
  for (std::size_t c = 0; c < s.sheets.chains.size(); ++c)
    if (s.sheets.chains[c].owned) put_owned_chain(out, s.sheets, c);
}

ResumedState read_state(ByteReader& shared, std::vector<ByteReader>& pieces) {
  ResumedState r;
  SystemState& s = r.setup;
  const auto step = shared.get<std::int64_t>();
  const auto time = shared.get<double>();
  s.restore_clock(step, time);
  shared.get(s.bonds_created);
  shared.get(s.params.gravity);
  shared.get(s.params.local_damping);
  shared.get(s.params.skin);
  shared.get(s.params.dt);
  s.table = get_table(shared);
  s.walls = get_walls(shared);
  s.waiting_walls = get_walls(shared);
  const auto chains = shared.get<std::uint64_t>();
  if (chains > shared.left()) shared.fail("more chains than bytes");
  for (std::uint64_t c = 0; c < chains; ++c) s.sheets.chains.push_back(get_chain(shared));
  shared.expect_end();

  std::vector<std::optional<ChainPiece>> chain_pieces(s.sheets.chains.size());
  BodyStore& b = s.bodies;
  DiscStore& d = s.discs;
  for (ByteReader& in : pieces) {
    std::vector<std::int64_t> gid;
    in.get(gid);
    const std::size_t nb = gid.size();
    append(b.gid, gid);
    append(b.x, get_vector<Vec2>(in, nb));
    append(b.theta, get_vector<double>(in, nb));
    append(b.v, get_vector<Vec2>(in, nb));
    append(b.omega, get_vector<double>(in, nb));
    append(b.mass, get_vector<double>(in, nb));
    append(b.inertia, get_vector<double>(in, nb));
    append(b.force, get_vector<Vec2>(in, nb));
    append(b.torque, get_vector<double>(in, nb));
    const std::vector<std::int32_t> counts = get_vector<std::int32_t>(in, nb);
    std::size_t nd = 0;
    for (const std::int32_t n : counts) {
      if (n < 1) in.fail("a body without a disc");
      nd += static_cast<std::size_t>(n);
    }
    if (nd > in.left()) in.fail("more discs than bytes");
    const auto first_body = static_cast<std::int32_t>(b.disc_count.size());
    auto next_disc = static_cast<std::int32_t>(d.gid.size());
    for (std::size_t k = 0; k < nb; ++k) {
      b.disc_begin.push_back(next_disc);
      b.disc_count.push_back(counts[k]);
      next_disc += counts[k];
      d.body.insert(d.body.end(), static_cast<std::size_t>(counts[k]), first_body + static_cast<std::int32_t>(k));
    }
    append(d.gid, get_vector<std::int64_t>(in, nd));
    append(d.offset, get_vector<Vec2>(in, nd));
    append(d.radius, get_vector<double>(in, nd));
    append(d.material, get_vector<std::int32_t>(in, nd));
    append(d.x, get_vector<Vec2>(in, nd));
    std::vector<KeyedHistory> disc_histories;
    in.get(disc_histories);
    append(r.contacts.discs, disc_histories);
    std::vector<KeyedSheetHistory> sheet_histories;
    in.get(sheet_histories);
    append(r.contacts.sheets, sheet_histories);
    const auto owned_chains = in.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < owned_chains; ++k) {
      const auto c = in.get<std::uint64_t>();
      if (c >= chain_pieces.size() || chain_pieces[c]) in.fail("a chain held twice or unknown");
      chain_pieces[c] = get_owned_chain(in, s.sheets.chains[c]);
    }
    in.expect_end();
  }
  for (std::size_t c = 0; c < chain_pieces.size(); ++c) {
    if (!chain_pieces[c]) shared.fail("chain '" + s.sheets.chains[c].name + "' is in no piece");
    append_chain(s.sheets, c, *chain_pieces[c]);
  }
  s.owned_bodies = b.size();
  return r;
}

}  // namespace geospar::core
