# The hydroid command line: one executable, one file per subcommand in commands/,
# each registering itself with the command registry (so adding a command touches no shared file).
file(GLOB HYDROID_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cc)
add_executable(hydroid main.cc command_registry.cc command_ranks.cc ${HYDROID_COMMAND_SOURCES})
target_link_libraries(hydroid PRIVATE hydroid_ident CLI11::CLI11 fmt::fmt)
if(HYDROID_WITH_MPI)
  target_sources(hydroid PRIVATE batch_over_mpi.cc mpi_session.cc mpi_task_runner.cc)
  target_link_libraries(hydroid PRIVATE MPI::MPI_CXX)
  target_compile_definitions(hydroid PRIVATE HYDROID_WITH_MPI=1)
endif()
install(TARGETS hydroid RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
