// keepVulkanModulesLoaded (keep_modules.h).
#include "keep_modules.h"

#if defined(__SANITIZE_ADDRESS__)
#define VITRINE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VITRINE_ASAN 1
#endif
#endif

#ifdef VITRINE_ASAN
#include <dlfcn.h>
#include <link.h>

#include <string>
#include <vector>
#endif

namespace vitrine::vk::detail {

void keepVulkanModulesLoaded() {
#ifdef VITRINE_ASAN
    std::vector<std::string> names;
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* out) {
            const std::string name = info->dlpi_name ? info->dlpi_name : "";
            if (name.find("libvulkan_") != std::string::npos || name.find("libVkLayer_") != std::string::npos)
                static_cast<std::vector<std::string>*>(out)->push_back(name);
            return 0;
        },
        &names);
    // RTLD_NOLOAD: only a module already loaded is touched; RTLD_NODELETE then stays with it (dlopen(3)).
    for (const std::string& n : names) dlopen(n.c_str(), RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}

} // namespace vitrine::renderer::detail
