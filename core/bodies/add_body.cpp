// Mass properties of a rigid set of discs (their union, lenses removed) and
// appending the body to the stores.
#include "core/bodies/add_body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace geospar::core {

namespace {

// Segment of a circle of radius r cut by a chord at signed distance h from the
// centre (half-chord c = √(r² − h²)): area, first moment towards the chord and polar
// second moment about the centre, as in add_body.hpp. α = atan2(c, h) rather than
// acos(h/r), which loses all digits of a thin segment (h/r rounds to 1, α to 0).
struct Segment {
  double area;
  double moment;
  double polar;
};

Segment circular_segment(double r, double h, double c) {
  const double alpha = std::atan2(c, h);
  const double c3 = c * c * c;
  return {r * r * alpha - c * h, 2.0 / 3.0 * c3, 0.5 * r * r * r * r * alpha - (0.5 * c * h * h * h + c3 * h / 6.0)};
}

// An overlapping pair of discs i < j of one body: its lens in the frame of disc i
// and the unit vector from the centre of i towards that of j.
struct Overlap {
  std::size_t i;
  std::size_t j;
  DiscLens lens;
  Vec2 axis;
};

std::string gid_text(const DiscSpec& d) { return "disc " + std::to_string(d.gid); }

// The overlapping pairs of the body, after checking the pair and triple contracts
// of mass_properties.
std::vector<Overlap> overlaps(std::span<const DiscSpec> discs, const ContactTable& table) {
  std::vector<Overlap> out;
  for (std::size_t i = 0; i < discs.size(); ++i)
    for (std::size_t j = i + 1; j < discs.size(); ++j) {
      const DiscSpec& a = discs[i];
      const DiscSpec& b = discs[j];
      const Vec2 ab = b.centre - a.centre;
      const double d = ab.norm();
      if (!(d > std::abs(a.radius - b.radius))) {
        std::ostringstream msg;
        msg << (a.radius >= b.radius ? gid_text(b) + " lies inside " + gid_text(a)
                                     : gid_text(a) + " lies inside " + gid_text(b))
            << " of one body (radii " << a.radius << " m and " << b.radius << " m, centres " << d << " m apart)";
        throw std::invalid_argument(msg.str());
      }
      if (d >= a.radius + b.radius) continue;
      if (table.density(a.material) != table.density(b.material)) {
        std::ostringstream msg;
        msg << gid_text(a) << " (density " << table.density(a.material) << " kg/m³) and " << gid_text(b) << " (density "
            << table.density(b.material) << " kg/m³) of one body overlap: overlapping discs must share a density";
        throw std::invalid_argument(msg.str());
      }
      out.push_back({i, j, disc_lens(a.radius, b.radius, d), ab / d});
    }
  // A triple region has a corner where two of its circles cross strictly inside the
  // third disc; every overlapping pair is tried against every other disc.
  const auto overlapping = [&](std::size_t p, std::size_t q) {
    return (discs[p].centre - discs[q].centre).norm() < discs[p].radius + discs[q].radius;
  };
  for (const Overlap& o : out) {
    const DiscSpec& a = discs[o.i];
    const DiscSpec& b = discs[o.j];
    const double d = (b.centre - a.centre).norm();
    const double h = (d * d + a.radius * a.radius - b.radius * b.radius) / (2.0 * d);
    const double c = std::sqrt(std::max(0.0, a.radius * a.radius - h * h));
    const Vec2 normal(-o.axis.y(), o.axis.x());
    for (std::size_t k = 0; k < discs.size(); ++k) {
      if (k == o.i || k == o.j || !overlapping(k, o.i) || !overlapping(k, o.j)) continue;
      for (const double side : {-1.0, 1.0}) {
        const Vec2 corner = a.centre + h * o.axis + side * c * normal;
        if ((corner - discs[k].centre).norm() < discs[k].radius) {
          std::ostringstream msg;
          msg << gid_text(a) << ", " << gid_text(b) << " and " << gid_text(discs[k])
              << " of one body share a region: the union is exact only when no point lies inside three discs";
          throw std::invalid_argument(msg.str());
        }
      }
    }
  }
  return out;
}

}  // namespace

