#pragma once
/// @file expected.hpp
/// The return type of every public function of asvp_data: a value or an error message.
/// No function of the data library throws; failures come back as an Expected holding the error.

#include <string>
#include <utility>
#include <variant>

namespace asvp::data {

/// What went wrong: a one-line message that names the offending field, line, element or file,
/// e.g. "ego.speed: expected a number, got string \"fast\"".
struct Error {
  std::string message; ///< Human-readable, names where the problem is.
};

/// Either a T or an Error (a small stand-in for C++23 std::expected).
///
///   asvp::data::Expected<Snapshot> r = asvp::data::parse_snapshot(text);
///   if (!r) { std::cerr << r.error().message; return 2; }
///   const Snapshot& snap = *r;
template <class T>
class Expected {
public:
  Expected(T value) : v_(std::in_place_index<0>, std::move(value)) {}   // NOLINT: implicit by design
  Expected(Error error) : v_(std::in_place_index<1>, std::move(error)) {} // NOLINT: implicit by design

  [[nodiscard]] bool has_value() const { return v_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  /// @pre has_value()
  [[nodiscard]] T& value() & { return std::get<0>(v_); }
  [[nodiscard]] const T& value() const& { return std::get<0>(v_); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  /// @pre !has_value()
  [[nodiscard]] const Error& error() const { return std::get<1>(v_); }

private:
  std::variant<T, Error> v_;
};

/// The value of an Expected that carries no data ("it worked").
struct Unit {};

/// Convenience: an Error from a message.
[[nodiscard]] inline Error make_error(std::string message) { return Error{std::move(message)}; }

}  // namespace asvp::data
