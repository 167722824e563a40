/** @file core::Status and core::Result<T>: success, failure and the message. */
#include "dodge/core/result.hpp"

#include <doctest/doctest.h>
#include <string>

using namespace dodge;

namespace {
core::Result<int> half(int v) {
    if (v % 2 != 0) {
        return core::Status::fail(std::to_string(v) + " is odd");
    }
    return v / 2;
}
} // namespace

TEST_CASE("Status: success has no message, a failure keeps its own") {
    const core::Status ok;
    CHECK(ok.ok());
    CHECK(static_cast<bool>(ok));
    CHECK(ok.message().empty());
    const core::Status bad = core::Status::fail("--zones: too many");
    CHECK_FALSE(bad.ok());
    CHECK_FALSE(static_cast<bool>(bad));
    CHECK(bad.message() == "--zones: too many");
}

TEST_CASE("Result: a value or the failure's message, and back to a Status") {
    const core::Result<int> four = half(8);
    REQUIRE(four.ok());
    CHECK(*four == 4);
    CHECK(four.message().empty());
    CHECK(four.status().ok());
    const core::Result<int> odd = half(7);
    CHECK_FALSE(odd.ok());
    CHECK(odd.message() == "7 is odd");
    CHECK(odd.status().message() == "7 is odd");
    // A string value and a string message stay apart.
    const core::Result<std::string> text = std::string("value");
    REQUIRE(text.ok());
    CHECK(*text == "value");
    const core::Result<std::string> failed = core::Status::fail("why");
    CHECK_FALSE(failed.ok());
    CHECK(failed.message() == "why");
}
