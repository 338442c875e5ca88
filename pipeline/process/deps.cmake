# pipeline/process: the chain of `vitrine process` (process.h).
find_package(nlohmann_json REQUIRED)
target_link_libraries(vitrine_pipeline PRIVATE nlohmann_json::nlohmann_json)
