#include "usv/cli/process.hpp"

#include <iostream>
#include <stdexcept>

#include "usv/cli/command_line.hpp"
#include "usv/scenario/scenario.hpp"

namespace usv::cli {

int runProcess(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << e.what() << "\n";  // already names the program and the flag
    return 2;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace usv::cli
