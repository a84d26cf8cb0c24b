#include "memory_check.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace rolldem::scene {

double available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    double kb = 0;
    if (words >> key >> kb && key == "MemAvailable:")
      return kb * 1024;
  }
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * page : 0;
}

std::string memory_shortfall(double count) {
  const double need = count * kBytesPerParticle, have = available_memory();
  if (!(have > 0) || need <= have)
    return "";
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "%.0f particles need about %.3g GB of memory (%.0f kB each), more than the %.3g GB "
                "available on this machine",
                count, need / 1e9, kBytesPerParticle / 1024, have / 1e9);
  return buf;
}

} // namespace rolldem::scene
