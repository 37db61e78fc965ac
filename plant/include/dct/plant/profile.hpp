#pragma once
// A piecewise-linear function of time: the one profile type of every scenario (the SIL's driver
// inputs and dct-plant-sim's open-loop actuators), so both read and evaluate profiles alike.

#include <utility>
#include <vector>

namespace dct::plant {

// Points are (time_s, value) with strictly increasing times; the value is held constant before
// the first and after the last point. An empty profile is 0 everywhere.
class Profile {
 public:
  struct Point {
    double time_s;
    double value;
  };
  Profile() = default;
  explicit Profile(std::vector<Point> points) : points_(std::move(points)) {}

  [[nodiscard]] double At(double time_s) const;
  [[nodiscard]] const std::vector<Point>& points() const { return points_; }

 private:
  std::vector<Point> points_;
};

}  // namespace dct::plant
