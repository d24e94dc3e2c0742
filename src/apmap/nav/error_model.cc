#include "apmap/nav/error_model.h"

#include <cmath>
#include <stdexcept>

namespace apmap::nav {

void ErrorModel::Validate() const {
  if (!std::isfinite(c_m) || !std::isfinite(k1_mps) || !std::isfinite(k2)) {
    throw std::invalid_argument("ErrorModel: coefficients must be finite");
  }
}

}  // namespace apmap::nav
