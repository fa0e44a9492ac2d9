// SPDX-License-Identifier: MIT
#pragma once
// OptionCheck: the body of an Options::valid(why). Each check names its field, so an
// invalid option is reported as "mapping.max_speed_mps must be finite and > 0"; the first
// failure is kept.
//
//   bool valid(std::string* why) const {
//     return OptionCheck(why, "mapping.").positive("max_speed_mps", max_speed_mps)
//                                        .in_range("fraction", fraction, 0.0, 1.0).ok();
//   }
#include <cmath>
#include <string>
#include <string_view>

namespace fsd {

class OptionCheck {
 public:
  /// `prefix` is put before every field name (a group: "mapping.").
  explicit OptionCheck(std::string* why, std::string_view prefix = {}) : why_(why), prefix_(prefix) {}

  /// finite and > 0
  OptionCheck& positive(std::string_view field, double v) { return check(std::isfinite(v) && v > 0.0, field, "must be finite and > 0"); }
  /// finite and >= 0
  OptionCheck& non_negative(std::string_view field, double v) {
    return check(std::isfinite(v) && v >= 0.0, field, "must be finite and >= 0");
  }
  /// finite and >= lo
  OptionCheck& at_least(std::string_view field, double v, double lo) {
    return check(std::isfinite(v) && v >= lo, field, "must be finite and >= " + number(lo));
  }
  /// finite and in [lo, hi]
  OptionCheck& in_range(std::string_view field, double v, double lo, double hi) {
    return check(std::isfinite(v) && v >= lo && v <= hi, field, "must be in [" + number(lo) + ", " + number(hi) + "]");
  }
  /// A rule between fields: `message` says it in full (without the prefix).
  OptionCheck& require(bool holds, std::string_view message) {
    if (ok_ && !holds) fail(std::string(message));
    return *this;
  }
  /// A nested options struct's own valid(why); its message gets this check's prefix.
  template <typename Options>
  OptionCheck& nested(const Options& o) {
    return satisfies([&o](std::string* w) { return o.valid(w); });
  }
  /// Any check of the form bool(std::string* why), run only while every check before it
  /// passed; its message gets this check's prefix.
  template <typename Check>
  OptionCheck& satisfies(Check&& check) {
    if (!ok_) return *this;
    std::string inner;
    if (!check(&inner)) fail(prefix_ + inner);
    return *this;
  }
  bool ok() const noexcept { return ok_; }

 private:
  OptionCheck& check(bool holds, std::string_view field, const std::string& rule) {
    if (ok_ && !holds) fail(prefix_ + std::string(field) + " " + rule);
    return *this;
  }
  void fail(std::string message) {
    ok_ = false;
    if (why_) *why_ = std::move(message);
  }
  static std::string number(double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }

  std::string* why_;
  std::string prefix_;
  bool ok_ = true;
};

}  // namespace fsd
