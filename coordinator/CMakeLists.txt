# The coordinator process (library): the broker (the loop, jobs on workers, client requests),
# the campaign store, authentication and admission of workers' messages, and dashboard/ (the
# read-only HTTP dashboard, docs/service.md). The tcopt command that runs it is cli/.
file(GLOB TCOPT_COORDINATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/*.cc)
add_library(tcopt_coordinator STATIC ${TCOPT_COORDINATOR_SOURCES})
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# dashboard/: the read-only HTTP dashboard (Debian's libcpp-httplib-dev).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_include_directories(tcopt_coordinator PUBLIC ${CMAKE_SOURCE_DIR})
# tcopt_optimise: a hosted optimisation's submission is checked with the parsers of tcopt
# optimise (optimise/prepared_optimisation.h); its search runs in a child process.
target_link_libraries(tcopt_coordinator PUBLIC tcopt_optimise tcopt_evaluation tcopt_transport
  tcopt_proto tcopt_common
  cppzmq SQLite::SQLite3 spdlog::spdlog)
target_link_libraries(tcopt_coordinator PRIVATE PkgConfig::SODIUM PkgConfig::HTTPLIB)
