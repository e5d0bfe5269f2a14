// Counts heap allocations made by the calling thread inside a scope.
#pragma once

#include <cstdint>

namespace stiction::test {

/// While alive, every global operator new (and malloc/calloc/realloc outside
/// sanitizer builds) made by this thread is counted. Scopes do not nest.
class AllocationScope {
 public:
  AllocationScope() noexcept;
  ~AllocationScope();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;

  [[nodiscard]] std::int64_t count() const noexcept;
};

/// True if this build can see malloc calls too (not only operator new).
[[nodiscard]] bool counts_malloc() noexcept;

}  // namespace stiction::test
