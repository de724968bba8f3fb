// Test helper shared by the validation tests: runs a callable and requires an
// illum::invalid_parameter whose message names every given part.
#pragma once

#include <catch2/catch.hpp>

#include <initializer_list>
#include <string>

#include <illum/error.hpp>

/// Runs f and requires an invalid_parameter whose message contains every part.
template <class F>
void require_invalid(F&& f, std::initializer_list<const char*> parts) {
    try {
        f();
    } catch (const illum::invalid_parameter& e) {
        const std::string message = e.what();
        for (const char* part : parts) {
            INFO("message: " << message);
            CHECK(message.find(part) != std::string::npos);
        }
        return;
    }
    FAIL("no invalid_parameter thrown");
}
