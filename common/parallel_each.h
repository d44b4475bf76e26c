#pragma once
// A parallel loop over independent items (layer patches, levels) whose errors are kept per
// item and rethrown after the loop, the lowest index first, so that a failure reads the same
// whatever the thread count or schedule.
#include <tbb/parallel_for.h>

#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "error.h"

namespace isolayer {

// Runs body(i) for i in [0, n). On failure, rethrows as the same kind (InputError stays an
// InputError) with `what(i)` in front of the message of the lowest failing index.
inline void parallel_each(std::size_t n, const std::function<void(std::size_t)>& body,
                          const std::function<std::string(std::size_t)>& what) {
  std::vector<std::string> errors(n);
  std::vector<char> bad_input(n, 0);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    try {
      body(i);
    } catch (const InputError& e) {
      errors[i] = e.what();
      bad_input[i] = 1;
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (errors[i].empty()) continue;
    const std::string message = what(i) + ": " + errors[i];
    if (bad_input[i]) throw InputError(message);
    throw std::runtime_error(message);
  }
}

}  // namespace isolayer
