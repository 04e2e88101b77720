#pragma once
// Helpers for tests of the scene readers: .iv text in, Description or error message out.

#include <string>
#include <vector>

#include "core/error.h"
#include "scene/iv_convert.h"

namespace pips::test {

inline const char* kIvHeader = "#Inventor V2.1 ascii\n";

/// Reads `body` after the standard header as file "t.iv"; warnings are collected when asked.
inline scene::Description read_scene(const std::string& body,
                                     std::vector<scene::Warning>* warnings = nullptr,
                                     const scene::ReadLimits& limits = {}) {
    scene::WarningSink sink;
    if (warnings) sink = [warnings](const scene::Warning& w) { warnings->push_back(w); };
    return scene::read_iv(std::string(kIvHeader) + body, "t.iv", "", limits, sink);
}

/// The message of the pips::Error that `f` throws, or "<no error>". Any other exception type
/// propagates and fails the test.
template <class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "<no error>";
}

/// The error of reading `body` (after the header).
inline std::string scene_error(const std::string& body, const scene::ReadLimits& limits = {}) {
    return error_of([&] { read_scene(body, nullptr, limits); });
}

} // namespace pips::test
