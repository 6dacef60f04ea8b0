# datasets_generate: `hydroid generate` with every bundled system linked (see generate_tool.cc);
# used by scripts/make-datasets and by datasets_datasets (regeneration byte check).
add_executable(datasets_generate generate_tool.cc)
target_link_libraries(datasets_generate PRIVATE hydroid_ident)
if(TARGET datasets_datasets)
  target_compile_definitions(datasets_datasets PRIVATE DATASETS_GENERATE_TOOL="$<TARGET_FILE:datasets_generate>")
  add_dependencies(datasets_datasets datasets_generate)
endif()