DiscLens disc_lens(double r1, double r2, double d) {
  if (!(r1 > 0.0) || !(r2 > 0.0) || !(d > std::abs(r1 - r2))) {
    std::ostringstream msg;
    msg << "lens of discs of radii " << r1 << " m and " << r2 << " m with centres " << d
        << " m apart: radii must be > 0 and neither disc inside the other";
    throw std::invalid_argument(msg.str());
  }
  if (d >= r1 + r2) return {};
  const double h1 = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
  const double h2 = d - h1;
  const double c = std::sqrt(std::max(0.0, r1 * r1 - h1 * h1));
  const Segment s1 = circular_segment(r1, h1, c);
  const Segment s2 = circular_segment(r2, h2, c);
  // Segment 2 has first moment −(2/3)·c³ along x about its own centre (d, 0).
  return {s1.area + s2.area, d * s2.area, s1.polar + s2.polar - 2.0 * d * s2.moment + d * d * s2.area};
}

BodyMassProperties mass_properties(std::span<const DiscSpec> discs, const ContactTable& table) {
  for (const DiscSpec& d : discs) {
    if (!(d.radius > 0.0)) {
      std::ostringstream msg;
      msg << "radius " << d.radius << " m of " << gid_text(d) << " must be > 0";
      throw std::invalid_argument(msg.str());
    }
    if (d.material < 0 || d.material >= table.count()) {
      std::ostringstream msg;
      msg << "material " << d.material << " of " << gid_text(d) << " is not a row of the contact table ("
          << table.count() << " materials)";
      throw std::invalid_argument(msg.str());
    }
  }
  if (discs.empty()) throw std::invalid_argument("a body needs at least one disc");
  const std::vector<Overlap> lenses = overlaps(discs, table);
  // Moments about the first centre: the body's size, not its distance from the origin.
  const Vec2 origin = discs.front().centre;
  BodyMassProperties p;
  Vec2 first = Vec2::Zero();
  for (const DiscSpec& d : discs) {
    const double m = table.density(d.material) * std::numbers::pi * d.radius * d.radius;
    p.mass += m;
    first += m * (d.centre - origin);
  }
  for (const Overlap& o : lenses) {
    const double rho = table.density(discs[o.i].material);
    p.mass -= rho * o.lens.area;
    first -= rho * (o.lens.moment * o.axis + o.lens.area * (discs[o.i].centre - origin));
  }
  if (!(p.mass > 0.0)) {
    std::ostringstream msg;
    msg << "body of " << discs.size() << " discs from " << gid_text(discs.front()) << " has mass " << p.mass
        << " kg/m: it needs a disc of positive density";
    throw std::invalid_argument(msg.str());
  }
  p.centroid = discs.size() == 1 ? origin : Vec2(origin + first / p.mass);
  for (const DiscSpec& d : discs) {
    const double m = table.density(d.material) * std::numbers::pi * d.radius * d.radius;
    p.inertia += 0.5 * m * d.radius * d.radius + m * (d.centre - p.centroid).squaredNorm();
  }
  // Polar moment about g of a lens known about the centre c of disc i:
  // J_g = J_c + 2·(c − g)·S_c + A·|c − g|², S_c = moment·axis.
  for (const Overlap& o : lenses) {
    const double rho = table.density(discs[o.i].material);
    const Vec2 cg = discs[o.i].centre - p.centroid;
    p.inertia -= rho * (o.lens.polar + 2.0 * o.lens.moment * cg.dot(o.axis) + o.lens.area * cg.squaredNorm());
  }
  return p;
}

std::int32_t add_body(BodyStore& bodies, DiscStore& discs, std::int64_t gid, std::span<const DiscSpec> specs,
                      const ContactTable& table) {
  const BodyMassProperties p = mass_properties(specs, table);
  const std::size_t k = bodies.size();
  bodies.resize(k + 1);
  bodies.gid[k] = gid;
  bodies.x[k] = p.centroid;
  bodies.mass[k] = p.mass;
  bodies.inertia[k] = p.inertia;
  bodies.disc_begin[k] = static_cast<std::int32_t>(discs.size());
  bodies.disc_count[k] = static_cast<std::int32_t>(specs.size());
  for (const DiscSpec& d : specs) {
    const std::size_t i = discs.size();
    discs.resize(i + 1);
    discs.gid[i] = d.gid;
    discs.body[i] = static_cast<std::int32_t>(k);
    discs.offset[i] = d.centre - p.centroid;
    discs.radius[i] = d.radius;
    discs.material[i] = d.material;
    discs.x[i] = d.centre;
  }
  return static_cast<std::int32_t>(k);
}

}  // namespace geospar::core
