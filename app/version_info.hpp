// `rolldem --version`: the rolldem version and git commit it was built from, the Kokkos it was
// built against, the backends built in, whether MPI is built in (ROLLDEM_MPI), and the default
// precision.
#pragma once
#include <string>

namespace rolldem {

std::string version_text();

} // namespace rolldem
