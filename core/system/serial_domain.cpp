// The single-rank Domain: ownership of everything, and collectives that do nothing.
#include "core/system/serial_domain.hpp"

#include <cstdio>

#include <stdexcept>

#include "core/storage/rigid_layout.hpp"

namespace geospar::core {

void SerialDomain::decompose(SystemState& s) {
  s.owned_bodies = s.bodies.size();
  for (SheetChain& c : s.sheets.chains) c.owned = true;
}

void SerialDomain::insert_owned(SystemState& s, SystemState& incoming) {
  if (s.bodies.size() != s.owned_bodies) throw std::logic_error("insert_owned: drop the ghosts first");
  for (std::size_t k = 0; k < incoming.bodies.size(); ++k)
    append_body(s.bodies, s.discs, incoming.bodies, incoming.discs, k);
  s.owned_bodies = s.bodies.size();
}

void SerialDomain::report_local(const std::string& what, std::int64_t step, std::int64_t gid) const {
  std::fprintf(stderr, "geospar: rank 0, step %lld, gid %lld: %s\n", static_cast<long long>(step),
               static_cast<long long>(gid), what.c_str());
}

Engine serial_engine(SystemState setup) {
  Engine engine(std::move(setup), std::make_unique<SerialDomain>());
  engine.prepare();
  return engine;
}

}  // namespace geospar::core
