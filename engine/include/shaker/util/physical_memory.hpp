#pragma once
// This machine's physical memory, which the programs' refusals weigh requests against (a
// box too large to hold, a dataset a damaged file declares far larger than itself).
#include <unistd.h>

namespace shaker {

// In bytes; 0 where the system does not say.
inline double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0;
}

}  // namespace shaker
