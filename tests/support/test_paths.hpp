#pragma once
// Where the tests find the quadmc binary and the source tree. The paths are compiled into
// one generated unit of the build directory (tests/CMakeLists.txt, test_paths.cpp), not
// into every test: a test unit's compile command is then the same in every clone, so
// ccache (scripts/setup_env.sh, quadmc_launcher) serves it to CI's fresh clones.

namespace quadmc::test {

/// The quadmc binary of this build (absolute path).
const char* exe_path();
/// The source tree this build was configured from (absolute path).
const char* source_dir();
/// The directory of the test plug-ins (build/plugins/*.so).
const char* plugin_dir();

}  // namespace quadmc::test

#define QUADMC_EXE (::quadmc::test::exe_path())
#define QUADMC_SOURCE_DIR (::quadmc::test::source_dir())
#define QUADMC_PLUGIN_DIR (::quadmc::test::plugin_dir())
