#pragma once
// The one exception type of pips.

#include <stdexcept>
#include <string>

namespace pips {

/// An error meant for the person running pips, complete in one line: it names the file (and line
/// and column where there are such) and what was expected, e.g.
/// "scene.iv:12:5: expected '{' after Separator". Thrown for bad input and failed I/O only, never
/// inside traversal or shading loops; the CLI prints what() and exits 1.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace pips
