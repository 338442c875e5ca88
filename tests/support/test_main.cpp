// main() of every test binary: the environment the suite promises (tests/CMakeLists.txt), then GoogleTest.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

int main(int argc, char** argv) {
    // Every Vulkan context in a test has the Khronos validation layer on; any message fails the test.
    setenv("VITRINE_VALIDATION", "1", 0);
    // The Vulkan loader complains without a private XDG_RUNTIME_DIR (docs/platform.md).
    if (!std::getenv("XDG_RUNTIME_DIR")) {
        const std::filesystem::path dir = std::filesystem::path(VITRINE_TEST_OUTPUT_DIR) / "xdg-runtime";
        std::filesystem::create_directories(dir);
        std::filesystem::permissions(dir, std::filesystem::perms::owner_all, std::filesystem::perm_options::replace);
        setenv("XDG_RUNTIME_DIR", dir.c_str(), 1);
    }
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
