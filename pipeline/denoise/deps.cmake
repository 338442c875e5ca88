# Denoise stage (issue 9): CBM3D and noise measurement. TBB is already linked by pipeline/; the JSON
# noise report uses nlohmann_json (header-only).
find_package(nlohmann_json REQUIRED)
target_link_libraries(vitrine_pipeline PRIVATE nlohmann_json::nlohmann_json TBB::tbb)
