# pipeline/package: the version recorded in every output folder's manifest (output_folder.cpp).
target_compile_definitions(vitrine_pipeline PRIVATE VITRINE_VERSION="${PROJECT_VERSION}")
