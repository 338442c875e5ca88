# pipeline/derive: report.json is written with nlohmann_json (header-only). TBB (parallel sampling) is
# already linked by pipeline/CMakeLists.txt. meshoptimizer is NOT linked here: it is only the
# benchmark's peer (bench/decimate).
find_package(nlohmann_json REQUIRED)
target_link_libraries(vitrine_pipeline PRIVATE nlohmann_json::nlohmann_json)
