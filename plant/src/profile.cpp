#include "dct/plant/profile.hpp"

#include <algorithm>

namespace dct::plant {

double Profile::At(double time_s) const {
  if (points_.empty()) return 0.0;
  if (time_s <= points_.front().time_s) return points_.front().value;
  if (time_s >= points_.back().time_s) return points_.back().value;
  const auto upper = std::upper_bound(points_.begin(), points_.end(), time_s,
                                      [](double t, const Point& p) { return t < p.time_s; });
  const Point& b = *upper;
  const Point& a = *(upper - 1);
  const double f = (time_s - a.time_s) / (b.time_s - a.time_s);
  return a.value + f * (b.value - a.value);
}

}  // namespace dct::plant
