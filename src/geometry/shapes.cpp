#include "geometry/shapes.hpp"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sedsph::geometry {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint>;

struct Polygon::Impl {
  BPolygon poly;
  Box box;
};

Polygon::Polygon(const std::vector<Vec>& points) : impl_(std::make_unique<Impl>()) {
  if (points.size() < 3) throw std::invalid_argument("a polygon needs at least three points");
  for (const Vec& p : points) bg::append(impl_->poly.outer(), BPoint(p[0], p[1]));
  bg::correct(impl_->poly);  // closes the ring and orders it as Boost.Geometry expects
  std::string why;
  if (!bg::is_valid(impl_->poly, why)) {
    if (bg::area(impl_->poly) == 0) throw std::invalid_argument("the polygon has no area");
    throw std::invalid_argument("the polygon is not simple (its edges cross or touch): " + why);
  }
  bg::model::box<BPoint> b;
  bg::envelope(impl_->poly, b);
  impl_->box = {Vec{{b.min_corner().x(), b.min_corner().y()}},
                Vec{{b.max_corner().x(), b.max_corner().y()}}};
}
Polygon::~Polygon() = default;
Polygon::Polygon(Polygon&&) noexcept = default;
Polygon& Polygon::operator=(Polygon&&) noexcept = default;

bool Polygon::contains(const Vec& x) const { return bg::within(BPoint(x[0], x[1]), impl_->poly); }
double Polygon::area() const { return std::fabs(bg::area(impl_->poly)); }
Box Polygon::bounds() const { return impl_->box; }

void ProfileRegion::check(const std::vector<Vec>& profile) {
  if (profile.size() < 2) throw std::invalid_argument("a profile needs at least two points");
  for (std::size_t k = 1; k < profile.size(); ++k)
    if (!(profile[k][0] > profile[k - 1][0]))
      throw std::invalid_argument("point " + std::to_string(k + 1) +
                                  " of the profile: x must increase strictly");
}

double ProfileRegion::z_bed(double x) const {
  const auto it = std::upper_bound(profile.begin(), profile.end(), x,
                                   [](double v, const Vec& p) { return v < p[0]; });
  if (it == profile.begin()) return profile.front()[1];
  if (it == profile.end()) return profile.back()[1];
  const Vec &a = *std::prev(it), &b = *it;
  return a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]);
}

bool ProfileRegion::contains(const Vec& x) const {
  if (!(x[0] > profile.front()[0] && x[0] < profile.back()[0])) return false;
  const double zb = z_bed(x[0]);
  return below ? (x[1] > limit && x[1] < zb) : (x[1] > zb && x[1] < limit);
}

Box ProfileRegion::bounds() const {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const Vec& p : profile) {
    lo = std::min(lo, p[1]);
    hi = std::max(hi, p[1]);
  }
  return {Vec{{profile.front()[0], below ? limit : lo}},
          Vec{{profile.back()[0], below ? hi : limit}}};
}

std::vector<Vec> circle_polyline(const Vec& c, double r, double spacing) {
  const int n = std::max(8, static_cast<int>(std::lround(2 * std::numbers::pi * r / spacing)));
  std::vector<Vec> pts;
  for (int k = 0; k < n; ++k) {
    const double a = -2 * std::numbers::pi * k / n;  // clockwise
    pts.push_back(c + Vec{{r * std::cos(a), r * std::sin(a)}});
  }
  return pts;
}

}  // namespace sedsph::geometry
