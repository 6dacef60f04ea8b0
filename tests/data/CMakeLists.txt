# tests/data extras: the .mat test writes its fixtures with libmatio's API directly.
target_link_libraries(data_mat_loader_test PRIVATE PkgConfig::MATIO)
