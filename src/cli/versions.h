// The versions jcsweep was built with, for provenance records.
#ifndef JCSWEEP_CLI_VERSIONS_H_
#define JCSWEEP_CLI_VERSIONS_H_

#include <string>
#include <utility>
#include <vector>

namespace jcsweep::cli {

// (name, version) of every dependency, from its headers.
std::vector<std::pair<std::string, std::string>> DependencyVersions();

}  // namespace jcsweep::cli

#endif  // JCSWEEP_CLI_VERSIONS_H_
