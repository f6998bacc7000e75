#include "volume/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "core/error.h"

namespace sw::volume {

uint64_t defaultMemoryBudget() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGE_SIZE);
  const uint64_t cap = uint64_t{64} << 30;
  if (pages <= 0 || pageSize <= 0) return uint64_t{8} << 30;
  const uint64_t physical = static_cast<uint64_t>(pages) * static_cast<uint64_t>(pageSize);
  return std::min(cap, physical / 4 * 3);
}

std::string bytesText(uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 6) {
    value /= 1024.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", value, units[unit]);
  return text;
}

uint64_t checkMemoryBudget(const Dims& dims, SampleType type, uint64_t budgetBytes,
                           const std::string& where) {
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0)
    fail(where, "dimensions " + dimsText(dims) + " must all be positive");
  uint64_t bytes = 0;
  const bool overflow =
      __builtin_mul_overflow(static_cast<uint64_t>(dims.x), static_cast<uint64_t>(dims.y),
                             &bytes) ||
      __builtin_mul_overflow(bytes, static_cast<uint64_t>(dims.z), &bytes) ||
      __builtin_mul_overflow(bytes, static_cast<uint64_t>(bytesPerSample(type)), &bytes);
  if (overflow || bytes > budgetBytes) {
    const std::string need = overflow ? std::string("more than 16 EiB") : bytesText(bytes);
    fail(where, "a " + dimsText(dims) + " " + sampleTypeName(type) + " volume needs " + need +
                    ", more than the memory budget of " + bytesText(budgetBytes) +
                    " (raise it with --memory-budget GIB)");
  }
  return bytes;
}

uint64_t checkMemoryTotal(const std::vector<MemoryItem>& items, uint64_t budgetBytes,
                          const std::string& where, const std::string& fix) {
  uint64_t total = 0;
  for (const MemoryItem& item : items)
    if (__builtin_add_overflow(total, item.bytes, &total)) total = UINT64_MAX;
  if (total <= budgetBytes) return total;
  std::string list;
  for (const MemoryItem& item : items)
    list += (list.empty() ? "" : ", ") + item.what + " " + bytesText(item.bytes);
  fail(where, "needs " + bytesText(total) + " in all, " + bytesText(total - budgetBytes) +
                  " more than the memory budget of " + bytesText(budgetBytes) + " (" + list +
                  "); raise it with --memory-budget GIB" + (fix.empty() ? "" : " or " + fix));
}

}  // namespace sw::volume
