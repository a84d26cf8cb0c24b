//! The rolling-resistance model of a material pair, one enum for the whole code (scene files,
//! the pair table, the kernels). Depends on nothing, so the scene library includes it too.
#pragma once

namespace rolldem {

//! None, CDT (paper eq. (5), constant directional torque), EPSD (Ai et al. 2011, model C).
enum class RollingModel : int { None = 0, Cdt = 1, Epsd = 2 };

} // namespace rolldem
