# Warnings for Vitrine's own targets (not applied to third-party headers, which are SYSTEM includes).
function(vitrine_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
endfunction()
