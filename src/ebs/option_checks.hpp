#pragma once
// Small helpers the EBS options' valid(why) functions share (internal).
#include <cmath>
#include <string>

namespace fsd::ebs::detail {

inline bool pos(double v) { return std::isfinite(v) && v > 0.0; }

inline bool fail_why(std::string* why, const char* msg) {
  if (why) *why = msg;
  return false;
}

}  // namespace fsd::ebs::detail
