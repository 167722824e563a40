/**
 * The one result type of fallible operations (issue 14): `Status` (done, or why not) and
 * `Result<T>` (a value, or why not). Both are [[nodiscard]], so an error cannot be dropped by
 * accident. The message reads like the rest of the sentence after "dodgeball: " ("--zones: 30
 * zones per side do not fit ..."); the caller adds the prefix and picks the exit status.
 * (std::expected would do, but GCC 12 has it in C++23 mode only.)
 */
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace dodge::core {

class [[nodiscard]] Status {
public:
    Status() = default; ///< success
    static Status fail(std::string message) {
        Status s;
        s.error_ = std::move(message);
        return s;
    }
    bool ok() const { return !error_.has_value(); }
    explicit operator bool() const { return ok(); }
    /** Why it failed; "" on success. */
    const std::string& message() const {
        static const std::string none;
        return error_ ? *error_ : none;
    }

private:
    std::optional<std::string> error_;
};

template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}       // NOLINT: implicit
    Result(Status failed) : v_(std::in_place_index<1>, failed.message()) {} // NOLINT: implicit
    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }
    T& value() & { return std::get<0>(v_); }
    const T& value() const& { return std::get<0>(v_); }
    T&& value() && { return std::get<0>(std::move(v_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    /** Why it failed; "" on success. */
    const std::string& message() const {
        static const std::string none;
        return ok() ? none : std::get<1>(v_);
    }
    Status status() const { return ok() ? Status() : Status::fail(message()); }

private:
    std::variant<T, std::string> v_;
};

} // namespace dodge::core
