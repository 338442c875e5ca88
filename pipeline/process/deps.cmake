# pipeline/process: the chain of `vitrine process` (process.h).
find_package(nlohmann_json REQUIRED)
target_link_libraries(vitrine_pipeline PRIVATE nlohmann_json::nlohmann_json)
# The diffuse maps from the photos call pipeline/texture/projective.h (loadWorkspaceViews, projectPhotos), whose
# implementation is being written on another branch. Until it is in the library, photo_colour.cpp compiles the
# call out and PhotoSettings::projectColour reports that it is not built in; turn this on once it is.
option(VITRINE_PROCESS_PROJECTIVE "vitrine process: the diffuse maps from the photos (needs pipeline/texture's projection)" OFF)
if(VITRINE_PROCESS_PROJECTIVE)
  target_compile_definitions(vitrine_pipeline PRIVATE VITRINE_PROCESS_PROJECTIVE=1)
endif()
