// SPDX-License-Identifier: MIT
#pragma once
// Runtime error reporting: a Status (code + message) and Expected<T>, a value or a Status.
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include "fsd/core/assert.hpp"

namespace fsd {

enum class StatusCode {
  ok = 0,
  invalid_argument,   // impossible option or parameter
  parse_error,        // malformed file or message
  not_found,          // missing file, key or column
  out_of_range,       // value outside the physical/numeric limits
  out_of_order,       // timestamp older than accepted
  numerical_error,    // NaN/Inf or a failed factorisation
  unavailable,        // sensor or resource not present
  internal,
};

constexpr std::string_view to_string(StatusCode c) noexcept {
  switch (c) {
    case StatusCode::ok: return "ok";
    case StatusCode::invalid_argument: return "invalid_argument";
    case StatusCode::parse_error: return "parse_error";
    case StatusCode::not_found: return "not_found";
    case StatusCode::out_of_range: return "out_of_range";
    case StatusCode::out_of_order: return "out_of_order";
    case StatusCode::numerical_error: return "numerical_error";
    case StatusCode::unavailable: return "unavailable";
    case StatusCode::internal: return "internal";
  }
  return "unknown_status_code";
}

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status ok_status() { return {}; }

  bool ok() const noexcept { return code_ == StatusCode::ok; }
  explicit operator bool() const noexcept { return ok(); }
  StatusCode code() const noexcept { return code_; }
  const std::string& message() const noexcept { return message_; }
  std::string to_string() const {
    return ok() ? std::string("ok") : std::string(fsd::to_string(code_)) + ": " + message_;
  }

 private:
  StatusCode code_ = StatusCode::ok;
  std::string message_;
};

/// A value or the Status explaining why there is none (std::expected is C++23).
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : data_(std::move(value)) {}  // NOLINT: implicit by design
  Expected(Status error) : data_(std::move(error)) {  // NOLINT
    FSD_ASSERT(!std::get<Status>(data_).ok(), "Expected constructed from an ok Status");
  }

  bool has_value() const noexcept { return data_.index() == 0; }
  explicit operator bool() const noexcept { return has_value(); }

  T& value() & {
    FSD_ASSERT(has_value(), "Expected::value() on an error");
    return std::get<T>(data_);
  }
  const T& value() const& {
    FSD_ASSERT(has_value(), "Expected::value() on an error");
    return std::get<T>(data_);
  }
  T&& value() && {
    FSD_ASSERT(has_value(), "Expected::value() on an error");
    return std::get<T>(std::move(data_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Status& error() const {
    FSD_ASSERT(!has_value(), "Expected::error() on a value");
    return std::get<Status>(data_);
  }

 private:
  std::variant<T, Status> data_;
};

}  // namespace fsd
