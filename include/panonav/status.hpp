// SPDX-License-Identifier: Apache-2.0
// Errors as values: every public function returns Status or Result<T>; nothing throws across
// the public API. A Status carries a code and a human message naming what was wrong.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace panonav {

enum class StatusCode : std::uint8_t {
  kOk = 0,
  kInvalidArgument,     // a caller-supplied value is out of range or malformed
  kNotFound,            // a file, tensor or key does not exist
  kDataLoss,            // a file is truncated or corrupt
  kUnsupported,         // valid input that this build or CPU cannot handle
  kResourceExhausted,   // an arena or buffer is too small
  kFailedPrecondition,  // called in the wrong state
  kIoError,             // the operating system refused a read or write
  kInternal,
  kDeadlineExceeded,  // nothing arrived within the time allowed (a camera frame, say)
  kEndOfStream,       // a finite source has delivered everything (a replay's last frame)
};

const char* status_code_name(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok() { return Status(); }
  bool is_ok() const { return code_ == StatusCode::kOk; }
  explicit operator bool() const { return is_ok(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "InvalidArgument: message", or "OK".
  std::string to_string() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status invalid_argument(std::string m) {
  return {StatusCode::kInvalidArgument, std::move(m)};
}
inline Status not_found(std::string m) {
  return {StatusCode::kNotFound, std::move(m)};
}
inline Status data_loss(std::string m) {
  return {StatusCode::kDataLoss, std::move(m)};
}
inline Status unsupported(std::string m) {
  return {StatusCode::kUnsupported, std::move(m)};
}
inline Status resource_exhausted(std::string m) {
  return {StatusCode::kResourceExhausted, std::move(m)};
}
inline Status failed_precondition(std::string m) {
  return {StatusCode::kFailedPrecondition, std::move(m)};
}
inline Status io_error(std::string m) {
  return {StatusCode::kIoError, std::move(m)};
}
inline Status internal_error(std::string m) {
  return {StatusCode::kInternal, std::move(m)};
}
inline Status deadline_exceeded(std::string m) {
  return {StatusCode::kDeadlineExceeded, std::move(m)};
}
inline Status end_of_stream(std::string m) {
  return {StatusCode::kEndOfStream, std::move(m)};
}

// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}         // NOLINT(google-explicit-constructor)
  Result(Status status) : v_(std::move(status)) {}  // NOLINT(google-explicit-constructor)

  bool is_ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return is_ok(); }
  const Status& status() const {
    static const Status kOk;
    return is_ok() ? kOk : std::get<Status>(v_);
  }
  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace panonav

#define PANONAV_CONCAT_INNER(a, b) a##b
#define PANONAV_CONCAT(a, b) PANONAV_CONCAT_INNER(a, b)

// Returns the Status from the enclosing function if `expr` is not OK.
#define PANONAV_RETURN_IF_ERROR(expr)                     \
  do {                                                    \
    ::panonav::Status panonav_status_ = (expr);           \
    if (!panonav_status_.is_ok()) return panonav_status_; \
  } while (0)

// `PANONAV_ASSIGN_OR_RETURN(auto x, make())`: binds the value or returns the Status.
#define PANONAV_ASSIGN_OR_RETURN(lhs, expr) \
  PANONAV_ASSIGN_OR_RETURN_IMPL(PANONAV_CONCAT(panonav_result_, __LINE__), lhs, expr)
#define PANONAV_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                                  \
  if (!tmp.is_ok()) return tmp.status();              \
  lhs = std::move(tmp).value()
