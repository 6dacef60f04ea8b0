# datasets_generate: `hydroid generate` with every bundled system linked (see generate_tool.cc);
# used by scripts/make-datasets and by datasets_datasets_test (regeneration byte check).
add_executable(datasets_generate generate_tool.cc)
target_link_libraries(datasets_generate PRIVATE hydroid_ident)
if(TARGET datasets_datasets_test)
  target_compile_definitions(datasets_datasets_test PRIVATE DATASETS_GENERATE_TOOL="$<TARGET_FILE:datasets_generate>")
  add_dependencies(datasets_datasets_test datasets_generate)
endif()
# datasets_drive_friction: the reference simulator of datasets/examples/drive_friction*.csv
# (drive_friction_tool.cc; regenerated and compared byte for byte by datasets_datasets_test).
add_executable(datasets_drive_friction drive_friction_tool.cc)
target_link_libraries(datasets_drive_friction PRIVATE nlohmann_json::nlohmann_json)
if(TARGET datasets_datasets_test)
  target_compile_definitions(datasets_datasets_test PRIVATE DRIVE_FRICTION_TOOL="$<TARGET_FILE:datasets_drive_friction>")
  add_dependencies(datasets_datasets_test datasets_drive_friction)
endif()
