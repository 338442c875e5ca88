// Fallback test environment (see CMakeLists.txt): set before main() unless ctest already set it.
#include <cstdlib>

namespace {
const bool kEnvironmentSet = [] {
    setenv("VITRINE_SOURCE_DIR", VITRINE_MASTER_SOURCE_DIR, 0);
    setenv("VITRINE_SHARED_DATA", VITRINE_MASTER_SHARED_DATA, 0);
    setenv("VITRINE_TEST_OUTPUT", VITRINE_MASTER_TEST_OUTPUT, 0);
    setenv("VITRINE_BIN", VITRINE_MASTER_BIN, 0);
    return true;
}();
} // namespace
