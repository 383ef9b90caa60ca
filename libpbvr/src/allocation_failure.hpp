// pbvr: host allocation failures as pbvr::OutOfMemoryError.
//
// The API promises that every failure is a pbvr::Error. A std::vector or
// std::string that cannot get its memory throws std::bad_alloc, or
// std::length_error when asked for more elements than it can ever hold (a
// size computed from a huge count); both mean the same to a caller, who
// catches pbvr::Error. Each public entry point that allocates in proportion
// to its input runs its work through convertAllocationFailure.
#pragma once

#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "pbvr/error.hpp"

namespace pbvr::detail {

/// Returns `work()`; a std::bad_alloc or std::length_error leaving it becomes
/// OutOfMemoryError "<what> could not be allocated (out of host memory)".
/// `what` names the data, with its size where the caller knows it: "the
/// 1200x800 image (14 MiB)"; a callable returning that string is called only
/// on failure (for calls in the frame loop). Other exceptions pass unchanged.
template <typename What, typename Work>
decltype(auto) convertAllocationFailure(const What& what, Work&& work) {
  const auto name = [&]() -> std::string {
    if constexpr (std::is_invocable_v<const What&>)
      return what();
    else
      return std::string(what);
  };
  try {
    return std::forward<Work>(work)();
  } catch (const std::bad_alloc&) {
    throw OutOfMemoryError(name() + " could not be allocated (out of host memory)");
  } catch (const std::length_error&) {
    throw OutOfMemoryError(name() + " could not be allocated (larger than a host array can be)");
  }
}

}  // namespace pbvr::detail
