#pragma once
// The error policy of every binary, in one place: bad usage or bad input (a malformed
// flag, an invalid scenario) exits 2 with the message; any other failure at start-up or
// at run time exits 1 with it. Nothing escapes as a crash.

#include <functional>

namespace usv::cli {

int runProcess(const char* program, const std::function<int()>& body);

}  // namespace usv::cli
