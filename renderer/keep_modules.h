// Sanitizer builds only: keeps the Vulkan driver and layer libraries resident after vkDestroyInstance.
#pragma once

namespace vitrine::vk::detail {

// LeakSanitizer runs at exit, after the Vulkan loader has dlclose()d the ICD (lavapipe) and its layers.
// What such a library still referenced from its own static data then looks unreferenced, and is reported
// as leaked from "<unknown module>", which no suppression can name (LSan matches function, file or module
// names, and an unloaded module has none). Marking the loaded libvulkan_* and libVkLayer_* modules
// RTLD_NODELETE keeps their data mapped, so LSan sees those references, and a real leak inside them would
// carry the module's name. A no-op outside AddressSanitizer builds (docs/testing.md, "Sanitizers").
void keepVulkanModulesLoaded();

} // namespace vitrine::renderer::detail
