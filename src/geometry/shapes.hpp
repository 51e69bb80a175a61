// The shapes a case file fills with particles or lines with walls: a polygon (Boost.Geometry: an
// exact point-in-polygon test and a validity check), a disc, and the regions below and above a
// bed profile z(x). Each answers `contains` for a lattice point and gives its bounding box.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/neighbour_grid.hpp"
#include "core/vec.hpp"

namespace sedsph::geometry {

class Polygon {
 public:
  // The points in order (either orientation; closed implicitly). Throws std::invalid_argument
  // naming what is wrong: fewer than three points, zero area, or edges that cross.
  explicit Polygon(const std::vector<Vec>& points);
  ~Polygon();
  Polygon(Polygon&&) noexcept;
  Polygon& operator=(Polygon&&) noexcept;
  bool contains(const Vec& x) const;  // strictly inside
  double area() const;
  Box bounds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct Disc {
  Vec centre;
  double radius = 0;
  bool contains(const Vec& x) const { return norm(x - centre) < radius; }
  Box bounds() const { return {centre - Vec{{radius, radius}}, centre + Vec{{radius, radius}}}; }
};

// A bed profile z(x): points with x strictly increasing (throws std::invalid_argument naming the
// first that is not), linear between them; `below` the region bottom < z < z_bed(x), else
// z_bed(x) < z < top, both for x within the profile.
struct ProfileRegion {
  std::vector<Vec> profile;
  bool below = true;
  double limit = 0;  // the bottom (below) or the top (above)
  static void check(const std::vector<Vec>& profile);
  double z_bed(double x) const;
  bool contains(const Vec& x) const;
  Box bounds() const;
};

// The points of a circle of radius r about c, about `spacing` apart, clockwise: a closed wall
// polyline with the fluid on its left, i.e. outside.
std::vector<Vec> circle_polyline(const Vec& c, double r, double spacing);

}  // namespace sedsph::geometry
