# pipeline/master: Eigen (Umeyama's SVD, ICP's normal equations) and TBB are already linked by
# pipeline/CMakeLists.txt; nlohmann_json (report.json) is header-only.
find_package(nlohmann_json REQUIRED)
target_link_libraries(vitrine_pipeline PRIVATE nlohmann_json::nlohmann_json)
