# Projective texturing benchmark (issue 15): colour from 40 photos of 1.5 MP onto a 2048^2 atlas, timed
# stage by stage, against the same bake from vertex colours in the same run. No texturing engine is
# packaged in Debian bookworm (mvs-texturing, OpenMVS are not), so the peer is our own baker without photos.
if(TARGET vitrine_photoset)
  add_executable(texture_bench texture_bench.cpp)
  target_link_libraries(texture_bench PRIVATE vitrine_photoset vitrine_pipeline vitrine_importer)
  vitrine_warnings(texture_bench)
endif()
