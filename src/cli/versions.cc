#include "cli/versions.h"

#include <ceres/version.h>
#include <oneapi/tbb/version.h>
#include <sundials/sundials_config.h>
#include <toml++/toml.h>
#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <opencv2/core/version.hpp>

namespace jcsweep::cli {

std::vector<std::pair<std::string, std::string>> DependencyVersions() {
  auto join = [](int a, int b, int c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  return {{"eigen", join(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"ceres", CERES_VERSION_STRING},
          {"sundials", SUNDIALS_VERSION},
          {"opencv", CV_VERSION},
          {"onetbb", TBB_VERSION_STRING},
          {"cli11", CLI11_VERSION},
          {"tomlplusplus", join(TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)}};
}

}  // namespace jcsweep::cli
