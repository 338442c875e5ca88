# pipeline/bake: Embree 3 ray queries against the master (pipeline/bake/rays.cpp only). TBB (parallel texel
# loops) is already linked by pipeline/CMakeLists.txt.
find_package(embree 3 REQUIRED)
target_link_libraries(vitrine_pipeline PRIVATE embree)
