// Refusing scenes that cannot fit in memory before anything is allocated for them: a [generate]
// count of 2e9 would otherwise reserve hundreds of GB (std::bad_alloc at best, the OOM killer at
// worst, once the pages are touched).
#pragma once
#include <string>

namespace rolldem::scene {

// Memory a run needs per particle: host scene entry, engine state, and the two neighbour lists
// with their contact histories. Measured 0.9 kB per particle in a loose cloud (max RSS of 20000
// vs 80000 particles, EPSD); a dense pack has ~6 list slots of 56 B per particle in each list.
inline constexpr double kBytesPerParticle = 2048;

// Bytes available now: MemAvailable of /proc/meminfo, else the physical memory; 0 if unknown.
double available_memory();

// "" if `count` particles fit in the available memory, else why not.
std::string memory_shortfall(double count);

} // namespace rolldem::scene
